"""A small LaTeX printer for kinematic entries, memoised over shared subtrees.

SymPy's `latex` re-prints every shared subexpression and re-sorts every sum;
for a 7-joint Jacobian in the base frame that is a tenth of a second. Entries
here are sums of products of c_k, s_k, parameters, rationals and a few
functions, so a printer of that grammar is enough. Order depends on printed
text only (terms and factors sorted by it), never on hashes.
"""

from __future__ import annotations

import sympy

from ..algebra.exprtools import minus_sign

_FUNCTIONS = {sympy.cos: r"\cos", sympy.sin: r"\sin", sympy.tan: r"\tan",
              sympy.asin: r"\arcsin", sympy.acos: r"\arccos", sympy.atan: r"\arctan"}


class LatexPrinter:
    def __init__(self, symbol_names: dict):
        self.names = dict(symbol_names)
        self.memo: dict = {}

    def __call__(self, expr) -> str:
        expr = sympy.Integer(expr) if isinstance(expr, int) else expr
        done = self.memo.get(expr)
        if done is None:
            done = self.memo[expr] = self._print(expr)
        return done

    def _print(self, expr) -> str:
        if expr.is_Symbol:
            return self.names.get(expr) or sympy.latex(expr)
        if expr.is_Integer:
            return str(expr)
        if expr.is_Rational:
            sign = "- " if expr < 0 else ""
            return rf"{sign}\frac{{{abs(expr.p)}}}{{{expr.q}}}"
        if expr.is_Float:
            return repr(float(expr))
        if expr is sympy.pi:
            return r"\pi"
        if expr.is_Add:
            return self._add(expr)
        if expr.is_Mul:
            return self._mul(expr)
        if expr.is_Pow:
            return self._pow(expr)
        if expr.func in _FUNCTIONS:
            return rf"{_FUNCTIONS[expr.func]}\left({self(expr.args[0])}\right)"
        if expr.func is sympy.atan2:
            return rf"\operatorname{{atan2}}\left({self(expr.args[0])}, {self(expr.args[1])}\right)"
        return sympy.latex(expr)

    def _add(self, expr) -> str:
        terms = []
        for term in expr.args:
            negative = minus_sign(term)
            terms.append((self._factor(-term) if negative else self(term), negative))
        terms.sort()
        text = ("- " if terms[0][1] else "") + terms[0][0]
        return text + "".join((" - " if neg else " + ") + t for t, neg in terms[1:])

    def _factor(self, expr) -> str:
        text = self(expr)
        return rf"\left({text}\right)" if expr.is_Add else text

    def _mul(self, expr) -> str:
        coeff, rest = expr.as_coeff_Mul()
        if coeff < 0:
            return "- " + self._factor(-expr)          # -(a + b) keeps its parentheses
        numerator, denominator = [], []
        for factor in sympy.Mul.make_args(rest):
            if factor.is_Pow and factor.exp.is_Rational and factor.exp < 0:
                denominator.append(factor.base ** -factor.exp)
            else:
                numerator.append(factor)
        if coeff.is_Rational and coeff.q != 1:
            denominator.append(sympy.Integer(coeff.q))
        p = coeff.p if coeff.is_Rational else coeff
        head = [] if p == 1 else [self(sympy.Integer(p) if coeff.is_Rational else p)]
        plain = sorted(self._factor(f) for f in numerator if not f.is_Add)
        grouped = sorted(self._factor(f) for f in numerator if f.is_Add)
        top = " ".join(head + plain + grouped) or "1"
        if not denominator:
            return top
        bottom = " ".join(sorted(self._factor(f) for f in denominator))
        return rf"\frac{{{top}}}{{{bottom}}}"

    def _pow(self, expr) -> str:
        base, exp = expr.base, expr.exp
        if exp == sympy.Rational(1, 2):
            return rf"\sqrt{{{self(base)}}}"
        if exp.is_Rational and exp < 0:
            return rf"\frac{{1}}{{{self(base ** -exp)}}}"
        inner = self(base)
        if not (base.is_Symbol or (base.is_Integer and base >= 0)):
            inner = rf"\left({inner}\right)"
        return f"{inner}^{{{self(exp)}}}"
