"""Jacobians against finite differences of the emitted FK, and frame identities.

The oracles: central differences of the compiled FK (position rows, and the
angular rows from dR/dq R^T, eq. 19.53), NumPy products of DH matrices for
every frame rotation, numpy.linalg for determinants and ranks.
"""

from __future__ import annotations

import ctypes
import json
import math

import numpy as np
import pytest

from conftest import ALL_ROBOTS, CRobot, compile_shared, robot_id
from dh_reference import Robot, evaluate
from verify import singular_q

SAMPLES = 200
STEP = 1e-6


@pytest.fixture(scope="module")
def libs(generated, tmp_path_factory):
    """One compiled double-precision library per robot."""
    out = tmp_path_factory.mktemp("jac")
    cache = {}

    def get(path):
        if path not in cache:
            robot = Robot(path)
            so = compile_shared([generated / robot.name / f"{robot.name}.c"],
                                out / f"{robot.name}.so")
            cache[path] = (robot, CRobot(so, robot.name, robot.ndof, np.float64),
                           json.loads((generated / robot.name / f"{robot.name}.json").read_text()))
        return cache[path]
    return get


def _vee(m):
    return np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]]) / 2


def _fd_jacobian(fk, q):
    """6xn: d p / dq and omega from S(omega) = dR/dq R^T (eq. 19.53)."""
    t0 = fk(q)
    cols = []
    for k in range(len(q)):
        dq = np.zeros(len(q))
        dq[k] = STEP
        plus, minus = fk(q + dq), fk(q - dq)
        d = (plus - minus) / (2 * STEP)
        cols.append(np.concatenate([d[:3, 3], _vee(d[:3, :3] @ t0[:3, :3].T)]))
    return np.array(cols).T


def _call(c, name, q, n, rows=6):
    return c.call(name, q, rows * n).reshape(rows, n)


def _blockdiag(r):
    out = np.zeros((6, 6))
    out[:3, :3] = out[3:, 3:] = r
    return out


@pytest.mark.parametrize("path", ALL_ROBOTS, ids=robot_id)
def test_jacobians_match_finite_differences(path, libs):
    robot, c, _ = libs(path)
    n = robot.ndof
    fk = lambda x: c.call("fk", x, 16).reshape(4, 4)        # noqa: E731
    fk_0n = lambda x: c.call("fk_0n", x, 16).reshape(4, 4)  # noqa: E731
    scale = max(1.0, robot.reach())
    for q in robot.random_q(np.random.default_rng(1), SAMPLES):
        assert np.max(np.abs(_call(c, "jacobian", q, n) - _fd_jacobian(fk, q))) < 1e-7 * scale
        assert np.max(np.abs(_call(c, "jacobian_n", q, n) - _fd_jacobian(fk_0n, q))) < 1e-7 * scale


def _frame(robot, q, k):
    """0Tk by the NumPy product."""
    t = np.eye(4)
    for i in range(k):
        t = t @ robot.link(i, q[i])
    return t


@pytest.mark.parametrize("path", ALL_ROBOTS, ids=robot_id)
def test_renaud_product_and_frames(path, libs):
    robot, c, meta = libs(path)
    n, i, h = robot.ndof, meta["renaud"]["i"], meta["renaud"]["h"]
    frames = sorted(int(name[len("jacobian_frame"):]) for name in meta["functions"]
                    if name.startswith("jacobian_frame"))
    assert frames, "at least the Renaud frame is emitted"
    for q in robot.random_q(np.random.default_rng(2), SAMPLES):
        J = _call(c, "jacobian", q, n)
        b_i = robot.base @ _frame(robot, q, i)
        b_h = robot.base @ _frame(robot, q, h)
        b_e = robot.fk(q)
        shift = np.eye(6)
        p_he = b_i[:3, :3].T @ (b_e[:3, 3] - b_h[:3, 3])      # i p_he
        shift[:3, 3:] = -np.array([[0, -p_he[2], p_he[1]], [p_he[2], 0, -p_he[0]],
                                   [-p_he[1], p_he[0], 0]])
        product = _blockdiag(b_i[:3, :3]) @ shift @ _call(c, "jacobian_renaud", q, n)
        assert np.max(np.abs(product - J)) < 1e-12 * max(1, robot.reach())       # eq. 19.65
        for k in frames:
            b_k = robot.base @ _frame(robot, q, k)
            want = _blockdiag(b_k[:3, :3].T) @ J                                 # eq. 19.60
            assert np.max(np.abs(_call(c, f"jacobian_frame{k}", q, n) - want)) < 1e-12 * max(1, robot.reach())


