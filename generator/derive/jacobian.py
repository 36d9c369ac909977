"""Geometric Jacobians in any frame, Renaud's decomposition (eq. 19.57-19.65).

The simple factor iJ_{n,h} is built column by column from eq. 19.59: in
the frame of joint k's axis, a revolute column's linear part is
z x p = (-p_y, p_x, 0), with p the position of frame h's origin; it is
then rotated into frame i. Every factor comes from short chain products,
so entries stay as nested and short as the FK's. The base-frame Jacobian
is derived in several forms (eq. 19.65 with the tool's offset as in
eq. 19.61, for a few splits, and eq. 19.57 on prefix frames); `forms`
picks the cheapest.
"""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass

import sympy

from ..algebra import poly
from ..algebra.exprtools import minus_sign
from ..algebra.poly import expand
from .kinematics import chain_product, cross, forward_frames, rotate_vectors
from .model import KinematicModel, axis_frame, frame_ops
from ..algebra.trig import hoist_signs, reduce_squares, shortest

ZERO = sympy.Integer(0)


def default_split(ndof: int) -> tuple[int, int]:
    """The chapter's choice i = int(n/2), h = int(n/2) + 1, kept inside 0..n."""
    i = ndof // 2
    return i, min(i + 1, ndof)


class Frames:
    """Memoised iTk between link frames of one model."""

    def __init__(self, kmodel: KinematicModel):
        self.model = kmodel
        self.cache: dict[tuple[int, int], sympy.ImmutableMatrix] = {}

    def __call__(self, i: int, k: int) -> sympy.ImmutableMatrix:
        if (i, k) not in self.cache:
            if i > k:
                # iRk is the transpose of kRi; the position needs the inverse chain.
                forward = self(k, i)
                position = chain_product(frame_ops(self.model, i, k), self.model.trig)[:3, 3]
                rotation = forward[:3, :3].T
                self.cache[(i, k)] = sympy.ImmutableMatrix(
                    rotation.row_join(position).col_join(sympy.Matrix([[0, 0, 0, 1]])))
            else:
                self.cache[(i, k)] = chain_product(frame_ops(self.model, i, k), self.model.trig)
        return self.cache[(i, k)]

    def point(self, a: int, h: int) -> sympy.Matrix:
        """Origin of frame h in frame a; h = n + 1 stands for the end-effector frame e."""
        if h > self.model.ndof:
            return self.tool(a)[:3, 3]
        return self(a, h)[:3, 3]

    def tool(self, h: int) -> sympy.ImmutableMatrix:
        """hTe: frame h to the end-effector frame, tool included."""
        ops = frame_ops(self.model, h, self.model.ndof) + list(self.model.tool)
        return chain_product(ops, self.model.trig)


def renaud_factor(frames: Frames, i: int, h: int) -> sympy.ImmutableMatrix:
    """iJ_{n,h} (eq. 19.62): velocity of the point of link n at frame h's origin, in frame i."""
    kmodel = frames.model
    columns = []
    for joint in kmodel.spec.joints:
        a = axis_frame(kmodel, joint.index)
        rot = frames(i, a)[:3, :3]
        if joint.revolute:
            p = frames.point(a, h)
            linear = [-p[1] * rot[r, 0] + p[0] * rot[r, 1] for r in range(3)]
            angular = [rot[r, 2] for r in range(3)]
        else:
            linear = [rot[r, 2] for r in range(3)]
            angular = [ZERO] * 3
        columns.append(hoist_signs([shortest(e, kmodel.trig) for e in linear + angular]))
    return sympy.ImmutableMatrix(columns).T


def shift(jac: sympy.Matrix, offset) -> sympy.ImmutableMatrix:
    """[I -S(p); O I] J (eq. 19.61/19.63): move the reference point by p."""
    out = []
    for c in range(jac.shape[1]):
        v, w = list(jac[:3, c]), list(jac[3:, c])
        out.append([a + b for a, b in zip(v, cross(w, offset))] + w)   # v + w x p
    return sympy.ImmutableMatrix(out).T


