"""Tasks (section 19.6-19.7): chosen rows, the task-space weight (eq. 19.100-19.106) and
task priority (eq. 19.122) in C, C++ and Python, every shipped robot. Oracles: numpy's
pinv and the damped formula on the NumPy DH product's Jacobian (tests/dh_reference.py),
the bound of eq. 19.91, and the rows a weight of 0 removes."""

from __future__ import annotations

import ctypes
import json
import math

import numpy as np
import pytest

from clib import CLibrary
from conftest import SHIPPED, robot_id
from cpp_differential import task_inputs, tagged
from dh_reference import Robot
from test_jacobian import PythonFactors, _singular_configuration
from verify import damped_inverse

D = ctypes.c_double
P = ctypes.POINTER(D)
POSITION, ORIENTATION, ALL = 0x07, 0x38, 0x3F


def _ptr(a):
    return np.ascontiguousarray(a, dtype=float).ctypes.data_as(P)


def _mask(rows):
    return np.array([bool(rows >> k & 1) for k in range(6)])


class CTask:
    """The C dls_task, dls_priority, wrist_weight and clik_step of one robot."""

    def __init__(self, lib, prefix, n):
        self.task = getattr(lib, f"{prefix}_dls_task")
        self.task.argtypes = [P, P, ctypes.c_uint, ctypes.c_void_p, D, P]
        self.priority = getattr(lib, f"{prefix}_dls_priority")
        self.priority.argtypes = [P, P, ctypes.c_uint, ctypes.c_uint, D, P]
        self.weight = getattr(lib, f"{prefix}_wrist_weight", None)
        if self.weight is not None:
            self.weight.argtypes, self.weight.restype = [P, D, D, D, P], D
        self.step = getattr(lib, f"{prefix}_clik_step")
        self.step.argtypes = [P, P, P, D, D, D, ctypes.c_int, D, ctypes.c_int, ctypes.c_uint, P]
        self.n = n

    def dls_task(self, q, v, rows, W, damping):
        out = np.full(self.n, np.nan)
        W = None if W is None else np.ascontiguousarray(W, dtype=float)
        status = self.task(_ptr(q), _ptr(v), rows, None if W is None else W.ctypes.data, damping,
                           out.ctypes.data_as(P))
        return status, out

    def dls_priority(self, q, v, rows1, rows2, damping):
        out = np.full(self.n, np.nan)
        return self.priority(_ptr(q), _ptr(v), rows1, rows2, damping, out.ctypes.data_as(P)), out

    def wrist_weight(self, q, sigma, eps, w_min):
        W = np.full(36, np.nan)
        return self.weight(_ptr(q), sigma, eps, w_min, W.ctypes.data_as(P)), W.reshape(6, 6)

    def clik_step(self, q, Td, inverse, damping, rows, Kp=20.0, Ko=20.0, dt=0.01):
        out = np.full(self.n, np.nan)
        status = self.step(_ptr(q), _ptr(Td), _ptr(np.zeros(6)), Kp, Ko, dt, inverse, damping, 3, rows,
                           out.ctypes.data_as(P))
        return status, out


def _both(path, python_module, c_library):
    robot, module = Robot(path), python_module(path.stem)
    return robot, module, CTask(CLibrary(str(c_library(path.stem))), path.stem, robot.ndof)


def _full_rank(Js, bound=1e-3):
    """Js has full row rank (rows <= columns) or full column rank, condition < 1/bound."""
    sv = np.linalg.svd(Js, compute_uv=False)
    return len(sv) == min(Js.shape) and sv[-1] > bound * sv[0]


