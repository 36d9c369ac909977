"""Every emitted function of one robot against independent oracles.

Used by the drawn-robot property tests and the catalogue tier. The oracles: the
NumPy DH product and geometric Jacobian (dh_reference), numpy.linalg, finite
differences of XYZ Euler angles written here, a quaternion formula written here;
the C libraries (double and float) are then held to the checked Python.
"""

from __future__ import annotations

import ctypes
import math
import re
import zlib

import numpy as np
import sympy

from clib import CLibrary
from dh_reference import Robot
from helpers import declarations, free_argument

FLOAT_EPS = float(np.finfo(np.float32).eps)
STEP = 1e-6


def _seed(q) -> int:
    """A seed drawn from q, the same in every process (hash() of bytes is salted per
    process: the draws below would change from run to run)."""
    return zlib.crc32(np.asarray(q, dtype=float).tobytes())


def _vee(m):
    return np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]]) / 2


def _blockdiag(r):
    out = np.zeros((6, 6))
    out[:3, :3] = out[3:, 3:] = r
    return out


def geometric(robot: Robot, frames, point) -> np.ndarray:
    """6xn Jacobian at `point` from the frames (origin and axis of each joint) it is
    expressed in: z x (point - p) and z (revolute), z and 0 (prismatic)."""
    columns = []
    for i, j in enumerate(robot.joints):
        f = frames[i + 1] if robot.convention == "modified" else frames[i]
        z, p = f[:3, 2], f[:3, 3]
        columns.append(np.concatenate([np.cross(z, point - p), z]) if j["revolute"]
                       else np.concatenate([z, np.zeros(3)]))
    return np.array(columns).T


def euler_xyz(r):
    """Eq. 19.19: R = Rx(alpha) Ry(beta) Rz(gamma), beta in [-pi/2, pi/2]."""
    return np.array([math.atan2(-r[1, 2], r[2, 2]),
                     math.atan2(r[0, 2], math.hypot(r[0, 0], r[0, 1])),
                     math.atan2(-r[0, 1], r[0, 0])])


def rpy_rotation(rpy):
    """URDF's fixed-axis roll, pitch, yaw: Rz(yaw) Ry(pitch) Rx(roll), a product written here."""
    (cr, cp, cy), (sr, sp, sy) = np.cos(rpy), np.sin(rpy)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def quaternion_rotation(quat):
    """R of the unit quaternion (eta, eps): the textbook formula, written here."""
    eta, x, y, z = np.asarray(quat, float) / np.linalg.norm(quat)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - eta * z), 2 * (x * z + eta * y)],
        [2 * (x * y + eta * z), 1 - 2 * (x * x + z * z), 2 * (y * z - eta * x)],
        [2 * (x * z - eta * y), 2 * (y * z + eta * x), 1 - 2 * (x * x + y * y)]])


def expected(robot: Robot, q, meta: dict) -> dict:
    """The oracle's value of every function of the Python module that takes q."""
    n = robot.ndof
    frames0 = [np.eye(4)]
    for i, qi in enumerate(q):
        frames0.append(frames0[-1] @ robot.link(i, qi))
    fk = robot.base @ frames0[-1] @ robot.tool
    jac = robot.jacobian(q)
    out = {
        "fk": fk,
        "fk_0n": frames0[-1],
        "link_transforms": np.array([robot.link(i, q[i]) for i in range(n)]),
        "link_inverses": np.array([np.linalg.inv(robot.link(i, q[i])) for i in range(n)]),
        "jacobian": jac,
        "jacobian_n": geometric(robot, frames0, frames0[-1][:3, 3]),
    }
    i, h = meta["renaud"]["i"], meta["renaud"]["h"]
    point = (frames0[-1] @ robot.tool)[:3, 3] if h > n else frames0[h][:3, 3]
    out["jacobian_renaud"] = _blockdiag(frames0[i][:3, :3].T) @ geometric(robot, frames0, point)
    for name in meta["functions"]:
        match = re.fullmatch(r"jacobian_frame(\d+)", name)
        if match:
            frame = robot.base @ frames0[int(match.group(1))]
            out[name] = _blockdiag(frame[:3, :3].T) @ jac
    if n == 6:
        out["jacobian_det"] = np.linalg.det(jac)
    else:
        gram = jac @ jac.T if n > 6 else jac.T @ jac
        out["manipulability"] = math.sqrt(max(np.linalg.det(gram), 0.0))
    return out


def _close(got, want, tol, what):
    """|got - want| <= tol, elementwise (tol a number or an array like want)."""
    got, want = np.asarray(got, float), np.asarray(want, float)
    assert got.shape == want.shape, (what, got.shape, want.shape)
    excess = np.abs(got - want) - tol
    assert not got.size or excess.max() <= 0, \
        f"{what}: error {np.abs(got - want).max():.3g} > {np.max(tol):.3g}"


def scale(robot: Robot) -> float:
    return max(1.0, robot.reach())


def in_limit_turn(value: float, limits) -> float | None:
    """The turn value + 2 pi k within limits nearest 0 (value itself when in (-pi, pi]
    and allowed): what ik reports for a revolute joint; None where no turn is within,
    counted turn by turn."""
    wrapped = math.remainder(value, 2 * math.pi)
    if limits is None:
        return wrapped
    low, high = limits
    turns = [wrapped + 2 * math.pi * k for k in range(-5, 6)]
    allowed = [t for t in turns if low - 1e-12 <= t <= high + 1e-12]
    if not allowed:
        return None
    return min(allowed, key=lambda t: (abs(t), t < 0))     # pi, not -pi: (-pi, pi]


def reported(robot: Robot, q) -> np.ndarray:
    """q as ik reports it: each revolute angle its in-limit turn nearest 0."""
    return np.array([in_limit_turn(v, j["limits"]) if j["revolute"] else v
                     for v, j in zip(q, robot.joints)])