def _double(c, name):
    fn = getattr(c.lib, f"{c.name}_{name}")
    fn.restype = ctypes.c_double
    return lambda q: fn(np.ascontiguousarray(q, dtype=np.float64).ctypes.data_as(
        ctypes.POINTER(ctypes.c_double)))


SIX = [p for p in ALL_ROBOTS if Robot(p).ndof == 6]
OTHER = [p for p in ALL_ROBOTS if Robot(p).ndof != 6]


@pytest.mark.parametrize("path", SIX, ids=robot_id)
def test_determinant_and_factors(path, libs):
    robot, c, meta = libs(path)
    det = _double(c, "jacobian_det")
    factors = meta["singularities"]
    constant = evaluate(meta["determinant_constant"], robot.names)
    kinds = {f["kind"] for f in factors}
    assert {"shoulder", "elbow", "wrist"} <= kinds, factors
    for q in robot.random_q(np.random.default_rng(3), SAMPLES):
        J = _call(c, "jacobian", q, 6)
        want = np.linalg.det(J)
        assert abs(det(q) - want) < 1e-11 * max(1, robot.reach()) ** 6
        f = c.call("singularity_factors", q, len(factors))
        product = constant * np.prod([v ** m["multiplicity"] for v, m in zip(f, factors)])
        assert abs(product - want) < 1e-11 * max(1, robot.reach()) ** 6


class PythonFactors:
    """An emitted Python module's singularity_factors behind the .call() that
    _singular_configuration uses on a C library."""

    def __init__(self, module):
        self.module = module

    def call(self, name, q, size):
        return np.asarray(getattr(self.module, name)(q), dtype=float)


def _singular_configuration(robot, c, index, count, rng):
    """Random q with factor `index` driven to zero along its last joint (bisection)."""
    q = singular_q(robot, lambda x: c.call("singularity_factors", x, count)[index],
                   robot.singular_joints[index], rng)
    assert q is not None, "no sign change found"
    return q


@pytest.mark.parametrize("path", SIX, ids=robot_id)
def test_each_factor_vanishes_where_the_jacobian_loses_rank(path, libs):
    robot, c, meta = libs(path)
    factors = meta["singularities"]
    robot.singular_joints = [f["joints"] for f in factors]
    rng = np.random.default_rng(4)
    for index, factor in enumerate(factors):
        for _ in range(5):
            q = _singular_configuration(robot, c, index, len(factors), rng)
            values = c.call("singularity_factors", q, len(factors))
            assert abs(values[index]) < 1e-12 * max(1, robot.reach()) ** 2
            sigma = np.linalg.svd(_call(c, "jacobian", q, 6), compute_uv=False)
            assert sigma[-1] < 1e-9 * sigma[0], (factor, sigma)
            assert np.linalg.matrix_rank(_call(c, "jacobian", q, 6), tol=1e-9 * sigma[0]) < 6


@pytest.mark.parametrize("path", OTHER, ids=robot_id)
def test_manipulability(path, libs):
    robot, c, _ = libs(path)
    measure = _double(c, "manipulability")
    for q in robot.random_q(np.random.default_rng(5), SAMPLES):
        J = _call(c, "jacobian", q, robot.ndof)
        gram = J @ J.T if robot.ndof > 6 else J.T @ J
        # Compared squared: sqrt amplifies rounding where the robot is singular.
        want = np.linalg.det(gram)
        assert abs(measure(q) ** 2 - want) < 1e-12 * max(1.0, abs(want))


