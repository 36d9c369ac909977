"""Closed-form inverse kinematics, emitted C, C++ and Python, every shipped robot with
a spherical wrist. Oracle: the emitted FK (itself held to the NumPy DH product)."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from clib import CLibrary
from conftest import ROOT, SHIPPED, CRobot, compile_shared, robot_id
from generator import pipeline
from helpers import CIK, CppIK, StructIK, cpp_ik_library
from robotgen import generate
from verify import check_float_ik, ik_misses
from dh_reference import Robot
from test_jacobian import PythonFactors, _singular_configuration

WITH_IK = [p for p in SHIPPED if p.stem in ("anthropomorphic", "puma560", "stanford", "kr6", "ur5")]
POSES = 1000


def _random_q(path, rng, count):
    robot = Robot(path)
    q = rng.uniform(-math.pi, math.pi, (count, robot.ndof))
    for k, j in enumerate(robot.joints):
        if not j["revolute"]:
            q[:, k] = rng.uniform(*j["limits"], count) if j.get("limits") else rng.uniform(0.2, 1.0, count)
    return q


def _distance(a, b, revolute):
    d = np.asarray(a, float) - np.asarray(b, float)
    d[revolute] = np.arctan2(np.sin(d[revolute]), np.cos(d[revolute]))
    return float(np.abs(d).max())


def _expected_count(path, T) -> int | None:
    """How many solutions a pose has, from the geometry alone: 2 wrist x 2 elbow per
    shoulder branch that reaches the wrist centre. Without a shoulder offset a1
    both branches see the wrist centre at the same distance (8); the KR 6's a1
    moves the shoulder with theta1, so the branch reaching back over the base may
    fall short (4). None for the UR5: how many of its 2R branches reach depends on
    the pose in no simpler way, so its count is held to multi-start Newton instead
    (test_ik_parallel.py)."""
    if path.stem == "ur5":
        return None
    if path.stem != "kr6":
        return 8
    robot = Robot(path)
    j = robot.joints
    a1, d1, a2, a3, d4 = j[0]["a"], j[0]["d"], j[1]["a"], j[2]["a"], j[3]["d"]
    centre = T[:3, 3] - T[:3, 2] * j[5]["d"]          # back along z6 by d6
    reach = math.hypot(a3, d4)
    count = 0
    for theta1 in (math.atan2(centre[1], centre[0]), math.atan2(centre[1], centre[0]) + math.pi):
        shoulder = np.array([a1 * math.cos(theta1), a1 * math.sin(theta1), d1])
        rho = np.linalg.norm(centre - shoulder)
        count += 4 if abs(a2 - reach) <= rho <= a2 + reach else 0
    return count


@pytest.fixture(scope="module")
def solvers(generated, python_module, c_library, tmp_path_factory):
    out = {}
    cpp = cpp_ik_library([generated / p.stem for p in WITH_IK], tmp_path_factory.mktemp("cpp") / "ik.so")
    for path in WITH_IK:
        robot = path.stem
        module = python_module(robot)
        out[robot] = (module, CIK(c_library(robot), robot, module.NDOF), CppIK(cpp, robot, module.NDOF))
    return out


@pytest.mark.parametrize("language", ["python", "c", "cpp"])
@pytest.mark.parametrize("path", WITH_IK, ids=robot_id)
def test_every_solution_reaches_the_pose_and_the_original_is_among_them(path, language, solvers):
    module, c, cpp = solvers[path.stem]
    solve = {"python": module.ik, "c": c.ik, "cpp": cpp.ik}[language]
    revolute = np.array([j["revolute"] for j in Robot(path).joints])
    rng = np.random.default_rng(11)
    for q in _random_q(path, rng, POSES):
        T = module.fk(q)
        sols = solve(T)
        assert len(sols) == (_expected_count(path, T) or len(sols)) and sols
        for s, _ in sols:
            assert np.all(np.isfinite(s))
            assert np.abs(module.fk(s) - T).max() < 1e-10
        assert min(_distance(s, q, revolute) for s, _ in sols) < 1e-8
        gaps = [_distance(a, b, revolute) for i, (a, _) in enumerate(sols) for b, _ in sols[i + 1:]]
        assert min(gaps) > 1e-6, "generic poses have distinct solutions"


@pytest.mark.parametrize("path", WITH_IK, ids=robot_id)
def test_c_cpp_and_python_agree_and_nearest_picks_the_original(path, solvers):
    module, c, cpp = solvers[path.stem]
    revolute = np.array([j["revolute"] for j in Robot(path).joints])
    rng = np.random.default_rng(12)
    for q in _random_q(path, rng, 200):
        T = module.fk(q)
        py, cc, cx = module.ik(T), c.ik(T), cpp.ik(T)
        assert [f for _, f in py] == [f for _, f in cc] == [f for _, f in cx]
        assert max(_distance(a, b, revolute) for (a, _), (b, _) in zip(py, cc)) < 1e-9
        assert max(_distance(a, b, revolute) for (a, _), (b, _) in zip(cc, cx)) < 1e-9
        near_q, _ = module.ik_nearest(T, q, within_limits=False)
        assert _distance(near_q, q, revolute) < 1e-8
        within_q, within_flags = module.ik_nearest(T, q)     # the limits first
        for nearest in (c.nearest, cpp.nearest):
            # The same distance (a flipped wrist's q6 is pi from q6 either way: a tie
            # that rounding may break to either turn), the same flags, the pose.
            status, nq = nearest(T, q)
            assert status == within_flags
            assert abs(np.sum((nq - q) ** 2) - np.sum((within_q - q) ** 2)) < 1e-9
            assert np.abs(module.fk(nq) - T).max() < 1e-10


@pytest.fixture(scope="module")
def float_solvers(generated, c_library, tmp_path_factory):
    """robot -> (C built with KINEGEN_USE_FLOAT, the C++ solver for float)."""
    cpp = cpp_ik_library([generated / p.stem for p in WITH_IK], tmp_path_factory.mktemp("cpp_float") / "ik.so",
                         "float")
    out = {}
    for path in WITH_IK:
        n = Robot(path).ndof
        out[path.stem] = (CIK(c_library(path.stem, ["KINEGEN_USE_FLOAT"]), path.stem, n, np.float32),
                          CppIK(cpp, path.stem, n))
    return out


@pytest.mark.parametrize("path", WITH_IK, ids=robot_id)
def test_float_ik_solves_every_reachable_pose(path, float_solvers):
    """In float, C and C++: every pose fk(q) (rounded to float) at 1,000 random q has
    solutions reaching it to verify.FLOAT_IK_BOUND. (Issue 19: with double's
    tolerances the PUMA 560 missed 7 of 20,000.)"""
    robot = Robot(path)
    check_float_ik(robot, float_solvers[path.stem], _random_q(path, np.random.default_rng(14), 1000))


@pytest.mark.parametrize("path", WITH_IK, ids=robot_id)
def test_float_ik_at_singular_poses(path, float_solvers, c_library, generated):
    """In float, C and C++, at 60 q bisected (in double) onto each singular set: every
    pose has solutions reaching it, and the set's flag is set at 90 % of them at least.
    (Issue 19: with double's tolerances the PUMA 560 found no solution at 225 of 500
    poses at the elbow singularity, and flagged almost none.)"""
    robot = Robot(path)
    meta = json.loads((generated / path.stem / f"{path.stem}.json").read_text())
    robot.singular_joints = [f["joints"] for f in meta["singularities"]]
    double = CRobot(c_library(path.stem), path.stem, robot.ndof, np.float64)
    rng = np.random.default_rng(21)
    for index, factor in enumerate(meta["singularities"]):
        qs = [_singular_configuration(robot, double, index, len(meta["singularities"]), rng) for _ in range(60)]
        check_float_ik(robot, float_solvers[path.stem], qs, kind=factor["kind"])


def test_float_ik_tolerances_are_set_at_build_time(generated, tmp_path):
    """PUMA560_IK_EPS and _IK_WRIST_EPS given with -D replace the float defaults: a wrist
    centre 1e-3 inside the shoulder offset's cylinder (theta1's margin -1.5e-4 m) has no
    solution at the default (1.5e-5 * IK_SCALE) and solutions with the shoulder flag at
    1e-3; s5 = 1e-3 is a wrist singularity at IK_WRIST_EPS 1e-2 only."""
    source = generated / "puma560" / "puma560.c"
    default = CIK(compile_shared([source], tmp_path / "default.so", ["KINEGEN_USE_FLOAT"]), "puma560", 6,
                  np.float32)
    loose = CIK(compile_shared([source], tmp_path / "loose.so", ["KINEGEN_USE_FLOAT", "PUMA560_IK_EPS=1e-3f",
                                                                  "PUMA560_IK_WRIST_EPS=1e-2f"]),
                "puma560", 6, np.float32)
    robot = Robot(ROOT / "robots" / "puma560.yaml")
    inside = np.eye(4)
    inside[:3, 3] = [0.15005 * (1 - 1e-3), 0.0, 0.3]      # puma560: the wrist centre is T's origin
    assert default.ik(inside) == []
    sols = loose.ik(inside)
    assert sols and all(f & 8 for _, f in sols)
    assert ik_misses(robot, [s for s, _ in sols], inside).max() < 1e-3
    q = np.array([0.3, -0.8, 1.1, 0.4, 1e-3, -0.2])
    T = robot.fk(q)
    assert not any(f & 32 for _, f in default.ik(T))
    assert any(f & 32 for _, f in loose.ik(T))


@pytest.mark.parametrize("path", WITH_IK, ids=robot_id)
def test_unreachable_pose_returns_no_solution(path, solvers):
    module, c, cpp = solvers[path.stem]
    robot = Robot(path)
    far = module.fk(np.zeros(module.NDOF))
    far[:3, 3] *= 50.0
    if all(j["revolute"] for j in robot.joints):
        poses = [far]
    else:
        # A prismatic joint reaches 50 times as far, but only outside its limits.
        assert all(f & module.IK_OUTSIDE_LIMITS for _, f in module.ik(far))
        assert all(f & module.IK_OUTSIDE_LIMITS for _, f in c.ik(far))
        assert all(f & module.IK_OUTSIDE_LIMITS for _, f in cpp.ik(far))
        poses = []
    if path.stem in ("puma560", "stanford"):
        # Wrist centre on axis 1: inside the shoulder offset's cylinder.
        poses.append(np.eye(4) @ robot.tool)
    for T in poses:
        assert module.ik(T) == [] and c.ik(T) == [] and cpp.ik(T) == []
        assert module.ik_nearest(T, np.zeros(module.NDOF)) is None
        assert c.nearest(T, np.zeros(module.NDOF))[0] == -1
        assert cpp.nearest(T, np.zeros(module.NDOF))[0] == -1


@pytest.mark.parametrize("path", WITH_IK, ids=robot_id)
def test_singular_poses_give_finite_correct_solutions(path, solvers, generated):
    module, c, cpp = solvers[path.stem]
    robot = Robot(path)
    meta = json.loads((generated / path.stem / f"{path.stem}.json").read_text())
    robot.singular_joints = [f["joints"] for f in meta["singularities"]]

    rng = np.random.default_rng(13)
    kinds = set()
    for index, factor in enumerate(meta["singularities"]):
        for _ in range(10):
            q = _singular_configuration(robot, PythonFactors(module), index, len(meta["singularities"]), rng)
            T = module.fk(q)
            for solve in (module.ik, c.ik, cpp.ik):
                sols = solve(T)
                assert sols, f"no solution at a {factor['kind']} singularity"
                for s, flags in sols:
                    assert np.all(np.isfinite(s))
                    assert np.abs(module.fk(s) - T).max() < 1e-10
            kinds.add(factor["kind"])
    # the wrist singularity is flagged, with q4 free
    q = _random_q(path, rng, 1)[0]
    q[4] = 0.0
    for solve in (module.ik, c.ik, cpp.ik):
        sols = solve(module.fk(q))
        assert any(f & module.IK_WRIST_SINGULAR for _, f in sols)
    assert {"wrist"} <= kinds


# The shipped robots with a closed form: WITH_IK, and the arms with every axis
# parallel (tests/test_ik_planar.py).
# the rest of the UR family: its IK is checked in test_ik_parallel.py
CLOSED_FORM = WITH_IK + [p for p in SHIPPED if p.stem in ("scara", "planar3r", "panda") or
                         (p.stem.startswith("ur") and p not in WITH_IK)]


def test_robots_without_a_closed_form_say_why(generated, python_module):
    for path in SHIPPED:
        meta = json.loads((generated / path.stem / f"{path.stem}.json").read_text())
        module = python_module(path.stem)
        assert meta["ik"]["closed_form"] == (path in CLOSED_FORM)
        assert hasattr(module, "ik") == (path in CLOSED_FORM)
        for name in (f"{path.stem}.h", f"{path.stem}.hpp"):     # C, C++: the same functions
            text = (generated / path.stem / name).read_text()
            assert (re.search(r"\b(\w+_)?ik(_nearest)?\(", text) is not None) == (path in CLOSED_FORM), name
        if path not in CLOSED_FORM:
            assert meta["ik"]["reason"]


@pytest.mark.parametrize("path", [p for p in WITH_IK if p.stem != "ur5"], ids=robot_id)
def test_struct_parameters_calibrated_at_run_time(path, tmp_path):
    """--params struct: every parameter moved by up to 10 % at run time (a calibrated
    arm); Python, C and C++ agree, every solution reaches the calibrated pose, q is
    among them, ik_nearest returns q, ik_numeric takes the closed form's seed (the UR5:
    tests/test_ik_parallel.py)."""
    built = generate(tmp_path, path.read_text(), pipeline.Options(params="struct"))
    StructIK(built).check(np.random.default_rng(15), ik_misses, trials=3, poses=150)


def test_struct_parameters_that_can_break_the_class_seed_ik_numeric_nominally(tmp_path):
    """Pieper's condition written with a parameter: the UR5's a5 (row 5's a, nominally
    0) as a parameter. A calibrated a5 != 0 parts axes 5 and 6, so with --params struct
    there is no closed form of the calibrated robot: the JSON says why, and the robot
    file's closed form is emitted as ik_nominal (C, C++, Python), the seed of
    ik_numeric. With a5 = 2 mm and the other lengths moved by 1 %, ik_numeric from
    that seed reaches every calibrated pose (the oracle built with the moved values)
    in at most 6 iterations without a q0 or a restart; ik_nominal itself solves the nominal robot. With the
    parameters as constants the robot has its closed form."""
    text = (ROOT / "robots" / "ur5.yaml").read_text().replace("parameters:\n", "parameters:\n  a5: 0\n")
    text = text.replace("{type: revolute, alpha: -pi/2, a: 0,  d: d5,", "{type: revolute, alpha: -pi/2, a: a5, d: d5,")
    assert "a: a5" in text
    built = generate(tmp_path / "struct", text, pipeline.Options(params="struct"))
    meta, module = built.meta["ik"], built.module()
    assert not meta["closed_form"] and "holds for the robot file's values only" in meta["reason"], meta
    assert "seeded by ik_nominal" in meta["reason"] and not hasattr(module, "ik")
    lib = CLibrary(str(built.library()))
    assert hasattr(lib, "ur5_ik_nominal") and not hasattr(lib, "ur5_ik")
    assert "ik_nominal_nearest<Scalar>(" in (built.out / "ur5.hpp").read_text()
    nominal = Robot(built.path)
    rng = np.random.default_rng(16)
    for q in nominal.random_q(rng, 20):
        T = nominal.fk(q)
        assert module.ik_nominal(T) and ik_misses(nominal, [s for s, _ in module.ik_nominal(T)], T).max() < 1e-10
    values = {k: v * (1 + 0.01 * rng.uniform(-1, 1)) for k, v in nominal.names.items()}
    values["a5"] = 0.002
    robot, params = Robot(built.path, overrides=values), module.Params(**values)
    seeded = 0
    for q in robot.random_q(rng, 100):
        T = robot.fk(q)
        solution, info = module.ik_numeric(T, params=params)      # no q0: the seed is all
        assert solution is not None and ik_misses(robot, [solution], T).max() < 1e-10, info
        seeded += info["restarts"] == 0 and info["iterations"] <= 6
    assert seeded >= 90       # the rest: poses the nominal robot cannot reach (4 % measured)
    assert generate(tmp_path / "const", text).meta["ik"]["closed_form"]


def test_a_zero_wrist_length_given_as_a_parameter(tmp_path):
    """Regression: the PUMA 560 with a5 and d5 (its wrist's zero lengths) written as
    parameters of value 0 had no closed form at all: the analysis kept them symbolic,
    as lengths that can be anything. With the parameters as constants a parameter 0
    is a 0: the closed form is emitted and reaches every pose (NumPy DH product), q
    among the solutions; with --params struct a calibration can break the wrist, so
    the IK is ik_numeric seeded by ik_nominal, which reaches a calibrated a5 = 1 mm."""
    text = (ROOT / "robots" / "puma560.yaml").read_text().replace("parameters:\n", "parameters:\n  a5: 0\n  d5: 0\n")
    text = text.replace("{name: wrist2,   type: revolute, alpha: 90,  a: 0,  d: 0,",
                        "{name: wrist2,   type: revolute, alpha: 90,  a: a5, d: d5,")
    assert "a: a5, d: d5" in text
    built = generate(tmp_path / "const", text)
    assert built.meta["ik"]["closed_form"] and built.meta["ik"]["class"] == "spherical wrist", built.meta["ik"]
    robot, module = Robot(built.path), built.module()
    rng = np.random.default_rng(17)
    for q in robot.random_q(rng, 200):
        T = robot.fk(q)
        sols = module.ik(T)
        assert sols and ik_misses(robot, [s for s, _ in sols], T).max() < 1e-10
        assert min(_distance(s, q, [True] * 6) for s, _ in sols) < 1e-8
    struct = generate(tmp_path / "struct", text, pipeline.Options(params="struct"))
    assert not struct.meta["ik"]["closed_form"] and "seeded by ik_nominal" in struct.meta["ik"]["reason"]
    module = struct.module()
    values = dict(Robot(struct.path).names, a5=0.001)
    robot, params = Robot(struct.path, overrides=values), module.Params(**values)
    for q in robot.random_q(rng, 50):
        T = robot.fk(q)
        solution, info = module.ik_numeric(T, params=params)
        assert solution is not None and ik_misses(robot, [solution], T).max() < 1e-10, info
