"""The canonical formula file, `<robot>.formulas`: one entry a line, for `git diff`.

Each line is one output entry of one emitted function as SymPy prints it,
before CSE, in the textbook's symbols. The joint variables, the parameters
and the trig shorthands (c1, s23) are defined on lines of their own. Lines
come in a fixed order (joints in order, parameters, trig shorthands by
length and name, then each function of the header, its outputs and their
indices row-major), so a changed DH table or generator shows up in a diff as
exactly the entries that changed. `reader` reads it back; `formula_file` builds
what it reads without the text (`kinegen diff` of a robot file).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import sympy
from sympy.printing.str import StrPrinter

from ..emit.backend import EmitContext
from ..emit.printers import float_text
from .reader import FormulaFile


class SharedStrPrinter(StrPrinter):
    """`sympy.sstr`, each distinct subexpression printed once: the entries of a
    long chain share most of their subtrees, and sorting an Add's terms is
    most of printing it (a generic 7R: 30 s as sstr, 0.2 s here; same text)."""

    def __init__(self):
        super().__init__()
        self._memo = {}

    def _print(self, expr, **kwargs):
        if kwargs:
            return super()._print(expr, **kwargs)
        text = self._memo.get(expr)
        if text is None:
            text = self._memo[expr] = super()._print(expr)
        return text


def _indices(shape: tuple[int, ...]):
    return itertools.product(*[range(n) for n in shape]) if shape else [()]


@dataclass(frozen=True)
class Lines:
    """The formula file's content before it is text: each line's name and value."""
    banner: str
    joints: tuple[tuple[sympy.Symbol, str, str], ...]     # (variable, type, robot file's name)
    params: tuple[tuple[str, str], ...]                   # (name, "number  # exact")
    trig: tuple[tuple[str, str], ...]                     # (name, definition)
    entries: tuple[tuple[str, str], ...]                  # (label, printed)

    HEAD = 2        # comment lines before the first joint line


def lines(context: EmitContext, optimized) -> Lines:
    sstr = SharedStrPrinter().doprint
    # The formulas' variable (q1 ...), whatever the joint's name in the robot file.
    derived = context.derived
    joints = tuple((q, j.type, j.name) for q, j in zip(derived.model.q, derived.spec.joints))
    params = tuple((p.name, f"{float_text(p.number)}  # {sstr(p.value)}") for p in context.parameters)
    trig = {}
    for opt in optimized:
        for a in opt.trig:
            trig[a.symbol.name] = a.value
    shorthands = tuple((name, sstr(trig[name])) for name in sorted(trig, key=lambda n: (len(n), n)))
    entries = []
    for opt in optimized:
        routine, start = opt.routine, 0
        for argument in routine.filled:
            for index in _indices(argument.shape):
                label = "".join(f"[{i}]" for i in index)
                entries.append((f"{routine.name}.{argument.name}{label}",
                                sstr(routine.entries[start])))
                start += 1
    return Lines(context.banner, joints, params, shorthands, tuple(entries))


def text(context: EmitContext, optimized) -> str:
    return serialized(lines(context, optimized))


def serialized(content: Lines) -> str:
    out = [f"# {content.banner}",
           "# One entry a line, before common-subexpression elimination; see README."]
    out += [f"joint {q.name} {kind}  # {name}" for q, kind, name in content.joints]
    out += [f"param {name} = {value}" for name, value in content.params]
    out += [f"trig {name} = {value}" for name, value in content.trig]
    out += [f"{label} = {printed}" for label, printed in content.entries]
    return "\n".join(out) + "\n"


def formula_file(content: Lines, path: str) -> FormulaFile:
    """What `reader.read(serialized(content), path)` returns, built from the lines
    without writing and splitting the file. Each entry is still parsed from its
    printed text by the reader's parser: the generator's own trees are equal in value
    but not in form (`-(a - b)*c` where the text reads back as `(b - a)*c`), and a
    robot file must compare exactly as its .formulas file does."""
    result = FormulaFile(path=path)
    number = Lines.HEAD
    for q, kind, _ in content.joints:
        number += 1
        result.joints.append((q.name, kind))
    for table, rows in ((result.params, content.params), (result.trig, content.trig),
                        (result.entries, content.entries)):
        for name, value in rows:
            number += 1
            table[name] = (value, number)
    result.parse_all()
    return result
