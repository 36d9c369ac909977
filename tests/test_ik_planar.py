"""The closed-form IK of arms with every axis parallel (planar 2R and 3R, SCARA), over
the shipped SCARA and planar 3R and four class members written here: a planar 2R in
standard DH (the yaw is not set by the arm: it must match); a SCARA in modified DH with
the lift first, a flipped axis, offsets, a tilted base and a turned tool; an RRP arm
(the lift last, standard DH, a constant theta, a tilt after the last axis); an RRRP
(a constant turn after the last revolute joint, a DH-row tool); a flipped 2R with a
tool off to the side; and a 2R and a 3R with equal links, whose first joint is free
where the target is on its axis.
An arm with two revolute joints does not set the yaw: its solutions are held to the
pose's position and to its rotation up to a turn about the axes (verify.ik_misses).
Oracles: the NumPy DH product, multi-start Newton (tests/newton.py), and poses built
in joint space onto each singular set."""

from __future__ import annotations

import itertools
import math

from pathlib import Path

import numpy as np
import pytest

import newton
from conftest import ROOT, compile_shared
from generator import pipeline
from helpers import CIK, CppIK, StructIK, check_ik_languages_agree, cpp_ik_library, ik_arms
from robotgen import generate
from verify import ik_misses, reported, within_limits

VARIANTS = {
    "scara": (ROOT / "robots" / "scara.yaml").read_text(),
    "planar3r": (ROOT / "robots" / "planar3r.yaml").read_text(),
    "planar2r": """name: planar2r
convention: standard
angle_unit: rad
joints:
  - {type: revolute, alpha: 0, a: 0.45, d: 0,   limits: [-3, 3]}
  - {type: revolute, alpha: 0, a: 0.3,  d: 0.02}
""",
    "scara_lift_first": """name: scara_lift_first
convention: modified
angle_unit: deg
joints:
  - {type: prismatic, alpha: 0,   a: 0,    theta: 30,  offset: 0.1, limits: [-0.2, 0.4]}
  - {type: revolute,  alpha: 180, a: 0.05, d: 0.12, offset: 20,  limits: [-170, 170]}
  - {type: revolute,  alpha: 0,   a: 0.35, d: -0.04,             limits: [-400, 400]}
  - {type: revolute,  alpha: 180, a: 0.25, d: 0.03, offset: -75}
base: {xyz: [0.2, -0.1, 0.8], rpy: [0.3, -0.2, 50]}
tool: {xyz: [0.04, -0.01, 0.09], rpy: [10, -20, 35]}
""",
    "rrp": """name: rrp
convention: standard
angle_unit: rad
joints:
  - {type: revolute,  alpha: pi, a: 0.4,  d: 0.3, offset: 0.4}
  - {type: revolute,  alpha: 0,  a: 0.25, d: 0.05}
  - {type: prismatic, alpha: pi/2, a: 0.06, theta: 0.7, limits: [0, 0.3]}
""",
    "rrrp": """name: rrrp
convention: standard
angle_unit: deg
joints:
  - {type: revolute,  alpha: 0,   a: 0.3,  d: 0.2}
  - {type: revolute,  alpha: 180, a: 0.25, d: 0,    offset: 15}
  - {type: revolute,  alpha: 0,   a: 0.1,  d: 0.02, limits: [-300, 300]}
  - {type: prismatic, alpha: 0,   a: 0.04, theta: -40, limits: [0, 0.2]}
tool: {alpha: 30, a: 0.03, theta: 20, d: 0.05}
""",
    "flip2r": """name: flip2r
convention: modified
angle_unit: rad
joints:
  - {type: revolute, alpha: 0,  a: 0,   d: 0.1}
  - {type: revolute, alpha: pi, a: 0.4, d: 0.05, offset: 0.3}
tool: {xyz: [0.25, 0.07, 0.03], rpy: [0.1, 0.2, 0.3]}
""",
    "equal2r": """name: equal2r
convention: standard
angle_unit: rad
joints:
  - {type: revolute, alpha: 0, a: 0.45, d: 0.1}
  - {type: revolute, alpha: 0, a: 0.45, d: 0.02, limits: [-3.2, 3.2]}
""",
    "equal3r": """name: equal3r
convention: modified
angle_unit: rad
joints:
  - {type: revolute, alpha: 0, a: 0,   d: 0}
  - {type: revolute, alpha: 0, a: 0.3, d: 0}
  - {type: revolute, alpha: 0, a: 0.3, d: 0, limits: [-2.5, 2.5]}
tool: {a: 0.1}
""",
}
POSES = 10000
BRANCH_ELBOW, SHOULDER, ELBOW, OUTSIDE = 2, 8, 16, 64


