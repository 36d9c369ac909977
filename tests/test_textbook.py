"""The chapter's formulas, checked numerically first, then compared with ours.

A printed formula is never taken as truth: each is first evaluated against
the NumPy DH product, and only then used to check that the generator's
entry has the same form (angle sums, nesting) and no more operations.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import sympy

from conftest import ROOT
from dh_reference import Robot
from generator import kinematics, model, spec

ANTHRO = ROOT / "robots" / "anthropomorphic.yaml"
S = {name: sympy.Symbol(name, real=True) for name in
     "c1 s1 c2 s2 c4 s4 c5 s5 c6 s6 c23 s23 l3 d4".split()}


def _book_0T6():
    """Eq. 19.31-19.34 as printed (symbols: c_i, s_i, c23, s23, l3, d4)."""
    c1, s1, c2, s2, c4, s4, c5, s5, c6, s6, c23, s23, l3, d4 = S.values()
    p = [c1 * (c2 * l3 - s23 * d4), s1 * (c2 * l3 - s23 * d4), s2 * l3 + c23 * d4]
    n = [c1 * (c23 * (c4 * c5 * c6 - s4 * s6) - s23 * s5 * c6) - s1 * (s4 * c5 * c6 + c4 * s6),
         s1 * (c23 * (c4 * c5 * c6 - s4 * s6) - s23 * s5 * c6) + c1 * (s4 * c5 * c6 + c4 * s6),
         s23 * (c4 * c5 * c6 - s4 * s6) + c23 * s5 * c6]
    s = [c1 * (-c23 * (c4 * c5 * s6 + s4 * c6) + s23 * s5 * s6) + s1 * (s4 * c5 * s6 - c4 * c6),
         s1 * (-c23 * (c4 * c5 * s6 + s4 * c6) + s23 * s5 * s6) - c1 * (s4 * c5 * s6 - c4 * c6),
         -s23 * (c4 * c5 * s6 + s4 * c6) - c23 * s5 * s6]
    a = [-c1 * (c23 * c4 * s5 + s23 * c5) + s1 * s4 * s5,
         -s1 * (c23 * c4 * s5 + s23 * c5) - c1 * s4 * s5,
         -s23 * c4 * s5 + c23 * c5]
    return {"n": n, "s": s, "a": a, "p": p}


def _numeric(expr, q, values):
    subs = {S["c23"]: math.cos(q[1] + q[2]), S["s23"]: math.sin(q[1] + q[2])}
    for i in (1, 2, 4, 5, 6):
        subs[S[f"c{i}"]] = math.cos(q[i - 1])
        subs[S[f"s{i}"]] = math.sin(q[i - 1])
    subs[S["l3"]], subs[S["d4"]] = values["l3"], values["d4"]
    return float(expr.xreplace(subs))


def test_printed_formulas_hold_numerically():
    robot = Robot(ANTHRO)
    book = _book_0T6()
    rng = np.random.default_rng(7)
    for q in robot.random_q(rng, 50):
        want = robot.fk_0n(q)
        for column, key in enumerate("nsap"):
            got = [_numeric(e, q, robot.names) for e in book[key]]
            assert np.allclose(got, want[:3, column], atol=1e-12), key


def _ours():
    kin = kinematics.derive(model.build(spec.load(str(ANTHRO))))
    return kin.fk_0n


@pytest.mark.parametrize("column,key", list(enumerate("nsap")))
def test_anthropomorphic_0T6_reads_like_eq_19_31_to_19_34(column, key):
    book = _book_0T6()[key]
    ours = _ours()
    for row in range(3):
        entry, printed = ours[row, column], book[row]
        # Same polynomial in c1, s1, ..., c23, s23: the angle sum is kept as such.
        assert sympy.expand(entry - printed) == 0, (row, column, entry)
        assert entry.free_symbols <= set(S.values()), entry.free_symbols
        assert sympy.count_ops(entry) <= sympy.count_ops(printed), (entry, printed)


def test_link_inverse_has_the_form_of_eq_19_25(tmp_path):
    path = tmp_path / "arm.yaml"
    path.write_text("name: arm\nconvention: modified\nparameters: {al: 0.4, l: 0.3, dd: 0.2}\n"
                    "joints:\n  - {type: revolute, alpha: al, a: l, d: dd}\n")
    m = model.build(spec.load(str(path)))
    kin = kinematics.derive(m)
    l, dd = sympy.Symbol("l", real=True), sympy.Symbol("dd", real=True)
    c1, s1 = sympy.Symbol("c1", real=True), sympy.Symbol("s1", real=True)
    inv = kin.inverses[0]
    assert list(inv[:3, 3]) == [-l * c1, l * s1, -dd]          # needs c^2 + s^2 = 1
    assert inv[:3, :3] == kin.links[0][:3, :3].T


def test_eq_19_24_printed_matrix():
    """The printed link transform equals the product of its four factors."""
    from dh_reference import dh
    rng = np.random.default_rng(11)
    for alpha, a, theta, d in rng.uniform(-3, 3, (200, 4)):
        ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
        printed = np.array([[ct, -st, 0, a], [ca * st, ca * ct, -sa, -d * sa],
                            [sa * st, sa * ct, ca, d * ca], [0, 0, 0, 1]])
        assert np.allclose(printed, dh("modified", alpha, a, theta, d), atol=1e-14)
