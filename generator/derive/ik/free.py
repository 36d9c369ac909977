"""7R arms solved with one joint given (IKFast's free joint): the analysis.

With the free joint's angle theta_f given, its Rz(theta_f) joins the constant parts
around it, and the chain of the other six is, in screw form (parallel.py),

    T = D0 Rz(v1) D1 Rz(v2) D2 Rz(v3) D3 Rz(v4) D4 Rz(v5) D5 Rz(v6) D6,

the D_k constant transforms (one of them a function of theta_f). The class: axes v1
and v2 meet in a point S, axes v4, v5, v6 in a point W, and the six are solved by
equation types:

  v3  |W - S| is moved by v3 alone (rotations about axes through S or W keep it):
      X s3 + Y c3 = Z (the law of cosines of the elbow);
  v2  the direction of W - S: Rz(v1) R1 Rz(v2) g(v3) = w, whose z row is
      X s2 + Y c2 = Z; v1 by atan2 (the spherical two-angle problem);
  v5  the orientation left, N = Rz(v4) R4 Rz(v5) R5 Rz(v6): N z = Rz(v4) R4 Rz(v5) R5 z
      is the same two-angle problem (v5, then v4); v6 by atan2 of the rest.

The iiwa with q3 given is such a chain as it stands (S: axes 1, 2, 3; W: 5, 6, 7).
The Panda with q7 given is one reversed: axes 1, 2, 3 meet, and 5 and 6, so
T^-1 = D6^-1 Rz(-v6) D5^-1 ... Rz(-v1) D0^-1 is solved instead (angles negated).
S, W and the D's of the pair and the triple must not depend on theta_f, so that the
class holds for every value of the free joint.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from ..model import KinematicModel
from .common import inverse
from .parallel import screw, screw_form

CLASS = "one free joint"
THETA_F = sympy.Symbol("theta_f", real=True)     # the free joint's theta (q_free + offset)


@dataclass(frozen=True)
class Free:
    joint: int                          # the free joint, 0-based
    reversed: bool                      # the chain solved is T^-1's (angles negated)
    order: tuple[int, ...]              # the joints of v1..v6 (0-based)
    chain: tuple[sympy.ImmutableMatrix, ...]   # D0..D6 of the chain solved, base and tool
                                        # not included (the emitter adds them), in THETA_F
    s0: sympy.Expr                      # S = (0, 0, s0) before Rz(v1), (0, 0, s1) after D1
    s1: sympy.Expr
    w3: sympy.Expr                      # W = (0, 0, w3) where Rz(v4) acts, (0, 0, w5) where Rz(v6)
    w5: sympy.Expr


def _rz(angle) -> sympy.Matrix:
    c, s = sympy.cos(angle), sympy.sin(angle)
    return sympy.Matrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def _chain(spec, free: int) -> tuple[list[sympy.Matrix], list[int]]:
    """D0..D6 and the joints of v1..v6 with joint `free` given, from the screw form
    C0 Rz(th1) C1 ... Rz(th7) C7 (base and tool not included)."""
    rows, front, back = screw_form(spec)
    constants = [sympy.Matrix(front)] + [screw(*row) for row in rows] + [sympy.Matrix(back)]
    chain, order = [constants[0]], []
    for i in range(spec.ndof):
        if i == free:
            chain[-1] = chain[-1] * _rz(THETA_F) * constants[i + 1]
        else:
            order.append(i)
            chain.append(constants[i + 1])
    return chain, order


def _meet(d, point=None):
    """Where the z axis of the frame d (given in a frame F) meets F's z axis, as its
    height on F's z axis; None where they are parallel or skew. With `point` (a height
    on F's z axis), whether d's z axis passes through it."""
    r, t = d[:3, 2], d[:3, 3]
    across = sympy.simplify(r[0] ** 2 + r[1] ** 2)
    if across == 0 or sympy.simplify(t[0] * r[1] - t[1] * r[0]) != 0:
        return None
    height = sympy.simplify(t[2] - (t[0] * r[0] + t[1] * r[1]) / across * r[2])
    if point is not None and sympy.simplify(height - point) != 0:
        return None
    return height


def _height(d, height):
    """The point (0, 0, height) of a frame seen from the frame d: its z, or None where
    it is not on d's z axis."""
    p = inverse(d) * sympy.Matrix([0, 0, height, 1])
    if sympy.simplify(p[0]) != 0 or sympy.simplify(p[1]) != 0:
        return None
    return sympy.simplify(p[2])