def sets_yaw(robot: Robot) -> bool:
    """Whether the arm sets the yaw of its pose, from the robot file alone: every arm
    of 6 joints or more, and an arm with three revolute joints; an arm with two (a
    planar 2R, an RRP) reaches a position at a yaw of its own."""
    return robot.ndof >= 6 or sum(j["revolute"] for j in robot.joints) >= 3


def ik_misses(robot: Robot, sols, T) -> np.ndarray:
    """How far each solution's fk is from T: rotation entries, and position over the
    robot's scale. An arm that does not set the yaw (sets_yaw) is held to T's
    position, its rotation to T's up to a turn about the joints' axis."""
    got = robot.fk_batch(np.array(sols, dtype=float).reshape(-1, robot.ndof))
    if sets_yaw(robot):
        rotation = np.abs(got[:, :3, :3] - T[:3, :3]).max(axis=(1, 2))
    else:         # fk(s) R T R^T turns about the joints' common axis: it keeps the axis
        frames = robot.frames(np.zeros(robot.ndof))
        axis = frames[1 if robot.convention == "modified" else 0][:3, 2]
        turns = np.einsum("bij,kj->bik", got[:, :3, :3], T[:3, :3])
        rotation = np.abs(turns @ axis - axis).max(axis=1)
    return np.maximum(rotation, np.abs(got[:, :3, 3] - T[:3, 3]).max(axis=1) / scale(robot))


# A float build's solutions reach T = fk(q) rounded to float within this (rotation
# entries, position over the scale): the pose's rounding carried through a solve next
# to a singularity measured 2.2e-5 (PUMA 560, the elbow folded 0.5 mm from axis 2).
FLOAT_IK_BOUND = 1e-4
SINGULAR_FLAG = {"shoulder": 8, "elbow": 16, "wrist": 32}


def _on_the_boundary(robot: Robot, double, T, given, rng) -> bool:
    """Whether a pose within float's rounding of T (turned by 2e-7 rad about a random
    axis, moved by 2e-7 of the scale) has no solution in double: then float cannot
    tell T from an unreachable pose."""
    for _ in range(40):
        axis = rng.normal(size=3)
        angle = 2e-7 / np.linalg.norm(axis)
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]]) * angle
        moved = T.copy()
        moved[:3, :3] = (np.eye(3) + k + k @ k / 2) @ T[:3, :3]
        moved[:3, 3] += rng.normal(size=3) * 2e-7 * scale(robot) / math.sqrt(3)
        if not double.ik(moved, *given):
            return True
    return False


def check_float_ik(robot: Robot, solvers, qs, kind: str | None = None, share: float = 0.9,
                   free: int | None = None, double=None) -> None:
    """Float builds of a closed-form IK (CIK with float32, CppIK for float) at the poses
    fk(q) rounded to float: every pose has solutions in each, all finite and reaching T
    within FLOAT_IK_BOUND, and ik_nearest(T, q) finds one; with `kind` (the q lie on
    that singular set) its flag is set at `share` of the poses at least. With `double`
    (the double build's solver) a pose may have none where float cannot tell it from an
    unreachable one (_on_the_boundary: a drawn arm's pose near two singular sets)."""
    flagged = 0
    rng = np.random.default_rng(0)
    for q in qs:
        T = robot.fk(q).astype(np.float32).astype(float)
        given = () if free is None else (q[free],)
        first = None
        for solver in solvers:
            sols = solver.ik(T, *given)
            first = sols if first is None else first
            if not sols and double is not None and _on_the_boundary(robot, double, T, given, rng):
                continue
            assert sols, f"{robot.name}: the reachable pose fk({q.tolist()}) has no solution in float"
            assert np.all(np.isfinite([s for s, _ in sols]))
            miss = ik_misses(robot, [s for s, _ in sols], T).max()
            assert miss < FLOAT_IK_BOUND, (q.tolist(), miss)
            assert solver.nearest(T, q)[0] >= 0
        if kind is not None:
            flagged += any(f & SINGULAR_FLAG[kind] for _, f in first)
    if kind is not None:
        assert flagged >= share * len(qs), f"{kind} flagged at {flagged} of {len(qs)} poses"


def singular_q(robot: Robot, factor, joints, rng, tries: int = 50):
    """A random q with factor(q) driven to zero along one of `joints` (1-based, the
    last first) by bisection from a grid's sign change (revolute joints over
    (-pi, pi], prismatic over [-2, 2], outside the limits too: a singularity is a
    property of the geometry); None where `tries` draws of q show no sign change."""
    for _ in range(tries):
        q = robot.random_q(rng, 1)[0]
        for j in reversed(joints):
            low, high = (-math.pi, math.pi) if robot.joints[j - 1]["revolute"] else (-2.0, 2.0)
            grid = np.linspace(low, high, 65)

            def at(v, j=j):
                x = q.copy()
                x[j - 1] = v
                return factor(x)
            values = [at(g) for g in grid]
            cell = next(((a, b, fa) for a, b, fa, fb in zip(grid, grid[1:], values, values[1:])
                         if fa == 0 or fa * fb < 0), None)
            if cell is None:
                continue
            lo, hi, flo = cell
            for _ in range(200):
                mid = (lo + hi) / 2
                fm = at(mid)
                lo, hi, flo = (lo, mid, flo) if flo * fm <= 0 else (mid, hi, fm)
            q[j - 1] = (lo + hi) / 2
            return q
    return None


def _given(module, q) -> tuple:
    """ik's argument besides T: a 7R arm's q_free (its IK_FREE_JOINT's value in q)."""
    free = free_argument(module)
    return () if free is None else (q[free],)