def _euler_xyz(r):
    """Eq. 19.19: R = Rx(alpha) Ry(beta) Rz(gamma), beta in (-pi/2, pi/2)."""
    return np.array([math.atan2(-r[1, 2], r[2, 2]),
                     math.atan2(r[0, 2], math.hypot(r[0, 0], r[0, 1])),
                     math.atan2(-r[0, 1], r[0, 0])])


@pytest.mark.parametrize("path", ALL_ROBOTS, ids=robot_id)
def test_analytical_jacobian(path, libs, generated, tmp_path):
    robot, c, _ = libs(path)
    n = robot.ndof
    fn = getattr(c.lib, f"{robot.name}_jacobian_analytical")
    fn.restype = ctypes.c_int
    ptr = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))  # noqa: E731
    checked = 0
    for q in robot.random_q(np.random.default_rng(6), SAMPLES):
        r = robot.fk(q)[:3, :3]
        if math.hypot(r[0, 0], r[0, 1]) < 1e-2:
            continue  # near beta = +-pi/2: differences would wrap
        x = lambda v: np.concatenate([robot.fk(v)[:3, 3], _euler_xyz(robot.fk(v)[:3, :3])])  # noqa: E731
        fd = np.array([(x(q + STEP * e) - x(q - STEP * e)) / (2 * STEP) for e in np.eye(n)]).T
        qa = np.ascontiguousarray(q)
        out = np.zeros(6 * n)
        assert fn(ptr(qa), ptr(out)) == 0
        assert np.max(np.abs(out.reshape(6, n) - fd)) < 1e-6 * max(1, robot.reach())
        checked += 1
    assert checked > SAMPLES // 2
    # With the threshold above any |cos beta| the singularity is reported, and Ja is J.
    name = robot.name
    so = compile_shared([generated / name / f"{name}.c"], tmp_path / "eps.so",
                        [f"{name.upper()}_EULER_EPS=2.0"])
    lib = CRobot(so, name, n, np.float64)
    fn = getattr(lib.lib, f"{name}_jacobian_analytical")
    fn.restype = ctypes.c_int
    qa = np.ascontiguousarray(robot.random_q(np.random.default_rng(7), 1)[0])
    out = np.zeros(6 * n)
    assert fn(ptr(qa), ptr(out)) == 1
    assert np.allclose(out.reshape(6, n), _call(lib, "jacobian", qa, n), atol=0)


@pytest.mark.parametrize("path", ALL_ROBOTS, ids=robot_id)
def test_emitted_jacobian_costs_no_more_than_the_direct_form(path, libs):
    _, _, meta = libs(path)
    forms = meta["jacobian_forms"]
    emitted = meta["functions"]["jacobian"]["arithmetic"]
    assert emitted == min(f["arithmetic"] for f in forms.values())
    assert emitted <= forms["direct eq. 19.57"]["arithmetic"]