def _task_rows(module, rng):
    """Row masks to try: the rows J reaches, position, orientation, and a drawn subset."""
    reach = module.IK_ROWS
    drawn = reach & int(rng.integers(1, 64))
    return sorted({reach, reach & POSITION, reach & ORIENTATION, drawn} - {0})


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_dls_task_is_the_pseudo_inverse_of_the_chosen_rows(path, python_module, c_library):
    """At damping 0 on any rows J_s of full rank: qdot = pinv(J_s) v_s (C and Python,
    1e-9); the rows outside are not read (NaN there changes nothing); a full-rank weight
    changes nothing where J_s has full row rank (eq. 19.101: W J_s qdot = W v_s is the
    same system)."""
    robot, module, c = _both(path, python_module, c_library)
    rng = np.random.default_rng(2024)
    checked = 0
    for q in robot.random_q(rng, 40):
        J = robot.jacobian(q)
        for rows in _task_rows(module, rng):
            mask = _mask(rows)
            if not _full_rank(J[mask]):
                continue
            v = rng.normal(size=6)
            want = robot.saturated(np.linalg.pinv(J[mask]) @ v[mask])
            bound = 1e-9 * (1 + np.abs(want).max())
            assert np.abs(module.dls_task(q, v, rows) - want).max() <= bound, rows
            v_outside = np.where(mask, v, np.nan)
            status, got = c.dls_task(q, v_outside, rows, None, 0.0)
            assert status >= 0 and np.abs(got - want).max() <= bound, rows
            if mask.sum() <= robot.ndof:
                A = rng.normal(size=(mask.sum(), mask.sum()))
                W = np.eye(6)
                W[np.ix_(mask, mask)] += 0.3 * (A - A.T)      # I + antisymmetric: singular values >= 1
                status, got = c.dls_task(q, v, rows, W, 0.0)
                assert status >= 0 and np.abs(got - want).max() <= 1e-7 * (1 + np.abs(want).max()), rows
            checked += 1
    assert checked >= 40


def _wrist_singular(robot, rng):
    """Random q with q5 bisected onto axes 4 and 6 aligned ((a4 x a6) . a5 = 0 on the
    oracle's J)."""
    q = robot.random_q(rng, 1)[0]

    def f(x):
        y = q.copy()
        y[4] = x
        w = robot.jacobian(y)[3:]
        return float(np.cross(w[:, 3], w[:, 5]) @ w[:, 4])
    grid = np.linspace(-math.pi, math.pi, 65)
    a, b = next((a, b) for a, b in zip(grid, grid[1:]) if f(a) * f(b) <= 0)
    for _ in range(80):
        m = (a + b) / 2
        a, b = (a, m) if f(a) * f(m) <= 0 else (m, b)
    q[4] = (a + b) / 2
    return q


WRISTS = [p for p in SHIPPED
          if "_wrist_weight(" in (p.parent.parent / "generated" / p.stem / f"{p.stem}.h").read_text()]


def test_the_wrist_weight_is_emitted_for_the_spherical_wrists():
    assert {p.stem for p in WRISTS} == {"anthropomorphic", "kr6", "puma560", "stanford"}