def _check_ik(module, robot: Robot, qs) -> None:
    """The closed-form ik at fk(q): every solution reproduces the pose (NumPy DH
    product), q is among them, and ik_nearest(fk(q), q) is q."""
    for q in qs:
        T = robot.fk(q)
        sols = module.ik(T, *_given(module, q))
        assert sols, f"ik: no solution for the reachable pose of q = {list(q)}"
        assert ik_misses(robot, [s for s, _ in sols], T).max() < 1e-10, ("ik", q, sols)
        want = reported(robot, q)
        free = free_argument(module)
        if free is not None:        # q_free is copied as given, not wrapped
            want[free] = q[free]
        assert min(np.abs(s - want).max() for s, _ in sols) < 1e-6, ("ik misses q", q, sols)
        near, _ = module.ik_nearest(T, q, within_limits=False)
        _close(near, q, 1e-6, "ik_nearest(fk(q), q)")


def check_python(module, robot: Robot, meta: dict, qs) -> None:
    """Every function of the Python module at each q, against the oracle."""
    n, size = robot.ndof, scale(robot)
    tol = {"fk": 1e-12 * size, "fk_0n": 1e-12 * size, "link_transforms": 1e-12 * size,
           "link_inverses": 1e-12 * size}
    for q in qs:
        want = expected(robot, q, meta)
        for name, value in want.items():
            got = getattr(module, name)(q)
            bound = tol.get(name, 1e-11 * size ** (3 if name in ("jacobian_det", "manipulability")
                                                   else 1))
            if name == "manipulability":       # sqrt of a determinant: tiny values are noise
                bound = max(bound, 1e-7 * size ** 3)
            _close(got, value, bound, name)
        if n == 6 and "singularity_factors" in meta["functions"]:
            constant = float(sympy.sympify(meta["determinant_constant"]).subs(   # our own output
                {sympy.Symbol(k): v for k, v in robot.names.items()}))
            powers = [f["multiplicity"] for f in meta["singularities"]]    # q3^2: Stanford
            _close(constant * np.prod(np.asarray(module.singularity_factors(q)) ** powers),
                   want["jacobian_det"],
                   1e-11 * size ** 3, "det J = constant * factors")
        elif n == 6 and meta.get("determinant") != "numeric":   # numeric: jacobian_det above
            assert meta["determinant_constant"] == "0" and abs(want["jacobian_det"]) < 1e-9 * size ** 3
        result = module.kinematics(q)
        _close(result[0], want["fk"], 1e-12 * size, "kinematics.T")
        _close(result[1], want["jacobian"], 1e-11 * size, "kinematics.J")
        if n == 6:
            _close(result[2], want["jacobian_det"], 1e-11 * size ** 3, "kinematics.det")
        p, quat = module.fk_quat(q)
        _close(p, want["fk"][:3, 3], 1e-12 * size, "fk_quat.p")
        assert quat[0] >= 0 and abs(np.linalg.norm(quat) - 1) < 1e-12
        _close(quaternion_rotation(quat), want["fk"][:3, :3], 1e-12, "fk_quat.quat")
        p, phi, degenerate = module.fk_euler(q)
        _close(p, want["fk"][:3, 3], 1e-12 * size, "fk_euler.p")
        rotation = want["fk"][:3, :3]
        if math.hypot(rotation[0, 0], rotation[0, 1]) > 1e-6:
            assert not degenerate
            _close(np.angle(np.exp(1j * (phi - euler_xyz(rotation)))), np.zeros(3), 1e-9,
                   "fk_euler.phi")     # alpha = pi and -pi are one angle
        if math.hypot(rotation[0, 0], rotation[0, 1]) > 1e-2:
            _check_analytical(module, robot, q, size)
        _check_orientation(module, want["fk"][:3, :3])
        _check_dls(module, robot, want["jacobian"], q, size)
    if meta["ik"]["closed_form"]:
        _check_ik(module, robot, qs)
    _check_differential(module, robot, qs[0], size)
    _check_sigma(module, robot, qs[0])
    _check_redundancy(module, robot, qs[0])
    _check_task(module, robot, qs[0])
    _check_acceleration(module, robot, qs[0])
    batch = np.array(qs)
    _close(module.fk_batch(batch), [module.fk(q) for q in qs], 1e-12 * size, "fk_batch")
    results = module.kinematics_batch(batch)
    _close(results[1], [module.jacobian(q) for q in qs], 1e-11 * size, "kinematics_batch.J")
    if n == 6:
        _close(results[2], [module.jacobian_det(q) for q in qs], 1e-11 * size ** 3,
               "kinematics_batch.det")


DAMPING = 0.1


def dls_reference(J, v, damping) -> np.ndarray:
    """eq. 19.86 (n >= 6) or 19.87 (n < 6), by numpy.linalg.solve."""
    m, n = J.shape
    if n >= m:
        return J.T @ np.linalg.solve(J @ J.T + damping ** 2 * np.eye(m), v)
    return np.linalg.solve(J.T @ J + damping ** 2 * np.eye(n), J.T @ v)


def _twist(q) -> np.ndarray:
    return np.random.default_rng(_seed(q)).normal(size=6)


def _check_dls(module, robot, jac, q, size):
    """dls against the formula on the oracle's J, and its bound |qdot| <= |v| / (2 damping)
    (eq. 19.91)."""
    v = _twist(q)
    got, want = module.dls(q, v, DAMPING), robot.saturated(dls_reference(jac, v, DAMPING))
    _close(got, want, 1e-9 * size * (1 + np.abs(want).max()), "dls")
    assert np.linalg.norm(got) <= np.linalg.norm(v) / (2 * DAMPING) * (1 + 1e-9)


def nearby_start(robot: Robot, q) -> np.ndarray:
    """q moved by 0.05 rad (revolute) or 5 mm (prismatic) per joint, kept in the limits:
    a start from which a Newton-type IK must converge."""
    rng = np.random.default_rng(_seed(q))
    step = np.array([0.05 if j["revolute"] else 0.005 for j in robot.joints])
    out = np.asarray(q, float) + step * rng.choice([-1.0, 1.0], size=len(q))
    for i, j in enumerate(robot.joints):
        if j["limits"] is not None:
            out[i] = min(max(out[i], j["limits"][0]), j["limits"][1])
    return out


