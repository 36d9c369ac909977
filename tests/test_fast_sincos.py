"""The optional polynomial sincos (<ROBOT>_FAST_SINCOS): accuracy measured against libm."""

from __future__ import annotations

import ctypes
import math
import subprocess

import numpy as np
import pytest

from clib import CLibrary
from conftest import CC, SHIPPED, STRICT, compile_shared, robot_id


ROBOT = "anthropomorphic"
# The accuracy the routine is documented to have (README): measured here at
# 3.1e-15 (double, worst near odd multiples of pi/4; mean 5e-16) and 8.9e-8
# (float); the test prints what it measures.
BOUND = {"double": 5e-15, "float": 2e-7}


# Where the polynomial's exact reduction ends (the .c's <ROBOT>_SINCOS_REDUCED): past it,
# and for inf and NaN, libm's sin and cos are used.
REDUCED = {"double": 1.6e6, "float": 1.2e4}


def _points(limit):
    rng = np.random.default_rng(0)
    edges = np.array([k * np.pi / 4 + d for k in range(-400, 401) for d in (-1e-12, 0.0, 1e-12)])
    return np.concatenate([rng.uniform(-7, 7, 200_000), rng.uniform(-100, 100, 200_000),
                           rng.uniform(-limit, limit, 20_000), edges, [0.0, -0.0, limit, -limit]])


@pytest.mark.parametrize("precision", ["double", "float"])
def test_fast_sincos_error(precision, c_library, capsys):
    upper = ROBOT.upper()
    defines = [f"{upper}_FAST_SINCOS"] + (["KINEGEN_USE_FLOAT"] if precision == "float" else [])
    lib = CLibrary(str(c_library(ROBOT, defines)))
    real = ctypes.c_float if precision == "float" else ctypes.c_double
    fn = getattr(lib, f"{ROBOT}_fast_sincos")
    fn.argtypes = [real, ctypes.POINTER(real), ctypes.POINTER(real)]
    s, c = real(), real()
    x = _points(REDUCED[precision])
    if precision == "float":
        x = x.astype(np.float32).astype(np.float64)
    worst = 0.0
    for value in x:
        fn(value, ctypes.byref(s), ctypes.byref(c))
        worst = max(worst, abs(s.value - np.sin(value)), abs(c.value - np.cos(value)))
    with capsys.disabled():
        print(f"\n{precision} fast sincos: max |error| {worst:.3g} over {len(x)} points")
    assert worst < BOUND[precision]


def _main(name: str, header: str) -> str:
    """A program calling the FK/Jacobian/det path of robot `name` (what its header has)."""
    calls = [f"{name}_fk(q, T);", f"{name}_jacobian(q, J);"]
    if f" {name}_jacobian_det(" in header:
        calls.append(f"out[0] = {name}_jacobian_det(q);")
    if f" {name}_singularity_factors(" in header:
        calls.append(f"{name}_singularity_factors(q, out);")
    det = ", &out[1]" if f"{name}_real *det)" in header else ""
    calls.append(f"{name}_kinematics(q, T, J{det});")
    body = "\n    ".join(calls)
    return (f'#include "{name}.h"\n#include <stdio.h>\n'
            f"int main(int argc, char **argv)\n{{\n"
            f"    {name}_real q[{name.upper()}_NDOF] = {{0}}, T[16], J[6 * {name.upper()}_NDOF], out[16];\n"
            f"    int i;\n    (void)argv;\n    (void)out;\n"
            f"    for (i = 0; i < {name.upper()}_NDOF; ++i) q[i] = ({name}_real)(argc + i);\n"
            f"    {body}\n    printf(\"%g\\n\", (double)(T[3] + J[0]));\n    return 0;\n}}\n")


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_the_fk_jacobian_det_path_links_without_libm_under_fast_sincos(path, generated, tmp_path):
    """Item 5 of issue 19: with <ROBOT>_FAST_SINCOS, fk, jacobian, jacobian_det,
    singularity_factors and kinematics call no libm function (a lone s5 of det J
    included), so they link without -lm once unused functions are dropped and the
    large-argument fallback <ROBOT>_SINCOS_LARGE is defined (here: NaN); without the
    define they need libm (the check can fail)."""
    name = path.stem
    robot_dir = generated / name
    main = tmp_path / "main.c"
    main.write_text(_main(name, (robot_dir / f"{name}.h").read_text()))
    common = [CC, *STRICT, "-O2", "-ffunction-sections", "-fdata-sections", f"-I{robot_dir}",
              str(main), str(robot_dir / f"{name}.c"), "-Wl,--gc-sections", "-o", str(tmp_path / "m")]
    for precision in ([], ["-DKINEGEN_USE_FLOAT"]):
        fast = subprocess.run([*common, f"-D{name.upper()}_FAST_SINCOS", *precision,
                               f"-D{name.upper()}_SINCOS_LARGE(x,s,c)=(*(s)=*(c)=({name}_real)NAN)"],
                              capture_output=True, text=True)
        assert fast.returncode == 0, fast.stderr
    with_libm = subprocess.run(common, capture_output=True, text=True)
    assert with_libm.returncode != 0 and "undefined reference to" in with_libm.stderr


