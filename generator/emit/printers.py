"""Expression printers: SymPy printer subclasses, one per language.

Language differences are class attributes (how a literal, a function and a
joint variable are written); the visitor logic is shared in `_KinegenMixin`.
"""

from __future__ import annotations

import re

import sympy
from sympy.printing.c import C99CodePrinter
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.pycode import PythonCodePrinter

from ..algebra.exprtools import rebuild

JOINT = re.compile(r"q(\d+)\Z")     # a joint variable's symbol
EXACT_IN_FLOAT = 2 ** 24
_FUNCTIONS = ("sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sqrt")


def float_text(value: float) -> str:
    """Shortest text that reads back as the same double, always a float literal."""
    text = repr(float(value))
    if "e" not in text and "." not in text and "inf" not in text and "nan" not in text:
        text += ".0"
    return text


def numeric(expr: sympy.Expr) -> sympy.Expr:
    """Fold exact non-integer constants (pi/2, sqrt(2)/2, 1/3) into Floats."""
    if expr.is_Atom:
        if expr.is_Rational and not expr.is_Integer or isinstance(expr, sympy.NumberSymbol):
            return sympy.Float(sympy.N(expr, 30), 30)
        return expr
    if expr.is_number and not expr.is_Integer:
        return sympy.Float(sympy.N(expr, 30), 30)
    return rebuild(expr, tuple(numeric(arg) for arg in expr.args))


class _KinegenMixin:
    literal = "{}"            # how a floating literal is wrapped
    function = "{}"           # how a math function name is written
    joint_index = "q[{}]"     # how joint variable i (0-based) is read

    def _print_Symbol(self, expr):
        match = JOINT.match(expr.name)
        if match:
            return self.joint_index.format(int(match.group(1)) - 1)
        return expr.name

    def _print_Float(self, expr):
        return self.literal.format(float_text(float(expr)))

    def _print_Rational(self, expr):
        return self._print_Float(sympy.Float(expr, 30))

    def _print_Integer(self, expr):
        # Beyond 2^24 an integer is neither exact in float nor safe as a C int literal
        # (1e300 as a length would not compile): write it as a floating literal.
        if abs(int(expr)) > EXACT_IN_FLOAT:
            return self._print_Float(sympy.Float(expr, 30))
        return str(int(expr))

    def _call(self, name, *args):
        return f"{self.function.format(name)}({', '.join(self._print(a) for a in args)})"

    def _print_Pow(self, expr):
        base, exp = expr.args
        if exp == 2:
            text = self.parenthesize(base, PRECEDENCE["Mul"], strict=False)
            return f"{text}*{text}"
        if exp == -1:
            return f"{self.literal.format('1.0')}/{self.parenthesize(base, PRECEDENCE['Mul'], strict=True)}"
        if exp == sympy.Rational(1, 2):
            return self._call("sqrt", base)
        return self._call("pow", base, exp)


for _name in _FUNCTIONS:
    setattr(_KinegenMixin, f"_print_{_name}",
            lambda self, expr, _n=_name: self._call(_n, *expr.args))


class CPrinter(_KinegenMixin, C99CodePrinter):
    """C99 with a per-robot scalar: literals and functions go through macros."""

    def __init__(self, prefix: str):
        super().__init__()
        upper = prefix.upper()
        self.literal = upper + "_R({})"
        self.function = upper + "_{}"
        self.function_names = {n: f"{upper}_{n.upper()}" for n in _FUNCTIONS + ("pow",)}

    def _call(self, name, *args):
        return f"{self.function_names[name]}({', '.join(self._print(a) for a in args)})"

    def _print_Abs(self, expr):     # the scalar's fabs (fabsf in float), not double fabs
        return f"{self.function.format('FABS')}({self._print(expr.args[0])})"


class CppPrinter(CPrinter):
    """C++ templated on the scalar: `Scalar(0.5)`, unqualified `sin` (found for double,
    float and, by argument-dependent lookup, autodiff types), `q(i)` of an Eigen vector."""
    joint_index = "q({})"

    def __init__(self, prefix: str):
        super().__init__(prefix)
        self.literal = "Scalar({})"
        self.function_names = {n: n for n in _FUNCTIONS + ("pow",)}

    def _print_Abs(self, expr):     # unqualified: std::abs by the caller's using-declaration
        return f"abs({self._print(expr.args[0])})"


class PyPrinter(_KinegenMixin, PythonCodePrinter):
    """Python with `from math import ...` names."""

    def _print_Pow(self, expr):
        base, exp = expr.args
        if exp == -1:
            return f"1.0/{self.parenthesize(base, PRECEDENCE['Mul'], strict=True)}"
        return super()._print_Pow(expr)


class PyBatchPrinter(PyPrinter):
    """NumPy over a batch: joint i of every configuration is the row QT[i] of the
    transposed batch, and cos/sin of a bare joint variable are rows of C and S,
    computed for all joints in one call each."""
    joint_index = "QT[{}]"
    function = "np.{}"

    def _print_cos(self, expr):
        match = JOINT.match(getattr(expr.args[0], "name", ""))
        return f"C[{int(match.group(1)) - 1}]" if match else self._call("cos", *expr.args)

    def _print_sin(self, expr):
        match = JOINT.match(getattr(expr.args[0], "name", ""))
        return f"S[{int(match.group(1)) - 1}]" if match else self._call("sin", *expr.args)

    def _call(self, name, *args):
        name = {"asin": "arcsin", "acos": "arccos", "atan": "arctan", "atan2": "arctan2"}.get(name, name)
        return f"np.{name}({', '.join(self._print(a) for a in args)})"
