"""Helpers of the IK analysis: shorthands in single joints, and c^2 + s^2 = 1."""

from __future__ import annotations

import sympy

from ..model import KinematicModel
from ...algebra.poly import expand


def single(kmodel: KinematicModel, expr: sympy.Expr) -> sympy.Expr:
    """expr with every angle-sum symbol (c23) replaced by its definition in single joints."""
    trig = kmodel.trig
    sums = {s: v for atoms, p in trig.pairs.items() if len(atoms) > 1
            for s, v in zip(p, (trig.definitions[p[0]], trig.definitions[p[1]]))}
    for _ in range(len(kmodel.q)):
        new = expr.xreplace(sums)
        if new == expr:
            break
        expr = new
    return expand(expr)


def pair(kmodel: KinematicModel, joint: int) -> tuple[sympy.Symbol, sympy.Symbol]:
    """(c_k, s_k) of one joint."""
    return kmodel.trig.pairs[(joint,)]


def inverse(t) -> sympy.Matrix:
    """The inverse of a rigid transform (4x4): R^T and -R^T p."""
    t = sympy.Matrix(t)
    out = sympy.eye(4)
    out[:3, :3] = t[:3, :3].T
    out[:3, 3] = -t[:3, :3].T * t[:3, 3]
    return out


def reduce_square(expr, c, s):
    """expr with s^2 -> 1 - c^2 everywhere, expanded."""
    return expand(expand(expr).subs(s ** 2, 1 - c ** 2))
