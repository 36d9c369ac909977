"""CSE and operation counts on small expressions with hand-counted answers."""

from __future__ import annotations

import os
import subprocess
import sys

import sympy

from conftest import ROOT
from generator.routines import optimize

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


def test_cse_names_are_stable_across_hash_seeds():
    """Temporaries are named in an order that depends on the expressions only: the
    same text under other hash seeds (sets and dicts of SymPy objects iterate in
    hash order)."""
    program = ("import sympy; from generator.routines import optimize; "
               "a, b, c, d = sympy.symbols('a b c d'); "
               "print(optimize.cse([(a + b) * c, (a + b) * d, (c + d) * (a + b), c + d]))")
    runs = {subprocess.run([sys.executable, "-c", program], capture_output=True, text=True,
                           check=True, cwd=ROOT, env=dict(os.environ, PYTHONHASHSEED=seed,
                                                           PYTHONPATH=str(ROOT))).stdout
            for seed in ("0", "1", "4242")}
    assert len(runs) == 1
    temps, _ = optimize.cse([(a + b) * c, (a + b) * d, (c + d) * (a + b), c + d])
    assert [t.symbol.name for t in temps] == ["t0", "t1"]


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


def test_lower_bound_holds_for_every_candidate_form():
    """forms.cheapest prunes by optimize.lower_bound: naming and sign choice
    may only change negations, so the bound must equal the final count less
    its negations, for every form every shipped robot considers."""
    import pathlib
    from generator import spec
    from generator.derive import jacobian, kinematics, model
    from generator.routines import forms
    for path in sorted((pathlib.Path(__file__).parents[1] / "robots").glob("*.yaml")):
        kmodel = model.build(spec.load(str(path)))
        kin = kinematics.derive(kmodel)
        jac = jacobian.derive(kmodel)
        candidates = forms.fk_forms(kin, jac) + forms.jacobian_forms(jac)
        cache: dict = {}
        for entries in (f.entries for f in candidates):
            bound = optimize.lower_bound(entries, kmodel.trig, kmodel.spec.parameters, cache)
            ops = forms._ops(kmodel, entries, cache)
            assert bound == ops.arithmetic - ops.neg, path.name


def test_pruned_choice_equals_exhaustive_choice():
    import pathlib
    from generator import spec
    from generator.derive import jacobian, kinematics, model
    from generator.routines import forms
    for path in sorted((pathlib.Path(__file__).parents[1] / "robots").glob("*.yaml")):
        kmodel = model.build(spec.load(str(path)))
        candidates = forms.fk_forms(kinematics.derive(kmodel), jacobian.derive(kmodel))
        costs = [forms._ops(kmodel, c.entries, {}).arithmetic for c in candidates]
        assert forms.cheapest(kmodel, candidates, {}) == candidates[costs.index(min(costs))], path.name
