"""The algebra core (generator/algebra) on drawn expressions, against oracles that
share no code with it: SymPy's own expand and could_extract_minus_sign, numeric
evaluation at random angles (where c_X, s_X are the cosine and sine of one angle,
so every identity kinegen uses must hold), and plain recursion."""

from __future__ import annotations

import math
import random

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from generator.algebra import exprtools, poly, trig

C1, S1, C2, S2, C12, S12 = sympy.symbols("c1 s1 c2 s2 c12 s12", real=True)
L1, L2 = sympy.symbols("l1 l2", real=True)
ATOMS = [C1, S1, C2, S2, C12, S12, L1, L2]
PAIRS = [(C1, S1), (C2, S2), (C12, S12)]
ALGEBRA = settings(max_examples=150, deadline=None, derandomize=True, database=None)


def _expressions(depth: int = 3):
    leaves = st.one_of(st.sampled_from(ATOMS),
                       st.integers(-3, 3).map(sympy.Integer),
                       st.fractions(min_value=-2, max_value=2, max_denominator=4).map(
                           lambda f: sympy.Rational(f.numerator, f.denominator)))

    def extend(children):
        return st.one_of(
            st.lists(children, min_size=2, max_size=3).map(lambda a: sympy.Add(*a)),
            st.lists(children, min_size=2, max_size=3).map(lambda a: sympy.Mul(*a)),
            st.tuples(children, st.integers(2, 3)).map(lambda p: p[0] ** p[1]),
            children.map(lambda e: -e))
    return st.recursive(leaves, extend, max_leaves=12)


def _values(seed: int) -> dict:
    """c_X, s_X of two random angles and their sum; random lengths."""
    rng = random.Random(seed)
    q1, q2 = rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi)
    return {C1: math.cos(q1), S1: math.sin(q1), C2: math.cos(q2), S2: math.sin(q2),
            C12: math.cos(q1 + q2), S12: math.sin(q1 + q2),
            L1: rng.uniform(0.1, 1), L2: rng.uniform(0.1, 1)}


def _same_value(a: sympy.Expr, b: sympy.Expr) -> None:
    for seed in range(3):
        values = _values(seed)
        x, y = float(a.xreplace(values)), float(b.xreplace(values))
        assert abs(x - y) <= 1e-9 * (1 + abs(x)), (a, b)


@ALGEBRA
@given(_expressions())
def test_terms_is_sympy_expand(expr):
    assert sympy.expand(poly.to_expr(poly.terms(expr)) - sympy.expand(expr)) == 0


@ALGEBRA
@given(_expressions())
def test_a_budget_refuses_or_gives_the_same_terms(expr):
    full = poly.terms(expr)
    try:
        bounded = poly.terms(expr, budget=poly.Budget(5))
    except poly.TooLarge:
        return
    assert bounded == full


def test_a_budget_stops_an_expansion_past_it():
    big = sympy.Mul(*[sympy.Add(*sympy.symbols(f"x{k}_0:4")) for k in range(6)])   # 4^6 terms
    with pytest.raises(poly.TooLarge):
        poly.terms(big, budget=poly.Budget(1000))
    assert len(poly.terms(big, budget=poly.Budget(10 ** 6))) == 4 ** 6


@ALGEBRA
@given(_expressions())
def test_pythagorean_keeps_the_value_and_never_lengthens(expr):
    out = trig.pythagorean(expr, PAIRS)
    _same_value(expr, out)
    assert exprtools.size(out) <= exprtools.size(expr)


def test_pythagorean_uses_the_identity():
    expr = L1 * C1 ** 2 + L1 * S1 ** 2 + L2 * C2
    assert trig.pythagorean(expr, PAIRS) == L1 + L2 * C2


@ALGEBRA
@given(_expressions())
def test_contract_sums_keeps_the_value(expr):
    options = [((C1, C2), (S1, S2), -1, C12), ((S1, C2), (C1, S2), 1, S12)]
    out = poly.to_expr(poly.contract_sums(poly.terms(expr), options))
    _same_value(expr, out)


def test_contract_sums_forms_the_angle_sum():
    options = [((C1, C2), (S1, S2), -1, C12), ((S1, C2), (C1, S2), 1, S12)]
    expr = L1 * (C1 * C2 - S1 * S2) + L2 * (S1 * C2 + C1 * S2)
    assert poly.to_expr(poly.contract_sums(poly.terms(expr), options)) == L1 * C12 + L2 * S12


@ALGEBRA
@given(_expressions())
def test_hoist_signs_keeps_the_value(expr):
    (out,) = trig.hoist_signs([expr])
    _same_value(expr, out)


@ALGEBRA
@given(_expressions())
def test_minus_sign_is_sympys_could_extract_minus_sign(expr):
    for node in sympy.preorder_traversal(expr):
        assert exprtools.minus_sign(node) == node.could_extract_minus_sign(), node


def _naive_size(expr) -> int:
    return 1 + sum(_naive_size(a) for a in expr.args)


@ALGEBRA
@given(st.lists(_expressions(), min_size=1, max_size=3))
def test_tree_size_counts_every_occurrence(exprs):
    shared = sympy.Add(*exprs) * exprs[0]          # a subtree used twice
    assert exprtools.tree_size(exprs + [shared]) == sum(map(_naive_size, exprs + [shared]))


@ALGEBRA
@given(_expressions())
def test_rewrite_applies_the_node_function_bottom_up(expr):
    swap = {C1: S1, S1: C1}
    (out,) = exprtools.rewrite([expr], lambda e, args: swap.get(e, exprtools.rebuild(e, args)))
    assert sympy.expand(out - expr.xreplace(swap)) == 0


@ALGEBRA
@given(_expressions(), st.integers(0, 2))
def test_number_is_the_nearest_double(expr, seed):
    values = {k: sympy.Rational(v).limit_denominator(10 ** 6) for k, v in _values(seed).items()}
    assert exprtools.number(expr, values) == float(sympy.N(expr.xreplace(values), 50))


def test_quarter_turns_split_an_angle():
    q = sympy.Symbol("q", real=True)
    assert trig.quarter_turns(q + 3 * sympy.pi / 2) == (3, q)
    assert trig.quarter_turns(sympy.pi * 5 / 2 + sympy.Rational(1, 3)) == (1, sympy.Rational(1, 3))
    assert trig.constant_cos_sin(-sympy.pi / 2) == (0, -1)


@ALGEBRA
@given(_expressions(), st.booleans())
def test_substitute_square_keeps_the_value(expr, odd):
    """s1^2 -> 1 - c1^2 changes no value on the unit circle; with `odd` no power of
    s1 above 1 is left."""
    out = poly.substitute_square(poly.terms(expr), S1, {poly.ONE: 1, frozenset(((C1, 2),)): -1}, odd)
    _same_value(expr, poly.to_expr(out))
    powers = [e for mono in out for a, e in mono if a == S1]
    assert all(e < 2 for e in powers) if odd else all(e < 2 or e % 2 for e in powers)
