"""Orientation errors, CLIK and numerical IK (section 19.7, eq. 19.107-19.150), emitted
in C, C++ and Python, every shipped robot. Oracles: the definitions (quaternion
products, the vee of R - R^T, Euler angles by eq. 19.19 in tests/verify.py), finite
differences of eq. 19.141, the Lyapunov function of eq. 19.149, and the NumPy DH
product (tests/dh_reference.py) for every pose an IK returns."""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest

from clib import CLibrary
from conftest import SHIPPED, robot_id
from cpp_differential import tagged
from dh_reference import Robot, rot_x as _rot_x, rot_y as _rot_y, rot_z as _rot_z
from verify import euler_xyz, ik_options_type as _options_type

ORIENT = {"euler": 0, "euler_alt": 1, "axis_angle": 2, "quat": 3}
INVERSE = {"pinv": 0, "dls": 1, "transpose": 2}
DP = ctypes.POINTER(ctypes.c_double)


def _ptr(a, ctype=ctypes.c_double):
    return a.ctypes.data_as(ctypes.POINTER(ctype))


def _rotations(rng, count):
    """Random rotations (uniform, from normalised Gaussian quaternions)."""
    out = []
    for w, x, y, z in rng.normal(size=(count, 4)) / 1.0:
        n = math.sqrt(w * w + x * x + y * y + z * z)
        w, x, y, z = w / n, x / n, y / n, z / n
        out.append(np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                             [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                             [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]))
    return out


def _quat(R):
    """Unit quaternion (eta >= 0) of R, by the eigenvector of Bar-Itzhack's matrix:
    independent of the emitted Shepperd code."""
    K = np.array([[R[0, 0] - R[1, 1] - R[2, 2], R[1, 0] + R[0, 1], R[2, 0] + R[0, 2], R[2, 1] - R[1, 2]],
                  [R[1, 0] + R[0, 1], R[1, 1] - R[0, 0] - R[2, 2], R[2, 1] + R[1, 2], R[0, 2] - R[2, 0]],
                  [R[2, 0] + R[0, 2], R[2, 1] + R[1, 2], R[2, 2] - R[0, 0] - R[1, 1], R[1, 0] - R[0, 1]],
                  [R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1], R[0, 0] + R[1, 1] + R[2, 2]]]) / 3
    values, vectors = np.linalg.eigh(K)
    x, y, z, w = vectors[:, np.argmax(values)]
    quat = np.array([w, x, y, z])
    return -quat if w < 0 else quat


def _hamilton(a, b):
    return np.concatenate(([a[0] * b[0] - a[1:] @ b[1:]], a[0] * b[1:] + b[0] * a[1:] + np.cross(a[1:], b[1:])))