@pytest.fixture(scope="module")
def arms(tmp_path_factory):
    """name -> (Robot, Python module, C, C++): each generated and compiled once here."""
    return ik_arms(tmp_path_factory, VARIANTS, "all axes parallel")


def _gap(robot, a, b) -> float:
    d = np.asarray(a, float) - np.asarray(b, float)
    revolute = [j["revolute"] for j in robot.joints]
    d[revolute] = np.angle(np.exp(1j * d[revolute]))
    return float(np.abs(d).max())


def _check(robot, T, sols, q=None, near=1e-8):
    """Every solution reaches T, they are distinct, and q (if given) is among them."""
    assert sols, "a reachable pose has solutions"
    qs = [s for s, _ in sols]
    assert np.all(np.isfinite(qs))
    assert ik_misses(robot, qs, T).max() < 1e-10
    assert all(_gap(robot, a, b) > 1e-7 for a, b in itertools.combinations(qs, 2))
    if q is not None:         # as ik reports it; near a singularity, up to a turn (at +-pi)
        want = reported(robot, q)
        gap = (lambda s: np.abs(s - want).max()) if near <= 1e-8 else (lambda s: _gap(robot, s, want))
        assert min(gap(s) for s in qs) < near, (q, qs)


@pytest.mark.parametrize("name", list(VARIANTS))
def test_random_poses_in_c(name, arms):
    """10,000 poses fk(q), q uniform within the limits: 2 solutions each (elbow up and
    down) unless singular, every one reaching the pose, q among them."""
    robot, _, c, _ = arms[name]
    rng = np.random.default_rng(31)
    counts = []
    for q in robot.random_q(rng, POSES):
        T = robot.fk(q)
        sols = c.ik(T)
        _check(robot, T, sols, q, 1e-6 if any(f & (SHOULDER | ELBOW) for _, f in sols) else 1e-8)
        counts.append(len(sols))
    assert counts.count(2) > 0.99 * POSES


@pytest.mark.parametrize("name", list(VARIANTS))
def test_python_c_and_cpp_agree(name, arms):
    robot, module, c, cpp = arms[name]
    check_ik_languages_agree(robot, module, c, cpp, robot.random_q(np.random.default_rng(32), 300))


@pytest.mark.parametrize("name", list(VARIANTS))
def test_degenerate_angles(name, arms):
    """Every revolute joint at 0, +-pi/2 or pi (a prismatic one in its range): every
    solution reaches the pose, in every language, and ik_nearest(T, q) returns q."""
    robot, module, c, cpp = arms[name]
    values = [0.0, math.pi / 2, -math.pi / 2, math.pi]
    rng = np.random.default_rng(33)
    for combo in itertools.product(values, repeat=robot.ndof):
        q = np.array(combo)
        for k, j in enumerate(robot.joints):
            if not j["revolute"]:
                q[k] = robot.random_q(rng, 1)[0][k]
        T = robot.fk(q)
        for solve in (module.ik, c.ik, cpp.ik):
            _check(robot, T, solve(T))
        near, _ = module.ik_nearest(T, q, within_limits=False)
        assert _gap(robot, near, q) < 1e-6, (q, near)


