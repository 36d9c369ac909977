"""Value expressions from robot files (`pi/2`, `-d4`, `l3 + 0.05`).

A small recursive-descent parser of our own: numbers, declared names, `pi`,
`+ - * /`, unary signs, parentheses and a few functions. It builds SymPy
objects directly, so text from a file never reaches `eval`, `sympify` or
`parse_expr`; anything outside the grammar is an error.
"""

from __future__ import annotations

import difflib
import re
from fractions import Fraction
from typing import Mapping

import sympy

MAX_LENGTH = 200
MAX_DEPTH = 24
MAX_EXPONENT = 300
MAX_POWER = 16
MAX_DIGITS = 100        # in one literal (a double has 17)
MAX_SHOWN = 80          # characters of an expression echoed in a message

FUNCTIONS = {
    "sqrt": (sympy.sqrt, 1),
    "sin": (sympy.sin, 1),
    "cos": (sympy.cos, 1),
    "tan": (sympy.tan, 1),
    "asin": (sympy.asin, 1),
    "acos": (sympy.acos, 1),
    "atan": (sympy.atan, 1),
    "atan2": (sympy.atan2, 2),
}
CONSTANTS = {"pi": sympy.pi}

_TOKEN = re.compile(r"""
    (?P<space>[ \t]+)
  | (?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>\*\*|[-+*/(),])
""", re.VERBOSE)


class ExprError(ValueError):
    """An expression outside the grammar; the caller adds the location."""


def _tokens(text: str) -> list[tuple[str, str]]:
    out, pos = [], 0
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if match is None:
            raise ExprError(f"unexpected character {text[pos]!r} at column {pos + 1} "
                            f"in expression {shown(text)}")
        kind = match.lastgroup
        if kind != "space":
            out.append((kind, match.group()))
        pos = match.end()
    return out


def shown(text: str) -> str:
    """`text` quoted for a message, cut to a readable length."""
    if len(text) <= MAX_SHOWN:
        return repr(text)
    return f"{text[:MAX_SHOWN - 20]!r}... ({len(text)} characters)"


def _number(token: str) -> sympy.Expr:
    if len(token) > MAX_DIGITS:
        raise ExprError(f"number {token[:20]}... has more than {MAX_DIGITS} digits")
    mantissa, _, exponent = token.lower().partition("e")
    if len(mantissa) > 1 and mantissa[0] == "0" and mantissa[1].isdigit():
        raise ExprError(f"number {token!r} has a leading zero (YAML 1.1 would read it as octal)")
    if exponent and abs(int(exponent)) > MAX_EXPONENT:
        raise ExprError(f"exponent of {token!r} is out of range")
    value = Fraction(mantissa) * Fraction(10) ** int(exponent or 0)
    return sympy.Rational(value.numerator, value.denominator)


NOT_FINITE = (sympy.zoo, sympy.nan, sympy.oo, -sympy.oo, sympy.I)


def _finite(value: sympy.Expr, text: str) -> sympy.Expr:
    """tan(pi/2), sqrt(-1), atan2(0, 0): a constant that is not a finite real number."""
    if not value.free_symbols and (value.has(*NOT_FINITE) or value.is_extended_real is False):
        raise ExprError(f"{value} is not a finite real number in expression {shown(text)}")
    return value


