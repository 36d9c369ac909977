"""How a closed-form IK's template values write the robot's constants: with the
parameters as constants, their exact values substituted (a UR's zero terms vanish);
with --params struct, expressions of the parameters read at run time (params->l1)."""

from __future__ import annotations

import math

import sympy

from ..algebra import exprtools
from .printers import float_text, numeric


class Terms:
    def __init__(self, spec, text, literal: str, reads: dict | None):
        """`text` prints an expression, `literal` wraps a number; `reads` (struct): each
        parameter symbol -> the symbol printed as its read."""
        self.values, self.text, self.literal, self.reads = spec.values, text, literal, reads

    def exact(self, expr) -> sympy.Expr:
        """expr with the parameters' values (or reads) in, expanded."""
        return sympy.expand(expr.xreplace(self.reads if self.reads is not None else self.values))

    def raw(self, expr) -> str:
        """An expression already exact, printed."""
        return self.text(numeric(expr))

    def num(self, value: float) -> str:
        return self.literal.format(float_text(value))

    def lit(self, expr) -> str:
        """A constant of the robot as an operand: a number, or (struct) the expression
        of the parameters read, in parentheses where it is not a single term."""
        if self.reads is None:
            return self.num(exprtools.number(expr, self.values))
        value = self.exact(expr)
        if value.is_Atom or isinstance(value, sympy.Function):
            return self.raw(value)
        return f"({self.raw(value)})"

    def beta(self, x, y) -> str | None:
        """atan2(x, y) of two constants of the robot, as a literal (a solver's angle
        offset, not worth an atan2 per call); None where either is read at run time."""
        ex, ey = self.exact(x), self.exact(y)
        if not (ex.is_number and ey.is_number):
            return None
        return self.num(math.atan2(exprtools.number(ex), exprtools.number(ey)))
