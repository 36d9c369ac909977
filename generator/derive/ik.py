"""Closed-form inverse kinematics by decoupling (section 19.4): the analysis.

For a 6-joint arm whose last three axes meet in a point (a spherical wrist,
eq. 19.37), the wrist centre depends on q1..q3 only. Its equations are
solved by equation types rather than by formulas for one robot:

  1. In frame 1 the wrist centre is f(q2, q3); frame 0 sees Rz(theta1) (f + d1 z).
     One of f_x, f_y must be constant (a shoulder offset, or 0): that row is
     X s1 + Y c1 = Z in theta1 (two solutions).
  2. The other row and the z row give A = f_i(q2, q3), B = f_z(q2, q3), and
     A^2 + B^2 must not depend on q2 (joints 2, 3 act in one plane): that is
     X s3 + Y c3 = Z for a revolute joint 3 (eq. 19.41-19.42), a quadratic in
     d3 for a prismatic one (two solutions).
  3. f_i and f_z are linear in (c2, s2): a 2x2 system gives theta2.
  4. The wrist: M = 0R3^T 0R6 = 3R6(q4, q5, q6); the entry of 3R6 that is +-c5
     gives c5, its column s5 (c4, s4): q5 (two branches, s5 from the column's norm,
     accurate near 0) and q4 (eq. 19.44-19.52); q6 then from Rz(q6) = Rx(alpha6)^T
     3R5(q4, q5)^T M, which stays exact near s5 = 0, where the row would not. Where
     s5 = 0 only q4 +- q6 is defined: q4 is set to 0 and it is reported.

Joint offsets change no axis: the analysis runs on the same robot with every
offset removed, so it solves for theta_i (d_i for a prismatic joint), and the
emitted code subtracts each joint's whole offset. On the robot itself a
quarter-turn offset would turn the wrist's c5 into s5 and hide the structure.

Anything else gets a plan with the reason, and no IK is emitted.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import sympy

from .jacobian import Frames
from .model import KinematicModel, build
from ..algebra.poly import expand


@dataclass
class Plan:
    reason: str | None = None                  # why there is no closed form, or None
    front: tuple | None = None                 # (alpha1, a1) of Rx Tx before Rz(theta1), modified DH
    standard: bool = False
    p64: list = field(default_factory=list)    # wrist centre in frame 6 (constant)
    shoulder: tuple = ()                       # constants subtracted from A, B
    q1_row: str = ""                           # "x" or "y": the row with a constant
    q1_const: sympy.Expr | None = None         # f_y (or f_x), the constant
    g: dict = field(default_factory=dict)      # A^2 + B^2 = K0 + K1 s3 + K2 c3 (or in d3)
    prismatic3: bool = False
    linear2: dict = field(default_factory=dict)  # f_i, f_z = a c2 + b s2 + e, coefficients
    r03: sympy.Matrix | None = None            # 0R3 in c1, s1, c2, s2, c3, s3 (d3)
    wrist: dict = field(default_factory=dict)
    r35: sympy.Matrix | None = None            # 3R5 in c4, s4, c5, s5
    alpha6: sympy.Expr | None = None
    model: KinematicModel | None = None        # the robot without offsets, analysed


def without_offsets(kmodel: KinematicModel) -> KinematicModel:
    """The same robot with every joint offset 0: its joint variables are theta_i, d_i."""
    spec = kmodel.spec
    zero = sympy.Integer(0)
    joints = tuple(dataclasses.replace(j, offset=zero) for j in spec.joints)
    return build(dataclasses.replace(spec, joints=joints))


def _single(kmodel: KinematicModel, expr: sympy.Expr) -> sympy.Expr:
    """expr with every angle-sum symbol (c23) replaced by its definition in single joints."""
    trig = kmodel.trig
    sums = {s: v for atoms, pair in trig.pairs.items() if len(atoms) > 1
            for s, v in zip(pair, (trig.definitions[pair[0]], trig.definitions[pair[1]]))}
    for _ in range(len(kmodel.q)):
        new = expr.xreplace(sums)
        if new == expr:
            break
        expr = new
    return expand(expr)


def _pair(kmodel, joint):
    return kmodel.trig.pairs[(joint,)]


def _reduce_square(expr, c, s):
    """expr with s^2 -> 1 - c^2 everywhere, expanded."""
    return expand(expand(expr).subs(s ** 2, 1 - c ** 2))


def plan(robot: KinematicModel) -> Plan:
    """The closed-form analysis of `robot`, done on `without_offsets(robot)`."""
    kmodel = without_offsets(robot)
    spec = kmodel.spec
    out = Plan(model=kmodel)
    if spec.ndof != 6:
        out.reason = f"{spec.ndof} joints: closed-form IK is for 6-joint arms (redundant and " \
                     f"deficient ones need numerical IK)"
        return out
    j = spec.joints
    values = spec.values

    def zero(e):
        return sympy.simplify(e.xreplace(values)) == 0

    if spec.convention == "modified":     # frames 4, 5, 6 share their origin
        spherical = zero(j[4].a) and zero(j[4].d) and zero(j[5].a) and zero(j[5].d)
    else:                                 # z3, z4, z5 meet at the origin of frame 4
        spherical = zero(j[3].a) and zero(j[4].a) and zero(j[4].d)
    if not all(x.revolute for x in j[3:]) or not spherical:
        out.reason = "no spherical wrist: axes 4, 5, 6 do not meet in one point (eq. 19.37)"
        return out
    if not (j[0].revolute and j[1].revolute):
        out.reason = "joints 1 and 2 must be revolute for the decoupled solver"
        return out
    frames = Frames(kmodel)
    out.standard = spec.convention == "standard"
    p64 = [_single(kmodel, e) for e in frames(6, 4)[:3, 3]]
    if any(e.free_symbols & set(kmodel.trig.definitions) for e in p64):
        out.reason = "the wrist centre moves with q5 or q6 (a6 != 0): no spherical wrist"
        return out
    out.p64 = p64
    # 0T1 = Front Rz(theta1) Back: modified Rx(a1) Tx(a1) | Rz | Tz(d1); standard
    # Rz | Tz(d1) Tx(a1) Rx(alpha1). With u = Front^-1 pw: Rz(theta1)^T u = Back f = g.
    ca, sa = sympy.cos(j[0].alpha), sympy.sin(j[0].alpha)
    rx = sympy.Matrix([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    f = sympy.Matrix([_single(kmodel, e) for e in frames(1, 4)[:3, 3]])
    if out.standard:
        out.front = None
        g = sympy.Matrix([j[0].a, 0, j[0].d]) + rx * f
    else:
        out.front = (j[0].alpha, j[0].a)
        g = f + sympy.Matrix([0, 0, j[0].d])
    g = [expand(e) for e in g]
    q23 = {*_pair(kmodel, 2)} | ({*_pair(kmodel, 3)} if j[2].revolute else {kmodel.q[2]})
    free = [bool(e.free_symbols & q23) for e in g]
    if not free[1]:
        out.q1_row, other = "y", 0
    elif not free[0]:
        out.q1_row, other = "x", 1
    else:
        out.reason = "the wrist centre has no coordinate in frame 1 that q2, q3 leave " \
                     "constant: the first joint does not decouple"
        return out
    out.q1_const = g[0] if out.q1_row == "x" else g[1]
    c2, s2 = _pair(kmodel, 2)

    def split(e):       # (constant part, the part that moves with q2, q3)
        terms = sympy.Add.make_args(e)
        const = sympy.Add(*[t for t in terms if not t.free_symbols & q23])
        return const, expand(e - const)

    (ka, fa), (kz, fz) = split(g[other]), split(g[2])
    out.shoulder = (ka, kz)     # A - ka, B - kz: relative to the shoulder point
    g = _reduce_square(fa ** 2 + fz ** 2, c2, s2)
    if g.free_symbols & {c2, s2}:
        out.reason = "A^2 + B^2 depends on q2: joints 2 and 3 do not act in one plane"
        return out
    out.prismatic3 = not j[2].revolute
    if out.prismatic3:
        dsym = sympy.Symbol("d3v", real=True)     # d3 = q3 + offset
        poly = sympy.Poly(expand(g.xreplace({kmodel.q[2]: dsym - j[2].offset})), dsym)
        if poly.degree() > 2 or poly.free_symbols & q23:
            out.reason = "the prismatic joint 3 does not enter A^2 + B^2 as a quadratic"
            return out
        coeffs = dict(zip(range(poly.degree(), -1, -1), poly.all_coeffs()))
        zero = sympy.Integer(0)
        out.g = {"K0": coeffs.get(0, zero), "K1": coeffs.get(1, zero), "K2": coeffs.get(2, zero),
                 "d": dsym}
    else:
        c3, s3 = _pair(kmodel, 3)
        g = _reduce_square(g, c3, s3)
        p = sympy.Poly(g, c3, s3)
        if p.total_degree() > 1:
            out.reason = "A^2 + B^2 is not of the form K0 + K1 s3 + K2 c3"
            return out
        out.g = {"K0": p.coeff_monomial(1), "K1": p.coeff_monomial(s3), "K2": p.coeff_monomial(c3)}
    linear = {}
    for name, e in (("a", fa), ("z", fz)):
        p = sympy.Poly(e, c2, s2)
        if p.total_degree() > 1:
            out.reason = "the wrist centre is not linear in (c2, s2)"
            return out
        linear[name] = (p.coeff_monomial(c2), p.coeff_monomial(s2), p.coeff_monomial(1))
    out.linear2 = linear
    out.r03 = sympy.Matrix(3, 3, lambda r, c: _single(kmodel, frames(0, 3)[r, c]))
    w = frames(3, 6)[:3, :3]
    c4, s4 = _pair(kmodel, 4)
    c5, s5 = _pair(kmodel, 5)
    c6, s6 = _pair(kmodel, 6)
    wrist = None
    for i in range(3):
        for k in range(3):
            for sign in (1, -1):
                if expand(w[i, k] - sign * c5) == 0:
                    wrist = (i, k, sign)
    if wrist is None:
        out.reason = "the wrist has no entry +-c5 (are axes 4 and 6 parallel at q5 = 0?)"
        return out
    i, k, sign = wrist
    column, row = {}, {}
    for r in range(3):
        if r == i:
            continue
        for name, sym in (("c4", c4), ("s4", s4)):
            for sg in (1, -1):
                if expand(w[r, k] - sg * s5 * sym) == 0:
                    column[name] = (r, sg)
    for c in range(3):
        if c == k:
            continue
        for name, sym in (("c6", c6), ("s6", s6)):
            for sg in (1, -1):
                if expand(w[i, c] - sg * s5 * sym) == 0:
                    row[name] = (c, sg)
    if len(column) != 2 or len(row) != 2:
        out.reason = "the wrist's row and column of c5 are not s5 (c4, s4) and s5 (c6, s6)"
        return out
    out.wrist = {"i": i, "k": k, "sign": sign, "column": column, "row": row}
    out.r35 = sympy.Matrix(frames(3, 5)[:3, :3])
    out.alpha6 = j[5].alpha
    return out