def _solve(chain, values) -> tuple | str:
    """(s0, s1, w3, w5) of a chain in the class, or why it is not."""
    numeric = [sympy.Matrix(d).xreplace(values) for d in chain]
    for k in (1, 4, 5):
        if numeric[k].has(THETA_F):
            return "the free joint sits inside the pair or the triple of meeting axes"
    s0 = _meet(numeric[1])
    if s0 is None:
        return "the first two axes do not meet"
    w3 = _meet(numeric[4])
    if w3 is None:
        return "the axes of the fourth and fifth joints do not meet"
    w4 = _height(numeric[4], w3)
    if w4 is None or _meet(numeric[5], w4) is None:
        return "the last three axes do not meet in one point"
    w5 = _height(numeric[5], w4)
    if w5 is None:
        return "the last three axes do not meet in one point"
    # the same points with the parameters kept (--params struct reads them)
    s0p, w3p = _meet(chain[1]), _meet(chain[4])
    w4p = _height(chain[4], w3p) if w3p is not None else None
    w5p = _height(chain[5], w4p) if w4p is not None else None
    s1p = _height(chain[1], s0p) if s0p is not None else None
    if None in (s0p, s1p, w3p, w5p) or any(e.has(THETA_F) for e in (s0p, s1p, w3p, w5p)):
        return "the meeting points depend on the free joint or on a calibrated length"
    # the elbow moves |W - S|: u = D3 W and m = R2^T (t2 - S) both off axis v3
    u = numeric[3] * sympy.Matrix([0, 0, w3, 1])
    m = numeric[2][:3, :3].T * (numeric[2][:3, 3] - sympy.Matrix([0, 0, _height(numeric[1], s0)]))
    probe = {THETA_F: sympy.Rational(7, 10)}
    if (sympy.N((u[0] ** 2 + u[1] ** 2).xreplace(probe)) < 1e-12
            or sympy.N((m[0] ** 2 + m[1] ** 2).xreplace(probe)) < 1e-12):
        return "the middle joint does not move the distance between the meeting points"
    return s0p, s1p, w3p, w5p


def candidates(spec) -> list[Free]:
    """Every way the robot is in the class: a free joint, the chain forward or reversed."""
    found = []
    for free in range(spec.ndof):
        for reverse in (False, True):
            attempt = _attempt(spec, free, reverse)
            if attempt is not None:
                found.append(attempt)
                break
    return found


def _attempt(spec, free: int, reverse: bool) -> Free | None:
    chain, order = _chain(spec, free)
    if reverse:
        chain = [inverse(d) for d in reversed(chain)]
        order = order[::-1]
    found = _solve(chain, spec.values)
    if isinstance(found, str):
        return None
    s0, s1, w3, w5 = found
    return Free(joint=free, reversed=reverse, order=tuple(order),
                chain=tuple(sympy.ImmutableMatrix(d) for d in chain), s0=s0, s1=s1, w3=w3, w5=w5)


def default_joint(spec) -> int | None:
    """The free joint the analysis picks: of those that leave the class with the middle
    joint as the elbow (else of all), the one nearest the middle (ties: the lower):
    where IKFast's users put it (the iiwa's q3, the Panda's q7). Giving the elbow
    itself (the Kinova Gen3's q4 fits, by its offsets) leaves an ill-conditioned arm."""
    found = candidates(spec)
    if not found:
        return None
    middle = (spec.ndof - 1) // 2
    natural = [f for f in found if f.order[2] == middle] or found
    return min(natural, key=lambda f: (abs(f.joint - middle), f.joint)).joint


def solve_free(kmodel: KinematicModel, joint: int | None = None) -> Free | str:
    """The class's constants with `joint` (0-based; None: the default) given, or why
    the robot is not in it."""
    spec = kmodel.spec
    if spec.ndof != 7 or not all(x.revolute for x in spec.joints):
        return "not seven revolute joints"
    if joint is None:
        joint = default_joint(spec)
        if joint is None:
            return ("no joint, once given, leaves six with two axes meeting in a point at "
                    "one end and three at the other (the iiwa's and the Panda's structure)")
    for reverse in (False, True):
        found = _attempt(spec, joint, reverse)
        if found is not None:
            return found
    return (f"with joint {joint + 1} given, the other six do not have two meeting axes at "
            f"one end and three at the other")
