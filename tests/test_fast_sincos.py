"""The optional polynomial sincos (<ROBOT>_FAST_SINCOS): accuracy measured against libm."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest


ROBOT = "anthropomorphic"
# The accuracy the routine is documented to have (README): measured here at
# 3.1e-15 (double, worst near odd multiples of pi/4; mean 5e-16) and 8.9e-8
# (float); the test prints what it measures.
BOUND = {"double": 5e-15, "float": 2e-7}


def _points():
    rng = np.random.default_rng(0)
    edges = np.array([k * np.pi / 4 + d for k in range(-400, 401) for d in (-1e-12, 0.0, 1e-12)])
    return np.concatenate([rng.uniform(-7, 7, 200_000), rng.uniform(-100, 100, 200_000),
                           rng.uniform(-1e5, 1e5, 20_000), edges, [0.0, -0.0]])


@pytest.mark.parametrize("precision", ["double", "float"])
def test_fast_sincos_error(precision, c_library, capsys):
    upper = ROBOT.upper()
    defines = [f"{upper}_FAST_SINCOS"] + (["KINEGEN_USE_FLOAT"] if precision == "float" else [])
    lib = ctypes.CDLL(str(c_library(ROBOT, defines)))
    real = ctypes.c_float if precision == "float" else ctypes.c_double
    fn = getattr(lib, f"{ROBOT}_fast_sincos")
    fn.argtypes = [real, ctypes.POINTER(real), ctypes.POINTER(real)]
    s, c = real(), real()
    x = _points()
    if precision == "float":
        x = x[np.abs(x) <= 1e3].astype(np.float32).astype(np.float64)
    worst = 0.0
    for value in x:
        fn(value, ctypes.byref(s), ctypes.byref(c))
        worst = max(worst, abs(s.value - np.sin(value)), abs(c.value - np.cos(value)))
    with capsys.disabled():
        print(f"\n{precision} fast sincos: max |error| {worst:.3g} over {len(x)} points")
    assert worst < BOUND[precision]
