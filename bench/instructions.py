#!/usr/bin/env python3
"""Instructions executed per call on QEMU's Cortex-M4F (mps2-an386), float, gcc -Os:
kinegen's fk, jacobian, kinematics and ik against the C CasADi generates for the same
DH table (tests/casadi_reference.py: fk, and fk with J for kinematics), in one run.
Run on purpose (issue 19); needs arm-none-eabi-gcc, qemu-system-arm and casadi.

    .venv/bin/python bench/instructions.py [--fast] [robot ...]     (default: puma560 ur5 panda)

QEMU runs one instruction per translation block (-singlestep) and logs each
(-d exec,nochain); a call's count is the lines between two calls of a marker
function, less the same for an empty region: the call's own instructions, its
callees' and libm's. Exact and repeatable: no timer is read.

CasADi's C is made float as a careful user would: casadi_real float, libm's float
functions (sinf, cosf, sqrtf), its constants single precision
(-fsingle-precision-constant), so that it does no double arithmetic.
"""

from __future__ import annotations

import argparse
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
FLAGS = ["-std=c99", "-Os", "-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"]
QEMU_DIR = ROOT / "tests" / "qemu"
DRAWN, DRAW_SEED = 16, 19       # joint vectors drawn uniformly within the limits, and their seed


def casadi_source(path: pathlib.Path, prefix: str, work: pathlib.Path) -> tuple[pathlib.Path, dict]:
    """CasADi's C for fk and fk_jac in float, and each function's work sizes."""
    import casadi
    import casadi_reference
    fk, fk_jac = casadi_reference.functions(path, prefix)
    generator = casadi.CodeGenerator(f"{prefix}gen.c", {"casadi_real": "float", "casadi_int": "int"})
    generator.add(fk)
    generator.add(fk_jac)
    generator.generate(str(work) + "/")
    source = work / f"{prefix}gen.c"
    text = re.sub(r"\b(sin|cos|sqrt|fabs|atan2)\(", r"\1f(", source.read_text())
    source.write_text(text)
    return source, {f.name(): (f.sz_iw() + 1, f.sz_w() + 16) for f in (fk, fk_jac)}


def driver(robot: str, qs, cas: str, sizes: dict, has_ik: bool, free, has_det: bool) -> str:
    """main(): for each joint vector, an empty mark() pair, then each measured call
    followed by a mark()."""
    n = len(qs[0])
    rows = ",\n    ".join("{ " + ", ".join(f"{float(x)!r}f" for x in q) + " }" for q in qs)
    iw = max(s[0] for s in sizes.values())
    w = max(s[1] for s in sizes.values())
    given = "q[%d], " % free if free is not None else ""
    lines = [f'#include "{robot}.h"',
             "int %sfk(const float** arg, float** res, int* iw, float* w, int mem);" % cas,
             "int %sfk_jac(const float** arg, float** res, int* iw, float* w, int mem);" % cas,
             "__attribute__((noinline)) void mark(void) { __asm__ volatile(\"\"); }",
             f"static const float qs[{len(qs)}][{n}] = {{\n    {rows}\n}};",
             f"static float T[16], pose[16], J[{6 * n}], det, sols[{8 * n}], w[{w}];", f"static int iw[{iw}], flags[8];",
             "int main(void)", "{",
             "    const float *arg[1];", "    float *res[2];", "    int v;",
             "    res[0] = T; res[1] = J;",
             f"    for (v = 0; v < {len(qs)}; ++v) {{",
             "        const float *q = qs[v];",
             "        arg[0] = q;",
             f"        {robot}_fk(q, pose);       /* ik's pose (CasADi's T is column-major) */",
             "        mark(); mark();",
             f"        {robot}_fk(q, T); mark();",
             f"        {robot}_jacobian(q, J); mark();",
             f"        {robot}_kinematics(q, T, J{', &det' if has_det else ''}); mark();",
             f"        (void){cas}fk(arg, res, iw, w, 0); mark();",
             f"        (void){cas}fk_jac(arg, res, iw, w, 0); mark();"]
    if has_ik:
        lines.append(f"        (void){robot}_ik(pose, {given}sols, flags); mark();")
    lines += ["    }", "    (void)det;", "    return 0;", "}"]
    return "\n".join(lines) + "\n"


