"""Orientation conversions (section 19.2), emitted in C, C++ and Python.

Oracles: rotations built here with NumPy (Rodrigues' formula, Rx Ry Rz and
URDF's Rz Ry Rx products, the quaternion product formula), and identities
(round trips, unit norm, eta >= 0, both Euler and roll-pitch-yaw branches
giving one R).
"""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest

from clib import CLibrary
from conftest import SHIPPED, robot_id
from verify import rpy_rotation

TOL = 1e-12
ROBOT = "puma560"


def skew(a):
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def rodrigues(axis, theta):
    """exp(theta S(r)) by the series' closed form, r normalised."""
    r = np.asarray(axis, dtype=float)
    r = r / np.linalg.norm(r)
    k = skew(r)
    return np.eye(3) + math.sin(theta) * k + (1 - math.cos(theta)) * k @ k


def rx(a):
    return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])


def ry(a):
    return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])


def rz(a):
    return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])


def random_rotations(n, seed=0):
    rng = np.random.default_rng(seed)
    quats = rng.normal(size=(n, 4))
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    out = []
    for w, x, y, z in quats:    # the textbook product formula, with an independent layout
        e = np.array([x, y, z])
        out.append((w * w - e @ e) * np.eye(3) + 2 * np.outer(e, e) + 2 * w * skew(e))
    return out


def edge_rotations():
    """Identity, half turns about the axes and diagonals, beta = +-pi/2 and just off it."""
    rots = [np.eye(3)]
    for axis in ([1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1], [1, -1, 0], [0, 1, -1], [-1, 2, 3]):
        rots += [rodrigues(axis, math.pi), rodrigues(axis, math.pi - 1e-9),
                 rodrigues(axis, 1e-9), rodrigues(axis, 1e-300 + 1e-15)]
    for beta in (math.pi / 2, -math.pi / 2):
        for off in (0.0, 1e-13, -1e-13, 1e-10, 1e-7, -1e-7, 1e-4):
            for a, g in ((0.3, 1.1), (-2.0, 2.9), (math.pi, -math.pi / 2), (0.0, 0.0)):
                rots.append(rx(a) @ ry(beta + off) @ rz(g))
    return rots


ALL = random_rotations(2000) + edge_rotations()


@pytest.fixture(scope="module")
def py(python_module):
    return python_module(ROBOT)


def test_quaternion_round_trip_and_form(py):
    for R in ALL:
        quat = py.rot_to_quat(R)
        assert abs(np.linalg.norm(quat) - 1) < TOL
        assert quat[0] >= 0
        assert np.abs(py.quat_to_rot(quat) - R).max() < TOL
        assert np.abs(py.quat_to_rot(3.5 * quat) - R).max() < TOL      # normalised


def test_quaternion_matches_its_definition(py):
    """eta = cos(theta/2), eps = sin(theta/2) r (eq. 19.14) for rotations built from (theta, r)."""
    rng = np.random.default_rng(1)
    for _ in range(500):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        theta = rng.uniform(0, math.pi)
        expected = np.concatenate([[math.cos(theta / 2)], math.sin(theta / 2) * axis])
        assert np.abs(py.rot_to_quat(rodrigues(axis, theta)) - expected).max() < TOL


def test_euler_both_branches(py):
    for R in ALL:
        phi, alt, degenerate = py.rot_to_euler(R)
        cb = math.hypot(R[0, 0], R[0, 1])
        # In the degenerate band alpha = 0 (eq. 19.21) moves R's O(cos beta) entries
        # by up to pi cos beta: 2e-16 at beta = +-pi/2 itself.
        bound = TOL + (math.pi * cb if degenerate else 0)
        assert np.abs(py.euler_to_rot(phi) - R).max() < bound
        assert np.abs(py.euler_to_rot(alt) - R).max() < bound
        assert all(-math.pi < v <= math.pi for v in list(phi) + list(alt))
        assert -math.pi / 2 <= phi[1] <= math.pi / 2
        assert degenerate == (cb < py.EULER_EPS)
        if not degenerate:
            assert abs(alt[1]) >= math.pi / 2


