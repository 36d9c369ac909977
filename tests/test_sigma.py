"""The smallest singular value, its recursive estimate (eq. 19.93-19.99) and DLS with
variable damping (eq. 19.92), in C, C++ and Python, every shipped robot. Oracles:
numpy's SVD of the NumPy DH product's Jacobian (tests/dh_reference.py) and the
damped formula on it."""

from __future__ import annotations

import ctypes
import json
import math

import numpy as np
import pytest

from clib import CLibrary
from conftest import SHIPPED, robot_id
from cpp_differential import tagged
from dh_reference import Robot
from test_jacobian import PythonFactors, _singular_configuration
from verify import dls_reference

D = ctypes.c_double
P = ctypes.POINTER(D)


def _ptr(a):
    return np.ascontiguousarray(a, dtype=float).ctypes.data_as(P)


def _svd(robot, q):
    return np.linalg.svd(robot.jacobian(q), compute_uv=False)


def _smallest(robot, q):
    """sigma_min of J (6 x n): the 6th singular value for n >= 6, the n-th for n < 6."""
    return _svd(robot, q)[min(robot.ndof, 6) - 1]


class CSigma:
    def __init__(self, lib, prefix, n):
        k = min(n, 6)

        class State(ctypes.Structure):
            _fields_ = [("v", D * k), ("v_next", D * k), ("sigma_sq", D), ("sigma_next_sq", D)]
        self.State = State
        self.exact = getattr(lib, f"{prefix}_sigma_min")
        self.exact.restype, self.exact.argtypes = D, [P]
        self.init = getattr(lib, f"{prefix}_sigma_state_init")
        self.step = getattr(lib, f"{prefix}_sigma_min_estimate")
        self.step.restype, self.step.argtypes = D, [P, D, ctypes.c_void_p]
        self.variable = getattr(lib, f"{prefix}_dls_variable")
        self.variable.argtypes = [P, P, D, D, P, P]
        self.n = n

    def state(self):
        s = self.State()
        self.init(ctypes.byref(s))
        return s

    def dls_variable(self, q, v, eps, damping_max):
        qdot, damping = np.full(self.n, np.nan), np.full(1, np.nan)
        status = self.variable(_ptr(q), _ptr(v), eps, damping_max, qdot.ctypes.data_as(P),
                               damping.ctypes.data_as(P))
        return status, qdot, float(damping[0])


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_sigma_min_is_the_smallest_singular_value(path, python_module, c_library, generated):
    """At 200 random q and at configurations bisected onto det J = 0 (6 joints): C and
    Python sigma_min^2 equal the SVD's to 1e-13 sigma_max^2 (the Gram matrix's
    rounding); NaN in, NaN out."""
    robot, module = Robot(path), python_module(path.stem)
    c = CSigma(CLibrary(str(c_library(path.stem))), path.stem, robot.ndof)
    rng = np.random.default_rng(1971)
    qs = list(robot.random_q(rng, 200))
    factors = json.loads((generated / path.stem / f"{path.stem}.json").read_text()).get("singularities", [])
    robot.singular_joints = [f["joints"] for f in factors]
    qs += [_singular_configuration(robot, PythonFactors(module), index, len(factors), rng)
           for index in range(len(factors)) for _ in range(3)]
    for q in qs:
        sv = _svd(robot, q)
        want = sv[min(robot.ndof, 6) - 1]
        for got in (c.exact(_ptr(q)), module.sigma_min(q)):
            assert abs(got * got - want * want) <= 1e-13 * sv[0] ** 2, (q, got, want)
    q = qs[0].copy()
    q[0] = np.nan
    assert math.isnan(c.exact(_ptr(q))) and math.isnan(module.sigma_min(q))


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_sigma_estimate_tracks_the_svd_along_trajectories(path, python_module, c_library, record_property):
    """Along 3 straight joint-space paths of 600 steps between random in-limit q
    (damping 0.01): after 20 steps the estimate of eq. 19.93-19.99 is within 5e-3
    sigma_max of the SVD's sigma_min (every third step checked), and within 1e-3 where the second
    smallest is at least twice the smallest; C and Python agree to 1e-9. The
    largest and the median tracking errors are recorded."""
    robot, module = Robot(path), python_module(path.stem)
    c = CSigma(CLibrary(str(c_library(path.stem))), path.stem, robot.ndof)
    rng = np.random.default_rng(1993)
    errors = []
    for _ in range(3):
        a, b = robot.random_q(rng, 2)
        state, py_state = c.state(), module.SigmaState()
        for step, t in enumerate(np.linspace(0.0, 1.0, 600)):
            q = a + t * (b - a)
            got = c.step(_ptr(q), 0.01, ctypes.byref(state))
            assert got >= 0
            assert abs(module.sigma_min_estimate(q, 0.01, py_state) - got) <= 1e-9 * max(1.0, got)
            if step >= 20 and step % 3 == 0:
                sv = _svd(robot, q)
                k = min(robot.ndof, 6)
                errors.append((abs(got - sv[k - 1]) / sv[0], sv[k - 2] / sv[k - 1] if k > 1 else np.inf))
    errors, gaps = np.array(errors).T
    record_property("tracking_max", float(errors.max()))
    record_property("tracking_median", float(np.median(errors)))
    # Inverse iteration separates the two smallest at the rate of their ratio: where
    # they nearly meet the estimate lies between them, elsewhere it is close.
    assert errors.max() <= 5e-3, errors.max()
    assert errors[gaps > 2].max(initial=0) <= 1e-3, errors[gaps > 2].max()