@pytest.mark.parametrize("path", ALL_ROBOTS, ids=robot_id)
def test_python_module_matches_c(path, libs, generated):
    from conftest import load_module
    robot, c, meta = libs(path)
    module = load_module(generated / robot.name / f"{robot.name}.py")
    n = robot.ndof
    scale = max(1.0, robot.reach()) ** 6
    for q in robot.random_q(np.random.default_rng(8), 50):
        for name in meta["functions"]:
            if name == "kinematics":
                continue   # several outputs: test_kinematics_equals_the_separate_functions
            if name == "jacobian_det":
                assert abs(module.jacobian_det(q) - _double(c, name)(q)) < 1e-11 * scale
                continue
            if name == "manipulability":   # squared: sqrt amplifies rounding near 0
                assert abs(module.manipulability(q) ** 2 - _double(c, name)(q) ** 2) < 1e-12 * scale
                continue
            got = np.asarray(getattr(module, name)(q), dtype=float).ravel()
            want = c.call(name, q, got.size)
            assert np.max(np.abs(got - want)) < 1e-11 * scale, name
        ja = module.jacobian_analytical(q) if math.hypot(*robot.fk(q)[0, :2]) > 1e-6 else None
        if ja is not None:
            out = np.zeros(6 * n)
            fn = getattr(c.lib, f"{robot.name}_jacobian_analytical")
            fn(np.ascontiguousarray(q).ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
               out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
            assert np.max(np.abs(ja.ravel() - out)) < 1e-11 * scale
    module.EULER_EPS = 2.0
    with pytest.raises(module.RepresentationSingularity):
        module.jacobian_analytical(q)


@pytest.mark.parametrize("path", ALL_ROBOTS, ids=robot_id)
def test_float_jacobian_tracks_double(path, libs, generated, tmp_path):
    robot, c, _ = libs(path)
    so = compile_shared([generated / robot.name / f"{robot.name}.c"], tmp_path / "f.so",
                        ["KINEGEN_USE_FLOAT"])
    single = CRobot(so, robot.name, robot.ndof, np.float32)
    for q in robot.random_q(np.random.default_rng(9), SAMPLES):
        q32 = q.astype(np.float32).astype(np.float64)   # the same input in both
        for name in ("jacobian", "jacobian_renaud", "jacobian_n"):
            err = np.abs(single.call(name, q32, 6 * robot.ndof) - c.call(name, q32, 6 * robot.ndof))
            assert np.max(err) < 1e-5 * max(1.0, robot.reach()), name


@pytest.mark.parametrize("path", ALL_ROBOTS, ids=robot_id)
def test_kinematics_equals_the_separate_functions(path, libs, generated):
    from conftest import load_module
    robot, c, meta = libs(path)
    n = robot.ndof
    fn = getattr(c.lib, f"{robot.name}_kinematics")
    module = load_module(generated / robot.name / f"{robot.name}.py")
    ptr = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))  # noqa: E731
    scale = max(1.0, robot.reach()) ** 6
    for q in robot.random_q(np.random.default_rng(10), SAMPLES):
        qa = np.ascontiguousarray(q)
        t, j, det = np.zeros(16), np.zeros(6 * n), ctypes.c_double(0.0)
        args = [ptr(qa), ptr(t), ptr(j)] + ([ctypes.byref(det)] if n == 6 else [])
        fn(*args)
        assert np.max(np.abs(t - c.call("fk", q, 16))) < 1e-12 * scale
        assert np.max(np.abs(j - c.call("jacobian", q, 6 * n))) < 1e-12 * scale
        outputs = module.kinematics(q)
        assert np.max(np.abs(outputs[0].ravel() - t)) < 1e-12 * scale
        assert np.max(np.abs(outputs[1].ravel() - j)) < 1e-12 * scale
        if n == 6:
            assert abs(det.value - _double(c, "jacobian_det")(q)) < 1e-11 * scale
            assert abs(outputs[2] - det.value) < 1e-11 * scale


@pytest.mark.parametrize("path", ALL_ROBOTS, ids=robot_id)
def test_batch_functions_match_the_scalar_ones(path, generated):
    from conftest import load_module
    robot = Robot(path)
    module = load_module(generated / robot.name / f"{robot.name}.py")
    module.BATCH_BLOCK = 64          # several blocks and a ragged last one
    q = robot.random_q(np.random.default_rng(11), SAMPLES)
    t = module.fk_batch(q)
    outputs = module.kinematics_batch(q)
    assert t.shape == (SAMPLES, 4, 4) and outputs[1].shape == (SAMPLES, 6, robot.ndof)
    scale = max(1.0, robot.reach()) ** 6
    for k in range(SAMPLES):
        assert np.max(np.abs(t[k] - module.fk(q[k]))) < 1e-12 * scale
        for batch, scalar in zip(outputs, module.kinematics(q[k])):
            assert np.max(np.abs(np.asarray(batch[k]) - np.asarray(scalar))) < 1e-11 * scale