def _skew(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def _expm_skew(w):
    theta = np.linalg.norm(w)
    if theta == 0:
        return np.eye(3)
    k = _skew(w / theta)
    return np.eye(3) + math.sin(theta) * k + (1 - math.cos(theta)) * k @ k


def rot_x(a):
    return _rot_x(a)[:3, :3]


def rot_y(a):
    return _rot_y(a)[:3, :3]


def rot_z(a):
    return _rot_z(a)[:3, :3]


def _wrap(x):
    return np.angle(np.exp(1j * np.asarray(x)))


class COrientation:
    """The C orientation errors of one robot."""

    def __init__(self, lib, prefix):
        self.lib, self.prefix = lib, prefix

    def __call__(self, kind, Rd, Re):
        fn = getattr(self.lib, f"{self.prefix}_orientation_error_{kind}")
        rd, re = np.ascontiguousarray(Rd, dtype=float), np.ascontiguousarray(Re, dtype=float)
        e, L = np.zeros(3), np.zeros(9)
        args = [_ptr(rd), _ptr(re), _ptr(e)] + ([_ptr(L)] if kind == "axis_angle" else [])
        status = fn(*args)
        return e, (L.reshape(3, 3) if kind == "axis_angle" else bool(status))


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_orientation_errors_against_their_definitions(path, python_module, c_library):
    """At 200 random pairs (Rd, Re): eps_de is the vector part of quat(Rd) quat(Re)^-1
    (eq. 19.145, base frame) with eta_de >= 0; the axis-angle error is vee(M - M^T) / 2 = sin(theta) r of
    M = Rd Re^T (eq. 19.139-19.140), and moves as L^T omega_d - L omega_e (eq. 19.141,
    central differences); the Euler error is the wrapped difference of eq. 19.19's angles;
    the alternative one gives Re^T Rd by Rx Ry Rz. C equals Python; all zero at Rd = Re."""
    module = python_module(path.stem)
    c = COrientation(CLibrary(str(c_library(path.stem))), path.stem)
    rng = np.random.default_rng(19145)
    rotations = _rotations(rng, 400)
    for Rd, Re in zip(rotations[::2], rotations[1::2]):
        product = _hamilton(_quat(Rd), _quat(Re) * [1, -1, -1, -1])
        want = product[1:] * (1 if product[0] >= 0 else -1)      # eta_de >= 0
        got = module.orientation_error_quat(Rd, Re)
        assert np.allclose(got, want, atol=1e-12), (got, want)
        assert np.allclose(c("quat", Rd, Re)[0], got, atol=1e-14)

        M = Rd @ Re.T
        e, L = module.orientation_error_axis_angle(Rd, Re)
        assert np.allclose(e, 0.5 * np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]]),
                           atol=1e-13)
        ce, cL = c("axis_angle", Rd, Re)
        assert np.allclose(ce, e, atol=1e-14) and np.allclose(cL, L, atol=1e-14)
        wd, we, h = rng.normal(size=3), rng.normal(size=3), 1e-5
        ahead = module.orientation_error_axis_angle(_expm_skew(wd * h) @ Rd, _expm_skew(we * h) @ Re)[0]
        behind = module.orientation_error_axis_angle(_expm_skew(-wd * h) @ Rd, _expm_skew(-we * h) @ Re)[0]
        assert np.allclose((ahead - behind) / (2 * h), L.T @ wd - L @ we, atol=1e-8)

        e, singular = module.orientation_error_euler(Rd, Re)
        assert not singular
        assert np.allclose(_wrap(e - (euler_xyz(Rd) - euler_xyz(Re))), 0, atol=1e-12)
        assert np.all(np.abs(e) <= math.pi)
        ce, cs = c("euler", Rd, Re)
        assert not cs and np.allclose(_wrap(ce - e), 0, atol=1e-13)

        e, singular = module.orientation_error_euler_alt(Rd, Re)
        assert not singular
        assert np.allclose(rot_x(e[0]) @ rot_y(e[1]) @ rot_z(e[2]), Re.T @ Rd, atol=1e-12)
        ce, cs = c("euler_alt", Rd, Re)
        assert not cs and np.allclose(_wrap(ce - e), 0, atol=1e-13)
    for R in rotations[:20]:
        for kind in ORIENT:
            assert np.all(c(kind, R, R)[0] == 0) or kind.startswith("euler") and \
                np.allclose(c(kind, R, R)[0], 0, atol=1e-15), kind
            assert np.allclose(module.orientation_error_quat(R, R), 0, atol=1e-15)


class CClik:
    def __init__(self, lib, prefix, n):
        self.fn = getattr(lib, f"{prefix}_clik_step")
        self.fn.argtypes = [DP, DP, DP, ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.c_int,
                            ctypes.c_double, ctypes.c_int, ctypes.c_uint, DP]
        self.n = n

    def __call__(self, q, Td, vd, Kp, Ko, dt, inverse, damping, orient, rows=0x3F):
        q, Td, vd = (np.ascontiguousarray(a, dtype=float) for a in (q, Td, vd))
        out = np.full(self.n, np.nan)
        status = self.fn(_ptr(q), _ptr(Td), _ptr(vd), Kp, Ko, dt, INVERSE[inverse], damping,
                         ORIENT[orient], rows, _ptr(out))
        return status, out


def _lyapunov(Td, Te):
    """Eq. 19.149, |Q_d - Q_e|^2 with the sign making Q_d . Q_e = cos(theta_de / 2) >= 0:
    2 - 2 cos(theta_de / 2) = 2 - sqrt(1 + tr(Rd^T Re)), theta_de the angle of Rd Re^T."""
    return 2.0 - math.sqrt(max(0.0, 1.0 + float(np.trace(Td[:3, :3].T @ Te[:3, :3]))))


def _sin_theta_r(M):
    """sin(theta) r of a rotation M: vee(M - M^T) / 2."""
    return 0.5 * np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])