def _reduced(matrix, trig, hoist: bool = True) -> sympy.ImmutableMatrix:
    """c^2 + s^2 = 1 in every sum of `matrix`, and (unless `hoist` is off) signs hoisted."""
    rows, cols = matrix.shape
    entries = reduce_squares(list(matrix), trig)
    return sympy.ImmutableMatrix(rows, cols, hoist_signs(entries) if hoist else entries)


def rotate(ops, trig, jac: sympy.Matrix) -> sympy.ImmutableMatrix:
    """blockdiag(R, R) J (eq. 19.60), R the rotation of the chain `ops`."""
    vectors = []
    for c in range(jac.shape[1]):
        vectors += [list(jac[:3, c]), list(jac[3:, c])]
    rotated = hoist_signs(reduce_squares([e for v in rotate_vectors(ops, trig, vectors) for e in v],
                                         trig))
    columns = [rotated[6 * c: 6 * c + 6] for c in range(jac.shape[1])]
    return sympy.ImmutableMatrix(columns).T


def _rotated_offset(rotation, position) -> list:
    return list(rotation * sympy.Matrix(position))


# The label of bJe by eq. 19.57 on the prefix frames bT0, bT1, ... (the forms'
# other labels name Renaud's product and its split).
DIRECT = "direct eq. 19.57"


@dataclass(frozen=True)
class Jacobians:
    i: int
    h: int
    renaud: sympy.ImmutableMatrix       # iJ_{n,h}
    at_e: sympy.ImmutableMatrix         # iJ_e: end-effector origin, frame i
    base: dict                          # form -> bJ_e (end-effector origin, base frame), by
                                        # eq. 19.65 with several splits and by eq. 19.57
    link_n: sympy.ImmutableMatrix       # 0J_n: origin of frame n, frame 0 (eq. 19.57)
    in_frames: dict                     # k -> kJ_e, end-effector origin, link frame k
    forward: tuple                      # bT0, bT1, ..., bTn, bTe by prefix products


def derive(kmodel: KinematicModel, split: tuple[int, int] | None = None,
           frames_wanted=()) -> Jacobians:
    n = kmodel.ndof
    i, h = split or default_split(n)
    frames = Frames(kmodel)
    renaud = renaud_factor(frames, i, h)
    # End-effector point: i p_he = iRh hp_e (eq. 19.64); h = n + 1 is e itself.
    trig = kmodel.trig
    at_e = renaud if h > n else _reduced(shift(renaud, _rotated_offset(
        frames(i, h)[:3, :3], frames.tool(h)[:3, 3])), trig)
    at_n = _reduced(shift(at_e, _rotated_offset(frames(i, n)[:3, :3], -frames.tool(n)[:3, 3])),
                    trig)
    in_frames = {k: rotate(frame_ops(kmodel, k, i), trig, at_e) for k in frames_wanted}
    base_ops = list(kmodel.base)
    forms = {f"renaud {i}J_{{{n},{h}}}": rotate(base_ops + frame_ops(kmodel, 0, i), trig, at_e)}
    # Renaud's product with the reference point at e itself (no shift factor) and a
    # frame near the base (a short front rotation) is often cheaper to evaluate.
    for k in sorted({0, min(1, n)}):
        label = f"renaud {k}J_{{{n},e}}"
        if label not in forms:
            forms[label] = rotate(base_ops + frame_ops(kmodel, 0, k), trig,
                                  renaud_factor(frames, k, n + 1))
    # Eq. 19.57 directly in the base frame, on prefix frames shared along the chain.
    forward = forward_frames([kmodel.base] + list(kmodel.links) + [kmodel.tool], trig)
    # Signs left as they are: this form shares its products with the prefix-frame FK.
    forms[DIRECT] = _reduced(geometric_from_frames(kmodel, forward), trig, hoist=False)
    return Jacobians(i=i, h=h, renaud=renaud, at_e=at_e, base=forms, forward=tuple(forward),
                     link_n=rotate(frame_ops(kmodel, 0, i), trig, at_n), in_frames=in_frames)


