"""Tree walks that visit each distinct subexpression once.

Kinematic entries are DAGs: the tip-to-base product reuses every inner
entry in several outer ones, so a plain recursive walk (or SymPy's uncached
`free_symbols`, `has`, `atoms`) is exponential in the number of joints.
These helpers memoise on the subexpression, which makes them linear.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Callable

import sympy


class Walker:
    """Memoised bottom-up rewriting and free-symbol queries."""

    def __init__(self):
        self._symbols: dict[sympy.Basic, frozenset] = {}

    def free_symbols(self, expr: sympy.Basic) -> frozenset:
        found = self._symbols.get(expr)
        if found is None:
            if expr.is_Symbol:
                found = frozenset((expr,))
            elif not expr.args:
                found = frozenset()
            else:
                found = frozenset().union(*(self.free_symbols(a) for a in expr.args))
            self._symbols[expr] = found
        return found


def rewrite(exprs, node: Callable[[sympy.Basic, tuple], sympy.Basic]) -> list:
    """Apply `node(original, new_args)` bottom-up to every distinct subexpression."""
    cache: dict[sympy.Basic, sympy.Basic] = {}

    def walk(expr):
        done = cache.get(expr)
        if done is not None:
            return done
        args = tuple(walk(a) for a in expr.args)
        result = node(expr, args)
        cache[expr] = result
        return result

    return [walk(e) for e in exprs]


def rebuild(expr: sympy.Basic, args: tuple) -> sympy.Basic:
    """`expr` with new arguments, or `expr` itself when they did not change."""
    if all(a is b for a, b in zip(args, expr.args)):
        return expr
    return expr.func(*args)


def collect(exprs, predicate: Callable[[sympy.Basic], bool]) -> list:
    """Distinct subexpressions satisfying `predicate`, in first-visit order."""
    seen: set = set()
    found: list = []

    def walk(expr):
        if expr in seen:
            return
        seen.add(expr)
        if predicate(expr):
            found.append(expr)
        for a in expr.args:
            walk(a)

    for e in exprs:
        walk(e)
    return found


def size(expr: sympy.Basic) -> int:
    """Operations in `expr` as a tree (n-ary sums and products count n - 1): a fast
    stand-in for sympy.count_ops when comparing two forms of one entry."""
    if not expr.args:
        return 0
    own = len(expr.args) - 1 if (expr.is_Add or expr.is_Mul) else 1
    return own + sum(size(a) for a in expr.args)


class _NotPolynomial(Exception):
    pass


def _terms(expr, memo: dict) -> dict:
    """expr as {monomial: coefficient}; a monomial is a frozenset of (atom, power)."""
    done = memo.get(expr)
    if done is not None:
        return done
    if expr.is_Rational:
        coeff = int(expr.p) if expr.q == 1 else Fraction(int(expr.p), int(expr.q))
        result = {frozenset(): coeff} if coeff else {}
    elif expr.is_Float:
        raise _NotPolynomial
    elif expr.is_Atom:
        result = {frozenset(((expr, 1),)): 1}
    elif not (expr.is_Add or expr.is_Mul or expr.is_Pow):   # cos(alpha): one factor
        result = {frozenset(((rebuild(expr, tuple(expand(a) for a in expr.args)), 1),)): 1}
    elif expr.is_Add:
        result = {}
        for arg in expr.args:
            for mono, coeff in _terms(arg, memo).items():
                result[mono] = result.get(mono, 0) + coeff
        result = {m: c for m, c in result.items() if c != 0}
    elif expr.is_Mul:
        result = {frozenset(): 1}
        for arg in expr.args:
            result = _product(result, _terms(arg, memo))
    elif expr.is_Pow and expr.exp.is_Integer and expr.exp > 0:
        base = _terms(expr.base, memo)
        result = {frozenset(): 1}
        for _ in range(int(expr.exp)):
            result = _product(result, base)
    elif expr.is_Pow and expr.base.is_Atom and not expr.base.is_Float:
        result = {frozenset(((expr, 1),)): 1}    # 1/x, sqrt(2): one factor
    else:
        raise _NotPolynomial
    memo[expr] = result
    return result


def _product(left: dict, right: dict) -> dict:
    result: dict = {}
    for m1, c1 in left.items():
        for m2, c2 in right.items():
            powers = dict(m1)
            for atom, k in m2:
                powers[atom] = powers.get(atom, 0) + k
            mono = frozenset(powers.items())
            result[mono] = result.get(mono, 0) + c1 * c2
    return {m: c for m, c in result.items() if c != 0}


def expand(expr: sympy.Basic) -> sympy.Basic:
    """Distribute products over sums and positive integer powers, as sympy.expand
    does for kinematic entries (polynomials in c_i, s_i and parameters) but on
    plain dictionaries: sympy.expand is most of a Jacobian's derivation time."""
    try:
        terms = _terms(expr, {})
    except _NotPolynomial:
        return sympy.expand(expr)
    return sympy.Add(*[(sympy.Integer(c) if isinstance(c, int) else
                        sympy.Rational(c.numerator, c.denominator)) *
                       sympy.Mul(*[atom ** k for atom, k in mono])
                       for mono, c in terms.items()])
