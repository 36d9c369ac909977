"""6R arms with axes 2, 3, 4 parallel and axes 5, 6 meeting (Pieper's other case: the
Universal Robots family): the analysis.

Both conventions are first rewritten as one chain of constant transforms between the
joint rotations ("screw form"):

    T = C0 Rz(th1) C1 Rz(th2) C2 Rz(th3) C3 Rz(th4) C4 Rz(th5) C5 Rz(th6) C6,
    C_i = Tz(d_i) Tx(a_i) Rx(alpha_i), i = 1..5.

Standard DH: C_i is row i, C0 the base, C6 = row 6's Tz Tx Rx, then the tool.
Modified DH: C_i = (alpha, a of row i+1; d of row i), C0 = base Rx Tx of row 1,
C6 = Tz(d6), then the tool. With alpha2, alpha3 in {0, pi} (e2, e3 = cos = +-1),
Rz(th2) C2 Rz(th3) C3 Rz(th4) turns by phi = th2 + e2 th3 + e2 e3 th4 about the
common direction u of axes 2-4, and the point W where axes 5 and 6 meet (a5 = 0)
satisfies u . W = K for every q. The steps, each an equation type:

  th1  X s1 + Y c1 = Z from u(th1) . W = K;
  th5  X s5 + Y c5 = Z from u . z6 (X = 0);
  th6  a pair (x, y) = Rz(th6)(a, b), atan2;
  phi  atan2 of Rz(phi) = (Rz(th1) Rx(alpha1))^T R' (Rx(alpha4) ... Rz(th6))^T;
  th3  the law of cosines of a planar 2R (a2, a3), th2 a pair, th4 from phi.

Only exact conditions of the robot file decide the class (zero lengths, twists of 0
or pi): a calibrated, off-nominal table is not in it.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from ..model import KinematicModel

CLASS = "three parallel axes"


@dataclass(frozen=True)
class Parallel:
    alpha: tuple[sympy.Expr, ...]     # screw form, i = 1..5
    a: tuple[sympy.Expr, ...]
    d: tuple[sympy.Expr, ...]
    e2: int                           # cos(alpha2), cos(alpha3): +-1
    e3: int
    front: sympy.ImmutableMatrix      # C0 = base front (modified: Rx(alpha) Tx(a) of row 1)
    back: sympy.ImmutableMatrix       # C6 = back tool (row 6's constant part)
    k: sympy.Expr                     # u . W, the same for every q
    s: tuple[sympy.Expr, ...]         # W in the frame before Rz(th4)

    @property
    def e(self) -> int:
        return self.e2 * self.e3


def _rx(angle) -> sympy.Matrix:
    c, s = sympy.cos(angle), sympy.sin(angle)
    return sympy.Matrix([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def _translation(x=0, z=0) -> sympy.Matrix:
    return sympy.Matrix([[1, 0, 0, x], [0, 1, 0, 0], [0, 0, 1, z], [0, 0, 0, 1]])


def screw_form(spec):
    """((alpha_i, a_i, d_i) for i = 1..n-1, front, back) of the chain above, for n joints."""
    j, n = spec.joints, spec.ndof
    if spec.convention == "modified":
        rows = tuple((j[i + 1].alpha, j[i + 1].a, j[i].d) for i in range(n - 1))
        front = _rx(j[0].alpha) * _translation(x=j[0].a)
        back = _translation(z=j[n - 1].d)
    else:
        rows = tuple((j[i].alpha, j[i].a, j[i].d) for i in range(n - 1))
        front = sympy.eye(4)
        back = _translation(z=j[n - 1].d) * _translation(x=j[n - 1].a) * _rx(j[n - 1].alpha)
    return rows, sympy.ImmutableMatrix(front), sympy.ImmutableMatrix(back)


def screw(alpha, a, d) -> sympy.Matrix:
    """C = Tz(d) Tx(a) Rx(alpha), the constant part between two joint rotations."""
    return _translation(z=d) * _translation(x=a) * _rx(alpha)


def solve_parallel(kmodel: KinematicModel) -> Parallel | str:
    """The class's constants, or why the robot is not in it."""
    spec = kmodel.spec
    values = spec.values

    def zero(e) -> bool:
        return sympy.simplify(e.xreplace(values)) == 0

    if spec.ndof != 6 or not all(x.revolute for x in spec.joints):
        return "not six revolute joints"
    rows, front, back = screw_form(spec)
    alpha, a, d = zip(*rows)
    shift = 1 if spec.convention == "modified" else 0

    def row(i):           # the robot file's row of screw-form alpha_i, a_i
        return f"row {i + shift}"

    for i in (2, 3):
        if not zero(sympy.sin(alpha[i - 1])):
            return f"axes 2, 3, 4 are not parallel (alpha of {row(i)} is not 0 or pi)"
    if not zero(a[4]):
        return f"axes 5 and 6 do not meet (a of {row(5)} is not 0)"
    for i, what in ((1, "axis 1 is parallel to axes 2-4"), (4, "axis 5 is parallel to axes 2-4"),
                    (5, "axes 5 and 6 coincide")):
        if zero(sympy.sin(alpha[i - 1])):
            return f"degenerate: {what} (alpha of {row(i)} is 0 or pi)"
    for i in (2, 3):
        if zero(a[i - 1]):
            return f"degenerate: a of {row(i)} is 0 (two of axes 2, 3, 4 coincide)"
    e2, e3 = (1 if sympy.cos(alpha[i]).xreplace(values) > 0 else -1 for i in (1, 2))
    s = (a[3], -d[4] * sympy.sin(alpha[3]), d[3] + d[4] * sympy.cos(alpha[3]))
    k = d[0] * sympy.cos(alpha[0]) + d[1] + e2 * d[2] + e2 * e3 * s[2]
    return Parallel(alpha=alpha, a=a, d=d, e2=e2, e3=e3, front=front, back=back, k=k, s=s)
