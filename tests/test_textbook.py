"""The chapter's formulas, checked numerically first, then compared with ours.

A printed formula is never taken as truth: each is first evaluated against
the NumPy DH product, and only then used to check that the generator's
entry has the same form (angle sums, nesting) and no more operations.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy

from conftest import ROOT
import dh_reference
from dh_reference import Robot
from generator import spec
from generator.derive import kinematics, model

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


def _book_3J6(q, l3, d4):
    """Eq. 19.66 as printed."""
    s = {k: math.sin(v) for k, v in zip((2, 3, 4, 5), q[1:5])}
    c = {k: math.cos(v) for k, v in zip((2, 3, 4, 5), q[1:5])}
    s23, c23 = math.sin(q[1] + q[2]), math.cos(q[1] + q[2])
    return np.array([
        [0, l3 * s[3] - d4, -d4, 0, 0, 0],
        [0, l3 * c[3], 0, 0, 0, 0],
        [-l3 * c[2] + d4 * s23, 0, 0, 0, 0, 0],
        [s23, 0, 0, 0, s[4], -c[4] * s[5]],
        [c23, 0, 0, 1, 0, c[5]],
        [0, 1, 1, 0, c[4], s[4] * s[5]]])


def _fd_0J6(robot, q, step=1e-6):
    t0 = robot.fk_0n(q)
    cols = []
    for k in range(6):
        dq = np.zeros(6)
        dq[k] = step
        d = (robot.fk_0n(q + dq) - robot.fk_0n(q - dq)) / (2 * step)
        w = d[:3, :3] @ t0[:3, :3].T
        cols.append(np.concatenate([d[:3, 3], [w[2, 1], w[0, 2], w[1, 0]]]))
    return np.array(cols).T


def test_eq_19_66_holds_numerically_and_is_our_renaud_factor():
    robot = Robot(ANTHRO)
    l3, d4 = robot.names["l3"], robot.names["d4"]
    for q in robot.random_q(np.random.default_rng(12), 50):
        r03 = np.eye(4)
        for i in range(3):
            r03 = r03 @ robot.link(i, q[i])
        rot = np.zeros((6, 6))
        rot[:3, :3] = rot[3:, 3:] = r03[:3, :3].T
        assert np.allclose(rot @ _fd_0J6(robot, q), _book_3J6(q, l3, d4), atol=1e-8)
    from generator.derive import jacobian
    kin_model = model.build(spec.load(str(ANTHRO)))
    ours = jacobian.derive(kin_model).renaud
    c2, s3, c3, s4, c4, s5, c5, s23, c23, L3, D4 = (S[k] for k in
                                                    "c2 s1 c1 s4 c4 s5 c5 s23 c23 l3 d4".split())
    s3, c3 = sympy.Symbol("s3", real=True), sympy.Symbol("c3", real=True)
    book = sympy.Matrix([[0, L3 * s3 - D4, -D4, 0, 0, 0], [0, L3 * c3, 0, 0, 0, 0],
                         [-L3 * c2 + D4 * s23, 0, 0, 0, 0, 0], [s23, 0, 0, 0, s4, -c4 * s5],
                         [c23, 0, 0, 1, 0, c5], [0, 1, 1, 0, c4, s4 * s5]])
    assert (ours - book).expand() == sympy.zeros(6, 6)


def test_eq_19_70_sign():
    """The printed det(3J6) has the wrong sign: det(eq. 19.66) = -(eq. 19.70)."""
    robot = Robot(ANTHRO)
    l3, d4 = robot.names["l3"], robot.names["d4"]
    for q in robot.random_q(np.random.default_rng(13), 50):
        printed = l3 * d4 * math.cos(q[2]) * math.sin(q[4]) * (
            d4 * math.sin(q[1] + q[2]) - l3 * math.cos(q[1]))
        assert abs(np.linalg.det(_book_3J6(q, l3, d4)) + printed) < 1e-12
    from generator.derive import jacobian
    kin_model = model.build(spec.load(str(ANTHRO)))
    det = jacobian.determinant(kin_model, jacobian.derive(kin_model))
    c2, c3, s5, s23, L3, D4 = (sympy.Symbol(n, real=True) for n in "c2 c3 s5 s23 l3 d4".split())
    assert sympy.expand(det.expr - L3 * D4 * c3 * s5 * (L3 * c2 - D4 * s23)) == 0
    assert [f.kind for f in det.factors] == ["shoulder", "elbow", "wrist"]
    assert [f.expr for f in det.factors] == [L3 * c2 - D4 * s23, c3, s5]


def test_orientation_formulas():
    """Eq. 19.8, 19.9 and 19.16 as corrected in docs/errata.md (the printed signs
    fail), and eq. 19.18 as printed, against Rodrigues' formula and Rx Ry Rz."""
    def skew(a):
        return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])

    rng = np.random.default_rng(7)
    r = rng.normal(size=3)
    r /= np.linalg.norm(r)
    theta = 0.7
    c, s = np.cos(theta), np.sin(theta)
    exact = np.eye(3) + s * skew(r) + (1 - c) * skew(r) @ skew(r)
    printed_19_9 = c * np.eye(3) + (1 - c) * np.outer(r, r) - s * skew(r)
    assert np.abs(printed_19_9 - exact).max() > 0.1
    assert np.abs(c * np.eye(3) + (1 - c) * np.outer(r, r) + s * skew(r) - exact).max() < 1e-15
    eta, eps = np.cos(theta / 2), np.sin(theta / 2) * r
    base = (eta ** 2 - eps @ eps) * np.eye(3) + 2 * np.outer(eps, eps)
    assert np.abs(base - 2 * eta * skew(eps) - exact).max() > 0.1
    assert np.abs(base + 2 * eta * skew(eps) - exact).max() < 1e-15
    a, b, g = 0.3, -0.8, 1.9
    ca, sa, cb, sb, cg, sg = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(g), np.sin(g)
    printed_19_18 = np.array([
        [cb * cg, -cb * sg, sb],
        [sa * sb * cg + ca * sg, -sa * sb * sg + ca * cg, -sa * cb],
        [-ca * sb * cg + sa * sg, ca * sb * sg + sa * cg, ca * cb]])
    product = (dh_reference.rot_x(a) @ dh_reference.rot_y(b) @ dh_reference.rot_z(g))[:3, :3]
    assert np.abs(printed_19_18 - product).max() < 1e-15
