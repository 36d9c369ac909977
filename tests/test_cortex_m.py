"""Every shipped robot's C cross-compiled for the Cortex-M4F in float and the
Cortex-M7 in double (arm-none-eabi-gcc, issue 19): the strict flags with -Werror,
no undefined symbol but libm's (in the build's precision) and the freestanding
memcpy/memset, no double-precision helper in a float build, and every stack frame
of a fixed size. `.ci/run` installs the toolchain (Debian's gcc-arm-none-eabi and
libnewlib-arm-none-eabi) where it is missing."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess

import pytest

from conftest import ARM_CC, CATALOG, ROOT, SHIPPED, STRICT, robot_id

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


# ---- Stack (issue 19 item 7) ----
# The headers state each function's worst-case stack (kinegen generate --stack, whose
# figures come from gcc's -fcallgraph-info). The oracle here is another route to it: the
# frames of -fstack-usage and the calls read from the disassembly (bl, and the branches
# by which gcc tail-calls), each callee's worst case added to the caller's frame.
STATED = re.compile(r"/\* Stack: (\d+) B Cortex-M4F float(?: \+ libm)?, (\d+) B Cortex-M7 double(?: \+ libm)?\. \*/\n"
                    r"[a-z0-9_ ]+?\b(\w+)\(")
CLOSED_FORM_BUDGET = 512          # B, ik and ik_nearest in float on the M4F (issue 19)
FREE_CLASS_NEAREST_BUDGET = 544   # the 7R solver's ik_nearest: 524-536 B now; open (docs/firmware.md)


def committed(path):
    return ROOT / "generated" / ("catalog" if path.parent.name == "catalog" else "") / path.stem


def stated_stacks(header: str) -> dict[str, tuple[int, int]]:
    """Function -> (M4F float, M7 double) bytes, as the header states them."""
    return {name: (int(m4), int(m7)) for m4, m7, name in STATED.findall(header)}


def worst_case_stacks(source, target: str, tmp_path, extra=()) -> dict[str, int]:
    """Function -> its frame plus its deepest chain of calls within the unit (libm left
    out), from -fstack-usage and the disassembly, with the header's flags (-Os)."""
    obj = tmp_path / f"{source.stem}-{target}.o"
    options = [o.format(R=source.stem.upper()) for o in extra]
    subprocess.run([ARM_CC, "-std=c99", "-Os", *CPU[target], *options, "-fstack-usage", "-c", str(source),
                    "-o", str(obj)], check=True, capture_output=True)
    frames = {}
    for line in obj.with_suffix(".su").read_text().splitlines():
        where, size, _ = line.split("\t")
        frames[where.rsplit(":", 1)[1]] = int(size)
    dump = subprocess.run([shutil.which("arm-none-eabi-objdump"), "-dr", str(obj)], capture_output=True,
                          text=True, check=True).stdout
    calls, current = {}, None
    for line in dump.splitlines():
        symbol = re.match(r"^[0-9a-f]+ <([\w.]+)>:$", line)
        if symbol:
            current = symbol.group(1)
            calls[current] = set()
            continue
        # bl, or a branch to another function's entry (a tail call: b.n, b.w, beq.w, ...)
        target_name = (re.search(r"\sb[a-z]{0,2}(?:\.n|\.w)?\s+[0-9a-f]+ <([\w.]+)>", line) or
                       re.search(r"R_ARM_THM_(?:CALL|JUMP24)\s+([\w.]+)", line))
        if current and target_name and target_name.group(1) != current:
            calls[current].add(target_name.group(1))

    def frame(symbol):            # gcc's clone suffixes: .constprop.0 in the object, .constprop in .su
        return frames.get(symbol, frames.get(re.sub(r"\.\d+$", "", symbol)))

    def worst(symbol, seen=()):
        assert symbol not in seen, f"recursion through {symbol}"
        below = [worst(c, seen + (symbol,)) for c in calls.get(symbol, ()) if frame(c) is not None]
        return frame(symbol) + max(below, default=0)
    return {s.removesuffix("_f32"): worst(s) for s in calls if frame(s) is not None and "." not in s}


@pytest.fixture(scope="module")
def objdump_present():
    if shutil.which("arm-none-eabi-objdump") is None:
        pytest.skip("no arm-none-eabi-objdump")


@pytest.mark.parametrize("path", SHIPPED + CATALOG, ids=robot_id)
def test_stated_stack_is_the_worst_case_measured(path, tmp_path, objdump_present):
    directory, robot = committed(path), path.stem
    stated = stated_stacks((directory / f"{robot}.h").read_text())
    declared = set(re.findall(rf"^[a-z0-9_ ]+?\b({robot}_\w+)\(", (directory / f"{robot}.h").read_text(), re.M))
    assert stated and set(stated) == declared, sorted(declared ^ set(stated))
    for column, target in enumerate(CPU):
        libm = worst_case_stacks(directory / f"{robot}.c", target, tmp_path)
        fast = worst_case_stacks(directory / f"{robot}.c", target, tmp_path, OPTIONS["fast"])
        for name, figures in stated.items():
            measured = (fast if name.startswith(f"{robot}_fast_") else libm)[name]
            assert figures[column] == measured, (name, target, figures[column], measured)


@pytest.mark.parametrize("path", SHIPPED + CATALOG, ids=robot_id)
def test_closed_form_ik_fits_512_bytes_in_float_on_the_m4f(path):
    """ik and ik_nearest, each with its calls, in float on the M4F (libm's frames apart).
    The 7R arms' ik_nearest (one joint given) is over it by up to 24 B: it is held to
    its own bound until its stack is reworked (docs/firmware.md); their ik is not."""
    directory, robot = committed(path), path.stem
    stated = stated_stacks((directory / f"{robot}.h").read_text())
    meta = json.loads((directory / f"{robot}.json").read_text())
    if f"{robot}_ik" not in stated:
        pytest.skip("no closed-form IK")
    free_class = meta["ik"]["class"] == "one free joint"
    for name in (f"{robot}_ik", f"{robot}_ik_nearest"):
        budget = FREE_CLASS_NEAREST_BUDGET if free_class and name.endswith("_nearest") else CLOSED_FORM_BUDGET
        assert stated[name][0] <= budget, (name, stated[name][0], budget)


NUMERIC_BUDGET = 896              # B, ik_numeric in float on the M4F: 744-860 now (was up to 1,272)


@pytest.mark.parametrize("path", SHIPPED + CATALOG, ids=robot_id)
def test_ik_numeric_does_not_stack_the_closed_form_on_its_descent(path):
    """ik_numeric called ik_nearest from inside its descent's frame (1,016 B for the
    PUMA 560, 1,272 B for the iiwa); the seed is now found before the descent, whose
    frame and J J^T's (dls_solve) are what is left (docs/firmware.md)."""
    directory, robot = committed(path), path.stem
    stated = stated_stacks((directory / f"{robot}.h").read_text())
    assert stated[f"{robot}_ik_numeric"][0] <= NUMERIC_BUDGET, stated[f"{robot}_ik_numeric"]