def counts(path: pathlib.Path, fast: bool, work: pathlib.Path) -> tuple[dict, dict]:
    """The counts for the fixed vector, and their means over the drawn ones."""
    import json
    from dh_reference import Robot
    robot = path.stem
    gen = ROOT / "generated" / robot
    meta = json.loads((gen / f"{robot}.json").read_text())
    header = (gen / f"{robot}.h").read_text()
    has_ik = re.search(rf"\b{robot}_ik\(", header) is not None
    free = meta["ik"].get("free_joint")
    cas = f"cas_{robot}_"
    source, sizes = casadi_source(path, cas, work)
    has_det = re.search(rf"\b{robot}_kinematics\([^)]*\*det\)", header) is not None
    n = meta["ndof"]
    rng = np.random.default_rng(DRAW_SEED)
    qs = [[0.3 - 0.17 * j for j in range(n)], *Robot(path).random_q(rng, DRAWN)]
    (work / "main.c").write_text(driver(robot, qs, cas, sizes, has_ik, free - 1 if free else None, has_det))
    options = [f"-D{robot.upper()}_FAST_SINCOS", f"-D{robot.upper()}_FAST_ATAN2"] if fast else []
    elf = work / f"{robot}.elf"
    objects = []
    for src, extra in ((QEMU_DIR / "start.c", []), (work / "main.c", ["-DKINEGEN_USE_FLOAT", f"-I{gen}", *options]),
                       (gen / f"{robot}.c", ["-DKINEGEN_USE_FLOAT", *options]),
                       (source, ["-fsingle-precision-constant", "-w"])):
        obj = work / f"{src.stem}.o"
        subprocess.run(["arm-none-eabi-gcc", *FLAGS, *extra, "-c", str(src), "-o", str(obj)], check=True)
        objects.append(str(obj))
    subprocess.run(["arm-none-eabi-gcc", *FLAGS, "-nostartfiles", "-T", str(QEMU_DIR / "board.ld"),
                    "--specs=nosys.specs", *objects, "-lm", "-o", str(elf)], check=True)
    symbols = subprocess.run(["arm-none-eabi-nm", str(elf)], capture_output=True, text=True, check=True).stdout
    mark = int(re.search(r"^([0-9a-f]+) T mark$", symbols, re.M).group(1), 16)
    trace = work / "trace.txt"
    subprocess.run(["qemu-system-arm", "-M", "mps2-an386", "-singlestep", "-d", "exec,nochain", "-D", str(trace),
                    "-display", "none", "-monitor", "none", "-serial", "none",
                    "-semihosting-config", "enable=on,target=native", "-kernel", str(elf)],
                   check=True, capture_output=True, timeout=600)
    hits, count = [], 0
    for line in trace.open():
        match = re.match(r"Trace \d+: \S+ \[[0-9a-f]+/([0-9a-f]+)/", line)
        if not match:
            continue
        count += 1
        if int(match.group(1), 16) == mark & ~1:
            hits.append(count)
    names = ["fk", "jacobian", "kinematics", "casadi fk", "casadi fk+J"] + (["ik"] if has_ik else [])
    block = 2 + len(names)                        # a vector's marks: the empty pair, then one per call
    assert len(hits) == block * len(qs), (len(hits), block, len(qs))
    per_vector = []
    for v in range(len(qs)):
        marks = hits[v * block:(v + 1) * block]
        gaps = [b - a for a, b in zip(marks, marks[1:])]
        per_vector.append({name: g - gaps[0] for name, g in zip(names, gaps[1:])})
    drawn = per_vector[1:]
    return per_vector[0], {name: sum(c[name] for c in drawn) / len(drawn) for name in names}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fast", action="store_true", help="kinegen with FAST_SINCOS and FAST_ATAN2")
    parser.add_argument("robots", nargs="*", default=["puma560", "ur5", "panda"])
    args = parser.parse_args()
    for tool in ("arm-none-eabi-gcc", "qemu-system-arm"):
        if shutil.which(tool) is None:
            print(f"{tool} not found: apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm")
            return 1
    print(f"instructions per call, QEMU mps2-an386 (Cortex-M4F), float, gcc -Os"
          f"{', kinegen with FAST_SINCOS and FAST_ATAN2' if args.fast else ''}\n")
    print("| robot, q | fk | CasADi fk | ratio | kinematics (T, J, det J where square) | CasADi fk+J | ratio | jacobian | ik |")
    print("|---|---|---|---|---|---|---|---|---|")
    for robot in args.robots:
        with tempfile.TemporaryDirectory() as tmp:
            rows = counts(ROOT / "robots" / f"{robot}.yaml", args.fast, pathlib.Path(tmp))
        for label, c in zip(("q_j = 0.3 - 0.17 j", f"mean of {DRAWN} drawn"), rows):
            print(f"| {robot}, {label} | {c['fk']:,.0f} | {c['casadi fk']:,.0f} | {c['fk'] / c['casadi fk']:.0%} | "
                  f"{c['kinematics']:,.0f} | {c['casadi fk+J']:,.0f} | {c['kinematics'] / c['casadi fk+J']:.0%} | "
                  f"{c['jacobian']:,.0f} | {c.get('ik', 0):,.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