class _Parser:
    def __init__(self, text: str, names: Mapping[str, sympy.Expr], max_depth: int,
                 powers: bool, unknown_hint: str):
        self.text = text
        self.shown = shown(text)
        self.names = names
        self.toks = _tokens(text)
        self.pos = 0
        self.depth = 0
        self.max_depth = max_depth
        self.powers = powers
        self.unknown_hint = unknown_hint

    def peek(self) -> tuple[str, str] | None:
        return self.toks[self.pos] if self.pos < len(self.toks) else None

    def take(self, value: str | None = None) -> tuple[str, str]:
        tok = self.peek()
        if tok is None or (value is not None and tok[1] != value):
            want = repr(value) if value else "a value"
            got = repr(tok[1]) if tok else "end of expression"
            raise ExprError(f"expected {want}, found {got} in expression {self.shown}")
        self.pos += 1
        return tok

    def expr(self) -> sympy.Expr:
        self.depth += 1
        if self.depth > self.max_depth:
            raise ExprError(f"expression {self.shown} is nested too deeply")
        # Terms summed once at the end: adding them one at a time is quadratic.
        terms = [self.term()]
        while (tok := self.peek()) and tok[1] in "+-":
            self.pos += 1
            rhs = self.term()
            terms.append(rhs if tok[1] == "+" else -rhs)
        self.depth -= 1
        return sympy.Add(*terms)

    def term(self) -> sympy.Expr:
        factors = [self.unary()]
        while (tok := self.peek()) and tok[1] in "*/":
            self.pos += 1
            rhs = self.unary()
            if tok[1] == "*":
                factors.append(rhs)
            else:
                if rhs.is_zero:
                    raise ExprError(f"division by zero in expression {self.shown}")
                factors.append(1 / rhs)
        return sympy.Mul(*factors)

    def unary(self) -> sympy.Expr:
        tok = self.peek()
        if tok and tok[1] in "+-":
            self.pos += 1
            self.depth += 1
            if self.depth > self.max_depth:
                raise ExprError(f"expression {self.shown} is nested too deeply")
            value = self.unary()
            self.depth -= 1
            return -value if tok[1] == "-" else value
        value = self.atom()
        if self.peek() and self.peek()[1] == "**":
            value = self.power(value)
        return value

    def power(self, base: sympy.Expr) -> sympy.Expr:
        """`x**k`, a small positive integer k: only in formula files (SymPy's printing)."""
        if not self.powers:
            raise ExprError(f"'**' is not allowed in expression {self.shown}")
        self.pos += 1
        kind, value = self.take()
        if kind != "number" or not value.isdigit() or not 1 <= int(value) <= MAX_POWER:
            raise ExprError(f"exponent {value!r} is not an integer 1..{MAX_POWER} "
                            f"in expression {self.shown}")
        nested = max((abs(int(p.exp)) for p in base.atoms(sympy.Pow) if p.exp.is_Integer),
                     default=1)
        if nested * int(value) > MAX_POWER:
            raise ExprError(f"power of a power above degree {MAX_POWER} "
                            f"in expression {self.shown}")
        return base ** int(value)

    def atom(self) -> sympy.Expr:
        kind, value = self.take()
        if kind == "number":
            return _number(value)
        if kind == "name":
            if value in FUNCTIONS:
                func, arity = FUNCTIONS[value]
                self.take("(")
                args = [self.expr()]
                while self.peek() and self.peek()[1] == ",":
                    self.pos += 1
                    args.append(self.expr())
                self.take(")")
                if len(args) != arity:
                    raise ExprError(f"{value}() takes {arity} argument(s), got {len(args)} "
                                    f"in expression {self.shown}")
                return _finite(func(*args), self.text)
            if value in CONSTANTS:
                return CONSTANTS[value]
            if value in self.names:
                return self.names[value]
            lowered = {n.lower(): n for n in sorted(self.names)}
            close = difflib.get_close_matches(value.lower(), list(lowered), n=1)
            hint = f"did you mean {lowered[close[0]]!r}? " if close else ""
            raise ExprError(f"unknown name {value!r} in expression {self.shown} "
                            f"({hint}{self.unknown_hint})")
        if value == "(":
            inner = self.expr()
            self.take(")")
            return inner
        raise ExprError(f"unexpected {value!r} in expression {self.shown}")


def parse(text: str, names: Mapping[str, sympy.Expr], *, max_length: int = MAX_LENGTH,
          max_depth: int = MAX_DEPTH, powers: bool = False,
          unknown_hint: str = "declare it under 'parameters'") -> sympy.Expr:
    """Parse `text` into an exact SymPy expression over the given names.

    The defaults are those of robot-file values; formula files (read by
    `kinegen diff`) allow longer, deeper text and `x**k`.
    """
    if len(text) > max_length:
        raise ExprError(f"expression is longer than {max_length} characters")
    parser = _Parser(text, names, max_depth, powers, unknown_hint)
    if not parser.toks:
        raise ExprError("empty expression")
    value = parser.expr()
    if parser.peek() is not None:
        raise ExprError(f"unexpected {parser.peek()[1]!r} in expression {shown(text)}")
    return value
