"""The closed-form IK of 7R arms with one joint given (q_free), over the iiwa 14 (axes
1-2-3 and 5-6-7 meeting: q3 given, solved forward), the same with q7 given (solved
reversed), the Panda (axes 1-2-3 and 5-6 meeting, a wrist offset: q7 given, reversed),
the Kinova Gen3 (offsets along axes 2 and 4, a flipped base, half-turn joint offsets)
and a modified-DH arm written here (an elbow with offsets and a 60 degree twist,
offsets on joints, limits past +-pi, base and tool).
Oracles: the NumPy DH product, multi-start Newton with the free joint held fixed
(tests/newton.py), poses at the degenerate angles 0, +-pi/2, pi of every joint, and
poses bisected onto the singular sets between two solution counts."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

import newton
from conftest import ROOT, compile_shared, run_cli
from generator import pipeline
from generator.derive.ik import free as free_class
from generator.derive.ik import without_offsets
from generator.derive.model import build
from generator.spec import load
from helpers import CIK, CppIK, StructIK, check_ik_languages_agree, cpp_ik_library, free_joint, ik_arms
from robotgen import generate
from verify import ik_misses, reported

IIWA = (ROOT / "robots" / "catalog" / "kuka_lbr_iiwa14_r820.yaml").read_text()
VARIANTS = {
    "iiwa14": IIWA,
    "iiwa14_q7": (IIWA.replace("name: kuka_lbr_iiwa14_r820", "name: iiwa_q7"), pipeline.Options(ik_free=7)),
    "panda": (ROOT / "robots" / "panda.yaml").read_text(),
    "gen3": (ROOT / "robots" / "catalog" / "kinova_gen3.yaml").read_text(),
    "srs_modified": """name: srs_modified
convention: modified
angle_unit: deg
joints:
  - {type: revolute, alpha: 0,    a: 0,    d: 0.34, offset: 15}
  - {type: revolute, alpha: -90,  a: 0,    d: 0,    offset: -30, limits: [-200, 200]}
  - {type: revolute, alpha: 90,   a: 0,    d: 0.4}
  - {type: revolute, alpha: 60,   a: 0.03, d: 0.02, offset: 90, limits: [-400, 400]}
  - {type: revolute, alpha: -90,  a: 0.02, d: 0.38}
  - {type: revolute, alpha: 90,   a: 0,    d: 0}
  - {type: revolute, alpha: -120, a: 0,    d: 0.1,  offset: 45}
base: {xyz: [0.1, -0.2, 0.5], rpy: [0.3, -0.2, 50]}
tool: {xyz: [0.02, 0.01, 0.12], rpy: [10, -20, 35]}
""",
}
# (free joint, reversed) the analysis must find, 0-based
EXPECTED = {"iiwa14": (2, False), "iiwa14_q7": (6, True), "panda": (6, True), "gen3": (2, False),
            "srs_modified": (2, False)}
POSES = 10000
SHOULDER, ELBOW, WRIST, OUTSIDE = 8, 16, 32, 64


@pytest.fixture(scope="module")
def arms(tmp_path_factory):
    """name -> (Robot, Python module, C, C++, free joint): each generated and compiled once."""
    built = ik_arms(tmp_path_factory, VARIANTS, "one free joint")
    return {name: (*v, v[2].free) for name, v in built.items()}


def _gap(a, b) -> float:
    return float(np.abs(np.angle(np.exp(1j * (np.asarray(a, float) - np.asarray(b, float))))).max())


def _want(robot, q, free):
    want = reported(robot, q)
    want[free] = q[free]        # q_free is copied as given
    return want


def _check(robot, T, sols, free, q=None, near=1e-8):
    """Every solution reaches T with q_free in place, they are distinct, and q (if
    given) is among them."""
    assert sols, "a reachable pose has solutions"
    qs = [s for s, _ in sols]
    assert np.all(np.isfinite(qs))
    assert ik_misses(robot, qs, T).max() < 1e-10
    assert all(_gap(a, b) > 1e-7 for a, b in itertools.combinations(qs, 2))
    if q is not None:
        assert all(s[free] == q[free] for s in qs)
        want = _want(robot, q, free)
        gap = (lambda s: np.abs(s - want).max()) if near <= 1e-8 else (lambda s: _gap(s, want))
        assert min(gap(s) for s in qs) < near, (q, qs)


@pytest.mark.parametrize("name", list(VARIANTS))
def test_the_analysis_finds_the_free_joint(name, arms):
    robot, module, _, _, free = arms[name]
    assert free == EXPECTED[name][0] == module.IK_FREE_JOINT - 1
    spec = load(str(Path(module.__file__).parent.parent / "robot.yaml"))
    plan = free_class.solve_free(without_offsets(build(spec)), free)
    assert not isinstance(plan, str) and plan.reversed == EXPECTED[name][1]


@pytest.mark.parametrize("name", list(VARIANTS))
def test_random_poses_in_c(name, arms):
    """10,000 poses fk(q), q uniform within the limits, q_free = q's own: every solution
    reaches the pose, they are distinct, q is among them."""
    robot, _, c, _, free = arms[name]
    rng = np.random.default_rng(51)
    counts = []
    for q in robot.random_q(rng, POSES):
        T = robot.fk(q)
        sols = c.ik(T, q[free])
        _check(robot, T, sols, free, q)
        counts.append(len(sols))
    # each branch of each step its own count: 8, or fewer where a step's equation has no
    # root on a branch (the modified arm's twisted elbow: 6 and 2 too); Newton checks them
    assert max(counts) <= 8


@pytest.mark.parametrize("name", list(VARIANTS))
def test_python_c_and_cpp_agree(name, arms):
    robot, module, c, cpp, _ = arms[name]
    check_ik_languages_agree(robot, module, c, cpp, robot.random_q(np.random.default_rng(52), 300))


@pytest.mark.parametrize("name", list(VARIANTS))
def test_any_q_free_gives_the_pose(name, arms):
    """The self-motion: at 40 values of q_free across its range, every solution reaches
    the same pose with joint K at that value; the pose's own q_free has q among them."""
    robot, module, c, _, free = arms[name]
    rng = np.random.default_rng(53)
    low, high = robot.joints[free]["limits"] or (-math.pi, math.pi)
    for q in robot.random_q(rng, 5):
        T = robot.fk(q)
        for value in np.linspace(low, high, 40):
            sols = c.ik(T, value)
            assert [f for _, f in sols] == [f for _, f in module.ik(T, value)]
            if sols:
                assert all(s[free] == value for s, _ in sols)
                assert ik_misses(robot, [s for s, _ in sols], T).max() < 1e-10