@pytest.mark.parametrize("path", WRISTS, ids=robot_id)
def test_wrist_weight_removes_the_infeasible_direction(path, python_module, c_library):
    """At wrist-singular q (bisected): u is orthogonal to axes 4, 5 and 6 of the oracle's
    J; with sigma = 0 and w_min = 0, dls_task with W equals DLS on the five task
    directions orthogonal to [0; u] (the weight removes exactly the velocity the wrist
    cannot give); with w_min > 0, |qdot| <= |W v| / (2 damping) (eq. 19.91)."""
    robot, module, c = _both(path, python_module, c_library)
    rng = np.random.default_rng(105)
    for _ in range(10):
        q = _wrist_singular(robot, rng)
        J = robot.jacobian(q)
        assert np.linalg.svd(J, compute_uv=False)[-1] < 1e-9
        w, W = c.wrist_weight(q, 0.0, 0.1, 0.0)
        assert w == 0.0
        u = np.linalg.eigh(W[3:, 3:])[1][:, 0]       # the eigenvalue 0's vector
        assert np.abs(J[3:, 3:].T @ u).max() <= 1e-9
        basis = np.linalg.svd(np.concatenate([np.zeros(3), u])[None, :])[2][1:]      # the orthogonal 5
        v = rng.normal(size=6)
        want = robot.saturated(damped_inverse(basis @ J, 0.05) @ (basis @ v))
        status, got = c.dls_task(q, v, ALL, W, 0.05)
        assert status >= 0 and np.abs(got - want).max() <= 1e-9 * (1 + np.abs(want).max())
        assert np.abs(module.dls_task(q, v, ALL, module.wrist_weight(q, 0.0, 0.1, 0.0)[0], 0.05) - want).max() \
            <= 1e-9 * (1 + np.abs(want).max())
        w, W = c.wrist_weight(q, 0.0, 0.1, 0.2)
        assert abs(w - 0.2) <= 1e-15
        status, got = c.dls_task(q, v, ALL, W, 0.05)
        assert status >= 0 and np.linalg.norm(got) <= np.linalg.norm(W @ v) / (2 * 0.05) * (1 + 1e-9)


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_dls_task_stays_bounded_at_singularities(path, generated, python_module, c_library):
    """|qdot| <= |W v_s| / (2 damping) (eq. 19.91 on W J) at configurations bisected
    onto each singularity factor, for the rows J reaches, with and without a weight."""
    robot, module, c = _both(path, python_module, c_library)
    meta = json.loads((generated / path.stem / f"{path.stem}.json").read_text())
    factors = meta.get("singularities", [])
    robot.singular_joints = [f["joints"] for f in factors]
    rng = np.random.default_rng(23)
    rows = module.IK_ROWS
    mask = _mask(rows)
    for index in range(len(factors)):
        for _ in range(2):
            q = _singular_configuration(robot, PythonFactors(module), index, len(factors), rng)
            for W in (np.eye(6), np.eye(6) + 0.2 * rng.normal(size=(6, 6))):
                v = rng.normal(size=6)
                status, got = c.dls_task(q, v, rows, W, 0.05)
                assert status >= 0
                assert np.linalg.norm(got) <= np.linalg.norm((W @ v)[mask]) / (2 * 0.05) * (1 + 1e-9)


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_dls_priority_is_eq_19_122(path, python_module, c_library):
    """Position over orientation at damping 0: qdot = J1^+ v1 + (I - J1^+ J1) J2^+ v2 with
    numpy's pinv (C and Python, 1e-9), and J1 qdot = v1 (the primary task exact; times
    the factor of the speed limits where they scale qdot); at a damping, the damped
    formula with the same structure."""
    robot, module, c = _both(path, python_module, c_library)
    rng = np.random.default_rng(122)
    first, second = module.IK_ROWS & POSITION, module.IK_ROWS & ORIENTATION
    J1rows, J2rows = _mask(first), _mask(second)
    checked = 0
    for q in robot.random_q(rng, 40):
        J = robot.jacobian(q)
        J1, J2 = J[J1rows], J[J2rows]
        v = rng.normal(size=6)
        for damping in (0.0, 0.1):
            if damping == 0 and not (_full_rank(J1) and (not second or _full_rank(J2))):
                continue
            inv = np.linalg.pinv if damping == 0 else (lambda A: damped_inverse(A, damping))   # noqa: E731
            P1 = inv(J1)
            exact = P1 @ v[J1rows] + ((np.eye(robot.ndof) - P1 @ J1) @ inv(J2) @ v[J2rows] if second else 0)
            want = robot.saturated(exact)
            bound = 1e-9 * (1 + np.abs(want).max())
            status, got = c.dls_priority(q, v, first, second, damping)
            assert status >= 0 and np.abs(got - want).max() <= bound, damping
            assert np.abs(module.dls_priority(q, v, damping=damping) - want).max() <= bound
            if damping == 0 and J1.shape[0] <= robot.ndof:
                c_scale = float(np.linalg.norm(want) / np.linalg.norm(exact))     # < 1: scaled to the speed limits
                assert np.abs(J1 @ got - c_scale * v[J1rows]).max() <= 1e-9 * (1 + np.abs(got).max())
                checked += 1
    assert checked >= 20


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_clik_on_the_position_rows_reaches_the_point(path, python_module, c_library):
    """clik_step (C) on the position rows that J reaches, iterated from a start 0.2 rad
    away, whatever the orientation does: with the pseudo-inverse |p_d - p_e| < 1e-8
    after 300 steps; with the transpose (eq. 19.110, Kp = 20, dt = 0.01) the error
    never grows (V = |e|^2 / 2 is its Lyapunov function) and halves."""
    robot, module, c = _both(path, python_module, c_library)
    rng = np.random.default_rng(128)
    rows = module.IK_ROWS & POSITION
    chosen = _mask(rows)[:3]
    for q_star in robot.random_q(rng, 5):
        Td = robot.fk(q_star)
        start = np.array([x + (0.2 if j["revolute"] else 0.01) for x, j in zip(q_star, robot.joints)])
        for inverse in (0, 2):
            q = start.copy()
            errors = [np.linalg.norm((Td[:3, 3] - robot.fk(q)[:3, 3])[chosen])]
            for _ in range(300):
                status, q = c.clik_step(q, Td, inverse, 0.0, rows)
                assert status >= 0
                errors.append(np.linalg.norm((Td[:3, 3] - robot.fk(q)[:3, 3])[chosen]))
            if inverse == 0:
                assert errors[-1] < 1e-8, errors[-1]
            else:
                assert np.all(np.diff(errors) <= 1e-12) and errors[-1] < 0.5 * errors[0], errors[::50]


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_tasks_refuse_non_finite_input(path, python_module, c_library):
    robot, module, c = _both(path, python_module, c_library)
    n = robot.ndof
    q, v = np.full(n, 0.3), np.ones(6)
    for bad_q, bad_v, W in ((np.full(n, np.nan), v, None), (q, np.full(6, np.inf), None),
                            (q, v, np.full((6, 6), np.nan))):
        status, out = c.dls_task(bad_q, bad_v, ALL, W, 0.1)
        assert status == -2 and np.isnan(out).all()        # <ROBOT>_NONFINITE
        with pytest.raises(module.NonFiniteInput):
            module.dls_task(bad_q, bad_v, ALL, W, 0.1)
    status, out = c.dls_priority(np.full(n, np.nan), v, POSITION, ORIENTATION, 0.1)
    assert status == -2 and np.isnan(out).all()
    with pytest.raises(module.NonFiniteInput):
        module.dls_priority(np.full(n, np.nan), v, damping=0.1)
    masked = np.array([1.0, 1.0, 1.0, np.nan, np.nan, np.nan])     # rows outside `rows` are not read
    status, out = c.dls_task(q, masked, POSITION, None, 0.1)
    assert status in (0, 1) and np.isfinite(out).all()
    assert np.isfinite(module.dls_task(q, masked, POSITION, None, 0.1)).all()
    if c.weight is not None:
        assert math.isnan(c.wrist_weight(q, math.nan, 0.1, 0.2)[0])
        assert math.isnan(module.wrist_weight(q, math.nan, 0.1, 0.2)[1])


