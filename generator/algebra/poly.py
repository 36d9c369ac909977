"""Sparse polynomials of kinematic entries: expansion and the trig rewrites on it.

An entry expanded is a polynomial in c_i, s_i and parameters; building it as
SymPy trees (sympy.expand, subs, then expand again) is most of a Jacobian's
derivation time. Here it is a dict {monomial: coefficient}, a monomial being
a frozenset of (atom, power), and becomes a SymPy expression once, at the end.
"""

from __future__ import annotations

import functools
from fractions import Fraction

import sympy

from .exprtools import rebuild, size

ONE = frozenset()


class NotPolynomial(Exception):
    """A Float or a power this representation does not model: use SymPy."""


class TooLarge(NotPolynomial):
    """The expansion would exceed the caller's budget (`kinegen diff` of hostile text)."""


class Budget:
    """Coefficient products one expansion may take in all, function arguments included."""

    def __init__(self, products: int):
        self.left = products

    def spend(self, products: int) -> None:
        self.left -= products
        if self.left < 0:
            raise TooLarge


def terms(expr, memo: dict | None = None, budget: Budget | None = None) -> dict:
    """`budget`, where given, pays for every multiplication (`kinegen diff`)."""
    memo = {} if memo is None else memo
    done = memo.get(expr)
    if done is not None:
        return done

    if expr.is_Rational:
        coeff = int(expr.p) if expr.q == 1 else Fraction(int(expr.p), int(expr.q))
        result = {ONE: coeff} if coeff else {}
    elif expr.is_Float:
        raise NotPolynomial
    elif expr.is_Atom:
        result = {frozenset(((expr, 1),)): 1}
    elif expr.is_Add:
        result = {}
        for arg in expr.args:
            for mono, coeff in terms(arg, memo, budget).items():
                result[mono] = result.get(mono, 0) + coeff
        result = {m: c for m, c in result.items() if c != 0}
    elif expr.is_Mul:
        result = {ONE: 1}
        for arg in expr.args:
            result = _paid_product(budget, result, terms(arg, memo, budget))
    elif expr.is_Pow and expr.exp.is_Integer and expr.exp > 0:
        base, result = terms(expr.base, memo, budget), {ONE: 1}
        for _ in range(int(expr.exp)):
            result = _paid_product(budget, result, base)
    elif expr.is_Pow and expr.base.is_Atom and not expr.base.is_Float:
        result = {frozenset(((expr, 1),)): 1}          # 1/x, sqrt(2): one factor
    elif expr.is_Pow:
        raise NotPolynomial
    else:                                              # cos(alpha): one factor
        inner = tuple(to_expr(terms(a, None, budget)) for a in expr.args)
        result = {frozenset(((rebuild(expr, inner), 1),)): 1}
    memo[expr] = result
    return result


def _paid_product(budget: Budget | None, left: dict, right: dict) -> dict:
    if budget is not None:
        budget.spend(len(left) * len(right))
    return product(left, right)


def product(left: dict, right: dict) -> dict:
    result: dict = {}
    for m1, c1 in left.items():
        for m2, c2 in right.items():
            mono, factor = _rational_powers(times(m1, m2))
            result[mono] = result.get(mono, 0) + c1 * c2 * factor
    return {m: c for m, c in result.items() if c != 0}


def _rational_powers(mono: frozenset) -> tuple[frozenset, object]:
    """The roots of integers in a monomial as SymPy writes their product: sqrt(2)^2 = 2,
    sqrt(3) sqrt(6) = 3 sqrt(2), the rational part moved into the coefficient. Without
    this, c2^2 m sqrt(2)^2/4 and s2^2 m/2 would be different monomials (SymPy prints
    them alike) and c^2 + s^2 = 1 could not pair them."""
    roots = [(atom, k) for atom, k in mono if atom.is_Pow and atom.base.is_Integer]
    if not roots or (len(roots) == 1 and (roots[0][1] < roots[0][0].exp.q)):
        return mono, 1
    value = sympy.Mul(*[atom ** k for atom, k in roots])
    coeff, rest = value.as_coeff_Mul()
    powers = {atom: k for atom, k in mono if (atom, k) not in roots}
    for factor in sympy.Mul.make_args(rest):
        base, k = (factor.base, int(factor.exp)) if factor.is_Pow and factor.exp.is_Integer \
            else (factor, 1)
        if base != 1:
            powers[base] = powers.get(base, 0) + k
    factor = int(coeff.p) if coeff.q == 1 else Fraction(int(coeff.p), int(coeff.q))
    return frozenset(powers.items()), factor


