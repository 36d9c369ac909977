"""The optional rational atan2 (<ROBOT>_FAST_ATAN2): its error against libm over the
plane and at the edges of its reductions, C99's signed zeros, NaN; and the closed-form
IK built with it, which must still reproduce every pose to 1e-10 and return the
default build's solutions (to 1e-12) with the same flags."""

from __future__ import annotations

import ctypes
import json
import math

import numpy as np
import pytest

from clib import CLibrary
from conftest import ROOT, SHIPPED
from dh_reference import Robot
from helpers import CIK, free_joint
from verify import ik_misses

ROBOT = "anthropomorphic"
# Measured (the test prints it): 2 ulp of libm's result in double, 3 in float (the
# double's rational evaluated in float); the bounds are the README's, one ulp above.
BOUND_ULP = {"double": 3.0, "float": 4.0}
WITH_IK = [p for p in SHIPPED
           if json.loads((ROOT / "generated" / p.stem / f"{p.stem}.json").read_text())["ik"]["closed_form"]]


def _points():
    rng = np.random.default_rng(3)
    angle = np.concatenate([rng.uniform(-math.pi, math.pi, 100_000),
                            np.array([k * math.pi / 8 for k in range(-8, 9)]),
                            # either side of the reductions' switches: the octant and tan(pi/8)
                            np.array([k * math.pi / 8 + d for k in range(-8, 9) for d in (-1e-12, 1e-12, -1e-6, 1e-6)])])
    radius = np.exp(rng.uniform(-30, 30, len(angle)))
    y, x = radius * np.sin(angle), radius * np.cos(angle)
    tiny = np.array([[1e-300, 1.0], [1.0, 1e-300], [-1e-300, -1.0], [5e-324, 1.0], [1.0, -5e-324],
                     [1e300, 1e-300], [-1e-300, 1e300], [3.0, 4.0], [-3.0, 4.0], [4.0, -3.0]])
    return np.concatenate([y, tiny[:, 0]]), np.concatenate([x, tiny[:, 1]])


def _fast(precision, c_library):
    upper = ROBOT.upper()
    defines = [f"{upper}_FAST_ATAN2"] + (["KINEGEN_USE_FLOAT"] if precision == "float" else [])
    lib = CLibrary(str(c_library(ROBOT, defines)))
    real = ctypes.c_float if precision == "float" else ctypes.c_double
    fn = getattr(lib, f"{ROBOT}_fast_atan2")
    fn.argtypes = [real, real]
    fn.restype = real
    return fn


@pytest.mark.parametrize("precision", ["double", "float"])
def test_fast_atan2_error(precision, c_library, capsys):
    fn = _fast(precision, c_library)
    dtype = np.float32 if precision == "float" else np.float64
    y, x = _points()
    if precision == "float":
        keep = (np.abs(y) < 1e30) & (np.abs(x) < 1e30)
        y, x = y[keep].astype(np.float32), x[keep].astype(np.float32)
    expected = np.arctan2(y.astype(dtype), x.astype(dtype))
    got = np.array([fn(float(a), float(b)) for a, b in zip(y, x)], dtype=dtype)
    ulp = np.spacing(np.abs(expected).astype(dtype))
    ulps = np.abs(got.astype(np.float64) - expected.astype(np.float64)) / ulp.astype(np.float64)
    with capsys.disabled():
        print(f"\n{precision} fast atan2: max error {ulps.max():.2f} ulp over {len(y)} points")
    assert ulps.max() <= BOUND_ULP[precision], (y[ulps.argmax()], x[ulps.argmax()])


def test_fast_atan2_zeros_infinities_and_nan(c_library):
    fn = _fast("double", c_library)
    for y, x in [(0.0, 0.0), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0), (0.0, 2.0), (-0.0, 2.0),
                 (0.0, -2.0), (-0.0, -2.0), (2.0, 0.0), (-2.0, 0.0), (math.inf, 1.0), (-math.inf, 1.0),
                 (1.0, math.inf), (1.0, -math.inf), (-1.0, -math.inf)]:
        got, expected = fn(y, x), math.atan2(y, x)
        assert got == expected and math.copysign(1, got) == math.copysign(1, expected), (y, x, got)
    assert math.isnan(fn(math.nan, 1.0)) and math.isnan(fn(1.0, math.nan))


@pytest.mark.parametrize("path", WITH_IK, ids=lambda p: p.stem)
def test_the_ik_built_with_it(path, c_library):
    """Every shipped closed-form IK compiled with <ROBOT>_FAST_ATAN2: each solution
    reaches the pose to 1e-10 and the default build's solutions and flags come back."""
    name = path.stem
    robot = Robot(path)
    meta = json.loads((ROOT / "generated" / name / f"{name}.json").read_text())
    free = free_joint(meta)
    plain = CIK(c_library(name), name, robot.ndof, free=free)
    fast = CIK(c_library(name, [f"{name.upper()}_FAST_ATAN2"]), name, robot.ndof, free=free)
    rng = np.random.default_rng(23)
    for q in robot.random_q(rng, 300):
        T = robot.fk(q)
        given = () if free is None else (q[free],)
        want, got = plain.ik(T, *given), fast.ik(T, *given)
        assert [f for _, f in got] == [f for _, f in want]
        assert all(np.abs(a - b).max() < 1e-12 for (a, _), (b, _) in zip(got, want))
        assert ik_misses(robot, [s for s, _ in got], T).max() < 1e-10