def within_limits(robot: Robot, q, slack=0.0) -> bool:
    """q within the limits, to `slack` plus 2 ulps of each limit: the oracle converts a
    limit in degrees in floats (60 * pi / 180 = 1.0471975511965976), the generator
    rounds the exact value once (pi/3 = 1.0471975511965979)."""
    def ok(v, low, high):
        return low - slack - 4.5e-16 * abs(low) <= v <= high + slack + 4.5e-16 * abs(high)
    return all(j["limits"] is None or ok(v, *j["limits"]) for j, v in zip(robot.joints, q))


def ik_options_type(ctype):
    """The C <robot>_ik_options as a ctypes structure, for `ctype` the robot's real."""
    class Options(ctypes.Structure):
        _fields_ = [("max_iterations", ctypes.c_int), ("max_starts", ctypes.c_int),
                    ("pos_tol", ctype), ("rot_tol", ctype), ("damping", ctype),
                    ("rows", ctypes.c_uint), ("limits", ctypes.c_int),
                    ("closed_form", ctypes.c_int)]
    return Options


def _check_differential(module, robot, q, size):
    """Section 19.7 at one q: the quaternion and axis-angle errors between fk(q) and
    fk(q0) agree by sin(theta) r = 2 eta sin(theta/2) r; clik_step is q0 + dt J^# v
    with the oracle's J and v = [Kp e_p; Ko eps] (eq. 19.124-19.147); ik_numeric from
    q0 (a nearby start), seeded by the closed form where there is one and by damped
    Newton alone, reproduces fk(q) to 1e-10 of the scale, within the limits."""
    q0 = nearby_start(robot, q)
    Td, Te = robot.fk(q), robot.fk(q0)
    eps = module.orientation_error_quat(Td, Te)
    e, _ = module.orientation_error_axis_angle(Td, Te)
    _close(e, 2 * math.sqrt(max(0.0, 1 - eps @ eps)) * eps, 1e-12, "orientation errors")
    v = np.concatenate([2.0 * (Td[:3, 3] - Te[:3, 3]), 3.0 * eps])
    want = q0 + 0.01 * robot.saturated(dls_reference(robot.jacobian(q0), v, DAMPING))
    got = module.clik_step(q0, Td, np.zeros(6), 2.0, 3.0, 0.01, "dls", DAMPING, "quat")
    _close(got, want, 1e-11 * size * (1 + np.abs(want).max()), "clik_step")
    for closed_form in (True, False):
        solution, info = module.ik_numeric(Td, q0, closed_form=closed_form)
        assert solution is not None, (closed_form, info)
        _close(robot.fk(solution), Td, 1e-10 * size, f"ik_numeric, closed_form {closed_form}")
        assert within_limits(robot, solution)


def _check_sigma(module, robot, q):
    """sigma_min against the SVD of the oracle's J (sigma^2 to 1e-13 sigma_max^2); 30
    estimate steps at q converge to it where inverse iteration separates it from the
    second smallest in 30 steps (a contraction below 1e-6);
    dls_variable inside its singular region (eps = 2 sigma_min) damps by eq. 19.92."""
    J = robot.jacobian(q)
    sv = np.linalg.svd(J, compute_uv=False)
    k = min(robot.ndof, 6)
    sigma = module.sigma_min(q)
    assert abs(sigma ** 2 - sv[k - 1] ** 2) <= 1e-13 * max(sv[0], 1e-300) ** 2, (sigma, sv)
    # inverse iteration on G + 0.01^2 I contracts by (s_k^2 + d^2) / (s_{k-1}^2 + d^2) a step:
    # 30 steps separate the two smallest only where that is small (not where both are below d)
    if k > 1 and sv[k - 1] > 0 and ((sv[k - 1] ** 2 + 1e-4) / (sv[k - 2] ** 2 + 1e-4)) ** 30 < 1e-6:
        state = module.SigmaState()
        for _ in range(30):
            estimate = module.sigma_min_estimate(q, 0.01, state)
        assert abs(estimate - sv[k - 1]) <= 1e-6 * sv[0], (estimate, sv)
    if sv[k - 1] > 1e-6 * sv[0]:
        v = _twist(q)
        qdot, damping = module.dls_variable(q, v, 2 * sv[k - 1], 0.2)
        assert abs(damping - 0.2 * math.sqrt(0.75)) <= 1e-9, damping
        want = robot.saturated(dls_reference(J, v, damping))
        _close(qdot, want, 1e-9 * (1 + np.abs(want).max()), "dls_variable")


def _check_redundancy(module, robot, q):
    """The manipulability gradient against central differences of sqrt(det G) on the
    oracle's J (where w is not near 0); the joint-limit gradient against eq. 19.83's
    derivative (corrected denominator); dls_nullspace = J^# (v - J qdot0) + qdot0 with
    the damped formula on the oracle's J."""
    n = robot.ndof

    def w(x):
        J = robot.jacobian(x)
        return math.sqrt(max(0.0, np.linalg.det(J @ J.T if n >= 6 else J.T @ J)))
    size = scale(robot)
    if w(q) > 1e-3 * size ** min(n, 6):
        h = 1e-6
        want = np.array([(w(q + h * e) - w(q - h * e)) / (2 * h) for e in np.eye(n)])
        _close(module.manipulability_gradient(q), want, 1e-5 * (1 + np.abs(want).max()),
               "manipulability_gradient")
    want = np.zeros(n)
    for i, j in enumerate(robot.joints):
        if j["limits"] is not None:
            low, high = j["limits"]
            want[i] = -(q[i] - (low + high) / 2) / (n * (high - low) ** 2)
    _close(module.joint_limit_gradient(q), want, 1e-12, "joint_limit_gradient")
    J, v = robot.jacobian(q), _twist(q)
    qdot0 = np.linspace(-1.0, 1.0, n)
    want = robot.saturated(dls_reference(J, v - J @ qdot0, DAMPING) + qdot0)
    _close(module.dls_nullspace(q, v, DAMPING, qdot0), want, 1e-9 * size * (1 + np.abs(want).max()),
           "dls_nullspace")