def _elbow_singular(robot, rng, count):
    """q with the 2R stretched or folded: the second revolute joint turned until the
    tool point's distance from the first axis is extreme (a bracketing search on the
    oracle's distance, then a golden-section refinement)."""
    revolute = [k for k, j in enumerate(robot.joints) if j["revolute"]]
    out = []
    for attempt in range(count):
        q = robot.random_q(rng, 1)[0]

        def radius(x):
            v = q.copy()
            v[revolute[1]] = x
            return _target_radius(robot, v)

        grid = np.linspace(-math.pi, math.pi, 721)
        values = np.array([radius(g) for g in grid])
        k = int(np.argmax(values) if attempt % 2 == 0 else np.argmin(values))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
        sign = -1.0 if attempt % 2 == 0 else 1.0
        for _ in range(100):        # golden section on sign * radius
            a, b = hi - 0.618 * (hi - lo), lo + 0.618 * (hi - lo)
            if sign * radius(a) < sign * radius(b):
                hi = b
            else:
                lo = a
        q[revolute[1]] = (lo + hi) / 2
        out.append(q)
    return out


def _target_radius(robot, q):
    """The 2R's reach at q: the distance from the first revolute axis to the tool point
    (two revolute joints) or to the origin of the frame after the last one's link
    removed (three): measured with the oracle's frames, projected on the axes' normal."""
    revolute = [k for k, j in enumerate(robot.joints) if j["revolute"]]
    frames = robot.frames(q)
    axis = (lambda k: frames[k + 1] if robot.convention == "modified" else frames[k])
    first = axis(revolute[0])
    if len(revolute) == 3:
        point = axis(revolute[2])[:3, 3]
    else:
        point = robot.fk(q)[:3, 3]
    z, o = first[:3, 2], first[:3, 3]
    r = point - o
    return float(np.linalg.norm(r - (r @ z) * z))


@pytest.mark.parametrize("name", list(VARIANTS))
def test_stretched_and_folded_elbow(name, arms):
    """Poses with the 2R stretched or folded (searched in joint space on the oracle's
    geometry): one solution, flagged _IK_ELBOW_SINGULAR, that reaches the pose, and
    q (where it is within the limits and joint 1 is not free)."""
    robot, module, c, cpp = arms[name]
    rng = np.random.default_rng(34)
    for q in _elbow_singular(robot, rng, 20):
        T = robot.fk(q)
        for solve in (module.ik, c.ik, cpp.ik):
            sols = solve(T)
            free = any(f & SHOULDER for _, f in sols)      # equal links folded: joint 1 free
            _check(robot, T, sols, None if free or not within_limits(robot, q) else q, 1e-6)
            assert len(sols) == 1 and sols[0][1] & ELBOW, sols


@pytest.mark.parametrize("name", ["equal2r", "equal3r"])
def test_first_joint_free_where_the_target_is_on_its_axis(name, arms):
    """Equal links folded, the 2R's target on axis 1: joint 1 is free (0 in ik, q_ref's
    value in ik_nearest), flagged _IK_SHOULDER_SINGULAR and _IK_ELBOW_SINGULAR."""
    robot, module, c, cpp = arms[name]
    rng = np.random.default_rng(35)
    for _ in range(20):
        q = robot.random_q(rng, 1)[0]
        q[1] = math.pi
        T = robot.fk(q)
        for solve in (module.ik, c.ik, cpp.ik):
            sols = solve(T)
            _check(robot, T, sols)
            assert len(sols) == 1 and sols[0][1] & SHOULDER and sols[0][1] & ELBOW
            assert abs(sols[0][0][0]) < 1e-12
        for nearest in (c.nearest, cpp.nearest):
            status, nq = nearest(T, q)
            assert status & SHOULDER and _gap(robot, nq, q) < 1e-6, (q, nq)
        near, _ = module.ik_nearest(T, q)
        assert _gap(robot, near, q) < 1e-6


def _turned(T, axis, angle):
    """T with its rotation turned about a base axis by angle, the position kept."""
    c, s = math.cos(angle), math.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r = np.eye(3)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    out = T.copy()
    out[:3, :3] = r @ T[:3, :3]
    return out


