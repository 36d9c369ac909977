"""The closed-form IK of 6R arms with axes 2, 3, 4 parallel and axes 5, 6 meeting
(the UR family), over the shipped UR5 and three class members written here: the UR5
in modified DH with offsets, a base and a tool; a made-up member with every DH term
the solver reads (an antiparallel axis 3, twists that are not right angles, shoulder
and elbow offsets, a skewed last link); and a UR5 with d4 = 0, where the wrist point
W can reach axis 1 and theta1 is free. Oracles: the NumPy DH product, multi-start
Newton (tests/newton.py), and bisection onto each singular set in joint space.
The rest of the UR family shipped in robots/ (UR3, UR10, UR3e, UR5e, UR10e, UR16e) gets
every check here too."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import newton
from pathlib import Path

from conftest import ROOT, compile_shared
from dh_reference import Robot
from generator import pipeline
from helpers import CIK, CppIK, StructIK, check_ik_languages_agree, cpp_ik_library, ik_arms
from robotgen import generate
from verify import check_float_ik, ik_misses, in_limit_turn

UR5 = (ROOT / "robots" / "ur5.yaml").read_text()
LENGTHS = """parameters:
  d1: 0.089159
  a2: -0.425
  a3: -0.39225
  d4: 0.10915
  d5: 0.09465
  d6: 0.0823
"""
VARIANTS = {
    "ur5": UR5,
    "ur5_modified": """name: ur5_modified
convention: modified
angle_unit: rad
""" + LENGTHS + """joints:
  - {type: revolute, alpha: 0,     a: 0,  d: d1,                 limits: [-2*pi, 2*pi]}
  - {type: revolute, alpha: pi/2,  a: 0,  d: 0,  offset: -pi/2,  limits: [-2*pi, 2*pi]}
  - {type: revolute, alpha: 0,     a: a2, d: 0,                  limits: [-2*pi, 2*pi]}
  - {type: revolute, alpha: 0,     a: a3, d: d4, offset: -pi/2,  limits: [-2*pi, 2*pi]}
  - {type: revolute, alpha: pi/2,  a: 0,  d: d5,                 limits: [-2*pi, 2*pi]}
  - {type: revolute, alpha: -pi/2, a: 0,  d: d6,                 limits: [-2*pi, 2*pi]}
base: {xyz: [0.3, -0.2, 0.75], rpy: [0.2, -0.1, 0.6]}
tool: {xyz: [0.01, -0.02, 0.15], rpy: [0.0, 0.3, 1.2]}
""",
    "generic": """name: generic
convention: standard
angle_unit: rad
joints:
  - {type: revolute, alpha: 1.2,  a: 0.05, d: 0.30,  offset: 0.3,  limits: [-3, 3]}
  - {type: revolute, alpha: pi,   a: 0.40, d: 0.07,  offset: -0.5, limits: [-2*pi, 2*pi]}
  - {type: revolute, alpha: 0,    a: 0.35, d: -0.03, offset: 1.0}
  - {type: revolute, alpha: 1.1,  a: 0.02, d: 0.11,                limits: [-2*pi, 2*pi]}
  - {type: revolute, alpha: -0.9, a: 0,    d: 0.09,  offset: 0.2,  limits: [-2*pi, 2*pi]}
  - {type: revolute, alpha: 0.4,  a: 0.03, d: 0.08,                limits: [-4, 4]}