def test_euler_recovers_the_angles(py):
    rng = np.random.default_rng(2)
    for _ in range(500):
        a, b, g = rng.uniform(-math.pi, math.pi), rng.uniform(-1.5, 1.5), rng.uniform(-math.pi, math.pi)
        phi, alt, degenerate = py.rot_to_euler(rx(a) @ ry(b) @ rz(g))
        assert not degenerate
        assert np.abs(phi - [a, b, g]).max() < 1e-11
        # eq. 19.20's branch: (a + pi, pi - b, g + pi), wrapped
        wrap = lambda x: math.atan2(math.sin(x), math.cos(x))    # noqa: E731
        assert np.abs(np.array([wrap(v) for v in alt - [a + math.pi, math.pi - b, g + math.pi]])).max() < 1e-11


def test_euler_degenerate_case(py):
    """Eq. 19.21 as corrected: alpha + gamma at beta = pi/2, gamma - alpha at -pi/2."""
    for beta, combined in ((math.pi / 2, lambda a, g: a + g), (-math.pi / 2, lambda a, g: g - a)):
        for a, g in ((0.3, 1.1), (-2.0, 0.4)):
            phi, alt, degenerate = py.rot_to_euler(rx(a) @ ry(beta) @ rz(g))
            assert degenerate and phi[0] == 0 and np.array_equal(phi, alt)
            assert abs(math.remainder(phi[2] - combined(a, g), 2 * math.pi)) < TOL


def rpy(r, p, y):
    """URDF's roll, pitch, yaw: rotations about the fixed axes x, then y, then z."""
    return rpy_rotation([r, p, y])


def rpy_edges():
    """pitch = +-pi/2 and just off it, the roll-pitch-yaw singularity."""
    return [rpy(r, pitch + off, y) for pitch in (math.pi / 2, -math.pi / 2)
            for off in (0.0, 1e-13, -1e-13, 1e-10, 1e-7, -1e-7, 1e-4)
            for r, y in ((0.3, 1.1), (-2.0, 2.9), (math.pi, -math.pi / 2), (0.0, 0.0))]


def test_rpy_both_branches(py):
    for R in ALL + rpy_edges():
        got, alt, degenerate = py.rot_to_rpy(R)
        cp = math.hypot(R[0, 0], R[1, 0])
        bound = TOL + (math.pi * cp if degenerate else 0)
        assert np.abs(rpy(*got) - R).max() < bound
        assert np.abs(rpy(*alt) - R).max() < bound
        assert np.abs(py.rpy_to_rot(got) - rpy(*got)).max() < 1e-15
        assert all(-math.pi < v <= math.pi for v in list(got) + list(alt))
        assert -math.pi / 2 <= got[1] <= math.pi / 2
        assert degenerate == (cp < py.EULER_EPS)
        if not degenerate:
            assert abs(alt[1]) >= math.pi / 2


def test_rpy_recovers_the_angles(py):
    rng = np.random.default_rng(4)
    wrap = lambda x: math.atan2(math.sin(x), math.cos(x))    # noqa: E731
    for _ in range(500):
        r, p, y = rng.uniform(-math.pi, math.pi), rng.uniform(-1.5, 1.5), rng.uniform(-math.pi, math.pi)
        got, alt, degenerate = py.rot_to_rpy(rpy(r, p, y))
        assert not degenerate
        assert np.abs(got - [r, p, y]).max() < 1e-11
        # the other branch: (r + pi, pi - p, y + pi), wrapped
        assert np.abs(np.array([wrap(v) for v in alt - [r + math.pi, math.pi - p, y + math.pi]])).max() < 1e-11


def test_rpy_degenerate_case(py):
    """At pitch = pi/2 only yaw - roll is defined, at -pi/2 yaw + roll; roll = 0."""
    for pitch, combined in ((math.pi / 2, lambda r, y: y - r), (-math.pi / 2, lambda r, y: y + r)):
        for r, y in ((0.3, 1.1), (-2.0, 0.4)):
            got, alt, degenerate = py.rot_to_rpy(rpy(r, pitch, y))
            assert degenerate and got[0] == 0 and np.array_equal(got, alt)
            assert abs(math.remainder(got[2] - combined(r, y), 2 * math.pi)) < TOL
            assert np.abs(rpy(*got) - rpy(r, pitch, y)).max() < TOL


