#!/usr/bin/env python3
"""MISRA C:2012 findings of the emitted C, run on purpose: cppcheck's MISRA addon
(Debian: apt-get install cppcheck) over every shipped robot's .c in double and in
float (KINEGEN_USE_FLOAT), hits per rule summed over the robots, and the robots
with the most. docs/misra.md quotes a run and says which rules are deviations.

    python bench/misra.py [--out generated]
"""

from __future__ import annotations

import argparse
import collections
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
HIT = re.compile(r"\[misra-c2012-(\d+)\.(\d+)\]")


def findings(source: pathlib.Path, defines) -> collections.Counter:
    """cppcheck on a copy of the robot's .c and .h: its addon writes .dump and
    .ctu-info files beside the source, which must not land in generated/."""
    with tempfile.TemporaryDirectory(prefix="kinegen-misra-") as tmp:
        for file in (source, source.with_suffix(".h")):
            shutil.copy(file, tmp)
        run = subprocess.run(["cppcheck", "--addon=misra", "--std=c99", "--quiet",
                              *[f"-D{d}" for d in defines], source.name], cwd=tmp,
                             capture_output=True, text=True)
    return collections.Counter(f"{a}.{b}" for a, b in HIT.findall(run.stderr))


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default=str(ROOT / "generated"))
    args = parser.parse_args()
    if not shutil.which("cppcheck"):
        sys.exit("cppcheck is not installed (Debian: apt-get install cppcheck)")
    version = subprocess.run(["cppcheck", "--version"], capture_output=True, text=True).stdout.strip()
    robots = sorted(p.stem for p in (ROOT / "robots").glob("*.yaml"))
    total, worst = collections.Counter(), {}
    for name in robots:
        source = pathlib.Path(args.out) / name / f"{name}.c"
        for defines in ((), ("KINEGEN_USE_FLOAT",)):
            counts = findings(source, defines)
            total.update(counts)
            for rule, n in counts.items():
                if n > worst.get(rule, (0, ""))[0]:
                    worst[rule] = (n, f"{name}{' (float)' if defines else ''}")
    print(f"{version}, {len(robots)} robots x (double, float)")
    print(f"{'rule':>6s} {'hits':>6s}  most in one file")
    for rule in sorted(total, key=lambda r: tuple(int(x) for x in r.split("."))):
        print(f"{rule:>6s} {total[rule]:6d}  {worst[rule][0]} ({worst[rule][1]})")


if __name__ == "__main__":
    main()
