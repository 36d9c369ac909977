"""Closed-form inverse kinematics, emitted C and Python, every shipped robot with a
spherical wrist. Oracle: the emitted FK (itself held to the NumPy DH product)."""

from __future__ import annotations

import ctypes
import json
import math

import numpy as np
import pytest

from conftest import SHIPPED, compile_shared, load_module, robot_id
from dh_reference import Robot
from test_jacobian import PythonFactors, _singular_configuration

WITH_IK = [p for p in SHIPPED if p.stem in ("anthropomorphic", "puma560", "stanford", "kr6")]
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


def _expected_count(path, T) -> int:
    """How many solutions a pose has, from the geometry alone: 2 wrist x 2 elbow per
    shoulder branch that reaches the wrist centre. Without a shoulder offset a1
    both branches see the wrist centre at the same distance (8); the KR 6's a1
    moves the shoulder with theta1, so the branch reaching back over the base may
    fall short (4)."""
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


class CIK:
    def __init__(self, library, robot, ndof):
        self.lib, self.robot, self.n = ctypes.CDLL(str(library)), robot, ndof
        self.dp = ctypes.POINTER(ctypes.c_double)

    def ik(self, T):
        T = np.ascontiguousarray(T, dtype=float).ravel()
        q = np.full(8 * self.n, np.nan)
        flags = (ctypes.c_int * 8)()
        count = getattr(self.lib, f"{self.robot}_ik")(T.ctypes.data_as(self.dp), q.ctypes.data_as(self.dp), flags)
        return [(q[self.n * s:self.n * (s + 1)].copy(), flags[s]) for s in range(count)]

    def nearest(self, T, q_ref):
        T = np.ascontiguousarray(T, dtype=float).ravel()
        q_ref = np.ascontiguousarray(q_ref, dtype=float)
        q = np.zeros(self.n)
        status = getattr(self.lib, f"{self.robot}_ik_nearest")(
            T.ctypes.data_as(self.dp), q_ref.ctypes.data_as(self.dp), q.ctypes.data_as(self.dp))
        return status, q


@pytest.fixture(scope="module")
def solvers(generated, tmp_path_factory):
    out = {}
    for path in WITH_IK:
        robot = path.stem
        module = load_module(generated / robot / f"{robot}.py")
        lib = compile_shared([generated / robot / f"{robot}.c"],
                             tmp_path_factory.mktemp(robot) / "ik.so")
        out[robot] = (module, CIK(lib, robot, module.NDOF))
    return out


@pytest.mark.parametrize("language", ["python", "c"])
@pytest.mark.parametrize("path", WITH_IK, ids=robot_id)
def test_every_solution_reaches_the_pose_and_the_original_is_among_them(path, language, solvers):
    module, c = solvers[path.stem]
    solve = module.ik if language == "python" else c.ik
    revolute = np.array([j["revolute"] for j in Robot(path).joints])
    rng = np.random.default_rng(11)
    for q in _random_q(path, rng, POSES):
        T = module.fk(q)
        sols = solve(T)
        assert len(sols) == _expected_count(path, T)
        for s, _ in sols:
            assert np.all(np.isfinite(s))
            assert np.abs(module.fk(s) - T).max() < 1e-10
        assert min(_distance(s, q, revolute) for s, _ in sols) < 1e-8
        gaps = [_distance(a, b, revolute) for i, (a, _) in enumerate(sols) for b, _ in sols[i + 1:]]
        assert min(gaps) > 1e-6, "generic poses have distinct solutions"


@pytest.mark.parametrize("path", WITH_IK, ids=robot_id)
def test_c_and_python_agree_and_nearest_picks_the_original(path, solvers):
    module, c = solvers[path.stem]
    revolute = np.array([j["revolute"] for j in Robot(path).joints])
    rng = np.random.default_rng(12)
    for q in _random_q(path, rng, 200):
        T = module.fk(q)
        py, cc = module.ik(T), c.ik(T)
        assert [f for _, f in py] == [f for _, f in cc]
        assert max(_distance(a, b, revolute) for (a, _), (b, _) in zip(py, cc)) < 1e-9
        near_q, _ = module.ik_nearest(T, q, within_limits=False)
        assert _distance(near_q, q, revolute) < 1e-8
        status, cq = c.nearest(T, q)
        assert status >= 0


@pytest.mark.parametrize("path", WITH_IK, ids=robot_id)
def test_unreachable_pose_returns_no_solution(path, solvers):
    module, c = solvers[path.stem]
    robot = Robot(path)
    far = module.fk(np.zeros(module.NDOF))
    far[:3, 3] *= 50.0
    if all(j["revolute"] for j in robot.joints):
        poses = [far]
    else:
        # A prismatic joint reaches 50 times as far, but only outside its limits.
        assert all(f & module.IK_OUTSIDE_LIMITS for _, f in module.ik(far))
        assert all(f & module.IK_OUTSIDE_LIMITS for _, f in c.ik(far))
        poses = []
    if path.stem in ("puma560", "stanford"):
        # Wrist centre on axis 1: inside the shoulder offset's cylinder.
        poses.append(np.eye(4) @ robot.tool)
    for T in poses:
        assert module.ik(T) == [] and c.ik(T) == []
        assert module.ik_nearest(T, np.zeros(module.NDOF)) is None
        assert c.nearest(T, np.zeros(module.NDOF))[0] == -1


@pytest.mark.parametrize("path", WITH_IK, ids=robot_id)
def test_singular_poses_give_finite_correct_solutions(path, solvers, generated):
    module, c = solvers[path.stem]
    robot = Robot(path)
    meta = json.loads((generated / path.stem / f"{path.stem}.json").read_text())
    robot.singular_joints = [f["joints"] for f in meta["singularities"]]

    rng = np.random.default_rng(13)
    kinds = set()
    for index, factor in enumerate(meta["singularities"]):
        for _ in range(10):
            q = _singular_configuration(robot, PythonFactors(module), index, len(meta["singularities"]), rng)
            T = module.fk(q)
            for solve in (module.ik, c.ik):
                sols = solve(T)
                assert sols, f"no solution at a {factor['kind']} singularity"
                for s, flags in sols:
                    assert np.all(np.isfinite(s))
                    assert np.abs(module.fk(s) - T).max() < 1e-10
            kinds.add(factor["kind"])
    # the wrist singularity is flagged, with q4 free
    q = _random_q(path, rng, 1)[0]
    q[4] = 0.0
    sols = module.ik(module.fk(q))
    assert any(f & module.IK_WRIST_SINGULAR for _, f in sols)
    assert {"wrist"} <= kinds


def test_robots_without_a_spherical_wrist_say_why(generated):
    for path in SHIPPED:
        meta = json.loads((generated / path.stem / f"{path.stem}.json").read_text())
        module = load_module(generated / path.stem / f"{path.stem}.py")
        assert meta["ik"]["closed_form"] == (path in WITH_IK)
        assert hasattr(module, "ik") == (path in WITH_IK)
        if path not in WITH_IK:
            assert meta["ik"]["reason"]