def test_axis_angle_round_trip(py):
    for R in ALL:
        axis, theta = py.rot_to_axis_angle(R)
        assert 0 <= theta <= math.pi
        assert abs(np.linalg.norm(axis) - 1) < TOL
        assert np.abs(py.axis_angle_to_rot(axis, theta) - R).max() < TOL
        assert np.abs(py.axis_angle_to_rot(2 * axis, theta) - R).max() < TOL
    axis, theta = py.rot_to_axis_angle(np.eye(3))
    assert theta == 0 and list(axis) == [0, 0, 1]
    axis, theta = py.rot_to_axis_angle(rodrigues([0, 1, 0], math.pi))
    assert abs(theta - math.pi) < TOL and np.abs(np.abs(axis) - [0, 1, 0]).max() < TOL
    assert np.abs(py.axis_angle_to_rot([0, 0, 0], 1.0) - np.eye(3)).max() == 0


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_fk_quat_and_euler_agree_with_fk(path, python_module):
    module = python_module(path.stem)
    rng = np.random.default_rng(3)
    for q in rng.uniform(-math.pi, math.pi, size=(50, module.NDOF)):
        T = module.fk(q)
        p, quat = module.fk_quat(q)
        assert np.abs(p - T[:3, 3]).max() == 0
        assert np.abs(rodrigues_quat(quat) - T[:3, :3]).max() < TOL
        p2, phi, degenerate = module.fk_euler(q)
        assert not degenerate and np.abs(rx(phi[0]) @ ry(phi[1]) @ rz(phi[2]) - T[:3, :3]).max() < TOL


def rodrigues_quat(quat):
    """R from a unit quaternion via the angle/axis it encodes (eq. 19.14 inverted)."""
    w, e = quat[0], np.asarray(quat[1:])
    n = np.linalg.norm(e)
    return np.eye(3) if n == 0 else rodrigues(e / n, 2 * math.atan2(n, w))


class COrientation:
    def __init__(self, lib, prefix, ctype):
        self.lib, self.prefix, self.ctype = lib, prefix, ctype
        self.real = np.float32 if ctype is ctypes.c_float else np.float64

    def _ptr(self, array):
        return array.ctypes.data_as(ctypes.POINTER(self.ctype))

    def _fn(self, name):
        return getattr(self.lib, f"{self.prefix}_{name}")

    def rot_to_quat(self, R):
        R = np.ascontiguousarray(R, dtype=self.real).ravel()
        out = np.zeros(4, dtype=self.real)
        self._fn("rot_to_quat")(self._ptr(R), self._ptr(out))
        return out.astype(float)

    def quat_to_rot(self, quat):
        quat = np.ascontiguousarray(quat, dtype=self.real)
        out = np.zeros(9, dtype=self.real)
        self._fn("quat_to_rot")(self._ptr(quat), self._ptr(out))
        return out.astype(float).reshape(3, 3)

    def rot_to_euler(self, R):
        R = np.ascontiguousarray(R, dtype=self.real).ravel()
        phi, alt = np.zeros(3, dtype=self.real), np.zeros(3, dtype=self.real)
        status = self._fn("rot_to_euler")(self._ptr(R), self._ptr(phi), self._ptr(alt))
        return phi.astype(float), alt.astype(float), bool(status)

    def euler_to_rot(self, phi):
        phi = np.ascontiguousarray(phi, dtype=self.real)
        out = np.zeros(9, dtype=self.real)
        self._fn("euler_to_rot")(self._ptr(phi), self._ptr(out))
        return out.astype(float).reshape(3, 3)

    def rot_to_rpy(self, R):
        R = np.ascontiguousarray(R, dtype=self.real).ravel()
        got, alt = np.zeros(3, dtype=self.real), np.zeros(3, dtype=self.real)
        status = self._fn("rot_to_rpy")(self._ptr(R), self._ptr(got), self._ptr(alt))
        return got.astype(float), alt.astype(float), bool(status)

    def rpy_to_rot(self, angles):
        angles = np.ascontiguousarray(angles, dtype=self.real)
        out = np.zeros(9, dtype=self.real)
        self._fn("rpy_to_rot")(self._ptr(angles), self._ptr(out))
        return out.astype(float).reshape(3, 3)

    def rot_to_axis_angle(self, R):
        R = np.ascontiguousarray(R, dtype=self.real).ravel()
        axis, theta = np.zeros(3, dtype=self.real), self.ctype()
        self._fn("rot_to_axis_angle")(self._ptr(R), self._ptr(axis), ctypes.byref(theta))
        return axis.astype(float), theta.value

    def axis_angle_to_rot(self, axis, theta):
        axis = np.ascontiguousarray(axis, dtype=self.real)
        out = np.zeros(9, dtype=self.real)
        fn = self._fn("axis_angle_to_rot")
        fn.argtypes = [ctypes.POINTER(self.ctype), self.ctype, ctypes.POINTER(self.ctype)]
        fn(self._ptr(axis), theta, self._ptr(out))
        return out.astype(float).reshape(3, 3)