def _check_acceleration(module, robot, q):
    """jacobian_dot_qdot against central differences of the oracle's J along q + t qdot."""
    qdot = np.random.default_rng(_seed(q)).normal(size=robot.ndof)
    h = 1e-6
    want = (robot.jacobian(q + h * qdot) - robot.jacobian(q - h * qdot)) @ qdot / (2 * h)
    _close(module.jacobian_dot_qdot(q, qdot), want, 1e-7 * scale(robot) * (1 + qdot @ qdot), "jacobian_dot_qdot")


def _rows_of(q) -> int:
    """A nonempty task-row mask drawn from q (bit k: row k of x..wz)."""
    return int(np.random.default_rng(_seed(q)).integers(1, 64))


def _weight_of(q) -> np.ndarray:
    return np.eye(6) + 0.3 * np.random.default_rng(_seed(q) + 1).normal(size=(6, 6))


def damped_inverse(J, damping) -> np.ndarray:
    """J^T (J J^T + damping^2 I)^-1 (damping > 0: equal to the other form)."""
    return J.T @ np.linalg.inv(J @ J.T + damping ** 2 * np.eye(J.shape[0]))


def _check_task(module, robot, q):
    """dls_task on drawn rows and a drawn weight W = the damped formula on the rows of W J,
    W v (eq. 19.100-19.102); dls_priority = J1^# v1 + (I - J1^# J1) J2^# v2 (eq. 19.122)
    with position first, and J1 qdot = v1 at damping 0 where J1 has full rank;
    clik_step on the position rows = q0 + dt J_p^# v_p; wrist_weight (spherical wrists)
    against axes 4 and 5 of the oracle's J."""
    size, n = scale(robot), robot.ndof
    J, v = robot.jacobian(q), _twist(q)
    rows, W = _rows_of(q), _weight_of(q)
    mask = np.array([bool(rows >> k & 1) for k in range(6)])
    want = robot.saturated(damped_inverse((W @ J)[mask], DAMPING) @ (W @ v)[mask])
    _close(module.dls_task(q, v, rows, W, DAMPING), want, 1e-9 * size * (1 + np.abs(want).max()), "dls_task")
    first = [k for k in range(3) if module.IK_ROWS >> k & 1]         # the rows J reaches
    second = [k for k in range(3, 6) if module.IK_ROWS >> k & 1]
    J1, J2 = J[first], J[second]
    P1 = damped_inverse(J1, DAMPING)
    want = P1 @ v[first]
    if second:
        want = want + (np.eye(n) - P1 @ J1) @ damped_inverse(J2, DAMPING) @ v[second]
    want = robot.saturated(want)
    _close(module.dls_priority(q, v, damping=DAMPING), want, 1e-9 * size * (1 + np.abs(want).max()),
           "dls_priority")
    sv = np.linalg.svd(J1, compute_uv=False)
    full = 0 < len(first) <= n and len(sv) == len(first) and sv[-1] > 1e-3 * max(size, 1e-3)
    if full and (not second or np.linalg.svd(J2, compute_uv=False)[-1] > 1e-3):
        qdot = module.dls_priority(q, v)
        c = float((J1 @ qdot) @ v[first] / (v[first] @ v[first]))   # < 1 where scaled to the speed limits
        assert 0 < c <= 1 + 1e-9, c
        _close(J1 @ qdot, c * v[first], 1e-8 * (1 + np.abs(qdot).max()) * max(size, 1.0), "dls_priority primary task")
    q0 = nearby_start(robot, q)
    Td, Te = robot.fk(q), robot.fk(q0)
    step = damped_inverse(robot.jacobian(q0)[:3], DAMPING) @ (2.0 * (Td[:3, 3] - Te[:3, 3]))
    want = q0 + 0.01 * robot.saturated(step)
    got = module.clik_step(q0, Td, np.zeros(6), 2.0, 3.0, 0.01, "dls", DAMPING, "quat", module.ROWS_POSITION)
    _close(got, want, 1e-11 * size * (1 + np.abs(want).max()), "clik_step on the position rows")
    if hasattr(module, "wrist_weight"):
        W, w = module.wrist_weight(q, 0.05, 0.1, 0.2)
        assert abs(w - (1 - 0.8 * math.sqrt(0.75))) <= 1e-15, w
        a4, a5 = J[3:, 3], J[3:, 4]
        u = np.cross(a4, a5) / np.linalg.norm(np.cross(a4, a5))
        want = np.eye(6)
        want[3:, 3:] -= (1 - w) * np.outer(u, u)
        _close(W, want, 1e-12, "wrist_weight")
        _close(module.wrist_weight(q, 0.2, 0.1, 0.2)[0], np.eye(6), 0.0, "wrist_weight outside eps")


def _check_orientation(module, rotation):
    """The conversions on the robot's own rotations: against the formulas above and
    as round trips."""
    quat = module.rot_to_quat(rotation)
    _close(quaternion_rotation(quat), rotation, 1e-12, "rot_to_quat")
    _close(module.quat_to_rot(quat), rotation, 1e-12, "quat_to_rot")
    axis, theta = module.rot_to_axis_angle(rotation)
    _close(module.axis_angle_to_rot(axis, theta), rotation, 1e-12, "axis angle round trip")
    phi, phi_alt, degenerate = module.rot_to_euler(rotation)
    if not degenerate:
        _close(module.euler_to_rot(phi), rotation, 1e-12, "rot_to_euler")
        _close(module.euler_to_rot(phi_alt), rotation, 1e-12, "rot_to_euler (other branch)")
    rpy, rpy_alt, degenerate = module.rot_to_rpy(rotation)
    if not degenerate:
        _close(rpy_rotation(rpy), rotation, 1e-12, "rot_to_rpy")
        _close(rpy_rotation(rpy_alt), rotation, 1e-12, "rot_to_rpy (other branch)")
    _close(module.rpy_to_rot(rpy), rpy_rotation(rpy), 1e-15, "rpy_to_rot")


