"""Property-based: the closed-form IK of randomly drawn 6R arms with a spherical
wrist (random lengths, shoulder and elbow offsets, offsets on any joint, both
conventions and units, limits past +-pi, base and tool), of drawn arms with
axes 2, 3, 4 parallel and axes 5, 6 meeting (the UR family's class), and of drawn
arms with every axis parallel (planar 2R and 3R, SCARA, with a prismatic joint
anywhere, flipped axes, tilted base and tool), and of drawn 7R arms solved with one
joint given (a shoulder point and a wrist point, or a wrist offset: the iiwa's and
the Panda's kinds).

At random poses fk(q), in Python, C and C++: every solution reproduces the pose
(NumPy DH product) to 1e-10, the solutions are distinct, the original q is among
them as its in-limit turn nearest 0, a multi-start Newton solver written in the
tests finds no solution the IK missed, and ik_nearest(fk(q), q) returns q. The C
built in float solves the same poses rounded to float, and poses bisected onto each
singular set the JSON lists, within verify.FLOAT_IK_BOUND (none only where a pose
within float's rounding has none in double). A NaN or infinite entry of T (or
q_ref, q_free) gives NONFINITE and NaN solutions in C (double and float) and
NonFiniteInput in Python.
"""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import given, note

import newton
import nonfinite
from dh_reference import Robot
from generator import pipeline
from robotgen import generate
import hypothesis.strategies as st
from strategies import (budget, free_joint_arms, parallel_axes_arms, planar_arms, spherical_wrist_arms,
                        with_a_zero_as_parameter, with_length_parameters)
from conftest import CRobot
from helpers import CIK, CppIK, StructIK, cpp_ik_library, free_joint
from verify import check_float_ik, ik_misses, reported, singular_q

POSES = 25
NEWTON_POSES = 2
FLOAT_SINGULAR = 4      # poses per singular set for the float build
_counter = itertools.count()


def _wrapped_gap(a, b) -> float:
    return float(np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))).max())


@budget(12)
@given(text=spherical_wrist_arms())
def test_closed_form_ik_of_a_drawn_arm(text, tmp_path_factory):
    _check_drawn(text, tmp_path_factory, "spherical wrist")


@budget(8)
@given(text=parallel_axes_arms())
def test_closed_form_ik_of_a_drawn_arm_with_three_parallel_axes(text, tmp_path_factory):
    _check_drawn(text, tmp_path_factory, "three parallel axes")


@budget(10)
@given(text=planar_arms())
def test_closed_form_ik_of_a_drawn_arm_with_every_axis_parallel(text, tmp_path_factory):
    _check_drawn(text, tmp_path_factory, "all axes parallel")


@budget(8)
@given(text=free_joint_arms())
def test_closed_form_ik_of_a_drawn_7r_arm_with_one_joint_given(text, tmp_path_factory):
    """7R arms with a shoulder point and a wrist point (the iiwa's kind) or a wrist
    offset (the Panda's): ik(T, q_free) at q_free = q's own value, Newton with that
    joint held fixed as the oracle of the count."""
    _check_drawn(text, tmp_path_factory, "one free joint")


@budget(6)
@given(text=st.one_of(with_length_parameters(spherical_wrist_arms()),
                      with_length_parameters(parallel_axes_arms()), planar_arms(parametric=True),
                      with_length_parameters(free_joint_arms())))
def test_closed_form_ik_of_a_drawn_arm_with_run_time_parameters(text, tmp_path_factory):
    """--params struct: every length of a drawn arm of each class a parameter, moved
    by up to 10 % at run time: Python, C and C++ agree, every solution reaches the
    moved robot's poses, q is among them, ik_nearest returns q, ik_numeric takes the
    closed form's seed (helpers.StructIK)."""
    note(text)
    built = generate(tmp_path_factory.mktemp(f"arm{next(_counter)}"), text, pipeline.Options(params="struct"))
    if not built.meta["params"] or not Robot(built.path).data.get("parameters"):
        return                  # every length 0: nothing to calibrate
    StructIK(built).check(np.random.default_rng(len(text)), ik_misses, trials=2, poses=POSES)


@budget(4)
@given(text=st.one_of(with_a_zero_as_parameter(spherical_wrist_arms()),
                      with_a_zero_as_parameter(parallel_axes_arms())))
def test_a_drawn_arm_whose_zero_length_is_a_parameter_seeds_ik_numeric_nominally(text, tmp_path_factory):
    """One of the wrist's zero lengths written as a parameter z0 (value 0): a calibration
    can break the class, so --params struct emits no ik but ik_nominal, the robot file's
    closed form, and the JSON says so. ik_nominal solves the nominal robot; with z0 = 2 mm
    and the other lengths moved by 1 %, ik_numeric from its seed alone reaches the
    calibrated poses (the oracle built with the moved values)."""
    note(text)
    built = generate(tmp_path_factory.mktemp(f"arm{next(_counter)}"), text, pipeline.Options(params="struct"))
    meta, module = built.meta["ik"], built.module()
    if "z0" not in text or meta["closed_form"]:
        return                  # no zero in the wrist's rows, or one the class does not need
    assert "seeded by ik_nominal" in meta["reason"] and not hasattr(module, "ik"), meta
    nominal = Robot(built.path)
    rng = np.random.default_rng(len(text))
    for q in nominal.random_q(rng, POSES):
        T = nominal.fk(q)
        sols = module.ik_nominal(T)
        assert sols and ik_misses(nominal, [s for s, _ in sols], T).max() < 1e-10
    values = {k: v * (1 + 0.01 * rng.uniform(-1, 1)) for k, v in nominal.names.items()}
    values["z0"] = 0.002
    robot, params = Robot(built.path, overrides=values), module.Params(**values)
    reached = 0
    for q in robot.random_q(rng, POSES):
        T = robot.fk(q)
        solution, info = module.ik_numeric(T, params=params)      # no q0: the seed is all
        assert solution is not None and ik_misses(robot, [solution], T).max() < 1e-10, info
        reached += info["restarts"] == 0
    assert reached >= 0.8 * POSES, reached


