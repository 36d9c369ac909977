#!/usr/bin/env python3
"""Code size and worst-case stack of every emitted C function on a Cortex-M, run on
purpose (issue 19): each shipped robot's committed C cross-compiled with
arm-none-eabi-gcc -Os for the Cortex-M4F in float and the Cortex-M7 in double. The
stack of a function is its own frame (-fstack-usage) plus the deepest chain of the
robot's functions it calls (-fcallgraph-info); libm's frames are not included (newlib
ships without stack data), which the table marks with +libm where a chain calls it.

    .venv/bin/python bench/firmware.py [--target m4f-float|m7-double] [--fast] [robot ...]

Instructions per call on QEMU, against CasADi's C: bench/instructions.py.
"""

from __future__ import annotations

import argparse
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from generator.stack import TARGETS, stack_of  # noqa: E402  (the figures the headers state)
CPU = dict(zip(("m4f-float", "m7-double"), (flags for _, flags in TARGETS)))


def sizes_of(obj: pathlib.Path, nm: str) -> dict[str, int]:
    """Function -> code size in bytes (nm --size-sort)."""
    out = subprocess.run([nm, "--size-sort", "-S", str(obj)], capture_output=True, text=True, check=True).stdout
    return {f[3]: int(f[1], 16) for f in (line.split() for line in out.splitlines()) if len(f) == 4 and f[2] in "Tt"}


def measure(robot: str, target: str, fast: bool, work: pathlib.Path) -> list[tuple[str, int, int, bool]]:
    upper = robot.upper()
    options = [f"-D{upper}_FAST_SINCOS", f"-D{upper}_FAST_ATAN2"] if fast else []
    obj = work / f"{robot}.o"
    subprocess.run(["arm-none-eabi-gcc", "-std=c99", "-Os", *CPU[target], *options, "-fstack-usage",
                    "-fcallgraph-info=su", "-c", str(ROOT / "generated" / robot / f"{robot}.c"), "-o", str(obj)],
                   check=True, cwd=work)
    stacks = stack_of(obj.with_suffix(".ci").read_text())
    sizes = sizes_of(obj, "arm-none-eabi-nm")
    return [(name, sizes.get(name, 0), *stacks[name]) for name in sorted(stacks, key=lambda n: -stacks[n][0])]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--target", choices=list(CPU), default="m4f-float")
    parser.add_argument("--fast", action="store_true", help="FAST_SINCOS and FAST_ATAN2")
    parser.add_argument("robots", nargs="*")
    args = parser.parse_args()
    if shutil.which("arm-none-eabi-gcc") is None:
        print("arm-none-eabi-gcc not found: apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi")
        return 1
    robots = args.robots or sorted(p.stem for p in (ROOT / "robots").glob("*.yaml"))
    print(f"target {args.target}, gcc -Os{' FAST_SINCOS FAST_ATAN2' if args.fast else ''}")
    with tempfile.TemporaryDirectory() as tmp:
        for robot in robots:
            rows = measure(robot, args.target, args.fast, pathlib.Path(tmp))
            total = sum(size for _, size, _, _ in rows)
            print(f"\n{robot}: {total} B of code in {len(rows)} functions\n")
            print("| function | code (B) | stack (B) |\n|---|---|---|")
            for name, size, stack, libm in rows:
                print(f"| {name.removeprefix(robot + '_')} | {size} | {stack}{' +libm' if libm else ''} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