def _check_analytical(module, robot, q, size):
    x = lambda v: np.concatenate([robot.fk(v)[:3, 3], euler_xyz(robot.fk(v)[:3, :3])])  # noqa: E731

    def difference(e):
        d = x(q + STEP * e) - x(q - STEP * e)
        d[3:] = np.angle(np.exp(1j * d[3:]))       # an angle may cross +-pi between the two
        return d / (2 * STEP)
    fd = np.array([difference(e) for e in np.eye(robot.ndof)]).T
    _close(module.jacobian_analytical(q), fd, 1e-6 * size, "jacobian_analytical")


# -- the C library: each function that takes q, against the checked Python ------

def factor_weights(meta: dict, robot: Robot) -> np.ndarray:
    """Per singularity factor, the sum of the absolute values of its expansion's
    coefficients (trig symbols at 1): what its evaluation's roundoff scales with."""
    names = {sympy.Symbol(k): v for k, v in robot.names.items()}
    weights = []
    for factor in meta.get("singularities", []):
        expr = sympy.expand(sympy.sympify(factor["factor"]).subs(names))   # our own output
        weights.append(sum(abs(float(term.subs({x: 1 for x in term.free_symbols})))
                           for term in sympy.Add.make_args(expr)))
    return np.array(weights)


def _python_outputs(module, name, q) -> list[np.ndarray]:
    value = getattr(module, name)(q)
    if name == "fk_euler":
        return [value[0], value[1]]
    if isinstance(value, tuple):
        return [np.asarray(v, float) for v in value]
    return [np.asarray(value, float)]


def check_c(library, header: str, prefix: str, module, robot: Robot, qs, precision: str,
            meta: dict | None = None) -> None:
    """The compiled C (double or float) equals the Python module at each q: to 1e-12
    of the robot's scale in double; in float to 32 n float-epsilons of it (the
    roundoff of n link products); both raised to the power of the lengths in the
    value (3 for det J, its factors and manipulability, else 1)."""
    lib = CLibrary(str(library))
    real = np.float32 if precision == "float" else np.float64
    ctype = ctypes.c_float if precision == "float" else ctypes.c_double
    ptr = lambda a: a.ctypes.data_as(ctypes.POINTER(ctype))  # noqa: E731
    size, n = scale(robot), robot.ndof
    unit = 32 * n * FLOAT_EPS if precision == "float" else 1e-12
    functions = declarations(header, prefix)
    assert {"fk", "jacobian", "kinematics"} <= {name for _, name, _ in functions}
    for q in qs:
        qa = np.ascontiguousarray(q, dtype=real)
        rotation = module.fk(q)[:3, :3]
        cos_beta = math.hypot(rotation[0, 0], rotation[0, 1])       # XYZ Euler's |cos beta|
        euler_safe = cos_beta > (1e-2 if precision == "float" else 1e-6)
        for kind, name, outputs in functions:
            if name in ("fk_euler", "jacobian_analytical") and not euler_safe:
                continue
            if name == "manipulability_gradient":     # its conditioning: _check_c_redundancy
                continue
            fn = getattr(lib, f"{prefix}_{name}")
            arrays = [np.zeros(count, dtype=real) for _, count in outputs]
            fn.restype = {"real": ctype, "int": ctypes.c_int, "void": None}[kind]
            returned = fn(ptr(qa), *[ptr(a) for a in arrays])
            want = _python_outputs(module, name, q)
            got = [returned] if kind == "real" else arrays
            if name == "jacobian_analytical":
                assert returned == 0
            # det J and its factors are of degree 3 in the lengths, the rest of degree 1
            power = 3 if name in ("jacobian_det", "manipulability", "singularity_factors") else 1
            for (label, _), g, w in zip(outputs or [("value", 1)], got, want):
                w = np.asarray(w, float).ravel()
                g = np.asarray(g, float).ravel()
                if name == "kinematics" and n == 6 and label == "det":
                    power = 3
                if name == "fk_quat" and label == "quat" and np.dot(g, w) < 0:
                    g = -g         # eta near 0: float may pick the other sign
                if name == "fk_euler" and label == "phi":
                    g = w + np.angle(np.exp(1j * (g - w)))     # alpha = pi and -pi
                bound = unit * size ** power * (10 if name in ("fk_euler", "jacobian_analytical",
                                                               "fk_quat") else 1)
                # near gimbal lock: alpha and gamma's roundoff grows as 1/cos beta; T(phi)^-1's
                # entries go as 1/cos beta and their derivatives as 1/cos^2 beta, which
                # the angular rows of Ja multiply by J's (unitless) angular rows
                if name == "fk_euler" and label == "phi":
                    bound += unit / cos_beta
                if name == "jacobian_analytical":
                    bound = np.concatenate([np.full(3 * n, bound), np.full(3 * n, bound + unit / cos_beta ** 2)])
                if name == "manipulability":    # sqrt of a determinant: sqrt(e) near 0
                    bound = max(bound, math.sqrt(unit) * size ** 3)
                if name == "sigma_min":         # root of the Gram matrix's eigenvalue: compare squares
                    g, w, bound = g * g, w * w, 10 * unit * size ** 2
                if name == "singularity_factors" and meta is not None:
                    bound = unit * np.maximum(1.0, factor_weights(meta, robot))
                _close(g, w, bound, f"C {precision} {name}.{label}")
        _check_c_dls(lib, prefix, module, q, real, ctype, precision)
    _check_c_differential(lib, prefix, module, robot, qs[0], real, ctype, precision)
    _check_c_sigma(lib, prefix, module, qs[0], real, ctype, precision)
    _check_c_redundancy(lib, prefix, module, qs[0], real, ctype, precision)
    _check_c_task(lib, prefix, module, qs[0], real, ctype, precision)
    _check_c_acceleration(lib, prefix, module, qs[0], real, ctype, precision)
    if meta is not None and meta["ik"]["closed_form"] and precision == "double":
        _check_c_ik(lib, prefix, module, robot, qs)