# Past the exact reduction, and inf and NaN: where the old (long) conversion was undefined
# (NaN, |x| > 3.4e9 with a 32-bit long) or the result wrong (1e6 off by 0.03 in float).
LARGE = ["nan", "-nan", "inf", "-inf", "1.2e4", "1.20001e4", "-1.3e4", "1e5", "1e6", "1.6e6", "1.6000001e6",
         "-2e6", "3.4e9", "3.5e9", "-1e10", "1e19", "1e300", "-1e300", "1e38", "3.4e38"]
LARGE_MAIN = """#include <stdio.h>
#include <stdlib.h>
#include "{name}.h"
int main(int argc, char **argv)
{{
    int i;
    for (i = 1; i < argc; ++i) {{
        {name}_real s, c;
#if defined(KINEGEN_USE_FLOAT)
        {name}_fast_sincos(strtof(argv[i], 0), &s, &c);    /* out of range: +-HUGE_VALF */
#else
        {name}_fast_sincos(strtod(argv[i], 0), &s, &c);
#endif
        printf("%a %a %d\\n", (double)s, (double)c, (int)sizeof(long));
    }}
    return 0;
}}
"""


@pytest.mark.parametrize("arch", ["-m64", "-m32"])
@pytest.mark.parametrize("precision", ["double", "float"])
def test_fast_sincos_is_defined_for_every_input(precision, arch, generated, tmp_path):
    """Item 4 of issue 19: NaN, inf and angles past the exact reduction go to libm's sin
    and cos (bit for bit), also with a 32-bit long (-m32), under
    -fsanitize=float-cast-overflow,undefined (any undefined conversion aborts)."""
    name = ROBOT
    robot_dir = generated / name
    main = tmp_path / "main.c"
    main.write_text(LARGE_MAIN.format(name=name))
    exe = tmp_path / "large"
    float_flag = ["-DKINEGEN_USE_FLOAT"] if precision == "float" else []
    build = subprocess.run([CC, *STRICT, arch, "-O2", "-fsanitize=float-cast-overflow,undefined",
                            "-fno-sanitize-recover=all", f"-D{name.upper()}_FAST_SINCOS", *float_flag,
                            f"-I{robot_dir}", str(main), str(robot_dir / f"{name}.c"), "-lm", "-o", str(exe)],
                           capture_output=True, text=True)
    if arch == "-m32" and build.returncode and "cannot find" in build.stderr:
        pytest.skip("no 32-bit C library here (Debian: gcc-multilib; .ci/run installs it)")
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe), *LARGE], capture_output=True, text=True)
    assert run.returncode == 0 and not run.stderr, run.stderr
    width = 4 if arch == "-m32" else 8
    for text, line in zip(LARGE, run.stdout.split("\n")):
        s, c, long_size = line.split()
        assert int(long_size) == width
        x = float(text)
        if precision == "float":
            with np.errstate(over="ignore"):
                x = float(np.float32(x))    # as strtof reads it (1e300: inf)
        got = [math.nan if "nan" in v else float.fromhex(v) for v in (s, c)]
        if not math.isfinite(x):
            assert all(math.isnan(v) for v in got), (text, got)
            continue
        want = [math.sin(x), math.cos(x)]
        # the polynomial within the reduction's range, libm's beyond: bit for bit in
        # double, within 1 ulp of float (sinf, cosf)
        tol = BOUND[precision] if abs(x) <= REDUCED[precision] else (0.0 if precision == "double" else 1.2e-7)
        assert abs(got[0] - want[0]) <= tol and abs(got[1] - want[1]) <= tol, (text, got, want)