def _check_drawn(text, tmp_path_factory, kind):
    note(text)
    built = generate(tmp_path_factory.mktemp(f"arm{next(_counter)}"), text)
    assert built.meta["ik"]["closed_form"] and built.meta["ik"]["class"] == kind, built.meta["ik"]
    robot, module = Robot(built.path), built.module()
    free = free_joint(built.meta)         # a 7R arm: ik(T, q_free), q_free copied as given
    c = CIK(built.library(), built.name, robot.ndof, free=free)
    cpp = CppIK(cpp_ik_library([built.out], built.out / "ik_cpp.so"), built.name, robot.ndof, free=free)
    fast = CIK(built.library([f"{built.name.upper()}_FAST_ATAN2"]), built.name, robot.ndof, free=free)
    rng = np.random.default_rng(len(text))
    for k, q in enumerate(robot.random_q(rng, POSES)):
        T = robot.fk(q)
        given = () if free is None else (q[free],)
        python, compiled, header = module.ik(T, *given), c.ik(T, *given), cpp.ik(T, *given)
        rational = fast.ik(T, *given)       # the C built with its own atan2
        assert [f for _, f in python] == [f for _, f in compiled] == [f for _, f in header] == \
            [f for _, f in rational]
        for (a, _), (b, _), (h, _), (r, _) in zip(python, compiled, header, rational):
            assert np.abs(a - b).max() < 1e-9 and np.abs(b - h).max() < 1e-9 and np.abs(b - r).max() < 1e-9
        assert python, "a reachable pose has solutions"
        assert ik_misses(robot, [s for s, _ in python], T).max() < 1e-10, python
        sols = [s for s, _ in python]
        assert all(_wrapped_gap(a, b) > 1e-7 for a, b in itertools.combinations(sols, 2))
        want = reported(robot, q)
        if free is not None:
            want[free] = q[free]
        assert min(np.abs(s - want).max() for s in sols) < 1e-8, (q, want, sols)
        for solve in (lambda: module.ik_nearest(T, q), lambda: c.nearest(T, q)[::-1],
                      lambda: cpp.nearest(T, q)[::-1]):
            near, flags = solve()
            assert flags >= 0 and np.abs(np.asarray(near) - q).max() < 1e-8, (q, near)
        _check_nearest_choice(module, c, robot, T, robot.random_q(rng, 1)[0])
        if k < NEWTON_POSES:
            starts = robot.random_q(rng, 150)
            for found in newton.solve(robot, T, starts, fixed=None if free is None else (free, q[free])):
                assert min(_wrapped_gap(found, s) for s in sols) < 1e-6, \
                    f"Newton found {found}, which the IK missed"
    _check_float(built, robot, free, rng)
    _check_nonfinite(built, robot)


def _check_nearest_choice(module, c, robot, T, ref):
    """For any q_ref, C's ik_nearest (which keeps only the best solution as the solver
    finds them) picks what Python's (which sorts them all) picks: a solution inside
    the limits where one is, at the least distance from q_ref; also with q passed as
    q_ref."""
    want = module.ik_nearest(T, ref)
    for in_place in (False, True):
        status, got = c.nearest(T, ref, in_place=in_place)
        if want is None:
            assert status == -1
            continue
        best, flags = want
        assert status >= 0 and (status & module.IK_OUTSIDE_LIMITS) == (flags & module.IK_OUTSIDE_LIMITS)
        d_c, d_py = float((got - ref) @ (got - ref)), float((best - ref) @ (best - ref))
        assert abs(d_c - d_py) <= 1e-9 * (1 + d_py), (ref, got, best)   # a tie may go either way
        assert ik_misses(robot, [got], T).max() < 1e-10, (ref, got)


def _check_nonfinite(built, robot):
    """The non-finite policy (tests/nonfinite.py) for the arm's closed-form IK: the C
    in double and float, and the Python."""
    header = built.files[f"{built.name}.h"]
    names = {f.name for f in nonfinite.parse(header, built.name, robot.ndof)
             if f.name.startswith("ik") and f.name not in ("ik_numeric", "ik_options_default")}
    assert names, "no closed-form IK to check"
    for defines, real in (((), np.float64), (("KINEGEN_USE_FLOAT",), np.float32)):
        nonfinite.check_library(built.library(defines), header, built.name, robot, real, names=names)
    nonfinite.check_python(built.module(), header, built.name, robot, names=names)


def _check_float(built, robot, free, rng):
    """The C in float (its own tolerances) at poses rounded to float: random ones, and
    ones bisected (in double) onto each singular set of the JSON."""
    single = CIK(built.library(["KINEGEN_USE_FLOAT"]), built.name, robot.ndof, np.float32, free=free)
    qs = list(robot.random_q(rng, POSES))
    factors = built.meta.get("singularities", [])
    if factors:
        double = CRobot(built.library(), built.name, robot.ndof, np.float64)
        for index, factor in enumerate(factors):
            def value(x, index=index):
                return double.call("singularity_factors", x, len(factors))[index]
            found = (singular_q(robot, value, factor["joints"], rng, tries=3) for _ in range(FLOAT_SINGULAR))
            qs += [q for q in found if q is not None]
    check_float_ik(robot, [single], qs, free=free,
                   double=CIK(built.library(), built.name, robot.ndof, free=free))