@pytest.mark.parametrize("name", list(VARIANTS))
def test_degenerate_angles(name, arms):
    """IKFast's test set: every joint at 0, pi/2, pi or -pi/2 (500 of the 4^7): finite
    solutions that reach the pose, q among them up to a turn, ik_nearest(T, q) = q (a
    free angle at a singularity is q_ref's); the singular flags are met on the way."""
    robot, module, c, cpp, free = arms[name]
    rng = np.random.default_rng(54)
    seen = 0
    for q in rng.choice([0.0, math.pi / 2, math.pi, -math.pi / 2], (500, 7)):
        T = robot.fk(q)
        sols = c.ik(T, q[free])
        qs = [s for s, _ in sols]
        assert qs and np.all(np.isfinite(qs)) and ik_misses(robot, qs, T).max() < 1e-9, (q, sols)
        seen |= int(np.bitwise_or.reduce([f for _, f in sols]))
        near = module.ik_nearest(T, q, within_limits=False)
        assert near is not None and _gap(near[0], q) < 1e-6, (q, near)
        for nearest in (c.nearest, cpp.nearest):       # inside the limits first
            status, got = nearest(T, q)
            assert status >= 0 and ik_misses(robot, [got], T).max() < 1e-9
    assert seen & (SHOULDER | WRIST | ELBOW), f"no singular flag at the degenerate angles: {seen}"


def _bisect(count) -> tuple[float, float]:
    """(lo, hi), adjacent doubles in [0, 1], where count(t) changes from count(0): to
    the last bit, because near a stretched elbow the next step's margin moves some 25
    times faster than the pose and would jump over its tolerance band in 1e-13."""
    lo, hi, first = 0.0, 1.0, count(0.0)
    while True:
        mid = (lo + hi) / 2
        if mid in (lo, hi):
            return lo, hi
        lo, hi = (mid, hi) if count(mid) == first else (lo, mid)


def _on_the_set(robot, module, c, poses, q_free, qs=(None, None)):
    """The two poses adjacent in t where the count changes: on each side finite solutions
    that reach it (with q, ik_nearest(T, q) returns q); on one side (two roots merging
    into one, or one into none) the double root flagged singular."""
    found = []
    for T, q in zip(poses, qs):
        sols = c.ik(T, q_free)
        found.append(sols)
        got = [s for s, _ in sols]
        assert np.all(np.isfinite(got)) and (not got or ik_misses(robot, got, T).max() < 1e-9)
        if q is not None and got:
            assert _gap(module.ik_nearest(T, q, within_limits=False)[0], q) < 1e-5
    assert any(f & (SHOULDER | ELBOW | WRIST) for sols in found for _, f in sols), found