HOOKS_H = """#ifndef HOOKS_H
#define HOOKS_H
double hook_sin(double x);
double hook_cos(double x);
double hook_sqrt(double x);
double hook_atan2(double y, double x);
extern long hook_calls;
#endif
"""
HOOKS_C = """#include <math.h>
#include "hooks.h"
long hook_calls;
double hook_sin(double x) { ++hook_calls; return sin(x); }
double hook_cos(double x) { ++hook_calls; return cos(x); }
double hook_sqrt(double x) { ++hook_calls; return sqrt(x); }
double hook_atan2(double y, double x) { ++hook_calls; return atan2(y, x); }
"""


def test_a_libm_hook_replaces_libm_in_every_call(generated, tmp_path):
    """Item 5 of issue 19: -D<ROBOT>_SIN=hook_sin (and _COS, _SQRT, _ATAN2) before
    compiling routes the robot's calls through the hooks (a vendor or CMSIS-DSP
    library), fk and ik alike; the results are libm's."""
    name, upper = "ur5", "UR5"
    robot_dir = generated / name
    (tmp_path / "hooks.h").write_text(HOOKS_H)
    (tmp_path / "hooks.c").write_text(HOOKS_C)
    (tmp_path / "main.c").write_text(f"""#include <stdio.h>
#include "{name}.h"
#include "hooks.h"
int main(void)
{{
    double q[6] = {{0.1, -0.4, 0.7, 0.2, 0.9, -0.3}}, T[16], sols[48];
    int flags[8], n;
    long after_fk;
    {name}_fk(q, T);
    after_fk = hook_calls;
    n = {name}_ik(T, sols, flags);
    printf("%ld %ld %d %.17g\\n", after_fk, hook_calls, n, T[3]);
    return 0;
}}
""")
    hooks = [f"-D{upper}_{f.upper()}=hook_{f}" for f in ("sin", "cos", "sqrt", "atan2")]
    exe = tmp_path / "m"
    build = subprocess.run([CC, *STRICT, *hooks, "-include", str(tmp_path / "hooks.h"),
                            f"-I{robot_dir}", f"-I{tmp_path}", str(tmp_path / "main.c"),
                            str(tmp_path / "hooks.c"), str(robot_dir / f"{name}.c"), "-lm",
                            "-o", str(exe)], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    after_fk, total, count, x = subprocess.run([str(exe)], capture_output=True, text=True,
                                               check=True).stdout.split()
    assert int(after_fk) >= 6 and int(total) > int(after_fk) and int(count) >= 1
    lib = CLibrary(str(compile_shared([robot_dir / f"{name}.c"], tmp_path / "plain.so")))
    q = (ctypes.c_double * 6)(0.1, -0.4, 0.7, 0.2, 0.9, -0.3)
    T = (ctypes.c_double * 16)()
    lib.ur5_fk(q, T)
    assert float(x) == T[3] and math.isfinite(float(x))
