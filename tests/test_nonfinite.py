"""The non-finite policy (docs/nonfinite.md, issue 19 item 2) for every emitted
function: C (double, float, FAST_SINCOS and FAST_ATAN2), Python and C++, every
robot; the drawn robots run the same checks (test_property_robots, test_property_ik).
The checks are in tests/nonfinite.py; the named regressions below are the bugs the
first run found."""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest

from clib import CLibrary
import nonfinite
from conftest import ALL_ROBOTS, _locked, compile_shared, shared_dir
from dh_reference import Robot
from helpers import compile_cpp

VARIANTS = {"double": (), "float": ("KINEGEN_USE_FLOAT",), "fast": ("{R}_FAST_SINCOS", "{R}_FAST_ATAN2")}
# One C++ library for a robot of each kind: spherical wrist, UR class, a 7R with a
# free joint, a prismatic joint, n < 6 (Gram J^T J), and the generic files.
CPP_ROBOTS = ["puma560", "ur5", "panda", "stanford", "scara", "planar3r", "generic"]


def _header(generated, name: str) -> str:
    return (generated / name / f"{name}.h").read_text()


@pytest.mark.parametrize("variant", list(VARIANTS))
@pytest.mark.parametrize("path", ALL_ROBOTS, ids=lambda p: p.stem)
def test_c_functions_follow_the_nonfinite_policy(path, variant, generated, c_library):
    name = path.stem
    defines = [d.format(R=name.upper()) for d in VARIANTS[variant]]
    real = np.float32 if variant == "float" else np.float64
    calls = nonfinite.check_library(c_library(name, defines), _header(generated, name), name, Robot(path), real)
    assert calls > 500


@pytest.mark.parametrize("path", ALL_ROBOTS, ids=lambda p: p.stem)
def test_python_functions_follow_the_nonfinite_policy(path, generated, python_module):
    name = path.stem
    calls = nonfinite.check_python(python_module(name), _header(generated, name), name, Robot(path))
    assert calls > 500


@pytest.fixture(scope="session")
def cpp_shims(generated, tmp_path_factory):
    """The C++ headers of CPP_ROBOTS behind C-signature shims, one library per run."""
    work = shared_dir(tmp_path_factory) / "nonfinite_cpp"
    library = work / "shims.so"
    with _locked(shared_dir(tmp_path_factory) / "nonfinite_cpp.lock"):
        if not library.exists():
            work.mkdir(parents=True, exist_ok=True)
            text = nonfinite.cpp_shims({r: (_header(generated, r), _robot(r).ndof) for r in CPP_ROBOTS})
            compile_cpp(work / "shims.cpp", text, [generated / r for r in CPP_ROBOTS], work / "tmp.so").rename(library)
    return library


def _robot(name: str) -> Robot:
    return Robot(next(p for p in ALL_ROBOTS if p.stem == name))


@pytest.mark.parametrize("name", CPP_ROBOTS)
def test_cpp_functions_follow_the_nonfinite_policy(name, generated, cpp_shims):
    header = nonfinite.cpp_header_text(_header(generated, name), name)
    calls = nonfinite.check_library(cpp_shims, header, f"cpp_{name}", _robot(name), np.float64)
    assert calls > 500


def test_the_checker_fails_a_clamp_that_hides_nan(tmp_path):
    """The oracle itself: a hand-written library with the old manipulability clamp
    (det > 0 ? sqrt(det) : 0) and an ik that reports success for a NaN pose fail."""
    source = tmp_path / "bad.c"
    source.write_text(
        "#include <math.h>\n"
        "double bad_manipulability(const double q[2]) { const double d = sin(q[0]) * cos(q[1]);"
        " return d > 0 ? sqrt(d) : 0; }\n"
        "int bad_ik(const double T[16], double q[4], int flags[2]) { q[0] = q[1] = q[2] = q[3] = T[3];"
        " flags[0] = flags[1] = 0; return 2; }\n")
    library = compile_shared([source], tmp_path / "bad.so", flags=["-std=c99"])
    header = ("typedef double bad_real;\n#define BAD_NONFINITE (-2)\n"
              "bad_real bad_manipulability(const bad_real q[2]);\n"
              "int bad_ik(const bad_real T[16], bad_real q[4], int flags[2]);\n")

    class Tiny:
        ndof = 2

        @staticmethod
        def random_q(rng, count):
            return rng.uniform(0.2, 1.2, (count, 2))

        @staticmethod
        def fk(q):
            return np.eye(4)

    with pytest.raises(AssertionError, match="bad_manipulability.*finite but depends"):
        nonfinite.check_library(library, header, "bad", Tiny, np.float64, names={"manipulability"})
    with pytest.raises(AssertionError, match="bad_ik.*returned 2, not -2"):
        nonfinite.check_library(library, header, "bad", Tiny, np.float64, names={"ik"})


# ---- Named regressions: what the first run of the checks found (issue 19 item 2). ----