@pytest.mark.parametrize("name", list(VARIANTS))
def test_poses_bisected_onto_the_reach_boundary(name, arms):
    """A pose moved out from the base until its solution count at its q_free changes
    (a branch, or all, out of reach), bisected to the last bit: there a step's double root
    (the elbow stretched or folded, a pair's or the triple's) is flagged singular."""
    robot, module, c, _, free = arms[name]
    rng = np.random.default_rng(55)
    for q in robot.random_q(rng, 6):
        T = robot.fk(q)
        out = T[:3, 3] / np.linalg.norm(T[:3, 3]) * 3 * robot.reach()

        def moved(t):
            m = T.copy()
            m[:3, 3] += t * out
            return m

        lo, hi = _bisect(lambda t: len(c.ik(moved(t), q[free])))
        _on_the_set(robot, module, c, (moved(lo), moved(hi)), q[free])


@pytest.mark.parametrize("name", list(VARIANTS))
def test_poses_bisected_between_solution_counts(name, arms):
    """Between two configurations (the same q_free) whose poses have different solution
    counts, bisection in joint space to the last bit finds a pose on a singular set: there the
    solutions are finite, reach it, ik_nearest(T, q) returns q, and the double root is
    flagged. (The iiwa has 8 solutions at every pose in its limits: no such pair.)"""
    robot, module, c, _, free = arms[name]
    rng = np.random.default_rng(55)
    found = 0
    qs = robot.random_q(rng, 400)
    for a, b in zip(qs[::2], qs[1::2]):
        b[free] = a[free]

        def count(t):
            q = a + t * (b - a)
            return len(c.ik(robot.fk(q), q[free]))

        if count(0.0) == count(1.0):
            continue
        ends = [a + t * (b - a) for t in _bisect(count)]
        _on_the_set(robot, module, c, [robot.fk(q) for q in ends], a[free], ends)
        found += 1
        if found == 6:
            break
    assert found >= 2 or name.startswith("iiwa"), "no pair of poses with different solution counts"


@pytest.mark.parametrize("name", list(VARIANTS))
def test_newton_with_the_free_joint_fixed_finds_no_solution_the_ik_missed(name, arms):
    """The solutions are all there is for this q_free: multi-start Newton over the six
    other joints (joint K held at q_free) from 200 starts finds none the IK missed."""
    robot, _, c, _, free = arms[name]
    rng = np.random.default_rng(56)
    for q in robot.random_q(rng, 4):
        T = robot.fk(q)
        sols = [s for s, _ in c.ik(T, q[free])]
        for found in newton.solve(robot, T, robot.random_q(rng, 200), fixed=(free, q[free])):
            assert min(_gap(found, s) for s in sols) < 1e-6, f"Newton found {found}, which the IK missed"


@pytest.mark.parametrize("name", list(VARIANTS))
def test_unreachable_poses_have_no_solution(name, arms):
    robot, module, c, cpp, free = arms[name]
    q = robot.random_q(np.random.default_rng(57), 1)[0]
    far = robot.fk(q)
    far[:3, 3] += 3 * robot.reach() * far[:3, 0]
    for solve in (module.ik, c.ik, cpp.ik):
        assert solve(far, q[free]) == []
    assert module.ik_nearest(far, q) is None and c.nearest(far, q)[0] == -1


def test_q_free_outside_its_limits_is_flagged(arms):
    robot, module, c, _, free = arms["iiwa14"]
    q = robot.random_q(np.random.default_rng(58), 1)[0]
    T = robot.fk(q)
    beyond = robot.joints[free]["limits"][1] + 0.01     # the pose is still reached
    sols = c.ik(T, beyond)
    assert sols and all(f & OUTSIDE for _, f in sols)
    assert [f for _, f in module.ik(T, beyond)] == [f for _, f in sols]


@pytest.mark.parametrize("name", list(VARIANTS))
def test_float_builds_reach_the_pose(name, arms, tmp_path):
    """The C built with KINEGEN_USE_FLOAT and the C++ solver for float (IK_EPS and
    IK_WRIST_EPS 1e-5; at 1e-6, the float error of the wrist's equation, one pose in
    3,000 lost its two solutions by the band): at 1,000 poses rounded to float, every solution reproduces the
    pose to 1e-4 (of the scale for positions), and the count is double's where neither
    flags a singular set (float's tolerances make a wider band around each)."""
    robot, module, _, _, free = arms[name]
    out = Path(module.__file__).parent
    c = CIK(compile_shared([out / f"{robot.name}.c"], tmp_path / "float.so", ["KINEGEN_USE_FLOAT"]),
            robot.name, robot.ndof, np.float32, free=free)
    cpp = CppIK(cpp_ik_library([out], tmp_path / "ik_float.so", "float"), robot.name, robot.ndof, free=free)
    rng = np.random.default_rng(59)
    for q in robot.random_q(rng, 1000):
        T = robot.fk(q).astype(np.float32).astype(float)
        value = float(np.float32(q[free]))
        want = module.ik(T, value)
        for solve in (c.ik, cpp.ik):
            sols = solve(T, value)
            if not any(f & (SHOULDER | ELBOW | WRIST) for _, f in want + sols):
                assert len(sols) == len(want), (q, sols, want)
            if sols:
                assert ik_misses(robot, [s for s, _ in sols], T).max() < 1e-4