SPEED_LIMITED = [p for p in SHIPPED if "velocity:" in p.read_text()]


@pytest.mark.parametrize("path", SPEED_LIMITED, ids=robot_id)
def test_speed_limits_scale_qdot_uniformly(path, python_module, c_library):
    """Robots whose file gives joint speed limits (UR5, Panda): for twists large enough to
    exceed them, dls, dls_task, dls_priority, dls_nullspace and clik_step (C, and
    Python) return the unlimited oracle divided by max_j |qdot_j| / velocity_j (the
    direction kept, the fastest joint exactly at its limit) and C status 1; below the
    limits, status 0 and the oracle itself."""
    robot, module, c = _both(path, python_module, c_library)
    lib = CLibrary(str(c_library(path.stem)))
    limit = np.array([j["velocity"] for j in robot.joints])
    assert np.all(limit > 0)
    nullspace = getattr(lib, f"{path.stem}_dls_nullspace")
    nullspace.argtypes = [P, P, D, P, P]
    rng = np.random.default_rng(91)
    scaled = 0
    for q in robot.random_q(rng, 30):
        J = robot.jacobian(q)
        for size in (0.01, 30.0):
            v = size * rng.normal(size=6)
            free = damped_inverse(J, 0.1) @ v
            want = robot.saturated(free)
            over = np.max(np.abs(free) / limit) > 1
            scaled += over
            bound = 1e-9 * (1 + np.abs(want).max())
            status, got = c.dls_task(q, v, ALL, None, 0.1)
            assert status == (1 if over else 0) and np.abs(got - want).max() <= bound
            assert np.abs(module.dls(q, v, 0.1) - want).max() <= bound
            if over:
                assert abs(np.max(np.abs(got) / limit) - 1) <= 1e-12
            status, got = c.dls_priority(q, v, POSITION, ORIENTATION, 0.1)
            assert status in (0, 1) and np.max(np.abs(got) / limit) <= 1 + 1e-12
            qdot0 = rng.normal(size=robot.ndof)
            out = np.full(robot.ndof, np.nan)
            status = nullspace(_ptr(q), _ptr(v), 0.1, _ptr(qdot0), out.ctypes.data_as(P))
            want0 = robot.saturated(damped_inverse(J, 0.1) @ (v - J @ qdot0) + qdot0)
            assert status in (0, 1) and np.abs(out - want0).max() <= 1e-9 * (1 + np.abs(want0).max())
            Td = robot.fk(q + size * 0.02)
            status, q_next = c.clik_step(q, Td, 1, 0.1, ALL, Kp=size, Ko=size)
            Te = robot.fk(q)
            eps = module.orientation_error_quat(Td, Te)
            twist = np.concatenate([size * (Td[:3, 3] - Te[:3, 3]), size * eps])
            step = robot.saturated(damped_inverse(J, 0.1) @ twist)
            assert status in (0, 1) and np.abs(q_next - (q + 0.01 * step)).max() <= 1e-11 * (1 + np.abs(q).max())
    assert 20 <= scaled <= 40      # the large twists exceed the limits, the small ones do not


