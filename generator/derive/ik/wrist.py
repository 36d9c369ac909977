"""The spherical wrist from M = 0R3^T 0R6 = 3R6(q4, q5, q6) (eq. 19.44-19.52).

The entry of 3R6 that is +-c5 gives c5, its column s5 (c4, s4): q5 (two
branches, s5 from the column's norm, accurate near 0) and q4; q6 then from
Rz(q6) = Rx(alpha6)^T 3R5(q4, q5)^T M, which stays exact near s5 = 0, where the
row would not. Where s5 = 0 only q4 +- q6 is defined: q4 is set to 0 and it is
reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from ..jacobian import Frames
from ..model import KinematicModel
from .common import pair
from ...algebra.poly import expand


@dataclass(frozen=True)
class Wrist:
    i: int                        # M[i, k] = sign c5
    k: int
    sign: int
    c4: tuple[int, int]           # (row r, sign g): M[r, k] = g s5 c4
    s4: tuple[int, int]
    c6: tuple[int, int]           # (column c, sign g): M[i, c] = g s5 c6
    s6: tuple[int, int]
    r35: sympy.ImmutableMatrix    # 3R5 in c4, s4, c5, s5
    alpha6: sympy.Expr


def solve_wrist(kmodel: KinematicModel, frames: Frames) -> Wrist | str:
    """Where c5, s5 c4, s5 s4 (and s5 c6, s5 s6) sit in 3R6, or why they do not."""
    w = frames(3, 6)[:3, :3]
    c4, s4 = pair(kmodel, 4)
    c5, s5 = pair(kmodel, 5)
    c6, s6 = pair(kmodel, 6)
    found = None
    for i in range(3):
        for k in range(3):
            for sign in (1, -1):
                if expand(w[i, k] - sign * c5) == 0:
                    found = (i, k, sign)
    if found is None:
        return "the wrist has no entry +-c5 (are axes 4 and 6 parallel at q5 = 0?)"
    i, k, sign = found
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
        return "the wrist's row and column of c5 are not s5 (c4, s4) and s5 (c6, s6)"
    return Wrist(i=i, k=k, sign=sign, c4=column["c4"], s4=column["s4"], c6=row["c6"],
                 s6=row["s6"], r35=sympy.ImmutableMatrix(frames(3, 5)[:3, :3]),
                 alpha6=kmodel.spec.joints[5].alpha)