base: {xyz: [0.1, 0.0, 0.2], rpy: [0.0, 0.0, 0.7]}
tool: {xyz: [0.0, 0.0, 0.12], rpy: [0.5, 0.0, 0.0]}
""",
    "ur5_d4zero": UR5.replace("name: ur5", "name: ur5_d4zero").replace("d4: 0.10915", "d4: 0.0"),
}
# the rest of the UR family shipped in robots/ (their tables: test_ur_family.py)
VARIANTS.update({p.stem: p.read_text() for p in sorted((ROOT / "robots").glob("ur*.yaml")) if p.stem != "ur5"})
POSES = 10000


@pytest.fixture(scope="module")
def arms(tmp_path_factory):
    """name -> (Robot, Python module, C, C++): each generated and compiled once here."""
    return ik_arms(tmp_path_factory, VARIANTS, "three parallel axes")


def _misses(robot, sols, T):
    """Largest |fk(s) - T| of each solution: rotation, and position over the reach."""
    miss = np.abs(robot.fk_batch(np.array(sols)) - T)
    return np.maximum(miss[:, :3, :3].max(axis=(1, 2)), miss[:, :3, 3].max(axis=1) / max(1.0, robot.reach()))


def _gap(a, b) -> float:
    return float(np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))).max())


def _check(robot, T, sols, q=None, near=1e-8):
    """Every solution reaches T, they are distinct, and q (if given) is among them."""
    assert sols, "a reachable pose has solutions"
    qs = [s for s, _ in sols]
    assert np.all(np.isfinite(qs))
    assert _misses(robot, qs, T).max() < 1e-10
    assert all(_gap(a, b) > 1e-7 for a, b in itertools.combinations(qs, 2))
    if q is not None:
        limits = [j["limits"] for j in robot.joints]
        reported = np.array([in_limit_turn(v, lim) for v, lim in zip(q, limits)])
        assert min(np.abs(s - reported).max() for s in qs) < near, (q, qs)


@pytest.mark.parametrize("name", list(VARIANTS))
def test_random_poses_in_c(name, arms):
    """10,000 poses fk(q), q uniform within the limits (IKFast's test size)."""
    robot, _, c, _ = arms[name]
    rng = np.random.default_rng(17)
    counts = set()
    for q in robot.random_q(rng, POSES):
        T = robot.fk(q)
        sols = c.ik(T)
        singular = any(f & 56 for _, f in sols)       # near a fold, q is conditioned as sqrt(eps)
        _check(robot, T, sols, q, 1e-6 if singular else 1e-8)
        counts.add(len(sols))
    assert 8 in counts


@pytest.mark.parametrize("name", list(VARIANTS))
def test_python_c_and_cpp_agree(name, arms):
    robot, module, c, cpp = arms[name]
    check_ik_languages_agree(robot, module, c, cpp, robot.random_q(np.random.default_rng(18), 200))


@pytest.mark.parametrize("name", list(VARIANTS))
def test_degenerate_angles(name, arms):
    """IKFast's degenerate samples: every joint at 0, +-pi/2 or pi (most poses singular):
    every solution reaches the pose, and ik_nearest(T, q) returns q."""
    robot, module, c, _ = arms[name]
    values = np.array([0.0, math.pi / 2, -math.pi / 2, math.pi])
    rng = np.random.default_rng(19)
    for index in rng.choice(4 ** 6, 400, replace=False):
        q = values[[(index // 4 ** k) % 4 for k in range(6)]]
        T = robot.fk(q)
        sols = c.ik(T)
        _check(robot, T, sols)
        assert [f for _, f in sols] == [f for _, f in module.ik(T)]
        # q itself where a joint is free (theta6 at s5 = 0): ik_nearest takes it from q_ref
        near, _ = module.ik_nearest(T, q, within_limits=False)
        assert _gap(near, q) < 1e-6, (q, near)
        if all(j["limits"] is None or j["limits"][0] <= v <= j["limits"][1] for v, j in zip(q, robot.joints)):
            status, near = c.nearest(T, q)
            assert status >= 0 and _gap(near, q) < 1e-6, (q, near)


def _wrist_point(robot, q):
    """W: where axes 5 and 6 meet, from the oracle's frames."""
    frames = robot.frames(q)
    f5, f6 = (frames[5], frames[6]) if robot.convention == "modified" else (frames[4], frames[5])
    # the point of axis 5 nearest axis 6 (they meet)
    p, u, o, v = f5[:3, 3], f5[:3, 2], f6[:3, 3], f6[:3, 2]
    w = p - o
    b = u @ v
    t = (b * (v @ w) - (u @ w)) / (1 - b * b)
    return p + t * u, frames


def _axis(robot, frames, k):
    f = frames[k] if robot.convention == "modified" else frames[k - 1]
    return f[:3, 3], f[:3, 2]


def _shoulder(robot, q):
    """det[z1, z2, W - o1]: zero where the line through W parallel to axes 2-4 meets axis 1."""
    w, frames = _wrist_point(robot, q)
    o1, z1 = _axis(robot, frames, 1)
    _, z2 = _axis(robot, frames, 2)
    return float(np.linalg.det(np.array([z1, z2, w - o1])))


def _bisect(f, q, joint):
    """q with q[joint] moved to a root of f on the first grid cell where it changes sign."""
    grid = np.linspace(-math.pi, math.pi, 129)
    values = []
    for g in grid:
        x = q.copy()
        x[joint] = g
        values.append(f(x))
    for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]):
        if fa * fb <= 0:
            lo, hi, flo = a, b, fa
            break
    else:
        return None
    x = q.copy()
    for _ in range(200):
        x[joint] = (lo + hi) / 2
        fm = f(x)
        if flo * fm <= 0:
            hi = x[joint]
        else:
            lo, flo = x[joint], fm
    x[joint] = (lo + hi) / 2
    return x


def _wrist(robot, q):
    """(z2 x z6) . z5: zero where axis 6 is parallel to axes 2-4 (and, off the UR
    family, where it only lies in the plane of axes 2 and 5)."""
    frames = robot.frames(q)
    z2, z5, z6 = (_axis(robot, frames, k)[1] for k in (2, 5, 6))
    return float(np.cross(z2, z6) @ z5)


def _theta3(robot):
    """Screw-form joint 3 is joint 3 in both conventions: theta3 = q3 + offset3."""
    return robot.joints[2]["offset"]


def _singular_poses(robot, kind, rng, count):
    out = []
    for attempt in range(20 * count):
        q = robot.random_q(rng, 1)[0]
        if kind == "wrist":
            x = _bisect(lambda v: _wrist(robot, v), q, 4)
        elif kind == "shoulder":
            x = _bisect(lambda v: _shoulder(robot, v), q, 1)
        else:                        # theta3 = 0 (stretched) or pi (folded)
            x = q.copy()
            x[2] = (math.pi if attempt % 2 else 0.0) - _theta3(robot)
        if x is not None:
            out.append(x)
        if len(out) == count:
            return out
    raise AssertionError(f"no {kind} singular poses found")


@pytest.mark.parametrize("kind", ["wrist", "shoulder", "elbow"])
@pytest.mark.parametrize("name", list(VARIANTS))
def test_singular_poses(name, kind, arms):
    """Poses bisected onto each singular set: finite solutions that reach the pose, in
    every language; the flag is set on q's own branch (where the set is a singularity
    of this robot: the generic member's axis 6 is never parallel to axes 2-4); and
    ik_nearest(T, q) returns q, its free joint taken from q_ref."""
    robot, module, c, cpp = arms[name]
    rng = np.random.default_rng(20)
    bit = {"wrist": 32, "shoulder": 8, "elbow": 16}[kind]
    flagged = 0
    for q in _singular_poses(robot, kind, rng, 25):
        T = robot.fk(q)
        for solve in (module.ik, c.ik, cpp.ik):
            sols = solve(T)
            _check(robot, T, sols)
        flagged += any(f & bit for _, f in c.ik(T))
        near, flags = module.ik_nearest(T, q)
        assert _misses(robot, [near], T).max() < 1e-10
        assert _gap(near, q) < 1e-6, (q, near)
        status, nq = c.nearest(T, q)
        assert _gap(nq, q) < 1e-6
        if status != flags:       # a double root: which of its two is nearer q is rounding
            assert _gap(nq, near) < 1e-6, (status, flags)
    assert flagged == (0 if name == "generic" and kind == "wrist" else 25)


@pytest.fixture(scope="module")
def float_arms(arms, tmp_path_factory):
    """name -> (C built with KINEGEN_USE_FLOAT, the C++ solver for float)."""
    dirs = {name: Path(module.__file__).parent for name, (_, module, _, _) in arms.items()}
    work = tmp_path_factory.mktemp("float")
    cpp = cpp_ik_library(list(dirs.values()), work / "ik_cpp.so", "float")
    out = {}
    for name, (robot, _, _, _) in arms.items():
        library = compile_shared([dirs[name] / f"{robot.name}.c"], work / f"{name}.so", ["KINEGEN_USE_FLOAT"])
        out[name] = (CIK(library, robot.name, 6, np.float32), CppIK(cpp, robot.name, 6))
    return out


@pytest.mark.parametrize("name", list(VARIANTS))
def test_float_ik_at_random_and_singular_poses(name, arms, float_arms):
    """In float, C and C++, their own tolerances (128 float epsilons): every pose fk(q)
    rounded to float has solutions reaching it to verify.FLOAT_IK_BOUND, at 300 random
    q and 25 q bisected onto each singular set, whose flag is set at 90 % of them at
    least (the generic member's axis 6 is never parallel to axes 2-4: no wrist flag).
    (Issue 19: with double's tolerances the UR5 found no solution at 45 of 200 poses at
    its shoulder singularity.)"""
    robot = arms[name][0]
    rng = np.random.default_rng(23)
    check_float_ik(robot, float_arms[name], robot.random_q(rng, 300))
    for kind in ("wrist", "shoulder", "elbow"):
        if name == "ur5_d4zero" and kind == "shoulder":
            continue    # W on axis 1: test_theta1_free_where_only_some_theta1_reach (a known gap)
        share = 0.0 if name == "generic" and kind == "wrist" else 0.9
        check_float_ik(robot, float_arms[name], _singular_poses(robot, kind, rng, 25), kind=kind, share=share)


def test_theta1_free_where_w_is_on_axis_1(arms):
    """With d4 = 0, W on axis 1: theta1 is free, taken from q_ref (0 in ik)."""
    robot, module, c, cpp = arms["ur5_d4zero"]
    rng = np.random.default_rng(21)
    for _ in range(20):
        q = robot.random_q(rng, 1)[0]

        def radial(v):       # W's signed distance from axis 1, along the arm's plane
            w, frames = _wrist_point(robot, v)
            o1, z1 = _axis(robot, frames, 1)
            _, z2 = _axis(robot, frames, 2)
            return float(np.cross(z2, z1) @ (w - o1))

        x = _bisect(radial, q, 1)
        T = robot.fk(x)
        for solve in (module.ik, c.ik, cpp.ik):
            sols = solve(T)
            _check(robot, T, sols)
            assert all(f & 8 for _, f in sols)
        status, nq = c.nearest(T, x)
        assert status & 8 and _gap(nq, x) < 1e-6


@pytest.mark.xfail(strict=True, reason="known gap: with W on axis 1, theta1 is taken as q_ref's (0 in "
                   "ik) although the 2R reaches only from some theta1 (README, the parallel class)")
def test_theta1_free_where_only_some_theta1_reach(arms):
    """With d4 = 0 and W exactly on axis 1 near the top of the reach, theta1 is free only
    within an interval: the pose fk(q) has q's own solution (ik_nearest(T, q) finds it),
    so ik must return solutions too. Found by the float tests of issue 19 (there W is on
    axis 1 within the tolerance at every pose bisected onto that set)."""
    robot, module, c, cpp = arms["ur5_d4zero"]
    q = np.array([-5.269598, -1.506588, 6.251814, 4.241504, -4.308738, 2.797798])
    T = robot.fk(q)
    w, _ = _wrist_point(robot, q)
    T[:2, 3] -= w[:2]             # W onto axis 1 (the z axis here): q is off it by 1.3e-7
    assert c.nearest(T, q)[0] >= 0
    for solve in (module.ik, c.ik, cpp.ik):
        assert solve(T), "a reachable pose with W on axis 1 has no solution"


@pytest.mark.parametrize("name", list(VARIANTS))
def test_newton_finds_no_solution_the_ik_missed(name, arms):
    """The solutions are all there is: multi-start Newton from 300 starts finds none
    that the IK does not return (so the count is the true count)."""
    robot, _, c, _ = arms[name]
    rng = np.random.default_rng(22)
    for q in robot.random_q(rng, 3):
        T = robot.fk(q)
        sols = [s for s, _ in c.ik(T)]
        for found in newton.solve(robot, T, robot.random_q(rng, 300)):
            assert min(_gap(found, s) for s in sols) < 1e-6, f"Newton found {found}, which the IK missed"


@pytest.mark.parametrize("name", list(VARIANTS))
def test_unreachable_poses_have_no_solution(name, arms):
    robot, module, c, cpp = arms[name]
    far = robot.fk(np.zeros(6))
    far[:3, 3] += 3 * robot.reach()
    for solve in (module.ik, c.ik, cpp.ik):
        assert solve(far) == []
    assert module.ik_nearest(far, np.zeros(6)) is None and c.nearest(far, np.zeros(6))[0] == -1


@pytest.mark.parametrize("name", ["ur5", "ur5_modified"])
def test_struct_parameters_calibrated_at_run_time(name, tmp_path):
    """--params struct: every length moved by up to 10 % at run time (a calibrated
    UR5); Python, C and C++ agree, every solution reaches the calibrated pose, q is
    among them, ik_nearest returns q, ik_numeric takes the closed form's seed."""
    built = generate(tmp_path, VARIANTS[name], pipeline.Options(params="struct"))
    StructIK(built).check(np.random.default_rng(23), ik_misses, trials=3, poses=150)


def test_equal_links_nearly_folded_are_not_taken_for_theta2_free(tmp_path):
    """Regression (as in the planar class): with a2 = a3, theta3 within 2e-7 rad of
    folded was merged to pi by angle, making theta2 look free and missing the pose;
    roots merge only where the 2R is folded within IK_EPS."""
    text = UR5.replace("name: ur5", "name: ur5_equal").replace("a3: -0.39225", "a3: -0.425")
    built = generate(tmp_path, text)
    robot, module = Robot(built.path), built.module()
    c = CIK(built.library(), built.name, 6)
    rng = np.random.default_rng(24)
    for delta in (1e-9, 3e-8, 9e-8, 1.1e-7, 1e-6):
        q = robot.random_q(rng, 1)[0]
        q[2] = math.pi - delta - robot.joints[2]["offset"]
        T = robot.fk(q)
        for solve in (module.ik, c.ik):
            _check(robot, T, solve(T))