def test_cpp_tasks_match_c(cpp_differential, python_module, c_library):
    """The C++ dls_task (drawn rows, a weight), dls_priority, clik_step on drawn rows, dls
    past the speed limits and wrist_weight (every shipped header, one program) equal the
    C's at 10 q per robot (1e-9)."""
    for p, k, got in tagged(cpp_differential, "task", SHIPPED, 10):
        robot = Robot(p)
        c = CTask(CLibrary(str(c_library(p.stem))), p.stem, robot.ndof)
        q, q1, v, W, rows = task_inputs(k, robot.ndof)
        _, a = c.dls_task(q, v, rows, W, 0.1)
        reach = python_module(p.stem).IK_ROWS
        _, b = c.dls_priority(q, v, POSITION & reach, ORIENTATION & reach, 0.1)
        _, s = c.clik_step(q, robot.fk(q1), 1, 0.1, rows, Kp=2.0, Ko=3.0)
        _, d = c.dls_task(q, 30.0 * v, ALL, None, 0.1)
        want = list(np.stack([a, b, s, d], axis=1).ravel())
        if c.weight is not None:
            want += list(c.wrist_weight(q, 0.05, 0.1, 0.2)[1].ravel())
        assert np.allclose(got, want, rtol=1e-9, atol=1e-9), (p.stem, k)