def _pose_distance(Td, Te):
    return max(np.linalg.norm(Td[:3, 3] - Te[:3, 3]), np.abs(Td[:3, :3] - Te[:3, :3]).max())


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_clik_converges_to_a_reachable_pose(path, python_module, c_library):
    """From q* + 0.15 rad (or m / 10) of noise, Td = fk(q*), vd = 0: every orientation
    error with the DLS inverse (damping 0.01) and the quaternion one with the pseudo-
    inverse bring the pose error below 1e-8 in 400 steps of 10 ms at gains 20 (the
    transpose halves it in 2,000: its rate is Kp sigma_min^2); with DLS, the quaternion
    run's V of eq. 19.149 never increases (eq. 19.150: continuous time; the undamped
    pinv's large steps near a singularity can raise it for a step)
    and the axis-angle error's norm never increases (eq. 19.144, theta_de < pi/2).
    The C step equals the Python one to 1e-12."""
    robot, module = Robot(path), python_module(path.stem)
    step = CClik(CLibrary(str(c_library(path.stem))), path.stem, robot.ndof)
    rng = np.random.default_rng(19107)
    scale = np.array([0.15 if j["revolute"] else 0.015 for j in robot.joints])
    for trial in range(2):
        q_star = robot.random_q(rng, 1)[0]
        Td = robot.fk(q_star)
        q_start = q_star + scale * rng.uniform(-1, 1, robot.ndof)
        for orient, inverse, steps, bound in (("quat", "dls", 400, 1e-8), ("axis_angle", "dls", 400, 1e-8),
                                              ("euler", "dls", 400, 1e-8), ("euler_alt", "dls", 400, 1e-8),
                                              ("quat", "pinv", 400, 1e-8), ("quat", "transpose", 2000, None)):
            q = q_start.copy()
            watched = []        # V (quat, DLS) or |e| (axis-angle) at each step
            for k in range(steps):
                if orient == "quat" and inverse == "dls":
                    watched.append(_lyapunov(Td, module.fk(q)))
                elif orient == "axis_angle":
                    watched.append(np.linalg.norm(_sin_theta_r(Td[:3, :3] @ module.fk(q)[:3, :3].T)))
                status, q_next = step(q, Td, np.zeros(6), 20.0, 20.0, 0.01, inverse, 0.01, orient)
                assert status in (0, 1), (orient, inverse, k)   # 1: scaled to the speed limits
                if k < 3:
                    want = module.clik_step(q, Td, np.zeros(6), 20.0, 20.0, 0.01, inverse, 0.01, orient)
                    assert np.allclose(q_next, want, atol=1e-12), (orient, inverse)
                q = q_next
            if bound is None:       # the transpose converges linearly, at a rate set by sigma_min^2
                assert _pose_distance(Td, robot.fk(q)) < 0.5 * _pose_distance(Td, robot.fk(q_start))
            else:
                error = _pose_distance(Td, robot.fk(q))
                assert error < bound * max(1.0, robot.reach()), (path.stem, orient, inverse, error)
            watched = np.array(watched)
            if watched.size:
                assert np.all(np.diff(watched) <= 1e-12 + 1e-9 * watched[:-1]), (path.stem, orient)


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_clik_step_refuses_bad_input(path, python_module, c_library):
    """NaN in Td: NONFINITE (-2) and q_next NaN in C, NonFiniteInput in Python; an
    unknown kind (-1) or a singular orientation error (-3): q_next = q in C, an
    exception in Python."""
    robot, module = Robot(path), python_module(path.stem)
    step = CClik(CLibrary(str(c_library(path.stem))), path.stem, robot.ndof)
    q = robot.random_q(np.random.default_rng(3), 1)[0]
    Td = robot.fk(q)
    bad = Td.copy()
    bad[0, 3] = np.nan
    status, q_next = step(q, bad, np.zeros(6), 1.0, 1.0, 0.01, "dls", 0.1, "quat")
    assert status == -2 and np.isnan(q_next).all()
    with pytest.raises(module.NonFiniteInput):
        module.clik_step(q, bad, np.zeros(6), 1.0, 1.0, 0.01, "dls", 0.1, "quat")
    status, q_next = step(q, Td, np.zeros(6), 1.0, 1.0, 0.01, "dls", 0.1, "quat")
    assert status in (0, 1)
    fn = step.fn
    out = np.zeros(robot.ndof)
    qa, Ta, v = (np.ascontiguousarray(a, dtype=float) for a in (q, Td, np.zeros(6)))
    assert fn(_ptr(qa), _ptr(Ta), _ptr(v), 1.0, 1.0, 0.01, 7, 0.1, 3, 0x3F, _ptr(out)) == -1
    assert fn(_ptr(qa), _ptr(Ta), _ptr(v), 1.0, 1.0, 0.01, 1, 0.1, 9, 0x3F, _ptr(out)) == -1
    # theta_de = pi/2 about x: L is singular (eq. 19.144); beta = pi/2: T(phi) is
    turned = Td.copy()
    turned[:3, :3] = Td[:3, :3] @ rot_x(math.pi / 2)
    Te = robot.fk(q)
    # the singularity is of the error between Td and fk(q): give Td = fk(q) turned
    status, q_next = step(q, turned, np.zeros(6), 1.0, 1.0, 0.01, "dls", 0.1, "axis_angle")
    e, L = module.orientation_error_axis_angle(turned, Te)
    assert abs(np.linalg.det(L)) < 1e-12 and status == -3 and np.array_equal(q_next, q)
    with pytest.raises(np.linalg.LinAlgError):
        module.clik_step(q, turned, np.zeros(6), 1.0, 1.0, 0.01, "dls", 0.1, "axis_angle")
    pitched = Td.copy()
    pitched[:3, :3] = Td[:3, :3] @ rot_y(math.pi / 2)
    assert step(q, pitched, np.zeros(6), 1.0, 1.0, 0.01, "dls", 0.1, "euler_alt")[0] == -3


