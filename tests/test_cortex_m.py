"""Every shipped robot's C cross-compiled for the Cortex-M4F in float and the
Cortex-M7 in double (arm-none-eabi-gcc, issue 19): the strict flags with -Werror,
no undefined symbol but libm's (in the build's precision) and the freestanding
memcpy/memset, no double-precision helper in a float build, and every stack frame
of a fixed size. `.ci/run` installs the toolchain (Debian's gcc-arm-none-eabi and
libnewlib-arm-none-eabi) where it is missing."""

from __future__ import annotations

import os
import re
import shutil
import subprocess

import pytest

from conftest import SHIPPED, STRICT, robot_id

ARM_CC = shutil.which("arm-none-eabi-gcc")
ARM_NM = shutil.which("arm-none-eabi-nm")
CPU = {"m4f-float": ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16", "-DKINEGEN_USE_FLOAT"],
       "m7-double": ["-mcpu=cortex-m7", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv5-d16"]}
OPTIONS = {"libm": [], "fast": ["-D{R}_FAST_SINCOS", "-D{R}_FAST_ATAN2"]}
LIBM = {"sin", "cos", "tan", "sqrt", "atan2", "asin", "acos", "atan", "pow", "fabs", "copysign", "floor", "ceil"}
FREESTANDING = {"memcpy", "memset", "memmove"}      # GCC may call these in any C, freestanding too

if ARM_CC is None or ARM_NM is None:     # .ci/run installs it and sets KINEGEN_REQUIRE_CROSS
    if os.environ.get("KINEGEN_REQUIRE_CROSS"):
        raise RuntimeError("arm-none-eabi-gcc is required (KINEGEN_REQUIRE_CROSS) but not found")
    pytestmark = pytest.mark.skip(reason="no arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi "
                                         "libnewlib-arm-none-eabi)")


def cross_compile(source, target: str, out, extra=()) -> subprocess.CompletedProcess:
    robot = source.stem
    options = [o.format(R=robot.upper()) for o in extra]
    return subprocess.run([ARM_CC, *STRICT, "-Os", *CPU[target], *options, "-c", str(source), "-o", str(out)],
                          capture_output=True, text=True)


@pytest.mark.parametrize("option", list(OPTIONS))
@pytest.mark.parametrize("target", list(CPU))
@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_cross_compiles_clean_and_needs_only_libm(path, target, option, generated, tmp_path):
    robot = path.stem
    obj = tmp_path / f"{robot}.o"
    result = cross_compile(generated / robot / f"{robot}.c", target, obj, ["-fstack-usage", *OPTIONS[option]])
    assert result.returncode == 0, result.stderr
    undefined = set(subprocess.run([ARM_NM, "-u", str(obj)], capture_output=True, text=True,
                                   check=True).stdout.split()) - {"U"}
    single = target.startswith("m4f")
    allowed = {f + "f" for f in LIBM} if single else set(LIBM)
    assert undefined <= allowed | FREESTANDING, sorted(undefined - allowed - FREESTANDING)
    if single:
        assert not any(re.match(r"__aeabi_(d|f2d|l2d|ul2d|i2d|ui2d)", s) for s in undefined), undefined
    frames = (tmp_path / f"{robot}.su").read_text().splitlines()
    assert frames and all(line.endswith("\tstatic") for line in frames), \
        [line for line in frames if not line.endswith("\tstatic")]


def test_float_code_has_no_double_arithmetic(generated, tmp_path):
    """The M4F's FPU is single precision: a double operation would be a libgcc call
    (__aeabi_d*) or a promotion (__aeabi_f2d); the disassembly has neither, nor any
    double-precision FPU instruction (vmov.f64, vadd.f64, ...)."""
    objdump = shutil.which("arm-none-eabi-objdump")
    if objdump is None:
        pytest.skip("no arm-none-eabi-objdump")
    for path in SHIPPED:
        robot = path.stem
        obj = tmp_path / f"{robot}.o"
        assert cross_compile(generated / robot / f"{robot}.c", "m4f-float", obj).returncode == 0
        text = subprocess.run([objdump, "-d", str(obj)], capture_output=True, text=True, check=True).stdout
        assert not re.search(r"\.f64\b|__aeabi_d|__aeabi_f2d", text), robot