STRUCT_VARIANTS = {"iiwa14": IIWA, "panda": VARIANTS["panda"]}


@pytest.mark.parametrize("name", list(STRUCT_VARIANTS))
def test_struct_parameters_calibrated_at_run_time(name, tmp_path):
    """--params struct: every parameter moved by up to 10 %: Python, C and C++ agree,
    every solution reaches the calibrated robot's pose, q is among them, ik_nearest
    returns q, ik_numeric takes the closed form's seed (helpers.StructIK.check)."""
    built = generate(tmp_path, STRUCT_VARIANTS[name], pipeline.Options(params="struct"))
    assert built.meta["ik"]["class"] == "one free joint" and free_joint(built.meta) == EXPECTED[name][0]
    StructIK(built).check(np.random.default_rng(60), ik_misses, trials=3, poses=150)


def test_ik_free_chooses_the_joint_and_is_recorded(tmp_path):
    """--ik-free 1 on the iiwa: joint 1 given (axes 2, 3 meet), in the JSON's overrides
    and ik entry; --ik-free 4 (the elbow) leaves no closed form, and the JSON says why."""
    text = IIWA.replace("name: kuka_lbr_iiwa14_r820", "name: iiwa")
    one = generate(tmp_path / "one", text, pipeline.Options(ik_free=1)).meta
    assert one["overrides"]["ik_free"] == 1 and one["ik"]["free_joint"] == 1
    four = generate(tmp_path / "four", text, pipeline.Options(ik_free=4)).meta
    assert not four["ik"]["closed_form"] and "with joint 4 given" in four["ik"]["reason"]
    default = generate(tmp_path / "default", text).meta
    assert default["overrides"]["ik_free"] is None and default["ik"]["free_joint"] == 3


@pytest.mark.parametrize("value, robot", [(8, "kuka_lbr_iiwa14_r820"), (0, "kuka_lbr_iiwa14_r820"),
                                          (3, "ur_ur5e")])
def test_ik_free_out_of_range_is_an_error(value, robot, tmp_path, capsys):
    """A joint that does not exist, or a robot without 7 joints: exit 2, the file named,
    nothing written."""
    path = ROOT / "robots" / "catalog" / f"{robot}.yaml"
    assert run_cli("generate", path, "--out", tmp_path, "--ik-free", value) == 2
    err = capsys.readouterr().err
    assert f"{robot}.yaml" in err and "--ik-free" in err
    assert not any(tmp_path.iterdir())


def test_catalogue_7r_arms_the_analysis_places(tmp_path):
    """The catalogue's 7R arms: the iiwa 7 and 14 and the Gen3 with q3 given, the Panda,
    FR3 and xArm 7 with q7 (their axes 5, 6 meet, axis 7 is off them)."""
    for stem, joint in (("kuka_lbr_iiwa7_r800", 2), ("kuka_lbr_iiwa14_r820", 2), ("kinova_gen3", 2),
                        ("franka_fr3", 6), ("ufactory_xarm7", 6)):
        spec = load(str(ROOT / "robots" / "catalog" / f"{stem}.yaml"))
        assert free_class.default_joint(without_offsets(build(spec)).spec) == joint, stem


def test_a_7r_arm_outside_the_class_gets_the_reason(tmp_path):
    """A Sawyer-like arm (offsets along every other axis, a shoulder offset): no joint
    given leaves two meeting axes at one end and three at the other; the plan says so."""
    from generator.derive import ik

    path = tmp_path / "sawyer.yaml"
    path.write_text("""name: sawyer_like
convention: standard
angle_unit: deg
joints:
  - {type: revolute, alpha: -90, a: 0.081, d: 0.317}
  - {type: revolute, alpha: -90, a: 0,     d: 0.1925, offset: -90}
  - {type: revolute, alpha: 90,  a: 0,     d: 0.4}
  - {type: revolute, alpha: -90, a: 0,     d: -0.1685}
  - {type: revolute, alpha: 90,  a: 0,     d: 0.4}
  - {type: revolute, alpha: -90, a: 0,     d: 0.1363}
  - {type: revolute, alpha: 0,   a: 0,     d: 0.13375}
""")
    plan = ik.plan(build(load(str(path))))
    assert plan.kind is None and plan.reason.startswith("not one free joint: no joint, once given")
