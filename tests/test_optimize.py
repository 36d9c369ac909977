"""CSE and operation counts on small expressions with hand-counted answers."""

from __future__ import annotations

import sympy

from generator import optimize

a, b, c, d, e = sympy.symbols("a b c d e", real=True)


def _inline(temps, outputs):
    subs = {}
    for t in temps:
        subs[t.symbol] = t.value.xreplace(subs)
    return [o.xreplace(subs) for o in outputs]


def test_cse_outputs_equal_inputs_and_share_negations():
    x = a * b + c
    entries = [x * d, -x * e, (-x) * (a + e), sympy.Integer(0)]
    temps, outputs = optimize.cse(entries)
    assert [sympy.expand(o - i) for o, i in zip(_inline(temps, outputs), entries)] == [0] * 4
    assert len(temps) == 1                     # a*b + c once, its negation reuses it
    assert sympy.expand(temps[0].value - x) == 0


def test_cse_names_are_stable():
    entries = [(a + b) * c, (a + b) * d, (c + d) * (a + b)]
    first = optimize.cse(entries)
    second = optimize.cse(list(entries))
    assert first == second
    assert [t.symbol.name for t in first[0]] == ["t0"]


def test_counts_by_hand():
    count = optimize.count_ops
    assert count([a * b + c]).as_dict() == dict(mul=1, add=1, neg=0, div=0, trig=0, call=0, arithmetic=2)
    assert count([a * b - c * d]).add == 1 and count([a * b - c * d]).neg == 0
    assert count([-a * b]).neg == 1
    assert count([-a - b]).neg == 1 and count([-a - b]).add == 1
    assert count([a * b * c * d]).mul == 3
    assert count([2 * a * b]).mul == 2
    assert count([a / b]).div == 1
    assert count([a ** 2]).mul == 1
    assert count([sympy.cos(a) + sympy.sin(b)]).trig == 2
    assert count([sympy.sqrt(a)]).call == 1


def test_constants_are_named_not_distributed():
    p = sympy.Symbol("p", real=True)
    entry = sympy.cos(p) * (a + b) + sympy.sqrt(2) / 2 * c
    constants, (out,) = optimize.name_constants([entry], {p})
    assert [k.value for k in constants] == [sympy.cos(p), sympy.sqrt(2) / 2]
    k0, k1 = (k.symbol for k in constants)
    assert out == k0 * (a + b) + k1 * c