def _damping_tolerance(sv, sigma, eps, damping_max):
    """1e-9, and what sigma_min^2's own error (1e-13 sigma_max^2, the Gram matrix's
    rounding: test_sigma_min_is_the_smallest_singular_value) moves eq. 19.92's damping
    by, d damping / d sigma^2 = damping_max / (2 eps^2 sqrt(1 - sigma^2 / eps^2)): it
    grows as sigma_max^2 / sigma_min^2 (the UR16e at sigma_max / sigma_min = 1.2e5
    is off by 4e-9)."""
    if sigma >= eps:
        return 1e-9
    return 1e-9 + damping_max * 1e-13 * sv[0] ** 2 / (2 * eps * eps * math.sqrt(1 - (sigma / eps) ** 2))


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_dls_variable_follows_eq_19_92(path, python_module, c_library):
    """damping^2 = 0 where sigma_min >= eps, else (1 - (sigma_min / eps)^2) damping_max^2,
    sigma_min from the SVD (to sigma_min's own accuracy, _damping_tolerance); qdot the
    damped formula on the oracle's J at the damping returned (1e-8); a non-finite q
    gives NONFINITE and NaN (C) and NonFiniteInput (Python)."""
    robot, module = Robot(path), python_module(path.stem)
    c = CSigma(CLibrary(str(c_library(path.stem))), path.stem, robot.ndof)
    rng = np.random.default_rng(1992)
    inside = 0
    for q in robot.random_q(rng, 100):
        v = rng.normal(size=6)
        sigma = _smallest(robot, q)
        eps = sigma * rng.choice([0.5, 2.0])        # outside and inside the singular region
        want_damping = 0.0 if sigma >= eps else 0.2 * math.sqrt(1 - (sigma / eps) ** 2)
        inside += sigma < eps
        status, qdot, damping = c.dls_variable(q, v, eps, 0.2)
        py_qdot, py_damping = module.dls_variable(q, v, eps, 0.2)
        for d in (damping, py_damping):
            assert abs(d - want_damping) <= _damping_tolerance(_svd(robot, q), sigma, eps, 0.2), (d, want_damping)
        if status >= 0:
            for got, d in ((qdot, damping), (py_qdot, py_damping)):
                want = robot.saturated(dls_reference(robot.jacobian(q), v, d))
                assert np.abs(got - want).max() <= 1e-8 * (1 + np.abs(want).max())
        else:
            assert want_damping == 0.0 and robot.ndof != 6   # undamped on a rank-deficient Gram
    assert 20 < inside < 80
    q = robot.random_q(rng, 1)[0]
    for bad in (np.inf, np.nan):
        q[1] = bad
        status, qdot, damping = c.dls_variable(q, np.ones(6), 0.1, 0.2)
        assert status == -2 and np.isnan(qdot).all() and math.isnan(damping)
        with pytest.raises(module.NonFiniteInput):
            module.dls_variable(q, np.ones(6), 0.1, 0.2)


def test_cpp_sigma_matches_c(cpp_differential, c_library):
    """The C++ sigma_min, sigma_min_estimate (30 steps at one q) and dls_variable of every
    shipped header (one program, strict flags) equal the C's at 10 q per robot (1e-9)."""
    for p, k, got in tagged(cpp_differential, "sigma", SHIPPED, 10):
        robot = Robot(p)
        c = CSigma(CLibrary(str(c_library(p.stem))), p.stem, robot.ndof)
        q = np.array([0.4 * math.sin(1.3 * k + 0.7 * j) for j in range(robot.ndof)])
        state = c.state()
        for _ in range(30):
            estimate = c.step(_ptr(q), 0.01, ctypes.byref(state))
        _, qdot, damping = c.dls_variable(q, np.ones(6), 0.2, 0.1)
        want = [c.exact(_ptr(q)), estimate, damping, qdot[0]]
        assert np.allclose(got, want, rtol=1e-9, atol=1e-9), (p.stem, k, got, want)
