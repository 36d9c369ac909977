"""The velocity-product term J-dot q-dot (acceleration-level control) in C, C++ and
Python, every shipped robot. Oracles: central differences of the NumPy DH product's
Jacobian (tests/dh_reference.py) along the motion, and the identities of a quadratic
form in qdot."""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest

from clib import CLibrary
from conftest import SHIPPED, robot_id
from cpp_differential import tagged
from dh_reference import Robot

D = ctypes.c_double
P = ctypes.POINTER(D)


def _ptr(a):
    return np.ascontiguousarray(a, dtype=float).ctypes.data_as(P)


def c_function(lib, prefix):
    fn = getattr(lib, f"{prefix}_jacobian_dot_qdot")
    fn.argtypes, fn.restype = [P, P, P], None

    def call(q, qdot):
        a = np.full(6, np.nan)
        fn(_ptr(q), _ptr(qdot), a.ctypes.data_as(P))
        return a
    return call


def along_the_motion(robot, q, qdot, h=1e-6):
    """(J(q + h qdot) - J(q - h qdot)) qdot / (2 h): d/dt J along q(t) = q + t qdot."""
    return (robot.jacobian(q + h * qdot) - robot.jacobian(q - h * qdot)) @ qdot / (2 * h)


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_jacobian_dot_qdot_is_the_derivative_of_j_along_the_motion(path, python_module, c_library):
    """At 50 random (q, qdot): C and Python equal the central differences of the oracle's J
    (1e-7 of |qdot|^2 times the robot's size); a(q, 0) = 0, a(q, 2 qdot) = 4 a(q, qdot),
    a(q, -qdot) = a(q, qdot) (a quadratic form); and the end-effector acceleration
    d/dt (J qdot) along q(t) = q + t qdot + t^2/2 qddot is J qddot + a."""
    robot, module = Robot(path), python_module(path.stem)
    c = c_function(CLibrary(str(c_library(path.stem))), path.stem)
    size = max(1.0, sum(abs(j["a"]) + abs(j["d"]) for j in robot.joints))
    rng = np.random.default_rng(56)
    for q in robot.random_q(rng, 50):
        qdot = rng.normal(size=robot.ndof)
        want = along_the_motion(robot, q, qdot)
        bound = 1e-7 * size * (1 + qdot @ qdot)
        got = c(q, qdot)
        assert np.abs(got - want).max() <= bound
        assert np.abs(module.jacobian_dot_qdot(q, qdot) - got).max() <= 1e-12 * size * (1 + qdot @ qdot)
        assert np.all(c(q, np.zeros(robot.ndof)) == 0)
        assert np.abs(c(q, 2 * qdot) - 4 * got).max() <= 1e-12 * size * (1 + qdot @ qdot)
        assert np.abs(c(q, -qdot) - got).max() <= 1e-12 * size * (1 + qdot @ qdot)
        qddot, h = rng.normal(size=robot.ndof), 1e-5
        velocity = lambda t: robot.jacobian(q + t * qdot + t * t / 2 * qddot) @ (qdot + t * qddot)  # noqa: E731
        acceleration = (velocity(h) - velocity(-h)) / (2 * h)
        assert np.abs(robot.jacobian(q) @ qddot + got - acceleration).max() <= 1e-5 * size * (1 + qdot @ qdot)


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_jacobian_dot_qdot_propagates_nan(path, python_module, c_library):
    robot, module = Robot(path), python_module(path.stem)
    c = c_function(CLibrary(str(c_library(path.stem))), path.stem)
    q = np.full(robot.ndof, 0.3)
    bad = q.copy()
    bad[0] = np.nan
    assert np.isnan(c(q, bad)).any() and np.isnan(module.jacobian_dot_qdot(q, bad)).any()
    assert np.isnan(c(bad, q)).any() and np.isnan(module.jacobian_dot_qdot(bad, q)).any()


def test_cpp_jacobian_dot_qdot_matches_c(cpp_differential, c_library):
    """The C++ jacobian_dot_qdot (every shipped header, one program) equals the C's at 10
    (q, qdot) per robot (1e-12 of the size)."""
    for p, k, got in tagged(cpp_differential, "jdot", SHIPPED, 10):
        robot = Robot(p)
        c = c_function(CLibrary(str(c_library(p.stem))), p.stem)
        q = np.array([0.5 * math.sin(0.7 * k + 0.3 * j) for j in range(robot.ndof)])
        qdot = np.array([math.cos(1.1 * k + 0.4 * j) for j in range(robot.ndof)])
        want = c(q, qdot)
        assert np.allclose(got, want, rtol=1e-12, atol=1e-12), (p.stem, k)