@pytest.mark.parametrize("name", list(VARIANTS))
def test_poses_the_arm_cannot_take_have_no_solution(name, arms):
    """A pose tilted off the axes' direction, or off the arm's plane (no prismatic
    joint), by 1e-5 has no solution in any language; tilted by 1e-8 (a pose rounded
    to float is off by that much) it is solved (within IK_POSE_EPS = 1e-6): the
    solutions reach it but for the tilt."""
    robot, module, c, cpp = arms[name]
    revolute = [j["revolute"] for j in robot.joints]
    frames = robot.frames(np.zeros(robot.ndof))        # the joints' common axis, base frame
    axis = frames[1 if robot.convention == "modified" else 0][:3, 2]
    # the base axis least aligned with it tilts the tool off it
    tilt_axis = int(np.argmin(np.abs(axis)))
    rng = np.random.default_rng(36)
    for q in robot.random_q(rng, 50):
        T = robot.fk(q)
        cases = [_turned(T, tilt_axis, 1e-5)]
        if all(revolute):
            moved = T.copy()
            moved[:3, 3] += 1e-5 * max(1.0, robot.reach()) * axis
            cases.append(moved)
        for case in cases:
            for solve in (module.ik, c.ik, cpp.ik):
                assert solve(case) == []
            assert module.ik_nearest(case, q) is None and c.nearest(case, q)[0] == -1
        slight = _turned(T, tilt_axis, 1e-8)
        sols = c.ik(slight)
        # the nearest pose the arm takes: off by the tilt itself, 1e-8
        assert sols and ik_misses(robot, [s for s, _ in sols], slight).max() < 1.5e-8


@pytest.mark.parametrize("name", list(VARIANTS))
def test_float_builds_reach_the_pose(name, arms, tmp_path):
    """The C built with KINEGEN_USE_FLOAT and the C++ solver for float (their own
    defaults, IK_EPS 1e-6 and IK_POSE_EPS 1e-4): at 1,000 poses rounded to float, the
    same solution count as double away from the singular sets, and every solution
    reproduces the pose to 1e-4 (of the scale for positions)."""
    robot, module, _, _ = arms[name]
    out = Path(module.__file__).parent
    c = CIK(compile_shared([out / f"{robot.name}.c"], tmp_path / "float.so", ["KINEGEN_USE_FLOAT"]),
            robot.name, robot.ndof, np.float32)
    cpp = CppIK(cpp_ik_library([out], tmp_path / "ik_float.so", "float"), robot.name, robot.ndof)
    rng = np.random.default_rng(39)
    for q in robot.random_q(rng, 1000):
        T = robot.fk(q).astype(np.float32).astype(float)
        want = module.ik(T)
        for solve in (c.ik, cpp.ik):
            sols = solve(T)
            if not any(f & (SHOULDER | ELBOW) for _, f in want):
                assert len(sols) == len(want), (q, sols, want)
            if sols:
                assert ik_misses(robot, [s for s, _ in sols], T).max() < 1e-4


@pytest.mark.parametrize("name", list(VARIANTS))
def test_newton_finds_no_solution_the_ik_missed(name, arms):
    """The solutions are all there is: multi-start Newton from 200 starts finds none
    that the IK does not return."""
    robot, _, c, _ = arms[name]
    rng = np.random.default_rng(37)
    for q in robot.random_q(rng, 4):
        T = robot.fk(q)
        sols = [s for s, _ in c.ik(T)]
        for found in newton.solve(robot, T, robot.random_q(rng, 200)):
            assert min(_gap(robot, found, s) for s in sols) < 1e-6, f"Newton found {found}, which the IK missed"


@pytest.mark.parametrize("name", list(VARIANTS))
def test_unreachable_poses_have_no_solution(name, arms):
    robot, module, c, cpp = arms[name]
    q = robot.random_q(np.random.default_rng(38), 1)[0]
    far = robot.fk(q)
    far[:3, 3] += 3 * robot.reach() * far[:3, 0]        # in the arm's plane, out of reach
    for solve in (module.ik, c.ik, cpp.ik):
        assert solve(far) == []
    assert module.ik_nearest(far, q) is None and c.nearest(far, q)[0] == -1


def test_the_analysis_says_why_an_arm_is_not_in_the_class(tmp_path):
    """A 3R with one twist off 0 or pi, and a 2R with no second link: no closed form,
    the reason names the row."""
    tilted = VARIANTS["planar3r"].replace("name: planar3r", "name: tilted").replace(
        "{type: revolute, alpha: 0, a: l2, d: 0}", "{type: revolute, alpha: 0.1, a: l2, d: 0}")
    meta = generate(tmp_path / "a", tilted).meta["ik"]
    assert not meta["closed_form"] and "axes 2 and 3 are not parallel (alpha of row 3" in meta["reason"]
    short = "name: stub\nconvention: standard\njoints:\n  - {type: revolute, alpha: 0, a: 0.4, d: 0}\n" \
            "  - {type: revolute, alpha: 0, a: 0, d: 0.1}\n"
    meta = generate(tmp_path / "b", short).meta["ik"]
    assert not meta["closed_form"] and "no link between the revolute joint 2 and the tool" in meta["reason"]