def geometric_from_frames(kmodel: KinematicModel, forward) -> sympy.ImmutableMatrix:
    """bJe by eq. 19.57 from the prefix frames bT0..bTn, bTe (axis z_k, origin p_k)."""
    pe = forward[-1][:3, 3]
    columns = []
    for joint in kmodel.spec.joints:
        t = forward[axis_frame(kmodel, joint.index)]
        z, p = t[:3, 2], t[:3, 3]
        if joint.revolute:
            columns.append(cross(z, pe - p) + list(z))
        else:
            columns.append(list(z) + [ZERO] * 3)
    return sympy.ImmutableMatrix(columns).T


@dataclass(frozen=True)
class Factor:
    expr: sympy.Expr
    multiplicity: int
    kind: str              # shoulder | elbow | wrist | mixed
    joints: tuple[int, ...]

    @property
    def condition(self) -> str:
        return f"{sympy.sstr(self.expr)} = 0"


@dataclass(frozen=True)
class Determinant:
    """det J = det iJ_{n,h} = constant * prod(factor ** multiplicity) (eq. 19.65, 19.70);
    or, past the budget, to be evaluated numerically (`bound` products estimated)."""
    constant: sympy.Expr | None
    factors: tuple[Factor, ...]
    bound: int = 0

    @property
    def numeric(self) -> bool:
        return self.constant is None

    @property
    def expr(self) -> sympy.Expr:
        return self.constant * sympy.Mul(*[f.expr ** f.multiplicity for f in self.factors])


DET_BUDGET = 2000       # products in the expansion (real arms: at most 48)


def expansion_bound(matrix) -> int:
    """An upper bound on the products of monomials the expanded determinant of a
    square matrix takes: the permanent of its entries' term counts."""
    n = matrix.shape[0]
    counts = []
    for r in range(n):
        row = []
        for c in range(n):
            try:
                row.append(len(poly.terms(matrix[r, c], budget=poly.Budget(DET_BUDGET))))
            except poly.NotPolynomial:
                row.append(DET_BUDGET + 1)
        counts.append(row)
    total = 0
    for perm in itertools.permutations(range(n)):
        product = 1
        for r in range(n):
            product *= counts[r][perm[r]]
            if not product:
                break
        total += product
    return total


def _joints_of(expr: sympy.Expr, kmodel: KinematicModel) -> tuple[int, ...]:
    atoms = {a: pair for a, pair in kmodel.trig.pairs.items()}
    by_symbol = {s: a for a, pair in atoms.items() for s in pair}
    joints = set()
    for symbol in expr.free_symbols:
        if symbol in by_symbol:
            joints |= set(by_symbol[symbol])
        elif symbol in kmodel.q:
            joints.add(kmodel.q.index(symbol) + 1)
    return tuple(sorted(joints))


def _kind(joints: tuple[int, ...], n: int) -> str:
    """Section 19.5.3's names, from the joints a factor involves and the chapter's
    split i = int(n/2) (never the split asked for): the wrist's joints come after
    frame i, the elbow is joint i alone, the shoulder the arm joints before it."""
    i = n // 2
    if all(j > i for j in joints):
        return "wrist"
    if joints == (i,):
        return "elbow"
    if all(1 < j for j in joints) and any(j < i for j in joints):
        return "shoulder"
    return "mixed"


