"""Arms whose joint axes are all parallel (planar 2R and 3R, SCARA): the analysis.

Both conventions are rewritten as one chain of joint screws and constant parts,

    T = C0 [Rz(th_1) Tz(d_1) Tx(a'_1) Rx(alpha'_1)] ... [Rz(th_n) Tz(d_n)] Cn,

(modified DH: a'_i, alpha'_i are row i+1's, C0 = base Rx(alpha1) Tx(a1); standard:
row i's, Cn = row n's Tx Rx, then the tool). With every alpha'_i 0 or pi, and
Rx(pi) Rz(t) = Rz(-t) Rx(pi), the flips move to the end: with the signs
sigma_i = cos(alpha'_1) ... cos(alpha'_{i-1}),

    C0^-1 T Cn^-1 = prod_i [Rz(sigma_i th_i) Tz(sigma_i d_i) Tx(a'_i)] Rx(0 or pi).

Its yaw is phi = sum sigma_i th_i, its height sum sigma_i d_i, and its (x, y) a sum of
link vectors turned by partial sums. With the revolute joints R1 < R2 (< R3) and
psi_k = sigma th_Rk + gamma_k their turns (gamma_k: a prismatic joint's constant
theta before R_k):

    (x, y) = b0 + Rz(psi1) l1 + Rz(psi1 + psi2) l2 (+ Rz(phi) l3'),  phi = psi1 + psi2 (+ psi3) + rho.

The steps, each an equation type: the prismatic joint (at most one) from the
height; psi2 from |(x, y) - b0 (- Rz(phi) l3')|^2, X s + Y c = Z (the law of cosines
of a planar 2R); psi1 by atan2; psi3 from phi. The pose's components the arm cannot
set must match: the tilt always, the height without a prismatic joint, the yaw
with two revolute joints.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from ..model import KinematicModel
from ..kinematics import chain_product
from .parallel import _rx, _translation

CLASS = "all axes parallel"


@dataclass(frozen=True)
class Planar:
    revolute: tuple[int, ...]          # the revolute joints' indices (0-based): 2 or 3
    prismatic: int | None              # the prismatic joint's index, or None
    sigma: tuple[int, ...]             # sigma_i of every joint: +-1
    flip: int                          # the final Rx(0 or pi): cos of it, +-1
    gamma: tuple[sympy.Expr, ...]      # the constant turn before each revolute joint
    rho: sympy.Expr                    # the constant turn after the last one
    b0: tuple[sympy.Expr, sympy.Expr]  # the links before R1
    links: tuple[tuple[sympy.Expr, sympy.Expr], ...]   # l1, l2 (, l3' = Rz(-rho) l3)
    height: sympy.Expr                 # sum of sigma_i d_i over the constant d's, and the tool's F bz
    front: sympy.ImmutableMatrix       # C0 after the base
    back: sympy.ImmutableMatrix        # the rotation of Cn tool (its translation is in the last link)

    @property
    def task(self) -> str:
        """The pose components the arm sets."""
        names = ["x", "y"] + (["z"] if self.prismatic is not None else [])
        return ", ".join(names + (["yaw"] if len(self.revolute) == 3 else []))


def _rows(spec):
    """(a'_i, alpha'_i) for i = 1..n (the last 0, 0), front, back, and the robot file's
    row of each alpha'_i."""
    j, n = spec.joints, spec.ndof
    zero = sympy.Integer(0)
    if spec.convention == "modified":
        rows = [(j[i + 1].a, j[i + 1].alpha) for i in range(n - 1)]
        front, back, shift = _rx(j[0].alpha) * _translation(x=j[0].a), sympy.eye(4), 2
    else:
        rows = [(j[i].a, j[i].alpha) for i in range(n - 1)]
        front, back, shift = sympy.eye(4), _translation(x=j[n - 1].a) * _rx(j[n - 1].alpha), 1
    return rows + [(zero, zero)], sympy.ImmutableMatrix(front), sympy.ImmutableMatrix(back), shift


def _turned(angle, x):
    return (sympy.cos(angle) * x, sympy.sin(angle) * x)


def solve_planar(kmodel: KinematicModel) -> Planar | str:
    """The class's constants, or why the robot is not in it."""
    spec = kmodel.spec
    values = spec.values

    def zero(e) -> bool:
        return sympy.simplify(e.xreplace(values)) == 0

    n = spec.ndof
    revolute = tuple(i for i, x in enumerate(spec.joints) if x.revolute)
    prismatic = [i for i, x in enumerate(spec.joints) if not x.revolute]
    if not 2 <= n <= 4 or len(revolute) not in (2, 3) or len(prismatic) > 1:
        return (f"{len(revolute)} revolute and {len(prismatic)} prismatic joints: the class is "
                "2 or 3 revolute joints and at most one prismatic")
    rows, front, back, shift = _rows(spec)
    for i, (_, alpha) in enumerate(rows[:-1]):
        if not zero(sympy.sin(alpha)):
            return (f"axes {i + 1} and {i + 2} are not parallel (alpha of row {i + shift} is "
                    "not 0 or pi)")
    sign, sigma = 1, []
    height, turn = sympy.Integer(0), sympy.Integer(0)
    vectors, gamma = [], []
    vector = [sympy.Integer(0), sympy.Integer(0)]
    for i, joint in enumerate(spec.joints):
        sigma.append(sign)
        if joint.revolute:            # a new segment starts at a revolute joint
            vectors.append(tuple(vector))
            gamma.append(turn)
            turn, vector = sympy.Integer(0), [sympy.Integer(0), sympy.Integer(0)]
            height += sign * joint.d
        else:
            turn += sign * joint.theta
        a, alpha = rows[i]
        dx, dy = _turned(turn, a)
        vector = [vector[0] + dx, vector[1] + dy]
        if i < n - 1:
            sign *= 1 if sympy.cos(alpha).xreplace(values) > 0 else -1
    flip = sign                       # the flips of rows 1..n-1: the final Rx(0 or pi)
    # B = Cn tool: its translation, seen through Rz(phi) F, ends the last link
    tool = back * chain_product(list(kmodel.tool), kmodel.trig)
    bx, by, bz = tool[0, 3], flip * tool[1, 3], flip * tool[2, 3]
    dx, dy = sympy.cos(turn) * bx - sympy.sin(turn) * by, sympy.sin(turn) * bx + sympy.cos(turn) * by
    vectors.append((vector[0] + dx, vector[1] + dy))
    height += bz
    b0, links = vectors[0], vectors[1:]
    if len(revolute) == 3:            # l3' = Rz(-rho) l3: turned by phi, not psi1 + psi2 + psi3
        c, s = sympy.cos(turn), sympy.sin(turn)
        x, y = links[2]
        links[2] = (c * x + s * y, -s * x + c * y)
    for k, (x, y) in enumerate(links[:2]):
        if zero(x) and zero(y):
            after = (f"joints {revolute[k] + 1} and {revolute[k + 1] + 1}" if k + 1 < len(revolute)
                     else f"joint {revolute[k] + 1} and the tool")
            return f"degenerate: no link between the revolute {after}"
    return Planar(revolute=revolute, prismatic=prismatic[0] if prismatic else None,
                  sigma=tuple(sigma), flip=flip, gamma=tuple(gamma), rho=turn, b0=b0,
                  links=tuple(links), height=height, front=front,
                  back=sympy.ImmutableMatrix(tool[:3, :3]))
