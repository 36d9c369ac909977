"""Redundancy resolution (section 19.6, eq. 19.79-19.83) in C, C++ and Python, every
shipped robot: the null-space term against numpy's pinv, the two objectives'
gradients against central differences of the objectives computed from the NumPy DH
product (tests/dh_reference.py) and the robot file's limits."""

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


def manipulability(robot, q) -> float:
    """eq. 19.82 on the oracle's J: sqrt(det(J J^T)) (n >= 6) or sqrt(det(J^T J))."""
    J = robot.jacobian(q)
    return math.sqrt(max(0.0, np.linalg.det(J @ J.T if robot.ndof >= 6 else J.T @ J)))


def limit_distance(robot, q) -> float:
    """eq. 19.83 with the range q_iM - q_im in the denominator; joints without limits
    left out of the sum (the 1/(2n) still counts every joint)."""
    total = 0.0
    for j, v in zip(robot.joints, q):
        if j["limits"] is not None:
            low, high = j["limits"]
            total += ((v - (low + high) / 2) / (high - low)) ** 2
    return -total / (2 * robot.ndof)


def central(f, q, h=1e-6):
    return np.array([(f(q + h * e) - f(q - h * e)) / (2 * h) for e in np.eye(len(q))])


class CRedundancy:
    def __init__(self, lib, prefix, n):
        self.gradient = getattr(lib, f"{prefix}_manipulability_gradient")
        self.gradient.argtypes = [P, P]
        self.limits = getattr(lib, f"{prefix}_joint_limit_gradient")
        self.limits.argtypes = [P, P]
        self.nullspace = getattr(lib, f"{prefix}_dls_nullspace")
        self.nullspace.argtypes = [P, P, D, P, P]
        self.n = n

    def manipulability_gradient(self, q):
        g = np.full(self.n, np.nan)
        return self.gradient(_ptr(q), g.ctypes.data_as(P)), g

    def joint_limit_gradient(self, q):
        g = np.full(self.n, np.nan)
        self.limits(_ptr(q), g.ctypes.data_as(P))
        return g

    def dls_nullspace(self, q, v, damping, qdot0):
        qdot = np.full(self.n, np.nan)
        return self.nullspace(_ptr(q), _ptr(v), damping, _ptr(qdot0), qdot.ctypes.data_as(P)), qdot


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_gradients_are_the_derivatives_of_the_objectives(path, python_module, c_library):
    """At 50 random q: C and Python manipulability_gradient equal the central
    differences of eq. 19.82 on the NumPy DH Jacobian (1e-6 of the gradient's size),
    joint_limit_gradient those of eq. 19.83 with the corrected denominator (1e-8; zero
    for joints without limits). Where w = 0 (a singular q): -1 and LinAlgError."""
    robot, module = Robot(path), python_module(path.stem)
    c = CRedundancy(CLibrary(str(c_library(path.stem))), path.stem, robot.ndof)
    for q in robot.random_q(np.random.default_rng(1982), 50):
        if manipulability(robot, q) < 1e-4:
            continue
        want = central(lambda x: manipulability(robot, x), q)
        status, got = c.manipulability_gradient(q)
        assert status == 0
        scale = 1e-6 * (1 + np.abs(want).max())
        assert np.abs(got - want).max() <= scale, (got, want)
        assert np.abs(module.manipulability_gradient(q) - want).max() <= scale
        want = central(lambda x: limit_distance(robot, x), q)
        assert np.abs(c.joint_limit_gradient(q) - want).max() <= 1e-8
        assert np.abs(module.joint_limit_gradient(q) - want).max() <= 1e-8
        for j, g in zip(robot.joints, c.joint_limit_gradient(q)):
            assert j["limits"] is not None or g == 0
    singular = np.zeros(robot.ndof)
    if manipulability(robot, singular) == 0.0 or np.linalg.svd(robot.jacobian(singular), compute_uv=False)[
            min(robot.ndof, 6) - 1] < 1e-12:
        status, g = c.manipulability_gradient(singular)
        assert status == -1 and np.all(g == 0)
        with pytest.raises(np.linalg.LinAlgError):
            module.manipulability_gradient(singular)


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_nullspace_term_is_eq_19_79(path, python_module, c_library):
    """At damping 0 and 50 random q of full rank: qdot = J^+ v + (I - J^+ J) qdot0 with
    numpy's pinv (1e-9); with v = 0 and qdot0 = the manipulability gradient (eq. 19.81),
    J qdot = 0 and the motion does not decrease w (g . qdot >= 0); C = Python."""
    robot, module = Robot(path), python_module(path.stem)
    c = CRedundancy(CLibrary(str(c_library(path.stem))), path.stem, robot.ndof)
    rng = np.random.default_rng(1979)
    for q in robot.random_q(rng, 50):
        J = robot.jacobian(q)
        if manipulability(robot, q) < 1e-3:
            continue
        v, qdot0 = rng.normal(size=6), rng.normal(size=robot.ndof)
        pinv = np.linalg.pinv(J)
        want = robot.saturated(pinv @ v + (np.eye(robot.ndof) - pinv @ J) @ qdot0)
        status, got = c.dls_nullspace(q, v, 0.0, qdot0)
        scale = 1e-9 * (1 + np.abs(want).max())
        assert status >= 0 and np.abs(got - want).max() <= scale
        assert np.abs(module.dls_nullspace(q, v, 0.0, qdot0) - want).max() <= scale
        g = module.manipulability_gradient(q)
        status, motion = c.dls_nullspace(q, np.zeros(6), 0.0, g)
        if robot.ndof > 6:
            assert np.abs(J @ motion).max() <= 1e-9 * (1 + np.abs(g).max())
            assert g @ motion >= -1e-12
        else:       # no null space: the motion is J^+ (-J g) + g, the part of g J cannot see
            want = robot.saturated((np.eye(robot.ndof) - pinv @ J) @ g)
            assert np.abs(motion - want).max() <= 1e-9 * (1 + np.abs(g).max())
    q = robot.random_q(rng, 1)[0]
    q[0] = np.nan
    status, qdot = c.dls_nullspace(q, np.ones(6), 0.1, np.zeros(robot.ndof))
    assert status == -2 and np.isnan(qdot).all()       # <ROBOT>_NONFINITE


def test_cpp_redundancy_matches_c(cpp_differential, c_library):
    """The C++ manipulability_gradient, joint_limit_gradient and dls_nullspace (every
    shipped header, one program) equal the C's at 10 q per robot (1e-9)."""
    for p, k, got in tagged(cpp_differential, "redundancy", SHIPPED, 10):
        robot = Robot(p)
        c = CRedundancy(CLibrary(str(c_library(p.stem))), p.stem, robot.ndof)
        q = np.array([0.4 * math.sin(1.1 * k + 0.6 * j) + 0.2 for j in range(robot.ndof)])
        status, g = c.manipulability_gradient(q)
        h = c.joint_limit_gradient(q)
        _, qdot = c.dls_nullspace(q, np.ones(6), 0.1, h)
        want = [status] + list(g) + list(h) + list(qdot)
        assert np.allclose(got, want, rtol=1e-9, atol=1e-9), (p.stem, k)