def determinant(kmodel: KinematicModel, jac: Jacobians) -> Determinant:
    """Factored det J (both front factors of eq. 19.65 have det 1).

    Computed on Renaud's factor of the chapter's split, whatever split `jac` was
    derived with: factor_list sees c23 and c2 as unrelated symbols, so another
    split writes the same function over other shorthands and factors it
    differently. The constant is kept exact (9/50, sqrt(3)/2): lengths written
    as numbers make it a fraction. A robot whose J is rank-deficient everywhere
    gets constant 0 and no factors.
    """
    split = default_split(kmodel.ndof)
    renaud = jac.renaud if (jac.i, jac.h) == split else renaud_factor(Frames(kmodel), *split)
    bound = expansion_bound(renaud)
    if bound > DET_BUDGET:      # generic twists: gigabytes; emitted as LU of the Jacobian
        return Determinant(constant=None, factors=(), bound=bound)
    if _reduced_det(renaud, kmodel) == 0:
        return Determinant(constant=ZERO, factors=())
    # Lengths written as numbers are factored as symbols, their values put back after:
    # factor_list would scale a factor of numbers to integer coefficients (9 c2 - 8 s23
    # for 0.45 c2 - 0.4 s23), and its values, a distance to the singularity, with it.
    symbolic, values = _lengths_as_symbols(kmodel)
    if values:
        renaud = renaud_factor(Frames(symbolic), *split)
    constant, factors = sympy.factor_list(_reduced_det(renaud, kmodel))
    out, const = [], constant.xreplace(values)
    order = {"shoulder": 0, "elbow": 1, "wrist": 2, "mixed": 3}
    for factor, multiplicity in factors:
        factor = expand(factor.xreplace(values))
        joints = _joints_of(factor, kmodel)
        if not joints:
            const *= factor ** multiplicity
            continue
        factor = shortest(factor, kmodel.trig)
        if minus_sign(factor):
            factor, const = -factor, const * (-1) ** multiplicity
        out.append(Factor(factor, int(multiplicity), _kind(joints, kmodel.ndof), joints))
    out.sort(key=lambda f: (order[f.kind], f.joints, sympy.default_sort_key(f.expr)))
    return Determinant(constant=const, factors=tuple(out))


def _reduced_det(renaud, kmodel) -> sympy.Expr:
    from ..algebra.trig import contract_sums, pythagorean
    det = expand(renaud.det(method="berkowitz"))
    return contract_sums(pythagorean(det, kmodel.trig.trig_pairs()), kmodel.trig)


def _lengths_as_symbols(kmodel: KinematicModel):
    """The model with each joint length that is a plain number (a, a revolute joint's
    d, a prismatic joint's offset) a symbol of its own, and those symbols' values.
    det J does not depend on base and tool; names start with '_', which robot files
    cannot use."""
    from .model import build
    values = {}

    def symbol(value, name):
        if value == 0 or value.free_symbols:
            return value
        s = sympy.Symbol(name, real=True)
        values[s] = value
        return s
    joints = []
    for j in kmodel.spec.joints:
        changes = {"a": symbol(j.a, f"_a{j.index}")}
        if j.revolute:
            changes["d"] = symbol(j.d, f"_d{j.index}")
        else:
            changes["offset"] = symbol(j.offset, f"_o{j.index}")
        joints.append(dataclasses.replace(j, **changes))
    if not values:
        return kmodel, values
    return build(dataclasses.replace(kmodel.spec, joints=tuple(joints))), values


def gram(jac: Jacobians, kmodel: KinematicModel, reduced: bool = False) -> sympy.ImmutableMatrix:
    """The matrix whose determinant is the squared manipulability (eq. 19.82).

    n > 6: J J^T = A iJ iJ^T A^T with det A = 1, so iJ_{n,h} iJ_{n,h}^T will do.
    n < 6: J J^T is singular everywhere (rank n < 6); the measure is then
    sqrt(det(J^T J)), and J^T J = iJ_e^T iJ_e (rotations drop out) at the
    end-effector point. `reduced`: each entry expanded and reduced by
    c^2 + s^2 = 1 where that is shorter (products of the factor's sums hide it:
    a planar arm's l2^2 + l3^2 + 2 l2 l3 c3); `forms` keeps the cheaper matrix.
    """
    if kmodel.ndof > 6:
        m = jac.renaud
        g = sympy.ImmutableMatrix(6, 6, lambda r, c: sum(m[r, k] * m[c, k] for k in range(m.shape[1])))
    else:
        m = jac.at_e
        n = m.shape[1]
        g = sympy.ImmutableMatrix(n, n, lambda r, c: sum(m[k, r] * m[k, c] for k in range(6)))
    g = reduce_squares(list(g), kmodel.trig)
    if reduced:     # entries of long chains expand past any use: those stay as built
        short = {}      # symmetric: each entry twice
        for e in g:
            if e not in short:
                short[e] = shortest(e, kmodel.trig)
        g = hoist_signs([short[e] for e in g])
    size = kmodel.ndof if kmodel.ndof < 6 else 6
    return sympy.ImmutableMatrix(size, size, g)