def _check_c_ik(lib, prefix, module, robot, qs):
    """The C ik equals the Python one at fk(q): the same flags, the same solutions."""
    n, dp = robot.ndof, ctypes.POINTER(ctypes.c_double)
    for q in qs:
        T = np.ascontiguousarray(robot.fk(q), dtype=float).ravel()
        out = np.full(8 * n, np.nan)
        flags = (ctypes.c_int * 8)()
        given = _given(module, q)
        count = getattr(lib, f"{prefix}_ik")(T.ctypes.data_as(dp), *map(ctypes.c_double, given),
                                             out.ctypes.data_as(dp), flags)
        want = module.ik(T.reshape(4, 4), *given)
        assert [f for _, f in want] == list(flags[:count]), ("C ik flags", want, list(flags[:count]))
        for k, (s, _) in enumerate(want):
            _close(out[n * k:n * (k + 1)], s, 1e-9, "C ik")


def _check_c_dls(lib, prefix, module, q, real, ctype, precision):
    """The C dls equals the Python one: to 1e-10 in double; in float to 1e-3 (the
    damped system's condition, up to (|J|^2 + damping^2) / damping^2, times float's
    epsilon)."""
    fn = getattr(lib, f"{prefix}_dls")
    fn.argtypes = [ctypes.POINTER(ctype), ctypes.POINTER(ctype), ctype, ctypes.POINTER(ctype)]
    v = _twist(q)
    qa, va = np.ascontiguousarray(q, dtype=real), np.ascontiguousarray(v, dtype=real)
    out = np.zeros(len(q), dtype=real)
    ptr = lambda a: a.ctypes.data_as(ctypes.POINTER(ctype))  # noqa: E731
    assert fn(ptr(qa), ptr(va), DAMPING, ptr(out)) >= 0
    want = module.dls(qa.astype(float), va.astype(float), DAMPING)
    tol = (1e-3 if precision == "float" else 1e-10) * (1 + np.abs(want).max())
    _close(out, want, tol, f"C {precision} dls")


def _check_c_acceleration(lib, prefix, module, q, real, ctype, precision):
    """The C jacobian_dot_qdot equals the Python one (1e-12 in double, 1e-4 in float, of
    the size)."""
    P = ctypes.POINTER(ctype)
    fn = getattr(lib, f"{prefix}_jacobian_dot_qdot")
    fn.argtypes, fn.restype = [P, P, P], None
    qa = np.ascontiguousarray(q, dtype=real)
    qdot = np.ascontiguousarray(np.linspace(-1.0, 1.0, len(q)), dtype=real)
    out = np.zeros(6, dtype=real)
    fn(qa.ctypes.data_as(P), qdot.ctypes.data_as(P), out.ctypes.data_as(P))
    want = module.jacobian_dot_qdot(qa.astype(float), qdot.astype(float))
    tol = (1e-4 if precision == "float" else 1e-12) * (1 + np.abs(want).max())
    _close(out, want, tol, f"C {precision} jacobian_dot_qdot")


def _check_c_task(lib, prefix, module, q, real, ctype, precision):
    """The C dls_task (drawn rows and weight), dls_priority and wrist_weight equal the
    Python ones (1e-10 in double, 1e-3 in float, as dls)."""
    P = ctypes.POINTER(ctype)
    ptr = lambda a: a.ctypes.data_as(P)  # noqa: E731
    qa, va = np.ascontiguousarray(q, dtype=real), np.ascontiguousarray(_twist(q), dtype=real)
    q64, v64 = qa.astype(float), va.astype(float)
    W = np.ascontiguousarray(_weight_of(q), dtype=real)
    out = np.zeros(len(q), dtype=real)
    tol = 1e-3 if precision == "float" else 1e-10
    task = getattr(lib, f"{prefix}_dls_task")
    task.argtypes = [P, P, ctypes.c_uint, ctypes.c_void_p, ctype, P]
    rows = _rows_of(q)
    for weight in (None, W):
        assert task(ptr(qa), ptr(va), rows, None if weight is None else ptr(weight), DAMPING, ptr(out)) >= 0
        want = module.dls_task(q64, v64, rows, None if weight is None else weight.astype(float), DAMPING)
        _close(out, want, tol * (1 + np.abs(want).max()), f"C {precision} dls_task")
    priority = getattr(lib, f"{prefix}_dls_priority")
    priority.argtypes = [P, P, ctypes.c_uint, ctypes.c_uint, ctype, P]
    assert priority(ptr(qa), ptr(va), 0x07 & module.IK_ROWS, 0x38 & module.IK_ROWS, DAMPING, ptr(out)) >= 0
    want = module.dls_priority(q64, v64, damping=DAMPING)
    _close(out, want, tol * (1 + np.abs(want).max()), f"C {precision} dls_priority")
    if hasattr(module, "wrist_weight"):
        weight = getattr(lib, f"{prefix}_wrist_weight")
        weight.argtypes, weight.restype = [P, ctype, ctype, ctype, P], ctype
        Wc = np.zeros(36, dtype=real)
        w = weight(ptr(qa), 0.05, 0.1, 0.2, ptr(Wc))
        want, w_want = module.wrist_weight(q64, 0.05, 0.1, 0.2)
        assert abs(w - w_want) <= tol, (w, w_want)
        _close(Wc.reshape(6, 6), want, tol, f"C {precision} wrist_weight")