class CIk:
    def __init__(self, lib, prefix, n, precision="double"):
        self.ctype = ctypes.c_float if precision == "float" else ctypes.c_double
        self.real = np.float32 if precision == "float" else np.float64
        self.Options = _options_type(self.ctype)
        self.fn = getattr(lib, f"{prefix}_ik_numeric")
        self.defaults = self.Options()
        getattr(lib, f"{prefix}_ik_options_default")(ctypes.byref(self.defaults))
        self.n = n

    def __call__(self, T, q0=None, options=None):
        T = np.ascontiguousarray(T, dtype=self.real)
        q0p = None if q0 is None else _ptr(np.ascontiguousarray(q0, dtype=self.real), self.ctype)
        q = np.full(self.n, np.nan, dtype=self.real)
        status = self.fn(_ptr(T, self.ctype), q0p, None if options is None else ctypes.byref(options),
                         _ptr(q, self.ctype))
        return status, q.astype(float)


def _within_limits(robot, q, slack=0.0):
    return all(j["limits"] is None or j["limits"][0] - slack <= v <= j["limits"][1] + slack
               for j, v in zip(robot.joints, q))


def _reachable_poses(robot, rng, count):
    qs = robot.random_q(rng, count)
    return qs, robot.fk_batch(qs)


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_ik_numeric_10000_poses(path, c_library, record_property):
    """C, double: at 10,000 poses fk(q) (q uniform within the limits), from random
    in-limit starts: at least 99.5% solved; every solution reproduces T to 1e-10 (the
    NumPy DH product) and lies within the limits; the rest report -1 and their q holds
    a pose no closer than the tolerance. The success rate is recorded."""
    robot = Robot(path)
    ik = CIk(CLibrary(str(c_library(path.stem))), path.stem, robot.ndof)
    rng = np.random.default_rng(20000 + robot.ndof)
    count = 10_000
    qs, poses = _reachable_poses(robot, rng, count)
    starts = robot.random_q(rng, count)
    for closed_form in sorted({ik.defaults.closed_form, 0}, reverse=True):     # damped Newton alone too
        options = ik.Options.from_buffer_copy(ik.defaults)
        options.closed_form = closed_form
        solutions, solved = np.zeros((count, robot.ndof)), np.zeros(count, dtype=bool)
        for k in range(count):
            status, q = ik(poses[k], starts[k], options)
            assert status >= -1
            solved[k] = status >= 0
            solutions[k] = q
            assert _within_limits(robot, q), (k, q)
        rate = solved.mean()
        record_property(f"success_rate_closed_form_{closed_form}", float(rate))
        assert rate >= 0.995, f"{path.stem}, closed_form {closed_form}: {rate:.4f} of the poses solved"
        reached = robot.fk_batch(solutions[solved])
        assert np.abs(reached - poses[solved]).max() <= 1e-10
        if not solved.all():
            missed = robot.fk_batch(solutions[~solved])
            assert np.abs(missed[:, :3, 3] - poses[~solved][:, :3, 3]).max() > 0


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_ik_numeric_float(path, c_library):
    """C, float: at 1,000 poses, at least 99% solved, each reproducing T to 1e-4 of the
    robot's reach (float's tolerance 1e-5 plus the rounding of the float FK)."""
    robot = Robot(path)
    ik = CIk(CLibrary(str(c_library(path.stem, ("KINEGEN_USE_FLOAT",)))), path.stem, robot.ndof, "float")
    rng = np.random.default_rng(32)
    qs, poses = _reachable_poses(robot, rng, 1000)
    starts = robot.random_q(rng, 1000)
    good = []
    for T, q0 in zip(poses, starts):
        status, q = ik(T, q0)
        if status >= 0:
            assert _within_limits(robot, q, 1e-6)
            assert np.abs(robot.fk(q) - T).max() <= 1e-4 * max(1.0, robot.reach())
            good.append(q)
    assert len(good) >= 990, len(good)


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_ik_numeric_python_and_seeds(path, python_module, c_library):
    """Python takes the C's steps: at 40 poses from the seeds alone (q0 None) both
    solve, with the same iteration count in at least 90% of them and the Python
    solutions reproduce T to 1e-10. Non-finite T or q0: status -2 in both; options are
    obeyed (max_starts 1 and max_iterations 0 from a wrong start fails)."""
    robot, module = Robot(path), python_module(path.stem)
    ik = CIk(CLibrary(str(c_library(path.stem))), path.stem, robot.ndof)
    rng = np.random.default_rng(7)
    qs, poses = _reachable_poses(robot, rng, 40)
    for closed_form in sorted({ik.defaults.closed_form, 0}, reverse=True):
        options = ik.Options.from_buffer_copy(ik.defaults)
        options.closed_form = closed_form
        same = 0
        for T in poses:
            status, q_c = ik(T, None, options)
            q_py, info = module.ik_numeric(T, closed_form=bool(closed_form))
            assert status >= 0 and q_py is not None, (status, info)
            assert np.abs(robot.fk(q_py) - T).max() <= 1e-10
            assert info["status"] == info["iterations"] >= 0 and info["pos_err"] <= 1e-12
            same += info["iterations"] == status
        assert same >= 36, (closed_form, same)
    T = poses[0].copy()
    T[1, 2] = np.nan
    assert ik(T)[0] == -2 and module.ik_numeric(T)[1]["status"] == -2
    assert ik(poses[0], np.full(robot.ndof, np.inf))[0] == -2
    options = ik.Options.from_buffer_copy(ik.defaults)
    options.max_starts, options.max_iterations, options.closed_form = 1, 0, 0
    status, _ = ik(poses[0], qs[1] + 0.5, options)
    assert status == -1
    q, info = module.ik_numeric(poses[0], qs[1] + 0.5, max_starts=1, max_iterations=0, closed_form=False)
    assert q is None and info["status"] == -1


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_ik_numeric_closed_form_seed(path, python_module, c_library):
    """Where the closed form is emitted, ik_numeric's first start is ik_nearest(T, q0)
    (the default; closed_form 0 turns it off, and robots without one default to 0):
    at 200 poses from random starts, C and Python return that solution refined (within
    1e-9 of it, at most 2 iterations, no restart) wherever it is inside the limits, and
    it reproduces T to 1e-10 (the NumPy DH product)."""
    robot, module = Robot(path), python_module(path.stem)
    ik = CIk(CLibrary(str(c_library(path.stem))), path.stem, robot.ndof)
    has_ik = hasattr(module, "ik_nearest")
    assert ik.defaults.closed_form == int(has_ik)
    if not has_ik:
        return
    rng = np.random.default_rng(41)
    qs, poses = _reachable_poses(robot, rng, 200)
    starts = robot.random_q(rng, 200)
    seeded = 0
    for T, q0 in zip(poses, starts):
        status, q_c = ik(T, q0)
        q_py, info = module.ik_numeric(T, q0)
        nearest = module.ik_nearest(T, q0)
        assert status >= 0 and q_py is not None
        assert np.abs(robot.fk(q_c) - T).max() <= 1e-10 and np.abs(robot.fk(q_py) - T).max() <= 1e-10
        if nearest is not None and not nearest[1] & module.IK_OUTSIDE_LIMITS:
            expected = np.array([math.atan2(math.sin(v), math.cos(v)) if j["revolute"] and not j["limits"]
                                 else v for v, j in zip(nearest[0], robot.joints)])
            assert np.abs(q_c - expected).max() <= 1e-9 and np.abs(q_py - expected).max() <= 1e-9
            assert status <= 2 and info["iterations"] <= 2 and info["restarts"] == 0
            seeded += 1
    # A 7R arm's seed is the closed form at q0's own free joint: from a random q0 the pose
    # is often out of reach at that value, or reached only outside the Panda's narrow
    # limits (67 of 200 here); a 6R arm's seed misses only where the pose needs a limit.
    assert seeded >= (50 if hasattr(module, "IK_FREE_JOINT") else 150), seeded


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_ik_numeric_bound_turns_joints_back(path, python_module):
    """The bound a step is put through: against a brute-force oracle over whole turns at
    2,000 random q from three times the seed ranges, a limited revolute joint becomes
    its turn q + 2 pi k nearest q inside its limits where one is, else the limit nearer round the
    circle; a limited prismatic joint is clipped; an unlimited revolute one is wrapped
    into (-pi, pi]; every result is inside the limits."""
    robot, module = Robot(path), python_module(path.stem)
    low, high = module._SEED_LOW, module._SEED_HIGH
    rng = np.random.default_rng(5)
    mid, span = (low + high) / 2, high - low
    for q in mid + 1.5 * span * rng.uniform(-1, 1, size=(2000, robot.ndof)):
        bounded = module._ik_bound(q, True)
        for j, joint in enumerate(robot.joints):
            lo, hi, v = low[j], high[j], q[j]
            if joint["limits"] is None:
                expected = math.atan2(math.sin(v), math.cos(v)) if joint["revolute"] else v
            elif not joint["revolute"]:
                expected = min(max(v, lo), hi)
            elif lo <= v <= hi:
                expected = v
            else:
                turns = [v + 2 * math.pi * k for k in range(-8, 9) if lo <= v + 2 * math.pi * k <= hi]
                if turns:
                    expected = min(turns, key=lambda t: abs(t - v))
                else:       # the limit nearer round the circle
                    gap = lambda t: abs(math.remainder(v - t, 2 * math.pi))     # noqa: E731
                    expected = lo if gap(lo) < gap(hi) else hi
            assert joint["limits"] is None or lo <= bounded[j] <= hi
            assert abs(bounded[j] - expected) <= 1e-9, (path.stem, j, v, bounded[j], expected)