@pytest.mark.parametrize("precision", ["double", "float"])
def test_c_conversions(precision, c_library, py):
    defines = ["KINEGEN_USE_FLOAT"] if precision == "float" else []
    lib = CLibrary(str(c_library(ROBOT, defines)))
    c = COrientation(lib, ROBOT, ctypes.c_float if precision == "float" else ctypes.c_double)
    tol = TOL if precision == "double" else 2e-6
    for R in ALL:
        if precision == "float":
            R = R.astype(np.float32).astype(float)
        quat = c.rot_to_quat(R)
        assert quat[0] >= 0 and abs(np.linalg.norm(quat) - 1) < tol
        assert np.abs(c.quat_to_rot(quat) - R).max() < tol
        phi, alt, degenerate = c.rot_to_euler(R)
        bound = 10 * tol + (math.pi * math.hypot(R[0, 0], R[0, 1]) if degenerate else 0)
        assert np.abs(c.euler_to_rot(phi) - R).max() < bound
        assert np.abs(c.euler_to_rot(alt) - R).max() < bound
        got, got_alt, degenerate = c.rot_to_rpy(R)
        bound = 10 * tol + (math.pi * math.hypot(R[0, 0], R[1, 0]) if degenerate else 0)
        assert np.abs(rpy(*got) - R).max() < bound and np.abs(rpy(*got_alt) - R).max() < bound
        assert np.abs(c.rpy_to_rot(got) - rpy(*got)).max() < 10 * tol
        axis, theta = c.rot_to_axis_angle(R)
        assert np.abs(c.axis_angle_to_rot(axis, theta) - R).max() < 10 * tol
        if precision == "double":       # the same algorithm as the Python module
            assert np.abs(quat - py.rot_to_quat(R)).max() < TOL
            assert np.abs(phi - py.rot_to_euler(R)[0]).max() < 1e-9


