"""The arm's three joints from the wrist centre (section 19.4, eq. 19.41-19.42).

In frame 1 the wrist centre is f(q2, q3); frame 0 sees Rz(theta1) (f + d1 z).
One of f_x, f_y must be constant (a shoulder offset, or 0): that row is
X s1 + Y c1 = Z in theta1 (two solutions). The other row and the z row give
A = f_i(q2, q3), B = f_z(q2, q3), and A^2 + B^2 must not depend on q2 (joints 2
and 3 act in one plane): X s3 + Y c3 = Z for a revolute joint 3, a quadratic in
d3 for a prismatic one (two solutions). f_i and f_z are linear in (c2, s2): a
2x2 system gives theta2.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from ..jacobian import Frames
from ..model import KinematicModel
from .common import pair, reduce_square, single
from ...algebra.poly import expand


@dataclass(frozen=True)
class Linear:
    """f = c c2 + s s2 + e, the coefficients in q3 (or d3)."""
    c: sympy.Expr
    s: sympy.Expr
    e: sympy.Expr


@dataclass(frozen=True)
class Arm:
    p64: tuple[sympy.Expr, ...]          # the wrist centre in frame 6 (constant)
    front: tuple | None                  # (alpha1, a1) of Rx Tx before Rz(theta1), modified DH
    q1_row: str                          # "x" or "y": the row of f that q2, q3 leave constant
    q1_const: sympy.Expr                 # that row's value
    shoulder: tuple[sympy.Expr, sympy.Expr]   # constants subtracted from A, B
    # A^2 + B^2 = K0 + K1 s3 + K2 c3, or K0 + K1 d3 + K2 d3^2 (prismatic joint 3)
    k0: sympy.Expr
    k1: sympy.Expr
    k2: sympy.Expr
    d3: sympy.Symbol | None              # the prismatic joint's d3 = q3 + offset, or None
    a: Linear                            # A - shoulder[0]
    z: Linear                            # B - shoulder[1]
    r03: sympy.ImmutableMatrix           # 0R3 in c1, s1, c2, s2, c3, s3 (or d3)

    @property
    def prismatic3(self) -> bool:
        return self.d3 is not None


def solve_arm(kmodel: KinematicModel, frames: Frames) -> Arm | str:
    """The arm's equations, or why they do not decouple."""
    j = kmodel.spec.joints
    p64 = tuple(single(kmodel, e) for e in frames(6, 4)[:3, 3])
    if any(e.free_symbols & set(kmodel.trig.definitions) for e in p64):
        return "the wrist centre moves with q5 or q6 (a6 != 0): no spherical wrist"
    # 0T1 = Front Rz(theta1) Back: modified Rx(a1) Tx(a1) | Rz | Tz(d1); standard
    # Rz | Tz(d1) Tx(a1) Rx(alpha1). With u = Front^-1 pw: Rz(theta1)^T u = Back f = g.
    ca, sa = sympy.cos(j[0].alpha), sympy.sin(j[0].alpha)
    rx = sympy.Matrix([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    f = sympy.Matrix([single(kmodel, e) for e in frames(1, 4)[:3, 3]])
    if kmodel.spec.convention == "standard":
        front = None
        g = sympy.Matrix([j[0].a, 0, j[0].d]) + rx * f
    else:
        front = (j[0].alpha, j[0].a)
        g = f + sympy.Matrix([0, 0, j[0].d])
    g = [expand(e) for e in g]
    q23 = {*pair(kmodel, 2)} | ({*pair(kmodel, 3)} if j[2].revolute else {kmodel.q[2]})
    free = [bool(e.free_symbols & q23) for e in g]
    if not free[1]:
        q1_row, other = "y", 0
    elif not free[0]:
        q1_row, other = "x", 1
    else:
        return ("the wrist centre has no coordinate in frame 1 that q2, q3 leave "
                "constant: the first joint does not decouple")
    q1_const = g[0] if q1_row == "x" else g[1]
    c2, s2 = pair(kmodel, 2)

    def split(e):       # (constant part, the part that moves with q2, q3)
        terms = sympy.Add.make_args(e)
        const = sympy.Add(*[t for t in terms if not t.free_symbols & q23])
        return const, expand(e - const)

    (ka, fa), (kz, fz) = split(g[other]), split(g[2])
    squares = reduce_square(fa ** 2 + fz ** 2, c2, s2)
    if squares.free_symbols & {c2, s2}:
        return "A^2 + B^2 depends on q2: joints 2 and 3 do not act in one plane"
    d3 = None
    if not j[2].revolute:
        d3 = sympy.Symbol("d3v", real=True)     # d3 = q3 + offset
        poly = sympy.Poly(expand(squares.xreplace({kmodel.q[2]: d3 - j[2].offset})), d3)
        if poly.degree() > 2 or poly.free_symbols & q23:
            return "the prismatic joint 3 does not enter A^2 + B^2 as a quadratic"
        coeffs = dict(zip(range(poly.degree(), -1, -1), poly.all_coeffs()))
        zero = sympy.Integer(0)
        k0, k1, k2 = (coeffs.get(k, zero) for k in range(3))
    else:
        c3, s3 = pair(kmodel, 3)
        p = sympy.Poly(reduce_square(squares, c3, s3), c3, s3)
        if p.total_degree() > 1:
            return "A^2 + B^2 is not of the form K0 + K1 s3 + K2 c3"
        k0, k1, k2 = p.coeff_monomial(1), p.coeff_monomial(s3), p.coeff_monomial(c3)
    linear = []
    for e in (fa, fz):
        p = sympy.Poly(e, c2, s2)
        if p.total_degree() > 1:
            return "the wrist centre is not linear in (c2, s2)"
        linear.append(Linear(p.coeff_monomial(c2), p.coeff_monomial(s2), p.coeff_monomial(1)))
    r03 = sympy.ImmutableMatrix(3, 3, lambda r, c: single(kmodel, frames(0, 3)[r, c]))
    return Arm(p64=p64, front=front, q1_row=q1_row, q1_const=q1_const, shoulder=(ka, kz),
               k0=k0, k1=k1, k2=k2, d3=d3, a=linear[0], z=linear[1], r03=r03)
