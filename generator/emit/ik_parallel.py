"""The IK of the three-parallel-axes class (derive/ik/parallel.py) as printed
expressions: each step's coefficients in the run-time quantities, with the robot's
constants substituted exactly, so that a UR's zero and unit terms vanish from the
code instead of being multiplied at run time."""

from __future__ import annotations

import sympy

from ..algebra import exprtools
from ..derive.derived import Derived
from ..derive.ik.common import inverse
from .numeric_ik import reach
from .ik_terms import Terms

S = sympy.Symbol
# The pose T's columns n, s, a and position p (the textbook's names).
POSE = sympy.Matrix(4, 4, lambda r, c: S(f"{'nsap'[c]}{'xyz'[r]}", real=True) if r < 3
                    else (1 if c == 3 else 0))
# R' = the rotation of C0^-1 T C6^-1, W its position.
RP = sympy.Matrix(3, 3, lambda r, c: S(f"r{r + 1}{c + 1}", real=True))
W = sympy.Matrix([S(f"w{x}", real=True) for x in "xyz"])
C1, S1, C5, S5, C6, S6, C3, S3 = sympy.symbols("c1 s1 c5 s5 c6 s6 c3 s3", real=True)
CPHI, SPHI, PHI, TH2, TH3 = sympy.symbols("cphi sphi phi theta2 theta3", real=True)
MX, MY, MZ = sympy.symbols("mx my mz", real=True)


def _rz(c, s):
    return sympy.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _rx(angle):
    c, s = sympy.cos(angle), sympy.sin(angle)
    return sympy.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def _dot(u, v):
    return sum((x * y for x, y in zip(u, v)), sympy.Integer(0))


def context(derived: Derived, text, literal: str, reads: dict | None = None) -> dict:
    """`reads`: with --params struct, each parameter symbol -> the symbol printed as
    its run-time read (params->d4); then every constant is an expression in them."""
    spec, plan = derived.spec, derived.ik.parallel
    values = spec.values
    terms = Terms(spec, text, literal, reads)
    exact, raw, lit = terms.exact, terms.raw, terms.lit

    c0 = derived.kinematics.base * plan.front
    c6 = plan.back * derived.kinematics.tool
    reduced = inverse(c0) * POSE * inverse(c6)
    al = [exact(x) for x in plan.alpha]
    ca = [sympy.cos(x) for x in al]
    sa = [sympy.sin(x) for x in al]
    e, e2 = plan.e, plan.e2
    s = [exact(x) for x in plan.s]
    r23s = (s[0], e * s[1], e * s[2])
    u = sympy.Matrix([sa[0] * S1, -sa[0] * C1, ca[0]])
    m = RP.T * u
    # Rz(phi) = A^T R' B: A = Rz(th1) Rx(alpha1), B = Rz(-th6) Rx(alpha5)^T Rz(-th5) R234^T
    a_rot = _rz(C1, S1) * _rx(al[0])
    r234 = sympy.diag(1, e, e) * _rx(al[3])
    b_rot = _rz(C6, -S6) * _rx(al[4]).T * _rz(C5, -S5) * r234.T
    b_rot = b_rot.applyfunc(sympy.expand)
    rb = [RP * b_rot[:, k] for k in (0, 1)]
    # W in the frame before Rz(th2), less the third link Rz(phi) R23 s: the 2R's target
    v = sympy.Matrix([C1 * W[0] + S1 * W[1] - plan.a[0], -S1 * W[0] + C1 * W[1], W[2] - plan.d[0]])
    pw = _rx(al[0]).T * v
    target = (pw[0] - (CPHI * r23s[0] - SPHI * r23s[1]), pw[1] - (SPHI * r23s[0] + CPHI * r23s[1]))
    gx, gy = e * sa[3] * S5, e * (sa[3] * ca[4] * C5 + ca[3] * sa[4])
    a2, a3 = (exact(x) for x in plan.a[1:3])
    steps = dict(
        x1=exact(sa[0] * W[0]), y1=exact(-sa[0] * W[1]), z1=exact(plan.k - ca[0] * W[2]),
        m=[exact(x) for x in m],
        z5=exact(MZ - e * ca[3] * ca[4]),
        d5=exact(MX ** 2 + MY ** 2 + 2 * e * ca[3] * ca[4] * MZ - ca[3] ** 2 - ca[4] ** 2),
        y6=exact(MX * gy - MY * gx), x6=exact(MX * gx + MY * gy),
        phi_y=_dot(a_rot[:, 1], rb[0]) - _dot(a_rot[:, 0], rb[1]),
        phi_x=_dot(a_rot[:, 0], rb[0]) + _dot(a_rot[:, 1], rb[1]),
        ox=exact(target[0]), oy=exact(target[1]), vx=exact(pw[0]), vy=exact(pw[1]),
        k1=exact(plan.a[1] + plan.a[2] * C3), k2=exact(e2 * plan.a[2] * S3),
        theta4=exact(e * (PHI - TH2 - e2 * TH3)),
    )
    # theta5's second root has the same c5 and -s5 (X = 0 in its equation); where the
    # equations of theta6 and phi are odd in s5 (and in c6, s6), that branch's theta6
    # and phi are the first's + pi, with no atan2 of their own
    flip = {S5: -S5, C6: -C6, S6: -S6}
    mirror = all(sympy.expand(x.xreplace(flip) + x) == 0
                 for x in (steps["y6"], steps["x6"], steps["phi_y"], steps["phi_x"]))
    used = set().union(*(x.free_symbols for v in steps.values()
                         for x in (v if isinstance(v, list) else [v])))
    pose = [(name, exact(reduced[r, c])) for r in range(3) for c, name in enumerate(RP[r, :])
            if name in used]
    pose += [(W[r], exact(reduced[r, 3])) for r in range(3) if W[r] in used]
    used |= set().union(*(x.free_symbols for _, x in pose))
    y5 = -e * sa[3] * sa[4]
    printed = {key: [raw(x) for x in v] if isinstance(v, list) else raw(v)
               for key, v in steps.items()}
    return dict(
        printed,
        scale=terms.num(reach(derived)),     # > 0: a2, a3 != 0 in the class
        entries=[(str(POSE[r, c]), 4 * r + c) for r in range(3) for c in range(4)
                 if POSE[r, c] in used],
        pose=[(str(name), raw(x)) for name, x in pose],
        mirror=mirror,
        y5=lit(y5), y5_negative=bool(exprtools.number(y5, values) < 0),
        a2=lit(a2), a3=lit(a3), stretched=lit(abs(a2) + abs(a3)), folded=lit(abs(abs(a2) - abs(a3))),
        y3=lit(2 * a2 * a3), sq23=lit(a2 * a2 + a3 * a3),
        beta5=terms.beta(sympy.Integer(0), y5), beta3=terms.beta(sympy.Integer(0), 2 * a2 * a3),
        # the third link's in-plane part, turned by phi: the wrist case moves phi along it
        link=[lit(r23s[0]), lit(r23s[1])],
        link_norm=lit(sympy.sqrt(r23s[0] ** 2 + r23s[1] ** 2)),
    )