def times(m1: frozenset, m2: frozenset) -> frozenset:
    if not m1:
        return m2
    if not m2:
        return m1
    powers = dict(m1)
    for atom, k in m2:
        powers[atom] = powers.get(atom, 0) + k
    return frozenset(powers.items())


def divide(mono: frozenset, atoms) -> frozenset | None:
    """mono / (product of atoms), or None where an atom is missing."""
    powers = dict(mono)
    for atom in atoms:
        k = powers.get(atom, 0)
        if k == 0:
            return None
        if k == 1:
            del powers[atom]
        else:
            powers[atom] = k - 1
    return frozenset(powers.items())


def _coefficient(c) -> sympy.Rational:
    return sympy.Integer(c) if isinstance(c, int) else sympy.Rational(c.numerator, c.denominator)


def to_expr(poly: dict) -> sympy.Expr:
    return sympy.Add(*[_coefficient(c) * sympy.Mul(*[atom ** k for atom, k in mono])
                       for mono, c in poly.items()])


def poly_size(poly: dict) -> int:
    """exprtools.size of to_expr(poly), without building it."""
    total = max(len(poly) - 1, 0)
    for mono, c in poly.items():
        args = len(mono) + (0 if c == 1 else 1)
        total += max(args - 1, 0) + sum(size(atom) + (1 if k > 1 else 0) for atom, k in mono)
    return total


@functools.lru_cache(maxsize=1 << 16)
def _name(atom) -> str:
    return str(atom)     # printing is most of sorting: an atom is printed once


def ordered(poly: dict) -> list:
    """Monomials in an order that depends on names only (never on hashes)."""
    return sorted(poly, key=lambda mono: sorted((_name(atom), k) for atom, k in mono))


def expand(expr: sympy.Expr) -> sympy.Expr:
    """sympy.expand for kinematic entries, on dictionaries."""
    try:
        return to_expr(terms(expr))
    except NotPolynomial:
        return sympy.expand(expr)


def has_square(poly: dict, atom) -> bool:
    return any((atom, 2) in mono for mono in poly)


def substitute_square(poly: dict, square, other: dict, odd: bool = False) -> dict:
    """poly with square_atom**2 replaced by `other`. As SymPy's subs, even powers
    are powers of the square and odd powers stay; with `odd`, x^(2j+1) is
    x (x^2)^j too, so no power above 1 is left."""
    result: dict = {}
    for mono, coeff in poly.items():
        k = dict(mono).get(square, 0)
        if k < 2 or (k % 2 and not odd):
            pieces = {mono: coeff}
        else:
            rest = frozenset((a, e) for a, e in mono if a != square)
            rest = times(rest, frozenset(((square, 1),))) if k % 2 else rest
            pieces = {rest: coeff}
            for _ in range(k // 2):
                pieces = product(pieces, other)
        for m, c in pieces.items():
            result[m] = result.get(m, 0) + c
    return {m: c for m, c in result.items() if c != 0}


def pythagorean(poly: dict, pairs, best_size: int) -> dict | None:
    """c^2 + s^2 = 1 for each pair where that makes the entry smaller than
    best_size; None where nothing does."""
    best = None
    for c, s in pairs:
        current = poly if best is None else best
        if not (has_square(current, c) or has_square(current, s)):
            continue
        for square, base in ((s, c), (c, s)):
            current = poly if best is None else best
            candidate = substitute_square(current, square, {ONE: 1, frozenset(((base, 2),)): -1})
            candidate_size = poly_size(candidate)
            if candidate_size < best_size:
                best, best_size = candidate, candidate_size
    return best


def contract_sums(poly: dict, options) -> dict:
    """Angle-sum identities (trig.contract_sums's options) applied until none applies."""
    poly = dict(poly)
    changed = True
    while changed:
        changed = False
        for (a1, a2), (b1, b2), sign, result in options:
            for mono in ordered(poly):
                if mono not in poly or (a1, 1) not in mono or (a2, 1) not in mono:
                    continue
                coeff = poly[mono]
                rest = divide(mono, (a1, a2))
                partner = times(rest, frozenset(((b1, 1), (b2, 1))) if b1 != b2 else
                                frozenset(((b1, 2),)))
                if partner == mono or poly.get(partner) != sign * coeff:
                    continue
                del poly[mono], poly[partner]
                new = times(rest, frozenset(((result, 1),)))
                poly[new] = poly.get(new, 0) + coeff
                if poly[new] == 0:
                    del poly[new]
                changed = True
    return poly