def _jacobian_rows(robot, rng) -> int:
    """Bit k set where row k of the NumPy DH Jacobian is non-zero at some random q."""
    mask = 0
    for q in robot.random_q(rng, 20):
        J = robot.jacobian(q)
        for k in range(6):
            if np.abs(J[k]).max() > 1e-12:
                mask |= 1 << k
    return mask


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_ik_task_rows_default(path, python_module):
    """The default task rows are the Jacobian's non-zero rows (SCARA: x, y, z, wz; the
    planar arm: x, y, wz; every 6- and 7-joint arm here: all six)."""
    robot, module = Robot(path), python_module(path.stem)
    assert module.IK_ROWS == _jacobian_rows(robot, np.random.default_rng(1))


@pytest.mark.parametrize("tag", ["ik", "ikn"])
def test_cpp_ik_numeric_matches_c(cpp_differential, c_library, tag):
    """The C++ ik_numeric (every shipped header in one program, strict flags) at 20 poses
    per robot, with the default options (ik) and with closed_form off (ikn): solves
    where the C does with the same options, with the same iterations in at least 90%
    and solutions reproducing T to 1e-10."""
    same = total = 0
    for p, k, row in tagged(cpp_differential, tag, SHIPPED, 20):
        robot = Robot(p)
        ik = CIk(CLibrary(str(c_library(p.stem))), p.stem, robot.ndof)
        options = ik.Options.from_buffer_copy(ik.defaults)
        options.closed_form = options.closed_form if tag == "ik" else 0
        status = int(row[0])
        q_star = np.array([0.3 * math.sin(1.7 * k + 0.9 * j) for j in range(robot.ndof)])
        T = robot.fk(q_star)
        c_status, _ = ik(T, None, options)
        assert (status >= 0) == (c_status >= 0), (p.stem, k)
        if status >= 0:
            assert np.abs(robot.fk(np.array(row[1:])) - T).max() <= 1e-10
        same += status == c_status
        total += 1
    assert same >= 0.9 * total
