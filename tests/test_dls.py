"""Damped least squares (section 19.6, eq. 19.86-19.87), emitted in C, C++ and Python,
every shipped robot. Oracles: numpy's pinv and the damped formula on the NumPy DH
product's Jacobian (tests/dh_reference.py), and the bound of eq. 19.91."""

from __future__ import annotations

import ctypes
import json

import numpy as np
import pytest

from clib import CLibrary
from conftest import SHIPPED, robot_id
from dh_reference import Robot
from helpers import cpp_function_library, declarations
from test_jacobian import PythonFactors, _singular_configuration
from verify import dls_reference


@pytest.fixture(scope="module")
def cpp_library(generated, tmp_path_factory):
    robots = {generated / p.stem: declarations((generated / p.stem / f"{p.stem}.h").read_text(), p.stem)
              for p in SHIPPED}
    library = tmp_path_factory.mktemp("dls") / "shims.so"
    return CLibrary(str(cpp_function_library(robots, "double", library)))


def _call(lib, name, q, v, damping):
    fn = getattr(lib, name)
    dp = ctypes.POINTER(ctypes.c_double)
    fn.argtypes = [dp, dp, ctypes.c_double, dp]
    q, v = np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(v, dtype=float)
    out = np.full(len(q), np.nan)
    status = fn(q.ctypes.data_as(dp), v.ctypes.data_as(dp), damping, out.ctypes.data_as(dp))
    return status, out


def _solvers(path, python_module, c_library, cpp_library):
    """(name, dls(q, v, damping) -> qdot or None on failure) for the three languages."""
    robot, module = path.stem, python_module(path.stem)
    c = CLibrary(str(c_library(robot)))

    def python(q, v, damping):
        try:
            return module.dls(q, v, damping)
        except module.NonFiniteInput:
            return "nonfinite"
        except np.linalg.LinAlgError:
            return None

    def compiled(lib, name):
        def solve(q, v, damping):
            status, out = _call(lib, name, q, v, damping)
            assert status in (0, 1, -1, -2)     # 1: scaled to the speed limits; -2 C's NONFINITE
            if status == -2 or (status == -1 and np.isnan(out).all()):    # C; the C++ shim's -1
                assert not all(np.isfinite(np.atleast_1d(a)).all() for a in (q, v, damping)), "NaN for finite input"
                return "nonfinite"
            if status < 0:
                assert np.all(out == 0), "qdot is zero on failure"
                return None
            return out
        return solve
    return [("python", python), ("c", compiled(c, f"{robot}_dls")),
            ("cpp", compiled(cpp_library, f"cpp_{robot}_dls"))]


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_dls_is_the_pseudo_inverse_and_the_damped_formula(path, python_module, c_library, cpp_library):
    robot = Robot(path)
    solvers = _solvers(path, python_module, c_library, cpp_library)
    rng = np.random.default_rng(21)
    rank = min(robot.ndof, 6)
    checked = 0
    for q in robot.random_q(rng, 100):
        J = robot.jacobian(q)
        v = rng.normal(size=6)
        sigma = np.linalg.svd(J, compute_uv=False)
        for damping in (0.0, 0.05, 0.5):
            if damping == 0 and sigma[rank - 1] < 1e-2 * sigma[0]:
                continue        # near a singularity the pseudo-inverse is ill-conditioned
            want = robot.saturated(np.linalg.pinv(J) @ v if damping == 0 else dls_reference(J, v, damping))
            for name, solve in solvers:
                got = solve(q, v, damping)
                assert got is not None, (name, damping)
                assert np.abs(got - want).max() <= 1e-8 * (1 + np.abs(want).max()), (name, damping)
            checked += damping == 0
    assert checked >= 50, "most random configurations are far from singular"


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_dls_stays_bounded_at_singularities(path, generated, python_module, c_library, cpp_library):
    """|qdot| <= |v| / (2 damping) (eq. 19.91) where J loses rank: at q = 0 where it is
    singular, and at configurations bisected onto each singularity factor."""
    robot = Robot(path)
    module = python_module(path.stem)
    meta = json.loads((generated / path.stem / f"{path.stem}.json").read_text())
    rng = np.random.default_rng(22)
    singular = []
    zero = np.zeros(robot.ndof)
    sigma = np.linalg.svd(robot.jacobian(zero), compute_uv=False)
    if sigma[min(robot.ndof, 6) - 1] < 1e-9 * sigma[0]:
        singular.append(zero)
    factors = meta.get("singularities", [])
    robot.singular_joints = [f["joints"] for f in factors]
    for index in range(len(factors)):
        singular += [_singular_configuration(robot, PythonFactors(module), index, len(factors), rng)
                     for _ in range(3)]
    if robot.ndof == 6:
        assert len(singular) >= 3 * len(factors) >= 3
    solvers = _solvers(path, python_module, c_library, cpp_library)
    for q in singular:
        J = robot.jacobian(q)
        for _ in range(5):
            v = rng.normal(size=6)
            want = robot.saturated(dls_reference(J, v, 0.05))
            for name, solve in solvers:
                got = solve(q, v, 0.05)
                assert got is not None, name
                assert np.linalg.norm(got) <= np.linalg.norm(v) / (2 * 0.05) * (1 + 1e-9), name
                assert np.abs(got - want).max() <= 1e-8 * (1 + np.abs(want).max()), name


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_dls_refuses_non_finite_input(path, python_module, c_library, cpp_library):
    n = Robot(path).ndof
    good_q, good_v = np.full(n, 0.3), np.ones(6)
    for q, v, damping in ((np.full(n, np.nan), good_v, 0.1), (good_q, np.full(6, np.nan), 0.1),
                          (good_q, np.full(6, np.inf), 0.1), (good_q, good_v, np.nan)):
        for name, solve in _solvers(path, python_module, c_library, cpp_library):
            assert isinstance(solve(q, v, damping), str), name    # C NONFINITE, qdot NaN; Python NonFiniteInput
