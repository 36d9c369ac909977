"""Worst-case stack of every emitted C function on two Cortex-M targets, measured with
arm-none-eabi-gcc (`kinegen generate --stack`), stated in the header above each
declaration.

A function's stack is its own frame (-fstack-usage) plus the deepest chain of the
robot's functions it calls (-fcallgraph-info=su); libm's frames are not included
(newlib ships without stack data): "+ libm" marks a chain that calls it. The figures
are those of the C as emitted, built -Os; another compiler or other flags give others.
"""

from __future__ import annotations

import functools
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

from .errors import SpecError

COMPILER = "arm-none-eabi-gcc"
# (label in the comment, flags): the M4F in float, the M7 in double.
TARGETS = (("Cortex-M4F float", ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16",
                                 "-DKINEGEN_USE_FLOAT"]),
           ("Cortex-M7 double", ["-mcpu=cortex-m7", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv5-d16"]))
FLAGS = ["-std=c99", "-Os"]


def stack_of(callgraph: str) -> dict[str, tuple[int, bool]]:
    """Function -> (worst-case stack in bytes, whether a chain calls libm), from gcc's
    -fcallgraph-info=su output (VCG); functions outside the unit are left out."""
    frames, calls = {}, {}
    for title, label in re.findall(r'node: \{ title: "([^"]+)" label: "([^"]*)"', callgraph):
        size = re.search(r"\\n(\d+) bytes", label)
        frames[title] = int(size.group(1)) if size else None      # None: external (libm)
    for source, target in re.findall(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', callgraph):
        calls.setdefault(source, set()).add(target)

    @functools.lru_cache(maxsize=None)
    def worst(node: str) -> tuple[int, bool]:
        if frames.get(node) is None:
            return 0, True
        below = [worst(c) for c in calls.get(node, ())]
        return frames[node] + max([b[0] for b in below] or [0]), any(b[1] for b in below)
    return {n: worst(n) for n, size in frames.items() if size is not None and ":" not in n}


def compiler_version(why: str = "--stack", file: str | None = None) -> str:
    """arm-none-eabi-gcc's version, or a SpecError saying how to install it."""
    if shutil.which(COMPILER) is None:
        raise SpecError(f"{why}: {COMPILER} is not on PATH (Debian: apt-get install "
                        "gcc-arm-none-eabi libnewlib-arm-none-eabi)", file=file)
    return _dumpversion()


@functools.lru_cache(maxsize=1)
def _dumpversion() -> str:        # once a run, not once per robot and per check
    return subprocess.run([COMPILER, "-dumpversion"], capture_output=True, text=True,
                          check=True).stdout.strip()


def measure(robot: str, header: str, source: str) -> dict[str, list[tuple[int, bool]]]:
    """Exported function (as the double build names it) -> its stack on each of TARGETS;
    <robot>_fast_sincos and _fast_atan2 in the build that has them (FAST_SINCOS,
    FAST_ATAN2), every other function in the libm build."""
    upper = robot.upper()
    found: dict[str, list[tuple[int, bool]]] = {}
    with tempfile.TemporaryDirectory(prefix="kinegen-stack-") as tmp:
        work = Path(tmp)
        (work / f"{robot}.h").write_text(header, encoding="utf-8")
        (work / f"{robot}.c").write_text(source, encoding="utf-8")
        for fast in (False, True):
            options = [f"-D{upper}_FAST_SINCOS", f"-D{upper}_FAST_ATAN2"] if fast else []
            for k, (_, flags) in enumerate(TARGETS):
                obj = work / f"{robot}{k}{int(fast)}.o"
                run = subprocess.run([COMPILER, *FLAGS, *flags, *options, "-fstack-usage",
                                      "-fcallgraph-info=su", "-c", f"{robot}.c", "-o", obj.name],
                                     cwd=work, capture_output=True, text=True)
                if run.returncode != 0:
                    raise RuntimeError(f"{COMPILER} failed on the emitted {robot}.c:\n{run.stderr}")
                for name, figure in stack_of(obj.with_suffix(".ci").read_text()).items():
                    name = name.removesuffix("_f32")
                    if not fast or name.startswith(f"{robot}_fast_"):
                        found.setdefault(name, []).append(figure)
    return found


def annotate(header: str, prefix: str, stacks: dict[str, list[tuple[int, bool]]], version: str) -> str:
    """The header with a stack line above each function declaration, and a note before
    its first #if saying how the figures were measured."""
    m4, m7 = (label.split()[0] for label, _ in TARGETS)
    note = (f"/* Stack: each function's worst case in bytes, its calls included, measured with\n"
            f" * {COMPILER} {version} {' '.join(FLAGS[1:])} -fstack-usage for a {m4} in float\n"
            f" * (-mfpu=fpv4-sp-d16) and a {m7} in double (-mfpu=fpv5-d16), in the build\n"
            f" * without FAST_SINCOS and FAST_ATAN2 ({prefix}_fast_sincos and _fast_atan2: in\n"
            f" * theirs). \"+ libm\": libm's own frames come on top. Other compilers and flags\n"
            f" * give other figures. */\n\n")
    declaration = re.compile(rf"^[a-z0-9_ ]+?\b({prefix}_\w+)\(", re.M)
    out, last = [], 0
    for match in declaration.finditer(header):
        name = match.group(1)
        if len(stacks.get(name, ())) != len(TARGETS):
            raise RuntimeError(f"no stack measured for {name}")
        figures = ", ".join(f"{size} B {label}{' + libm' if libm else ''}"
                            for (label, _), (size, libm) in zip(TARGETS, stacks[name]))
        out += [header[last:match.start()], f"/* Stack: {figures}. */\n"]
        last = match.start()
    out.append(header[last:])
    text = "".join(out)
    at = text.index("#if defined(KINEGEN_USE_FLOAT)")
    return text[:at] + note + text[at:]