def _lib(c_library, name, defines=()):
    return CLibrary(str(c_library(name, list(defines))))


def _ptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def test_regression_ik_of_a_nan_pose_is_not_eight_solutions(c_library):
    lib = _lib(c_library, "puma560")
    T = np.eye(4).ravel().copy()
    T[3] = math.nan
    q, flags = np.zeros(48), np.zeros(8, dtype=np.intc)
    n = lib.puma560_ik(_ptr(T), _ptr(q), flags.ctypes.data_as(ctypes.POINTER(ctypes.c_int)))
    assert n == -2 and np.isnan(q).all()
    q6 = np.zeros(6)
    assert lib.puma560_ik_nearest(_ptr(T), _ptr(np.zeros(6)), _ptr(q6)) == -2 and np.isnan(q6).all()


def test_regression_rot_to_euler_of_nan_is_not_success(c_library):
    lib = _lib(c_library, "puma560")
    R = np.eye(3).ravel().copy()
    R[4] = math.nan
    phi, alt = np.zeros(3), np.zeros(3)
    assert lib.puma560_rot_to_euler(_ptr(R), _ptr(phi), _ptr(alt)) == -2
    assert np.isnan(phi).all() and np.isnan(alt).all()


def test_regression_manipulability_of_nan_is_nan_not_zero(c_library, python_module):
    lib = _lib(c_library, "panda")
    lib.panda_manipulability.restype = ctypes.c_double
    q = np.array([0.1, math.nan, 0.3, -1.5, 0.2, 1.4, 0.0])
    assert math.isnan(lib.panda_manipulability(_ptr(q)))
    assert math.isnan(python_module("panda").manipulability(q))


def test_regression_sigma_min_does_not_drop_a_nan_row(c_library):
    """A NaN q[3] made some of the Gram matrix's rows NaN; the minimum over its
    diagonal skipped them (comparisons with NaN are false) and returned a number."""
    lib = _lib(c_library, "puma560")
    lib.puma560_sigma_min.restype = ctypes.c_double
    q = np.array([0.1, -0.5, 0.3, math.nan, 0.2, 0.4])
    assert math.isnan(lib.puma560_sigma_min(_ptr(q)))


def test_regression_axis_angle_to_rot_of_a_nan_axis_is_not_the_identity(c_library):
    lib = _lib(c_library, "puma560")
    R = np.zeros(9)
    lib.puma560_axis_angle_to_rot.argtypes = [ctypes.POINTER(ctypes.c_double), ctypes.c_double,
                                              ctypes.POINTER(ctypes.c_double)]
    assert lib.puma560_axis_angle_to_rot(_ptr(np.array([math.nan, 0.0, 1.0])), 0.5, _ptr(R)) == -2
    assert np.isnan(R).all()
    quat = np.array([math.inf, 0.1, 0.2, 0.3])      # |quat| = inf made R the identity
    assert lib.puma560_quat_to_rot(_ptr(quat), _ptr(R)) == -2 and np.isnan(R).all()


def test_regression_one_nan_sample_does_not_poison_the_sigma_estimate(c_library):
    lib = _lib(c_library, "puma560")
    lib.puma560_sigma_min_estimate.restype = ctypes.c_double
    lib.puma560_sigma_min_estimate.argtypes = [ctypes.POINTER(ctypes.c_double), ctypes.c_double, ctypes.c_void_p]
    seen, clean = (ctypes.create_string_buffer(nonfinite.STATE_BYTES) for _ in range(2))
    lib.puma560_sigma_state_init(seen)
    lib.puma560_sigma_state_init(clean)
    q = np.array([0.1, -0.5, 0.3, 0.2, 0.6, 0.4])
    lib.puma560_sigma_min_estimate(_ptr(q), 0.01, seen)
    lib.puma560_sigma_min_estimate(_ptr(q), 0.01, clean)
    assert math.isnan(lib.puma560_sigma_min_estimate(_ptr(np.full(6, math.nan)), 0.01, seen))
    after = [lib.puma560_sigma_min_estimate(_ptr(q), 0.01, seen) for _ in range(30)]
    without = [lib.puma560_sigma_min_estimate(_ptr(q), 0.01, clean) for _ in range(30)]
    assert after == without and all(x > 0 for x in after)


def test_regression_wrist_weight_of_an_infinite_eps_is_nan(c_library):
    lib = _lib(c_library, "puma560")
    fn = lib.puma560_wrist_weight
    fn.restype = ctypes.c_double
    fn.argtypes = [ctypes.POINTER(ctypes.c_double)] + [ctypes.c_double] * 3 + [ctypes.POINTER(ctypes.c_double)]
    W = np.zeros(36)
    assert math.isnan(fn(_ptr(np.array([0.1, -0.5, 0.3, 0.2, 0.6, 0.4])), 0.01, math.inf, 0.1, _ptr(W)))
    assert np.isnan(W).all()