def _check_c_differential(lib, prefix, module, robot, q, real, ctype, precision):
    """The C clik_step equals the Python one (1e-10 in double, 1e-3 in float, as dls);
    the C ik_numeric from a nearby start converges, with the default options and with
    closed_form 0, to 1e-10 (double) or 1e-4 (float) of the scale, within the limits."""
    P = ctypes.POINTER(ctype)
    ptr = lambda a: a.ctypes.data_as(P)  # noqa: E731
    size, n = scale(robot), robot.ndof
    q0 = nearby_start(robot, q)
    Td = np.ascontiguousarray(robot.fk(q), dtype=real)
    qa, vd, out = np.ascontiguousarray(q0, dtype=real), np.zeros(6, dtype=real), np.zeros(n, dtype=real)
    step = getattr(lib, f"{prefix}_clik_step")
    step.argtypes = [P, P, P, ctype, ctype, ctype, ctypes.c_int, ctype, ctypes.c_int, ctypes.c_uint, P]
    for rows in (0x3F, _rows_of(q)):
        assert step(ptr(qa), ptr(Td), ptr(vd), 2.0, 3.0, 0.01, 1, DAMPING, 3, rows, ptr(out)) >= 0
        want = module.clik_step(q0, robot.fk(q), np.zeros(6), 2.0, 3.0, 0.01, "dls", DAMPING, "quat", rows)
        tol = (1e-3 if precision == "float" else 1e-10) * (1 + np.abs(want).max())
        _close(out, want, tol, f"C {precision} clik_step, rows {rows:#x}")
    solve = getattr(lib, f"{prefix}_ik_numeric")
    solve.argtypes = [P, P, ctypes.c_void_p, P]
    newton = ik_options_type(ctype)()
    getattr(lib, f"{prefix}_ik_options_default")(ctypes.byref(newton))
    newton.closed_form = 0
    for options in (None, ctypes.byref(newton)):
        status = solve(ptr(Td), ptr(qa), options, ptr(out))
        label = f"C {precision} ik_numeric{'' if options is None else ', closed_form 0'}"
        assert status >= 0, f"{label}: status {status}"
        bound = (1e-4 if precision == "float" else 1e-10) * size
        _close(robot.fk(out.astype(float)), robot.fk(q), bound, label)
        assert within_limits(robot, out.astype(float), 1e-6 if precision == "float" else 0.0)


def _check_c_sigma(lib, prefix, module, q, real, ctype, precision):
    """The C sigma_min equals the Python one (sigma^2 to 1e-12 sigma_max^2 in double,
    1e-5 in float) and dls_variable at eps = 2 sigma_min damps as the Python one."""
    P = ctypes.POINTER(ctype)
    ptr = lambda a: a.ctypes.data_as(P)  # noqa: E731
    exact = getattr(lib, f"{prefix}_sigma_min")
    exact.restype, exact.argtypes = ctype, [P]
    qa = np.ascontiguousarray(q, dtype=real)
    J = module.jacobian(q)
    sigma_max = max(np.linalg.norm(J, 2), 1e-300)
    want = module.sigma_min(q)
    got = exact(ptr(qa))
    assert abs(got ** 2 - want ** 2) <= (1e-5 if precision == "float" else 1e-12) * sigma_max ** 2, (got, want)
    if want > (5e-2 if precision == "float" else 1e-3) * sigma_max:    # float: sigma^2 to 1e-7 sigma_max^2
        variable = getattr(lib, f"{prefix}_dls_variable")
        variable.argtypes = [P, P, ctype, ctype, P, P]
        v = np.ascontiguousarray(_twist(q), dtype=real)
        qdot, damping = np.zeros(len(q), dtype=real), np.zeros(1, dtype=real)
        assert variable(ptr(qa), ptr(v), 2 * want, 0.2, ptr(qdot), ptr(damping)) >= 0
        want_qdot, want_damping = module.dls_variable(q, v.astype(float), 2 * want, 0.2)
        assert abs(damping[0] - want_damping) <= (1e-3 if precision == "float" else 1e-9)
        tol = (1e-2 if precision == "float" else 1e-9) * (1 + np.abs(want_qdot).max())
        _close(qdot, want_qdot, tol, f"C {precision} dls_variable")


def _check_c_redundancy(lib, prefix, module, q, real, ctype, precision):
    """The C gradients and dls_nullspace equal the Python ones (1e-9 in double; float:
    1e-3, the gradient's solve with G^-1 amplifying rounding like dls)."""
    P = ctypes.POINTER(ctype)
    ptr = lambda a: a.ctypes.data_as(P)  # noqa: E731
    n = len(q)
    qa = np.ascontiguousarray(q, dtype=real)
    out = np.zeros(n, dtype=real)
    tol = 1e-3 if precision == "float" else 1e-9
    fn = getattr(lib, f"{prefix}_joint_limit_gradient")
    fn.argtypes = [P, P]
    fn(ptr(qa), ptr(out))
    _close(out, module.joint_limit_gradient(q), tol * 1e-3, f"C {precision} joint_limit_gradient")
    J = module.jacobian(q)
    sv = np.linalg.svd(J, compute_uv=False)
    if sv[min(n, 6) - 1] > (3e-2 if precision == "float" else 1e-4) * sv[0]:
        fn = getattr(lib, f"{prefix}_manipulability_gradient")
        fn.argtypes = [P, P]
        assert fn(ptr(qa), ptr(out)) == 0
        want = module.manipulability_gradient(q)
        _close(out, want, tol * (1 + np.abs(want).max()), f"C {precision} manipulability_gradient")
    fn = getattr(lib, f"{prefix}_dls_nullspace")
    fn.argtypes = [P, P, ctype, P, P]
    v = np.ascontiguousarray(_twist(q), dtype=real)
    qdot0 = np.ascontiguousarray(np.linspace(-1.0, 1.0, n), dtype=real)
    assert fn(ptr(qa), ptr(v), DAMPING, ptr(qdot0), ptr(out)) >= 0
    want = module.dls_nullspace(q, v.astype(float), DAMPING, qdot0.astype(float))
    _close(out, want, tol * (1 + np.abs(want).max()), f"C {precision} dls_nullspace")
