"""The canonical formula file, `<robot>.formulas`: one entry a line, for `git diff`.

Each line is one output entry of one emitted function as SymPy prints it,
before CSE, in the textbook's symbols. The joint variables, the parameters
and the trig shorthands (c1, s23) are defined on lines of their own. Lines
come in a fixed order (joints in order, parameters, trig shorthands by
length and name, then each function of the header, its outputs and their
indices row-major), so a changed DH table or generator shows up in a diff as
exactly the entries that changed. `generator.formula_file` reads it back.
"""

from __future__ import annotations

import itertools

from sympy.printing.str import StrPrinter

from ..emit.backend import EmitContext
from ..emit.printers import float_text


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


def text(context: EmitContext, optimized) -> str:
    sstr = SharedStrPrinter().doprint
    lines = [f"# {context.banner}",
             "# One entry a line, before common-subexpression elimination; see README."]
    # The formulas' variable (q1 ...), whatever the joint's name in the robot file.
    lines += [f"joint {q.name} {j.type}  # {j.name}"
              for q, j in zip(context.derived.model.q, context.derived.spec.joints)]
    lines += [f"param {p.name} = {float_text(p.number)}  # {sstr(p.value)}"
              for p in context.parameters]
    trig = {}
    for opt in optimized:
        for a in opt.trig:
            trig[a.symbol.name] = a.value
    lines += [f"trig {name} = {sstr(trig[name])}"
              for name in sorted(trig, key=lambda n: (len(n), n))]
    for opt in optimized:
        routine, start = opt.routine, 0
        for argument in routine.filled:
            for index in _indices(argument.shape):
                label = "".join(f"[{i}]" for i in index)
                lines.append(f"{routine.name}.{argument.name}{label} = "
                             f"{sstr(routine.entries[start])}")
                start += 1
    return "\n".join(lines) + "\n"