# --params struct: the geometry read at run time. The class holds for any value of
# these parameters (every twist a literal), so the closed form is emitted reading them.
STRUCT_VARIANTS = {
    "scara": VARIANTS["scara"],
    "planar3r": VARIANTS["planar3r"],
    "calibrated": """name: calibrated
convention: modified
angle_unit: rad
parameters:
  lift_theta: 0.5
  h: 0.12
  l1: 0.35
  l2: 0.27
  o2: 0.3
  tz: 0.09
joints:
  - {type: prismatic, alpha: 0,  a: 0,  theta: lift_theta, limits: [-0.2, 0.4]}
  - {type: revolute,  alpha: pi, a: 0.05, d: h, offset: o2}
  - {type: revolute,  alpha: 0,  a: l1, d: -0.04}
  - {type: revolute,  alpha: pi, a: l2, d: 0.03}
base: {xyz: [0.2, -0.1, 0.8], rpy: [0.3, -0.2, 0.9]}
tool: {xyz: [0.04, -0.01, tz], rpy: [0.2, -0.3, 0.6]}
""",
}
@pytest.fixture(scope="module")
def struct_arms(tmp_path_factory):
    """name -> the robot generated with --params struct, and compiled (helpers.StructIK)."""
    return {name: StructIK(generate(tmp_path_factory.mktemp(f"struct_{name}"), text,
                                    pipeline.Options(params="struct")))
            for name, text in STRUCT_VARIANTS.items()}


@pytest.mark.parametrize("name", list(STRUCT_VARIANTS))
def test_struct_parameters_calibrated_at_run_time(name, struct_arms):
    """With every parameter moved by up to 10 %: Python, C and C++ agree, every
    solution reaches the calibrated robot's pose, q is among them, ik_nearest returns
    q, ik_numeric is seeded by the closed form (helpers.StructIK.check)."""
    struct_arms[name].check(np.random.default_rng(40), ik_misses)


def test_struct_parameters_that_can_break_the_class_get_no_closed_form(tmp_path):
    """A twist written as a parameter (nominally 0): a calibration can tilt the axis,
    so with --params struct there is no closed form, and the JSON says why; with the
    parameters as constants the nominal robot has one."""
    text = STRUCT_VARIANTS["planar3r"].replace("parameters:\n", "parameters:\n  tw: 0\n").replace(
        "name: planar3r", "name: twisted").replace("{type: revolute, alpha: 0, a: l2, d: 0}",
                                                  "{type: revolute, alpha: tw, a: l2, d: 0}")
    meta = generate(tmp_path / "struct", text, pipeline.Options(params="struct")).meta["ik"]
    assert not meta["closed_form"] and "holds for the robot file's values only" in meta["reason"]
    assert generate(tmp_path / "const", text).meta["ik"]["closed_form"]


@pytest.mark.parametrize("name", ["equal2r", "equal3r"])
def test_equal_links_nearly_folded_are_not_taken_for_the_axis(name, arms):
    """Regression: the elbow's two roots were merged by angle (closer than 2e-7 rad)
    even where the target was not on the first axis by the length test; the merged
    root pi made joint 1 look free (set to 0), missing the pose by up to 1e-7 of the
    reach. Now roots merge only where the 2R is stretched or folded within IK_EPS."""
    robot, module, c, cpp = arms[name]
    for delta in (1e-9, 3e-8, 9e-8, 1.1e-7, 1e-6):
        q = np.zeros(robot.ndof)
        q[0], q[1] = 0.3, math.pi - delta
        T = robot.fk(q)
        for solve in (module.ik, c.ik, cpp.ik):
            sols = solve(T)
            _check(robot, T, sols, q, 1e-6)
            assert not any(f & SHOULDER for _, f in sols), (delta, sols)
