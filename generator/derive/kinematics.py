"""Direct kinematics by the DH structure: link transforms, inverses, 0Tn, bTe.

No general-purpose simplifier is called on whole matrices. Consecutive
operations about a common Z axis (parallel revolute axes, eq. 19.24 with
alpha = 0) are folded into one planar motion whose rotation is an angle sum
(c23, s23) and whose translation is a sum of l_k (c_phi, s_phi) terms. The
chain is then multiplied from the tip back to the base, so each entry comes
out nested like the chapter's: c1 (c2 l3 - s23 d4).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from .model import PLANAR, KinematicModel, Op
from ..algebra.exprtools import collect
from ..algebra.poly import expand
from ..algebra.trig import Angle, TrigTable, constant_cos_sin, hoist_signs, is_full_turn, pythagorean

ZERO, ONE = sympy.Integer(0), sympy.Integer(1)
Rows = list  # 3 rows of 4 entries; the fourth row is [0, 0, 0, 1]


def _identity() -> Rows:
    return [[ONE if r == c else ZERO for c in range(4)] for r in range(3)]


def _rotation(kind: str, angle: sympy.Expr) -> Rows:
    c, s = constant_cos_sin(angle)
    if kind == "rx":
        rows = [[ONE, ZERO, ZERO], [ZERO, c, -s], [ZERO, s, c]]
    elif kind == "ry":
        rows = [[c, ZERO, s], [ZERO, ONE, ZERO], [-s, ZERO, c]]
    else:
        rows = [[c, -s, ZERO], [s, c, ZERO], [ZERO, ZERO, ONE]]
    return [row + [ZERO] for row in rows]


def _planar(ops: list[Op], trig: TrigTable) -> Rows:
    """Trans(x, y, z) Rot(Z, phi) for a run of operations about one Z axis."""
    phi, x, y, z = Angle(), ZERO, ZERO, ZERO
    for op in ops:
        if op.kind == "rz":
            phi = phi + op.value
            continue
        c, s = trig.cos_sin(phi)
        if op.kind == "tx":
            x, y = x + op.value * c, y + op.value * s
        elif op.kind == "ty":
            x, y = x - op.value * s, y + op.value * c
        else:
            z = z + op.value
    c, s = trig.cos_sin(phi)
    return [[c, -s, ZERO, x], [s, c, ZERO, y], [ZERO, ZERO, ONE, z]]


def _is_identity(op: Op) -> bool:
    return op.kind in ("rx", "ry") and is_full_turn(op.value)


def cross(u, v) -> list:
    """u x v for 3-vectors of expressions."""
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]


def _elements(ops, trig: TrigTable) -> list[Rows]:
    out, run = [], []
    for op in ops:
        if op.kind in PLANAR:
            run.append(op)
            continue
        if _is_identity(op):
            continue
        if run:
            out.append(_planar(run, trig))
            run = []
        out.append(_rotation(op.kind, op.value))
    if run:
        out.append(_planar(run, trig))
    return out


def _multiply(left: Rows, right: Rows) -> Rows:
    out = []
    for r in range(3):
        row = []
        for c in range(4):
            terms = [left[r][k] * right[k][c] for k in range(3)
                     if left[r][k] != 0 and right[k][c] != 0]
            if c == 3:
                terms.append(left[r][3])
            row.append(sympy.Add(*terms))
        out.append(row)
    return out


def _tidy(rows: Rows, trig: TrigTable) -> Rows:
    entries = [entry for row in rows for entry in row]
    functions = collect(entries, lambda e: isinstance(e, sympy.cos))
    pairs = trig.trig_pairs() + [(f, sympy.sin(f.args[0])) for f in functions]
    entries = hoist_signs([pythagorean(entry, pairs) for entry in entries])
    return [entries[4 * r: 4 * r + 4] for r in range(3)]


def _matrix(rows: Rows) -> sympy.ImmutableMatrix:
    return sympy.ImmutableMatrix(rows + [[ZERO, ZERO, ZERO, ONE]])


def chain_product(ops, trig: TrigTable) -> sympy.ImmutableMatrix:
    """The homogeneous transform of a list of operations, base to tip."""
    elements = _elements(ops, trig)
    if not elements:
        return _matrix(_identity())
    result = elements[-1]
    for element in reversed(elements[:-1]):
        result = _multiply(element, result)
    return _matrix(_tidy(result, trig))


def forward_frames(segments, trig: TrigTable) -> list[sympy.ImmutableMatrix]:
    """Prefix products, base to tip: frame k = frame k-1 times segment k.

    Each frame's entries are built from the previous frame's, so an FK and a
    Jacobian (eq. 19.57) evaluated on these frames share every product, the
    way a forward recursion does. Runs of operations about one Z axis are
    still folded into angle sums, also across frame boundaries.
    """
    frames, done, run = [], _identity(), []

    def current():
        return _multiply(done, _planar(run, trig)) if run else done

    for ops in segments:
        for op in ops:
            if op.kind in PLANAR:
                run.append(op)
                continue
            if _is_identity(op):
                continue
            done = _multiply(current(), _rotation(op.kind, op.value))
            run = []
        frames.append(_matrix(current()))
    return frames


def rotate_vectors(ops, trig: TrigTable, vectors) -> list[list[sympy.Expr]]:
    """R v for each 3-vector v, R being the rotation of `ops`, one factor at a time.

    Applying Rz(phi), then Rx(pi/2), ... in turn (innermost first) costs at
    most 4 mul + 2 add per planar factor and nothing for quarter turns, less
    than a full 3x3 product, and it keeps the chapter's nesting.
    """
    rotations = [op for op in ops if op.kind not in ("tx", "ty", "tz")]
    elements = _elements(rotations, trig)
    out = []
    for vector in vectors:
        v = list(vector)
        for element in reversed(elements):
            v = [sympy.Add(*[element[r][k] * v[k] for k in range(3)
                             if element[r][k] != 0 and v[k] != 0]) for r in range(3)]
        out.append(v)
    return out


def inverse(transform: sympy.ImmutableMatrix, trig: TrigTable) -> sympy.ImmutableMatrix:
    """[R^T, -R^T p] (eq. 19.25), tidied with c^2 + s^2 = 1."""
    rot = transform[:3, :3].T
    pos = -(rot * transform[:3, 3])
    rows = [[rot[r, c] for c in range(3)] + [expand(pos[r])] for r in range(3)]
    return _matrix(_tidy(rows, trig))


@dataclass(frozen=True)
class Kinematics:
    model: KinematicModel
    links: tuple[sympy.ImmutableMatrix, ...]     # i-1 T i
    inverses: tuple[sympy.ImmutableMatrix, ...]  # i T i-1
    fk_0n: sympy.ImmutableMatrix                 # 0 T n (eq. 19.28)
    fk: sympy.ImmutableMatrix                    # b T e (eq. 19.29)
    base: sympy.ImmutableMatrix                  # b T 0 (identity without a base)
    tool: sympy.ImmutableMatrix                  # n T e (identity without a tool)


def derive(model: KinematicModel) -> Kinematics:
    trig = model.trig
    links = tuple(chain_product(ops, trig) for ops in model.links)
    all_links = [op for ops in model.links for op in ops]
    return Kinematics(
        model=model,
        links=links,
        inverses=tuple(inverse(t, trig) for t in links),
        fk_0n=chain_product(all_links, trig),
        fk=chain_product(list(model.base) + all_links + list(model.tool), trig),
        base=chain_product(list(model.base), trig),
        tool=chain_product(list(model.tool), trig),
    )