CPP_ORIENTATION_SHIM = """
#include "{robot}.hpp"
namespace r = {robot};
using V3 = Eigen::Matrix<double, 3, 1>;
using V4 = Eigen::Matrix<double, 4, 1>;
static r::Rotation<double> rot(const double* R) {{
    r::Rotation<double> m; for (int k = 0; k < 9; ++k) m(k / 3, k % 3) = R[k]; return m; }}
static void put(const r::Rotation<double>& m, double* out) {{
    for (int k = 0; k < 9; ++k) out[k] = m(k / 3, k % 3); }}
extern "C" void cpp_rot_to_quat(const double* R, double* quat) {{
    const V4 v = r::rot_to_quat<double>(rot(R)); for (int k = 0; k < 4; ++k) quat[k] = v(k); }}
extern "C" void cpp_quat_to_rot(const double* quat, double* R) {{
    put(r::quat_to_rot<double>(V4(quat[0], quat[1], quat[2], quat[3])), R); }}
extern "C" int cpp_rot_to_euler(const double* R, double* phi, double* alt) {{
    const auto e = r::rot_to_euler<double>(rot(R));
    for (int k = 0; k < 3; ++k) {{ phi[k] = e.phi(k); alt[k] = e.phi_alt(k); }}
    return e.degenerate ? 1 : 0; }}
extern "C" void cpp_euler_to_rot(const double* phi, double* R) {{
    put(r::euler_to_rot<double>(V3(phi[0], phi[1], phi[2])), R); }}
extern "C" int cpp_rot_to_rpy(const double* R, double* rpy, double* alt) {{
    const auto e = r::rot_to_rpy<double>(rot(R));
    for (int k = 0; k < 3; ++k) {{ rpy[k] = e.phi(k); alt[k] = e.phi_alt(k); }}
    return e.degenerate ? 1 : 0; }}
extern "C" void cpp_rpy_to_rot(const double* rpy, double* R) {{
    put(r::rpy_to_rot<double>(V3(rpy[0], rpy[1], rpy[2])), R); }}
extern "C" int cpp_rot_to_axis_angle(const double* R, double* axis, double* theta) {{
    const auto a = r::rot_to_axis_angle<double>(rot(R));
    for (int k = 0; k < 3; ++k) axis[k] = a.axis(k);
    *theta = a.theta; return a.identity ? 1 : 0; }}
extern "C" void cpp_axis_angle_to_rot(const double* axis, double theta, double* R) {{
    put(r::axis_angle_to_rot<double>(V3(axis[0], axis[1], axis[2]), theta), R); }}
"""


def test_c_cpp_and_python_conversions_agree(generated, c_library, py, tmp_path):
    """The conversions' hand-written parts (Shepperd's pivot, the Euler branches,
    the zero axis) live in one template per language: the three must agree, at
    random rotations and at every edge case, on every output."""
    from helpers import compile_cpp
    library = compile_cpp(tmp_path / "orientation.cpp", CPP_ORIENTATION_SHIM.format(robot=ROBOT),
                          [generated / ROBOT], tmp_path / "orientation_cpp.so")
    cpp = COrientation(CLibrary(str(library)), "cpp", ctypes.c_double)
    c = COrientation(CLibrary(str(c_library(ROBOT))), ROBOT, ctypes.c_double)
    rng = np.random.default_rng(5)
    for R in ALL:
        quats = [lang.rot_to_quat(R) for lang in (c, cpp)] + [np.asarray(py.rot_to_quat(R))]
        eulers = [c.rot_to_euler(R), cpp.rot_to_euler(R), py.rot_to_euler(R)]
        rpys = [c.rot_to_rpy(R), cpp.rot_to_rpy(R), py.rot_to_rpy(R)]
        axes = [c.rot_to_axis_angle(R), cpp.rot_to_axis_angle(R), py.rot_to_axis_angle(R)]
        for k in (1, 2):
            assert np.abs(quats[k] - quats[0]).max() < 1e-15
            assert eulers[k][2] == eulers[0][2]
            for got, want in zip(eulers[k][:2], eulers[0][:2]):
                assert np.abs(np.asarray(got) - want).max() < 1e-15
            assert rpys[k][2] == rpys[0][2]
            for got, want in zip(rpys[k][:2], rpys[0][:2]):
                assert np.abs(np.asarray(got) - want).max() < 1e-15
            assert np.abs(np.asarray(axes[k][0]) - axes[0][0]).max() < 1e-15
            assert abs(axes[k][1] - axes[0][1]) < 1e-15
        quat, phi, theta = rng.normal(size=4), rng.uniform(-4, 4, 3), axes[0][1]
        for convert, args in (("quat_to_rot", (quat,)), ("euler_to_rot", (phi,)), ("rpy_to_rot", (phi,)),
                              ("axis_angle_to_rot", (rng.normal(size=3), theta)),
                              ("axis_angle_to_rot", (np.zeros(3), theta))):
            want = getattr(c, convert)(*args)
            assert np.abs(getattr(cpp, convert)(*args) - want).max() < 1e-15, convert
            assert np.abs(getattr(py, convert)(*args) - want).max() < 1e-15, convert
