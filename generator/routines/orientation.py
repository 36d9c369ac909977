"""The orientation formulas (section 19.2) every language evaluates, written once.

The C, C++ and Python conversions print these expressions through their own
printers; what cannot be a formula (Shepperd's choice of pivot, the Euler
branches, the zero axis, the singular cos beta) stays in one template per
language, and tests/test_orientation.py holds the three to each other.
"""

from __future__ import annotations

import sympy

# Local names in the emitted functions.
W, X, Y, Z, S = sympy.symbols("w x y z s", real=True)        # quaternion, 2 / |quat|^2
CA, SA, CB, SB, CG, SG = sympy.symbols("ca sa cb sb cg sg", real=True)
CR, SR, CP, SP, CY, SY = sympy.symbols("cr sr cp sp cy sy", real=True)   # roll, pitch, yaw
C, V = sympy.symbols("c v", real=True)                        # cos theta, 1 - cos theta
WX, WY, WZ = sympy.symbols("wx wy wz", real=True)            # a column of J's angular rows


def _skew(x, y, z) -> sympy.Matrix:
    return sympy.Matrix([[0, -z, y], [z, 0, -x], [-y, x, 0]])


def _entries(m) -> tuple[sympy.Expr, ...]:
    return tuple(m[r, c] for r in range(m.shape[0]) for c in range(m.shape[1]))


def _rx(c, s) -> sympy.Matrix:
    return sympy.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(c, s) -> sympy.Matrix:
    return sympy.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(c, s) -> sympy.Matrix:
    return sympy.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def quat_to_rot() -> tuple[sympy.Expr, ...]:
    """R row-major from (w, x, y, z) and s = 2 / |quat|^2: eq. 19.16 with +2 eta S(eps)
    (the chapter prints -, see docs/errata.md), I + s (w S(eps) + S(eps)^2), which is
    a rotation for any non-zero quaternion."""
    e = _skew(X, Y, Z)
    return _entries(sympy.eye(3) + S * (W * e + e * e))


def euler_to_rot() -> tuple[sympy.Expr, ...]:
    """R = Rx(alpha) Ry(beta) Rz(gamma) row-major in ca, sa, ... (eq. 19.18)."""
    return _entries(_rx(CA, SA) * _ry(CB, SB) * _rz(CG, SG))


def rpy_to_rot() -> tuple[sympy.Expr, ...]:
    """R = Rz(yaw) Ry(pitch) Rx(roll) row-major in cr, sr, cp, sp, cy, sy: URDF's
    fixed-axis roll, pitch, yaw (the XYZ Euler angles of R^T, negated)."""
    return _entries(_rz(CY, SY) * _ry(CP, SP) * _rx(CR, SR))


def axis_angle_to_rot() -> tuple[sympy.Expr, ...]:
    """R row-major about the unit axis (x, y, z) with c, s of theta and v = 1 - c:
    c I + v r r^T + s S(r), eq. 19.9 with +s S(r) (the chapter prints -)."""
    r = sympy.Matrix([X, Y, Z])
    return _entries(C * sympy.eye(3) + V * r * r.T + S * _skew(X, Y, Z))


def euler_rates() -> tuple[sympy.Expr, ...]:
    """phi_dot = T(phi)^-1 omega for XYZ Euler angles (eq. 19.67-19.69): one column
    (wx, wy, wz) of J's angular rows becomes the column of Ja. omega = T(phi) phi_dot
    with T's columns x, Rx(alpha) y, Rx(alpha) Ry(beta) z; det T = cb (ca^2 + sa^2 = 1)."""
    t = sympy.Matrix([[1, 0, SB], [0, CA, -SA * CB], [0, SA, CA * CB]])

    def unit(e):        # ca^2 + sa^2 = 1
        return sympy.expand(sympy.expand(e).subs(SA ** 2, 1 - CA ** 2))

    det = unit(t.det())
    assert det == CB, det
    out = []
    for numerator in t.adjugate() * sympy.Matrix([WX, WY, WZ]):
        # what cb divides, divided; the rest over cb: wx + sb (sa wy - ca wz) / cb
        quotient, rest = sympy.div(unit(numerator), CB, CB)
        out.append(quotient + sympy.factor(rest) / CB)
    return tuple(out)
