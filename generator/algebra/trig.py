"""The textbook trigonometry: `c1`, `s1`, angle sums `c23`, quarter turns.

Each revolute joint i gets one pair c_i = cos(theta_i), s_i = sin(theta_i).
An angle is a sum of joint angles (over consecutive parallel axes) plus a
whole number of quarter turns; its cosine and sine are exact in those
symbols, and a sum's pair is defined from the pair before it, so emitted
code calls cos/sin once per joint and never for a sum.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy
from sympy.core.mul import _keep_coeff

from . import poly
from .exprtools import collect, minus_sign, rebuild, rewrite, size
from .poly import expand

HALF_PI = sympy.pi / 2
# Coefficient products one entry's expansion may take when looking for a shorter
# form (real arms: at most 117). Generic twists double an entry's terms at each
# joint; past the budget the entry is kept as it is, nested and unexpanded.
ENTRY_BUDGET = 2000


@dataclass(frozen=True)
class Angle:
    """sign * (sum of joint angles) + quarter * pi/2.

    Inverse chains (eq. 19.25) subtract joint angles, so an angle may be a
    negated sum; a sum never mixes signs.
    """
    atoms: tuple[int, ...] = ()   # revolute joints (1-based), sorted
    quarter: int = 0              # modulo 4
    negative: bool = False

    def __add__(self, other: "Angle") -> "Angle":
        if self.atoms and other.atoms and self.negative != other.negative:
            raise ValueError("an angle sum mixes added and subtracted joint angles")
        negative = self.negative if self.atoms else other.negative
        return Angle(tuple(sorted(self.atoms + other.atoms)),
                     (self.quarter + other.quarter) % 4, negative)

    def __neg__(self) -> "Angle":
        return Angle(self.atoms, (-self.quarter) % 4, not self.negative and bool(self.atoms))


def quarter_turns(angle: sympy.Expr) -> tuple[int, sympy.Expr]:
    """Split `angle` into k*pi/2 (k in 0..3) and an exact remainder."""
    k, rest = 0, sympy.Integer(0)
    for term in sympy.Add.make_args(expand(angle)):
        ratio = term / HALF_PI
        if ratio.is_Integer:
            k += int(ratio)
        else:
            rest += term
    return k % 4, rest


def rotate_quarter(c: sympy.Expr, s: sympy.Expr, k: int) -> tuple[sympy.Expr, sympy.Expr]:
    """cos and sin of x + k*pi/2 from cos x and sin x."""
    return [(c, s), (-s, c), (-c, -s), (s, -c)][k % 4]


def constant_cos_sin(angle: sympy.Expr) -> tuple[sympy.Expr, sympy.Expr]:
    """Exact cos and sin of a constant angle; quarter turns give 0, +-1."""
    k, rest = quarter_turns(angle)
    if rest == 0:
        return rotate_quarter(sympy.Integer(1), sympy.Integer(0), k)
    return rotate_quarter(sympy.cos(rest), sympy.sin(rest), k)


def is_full_turn(angle: sympy.Expr) -> bool:
    ratio = sympy.simplify(angle / (2 * sympy.pi)) if angle.free_symbols else angle / (2 * sympy.pi)
    return bool(ratio.is_Integer)


def label(atoms: tuple[int, ...], wide: bool) -> str:
    """The index of c/s for a joint or an angle sum: c1, c23 (c2_3 when `wide`).

    `wide` is decided once per robot (10 joints or more), so that the sum of
    joints 1 and 2 (c1_2) never shares a name with joint 12 (c12).
    """
    return "_".join(str(i) for i in atoms) if wide else "".join(str(i) for i in atoms)


class TrigTable:
    """Symbols for cos/sin of joint angles and their sums, with definitions; frozen.

    `theta` maps each revolute joint's index to its angle expression (q_i plus
    any offset that is not a quarter turn); `sums` lists every angle sum the
    derivation can meet (model.angle_sums), so the table is complete before
    anything is derived and a robot's output cannot depend on the order in
    which stages ask for pairs.
    """

    def __init__(self, theta: dict[int, sympy.Expr], sums, ndof: int):
        self.theta = dict(theta)
        self.wide = ndof >= 10
        self.definitions: dict[sympy.Symbol, sympy.Expr] = {}
        self.pairs: dict[tuple[int, ...], tuple[sympy.Symbol, sympy.Symbol]] = {}
        for joint in sorted(self.theta):
            self._define((joint,))
        for atoms in sorted(set(sums), key=lambda a: (len(a), a)):
            self._define(atoms)
        self._options = sum_options(self)

    def _define(self, atoms: tuple[int, ...]) -> None:
        name = label(atoms, self.wide)
        c, s = sympy.Symbol(f"c{name}", real=True), sympy.Symbol(f"s{name}", real=True)
        if len(atoms) == 1:
            theta = self.theta[atoms[0]]
            self.definitions[c], self.definitions[s] = sympy.cos(theta), sympy.sin(theta)
        else:
            c0, s0 = self.pairs[atoms[:-1]]
            c1, s1 = self.pairs[atoms[-1:]]
            self.definitions[c] = c0 * c1 - s0 * s1
            self.definitions[s] = s0 * c1 + c0 * s1
        self.pairs[atoms] = (c, s)

    def pair(self, atoms: tuple[int, ...]) -> tuple[sympy.Symbol, sympy.Symbol]:
        try:
            return self.pairs[atoms]
        except KeyError:
            raise KeyError(f"angle sum {atoms} is not in the model's trig table "
                           f"(model.angle_sums missed it)") from None

    def cos_sin(self, angle: Angle) -> tuple[sympy.Expr, sympy.Expr]:
        if angle.atoms:
            c, s = self.pair(angle.atoms)
            if angle.negative:
                s = -s
        else:
            c, s = sympy.Integer(1), sympy.Integer(0)
        return rotate_quarter(c, s, angle.quarter)

    def trig_pairs(self) -> list[tuple[sympy.Symbol, sympy.Symbol]]:
        return list(self.pairs.values())

    def sum_options(self) -> list:
        """sum_options(self), computed once: the table does not change."""
        return self._options


def pythagorean(expr: sympy.Expr, pairs) -> sympy.Expr:
    """Use c^2 + s^2 = 1 for each (c, s) pair where that shortens `expr`.

    Only entries that hold a square of a pair's member are expanded, so the
    nested FK entries (which have none) are never touched.
    """
    members = {m for pair in pairs for m in pair}
    if not collect([expr], lambda e: e.is_Pow and e.exp == 2 and e.base in members):
        return expr
    try:
        best = poly.pythagorean(poly.terms(expr, budget=poly.Budget(ENTRY_BUDGET)), pairs,
                                size(expr))
    except poly.NotPolynomial:       # TooLarge too
        return expr
    return expr if best is None else poly.to_expr(best)


def reduce_squares(exprs, trig: "TrigTable") -> list:
    """c^2 + s^2 = 1 in every sum, innermost first, where that shortens the sum.

    Rotating a column by a chain and back (jacobian_n, frames k) leaves
    c23^2 + s23^2 or c2 s2 - c2 (c3^2 s2 + s2 s3^2) deep inside an entry, where a
    rewrite of the whole entry would not see it as shorter.
    """
    pairs = trig.trig_pairs()
    members = {m for pair in pairs for m in pair}

    def squared(term):
        return any(f.is_Pow and f.exp == 2 and f.base in members for f in sympy.Mul.make_args(term))

    def node(expr, args):
        new = rebuild(expr, args)
        if new.is_Add and any(squared(t) for t in new.args):
            new = merge_squares(new, pairs)
            if new.is_Add and any(squared(t) for t in new.args):
                return pythagorean(new, pairs)
        return new

    return rewrite(exprs, node)


def merge_squares(add: sympy.Expr, pairs) -> sympy.Expr:
    """m c^2 + m s^2 -> m among the terms of one sum, the other terms untouched: always
    shorter, and it needs no expansion of terms that are sums of their own."""
    terms = list(add.args)
    for c, s in pairs:
        keyed = {}
        for k, term in enumerate(terms):
            for square in (c, s):
                if any(f == square ** 2 for f in sympy.Mul.make_args(term)):
                    keyed.setdefault((square, term / square ** 2), k)
        used = set()
        merged = []
        for (square, rest), k in sorted(keyed.items(), key=lambda item: item[1]):
            if square != c or k in used:
                continue
            partner = keyed.get((s, rest))
            if partner is not None and partner not in used:
                used |= {k, partner}
                merged.append(rest)
        if used:
            terms = [t for k, t in enumerate(terms) if k not in used] + merged
    return sympy.Add(*terms) if len(terms) != len(add.args) else add


def _hoist(expr: sympy.Basic, args: tuple) -> sympy.Basic:
    if expr.is_Mul:
        args, sign = list(args), 1
        for i, arg in enumerate(args):
            negative = sum(1 for t in arg.args if minus_sign(t)) if arg.is_Add else 0
            if arg.is_Add and 2 * negative > len(arg.args):
                args[i], sign = -arg, -sign
        if sign == 1:
            return rebuild(expr, tuple(args))
        return -sympy.Mul(*args)
    return rebuild(expr, args)


def hoist_signs(exprs) -> list:
    """c23 (-a - b) -> -c23 (a + b): one negation instead of one per term.

    Only sums with more negative than positive terms are flipped, so the
    number of negations never grows.
    """
    return rewrite(exprs, _hoist)


def sum_options(trig: "TrigTable") -> list:
    """The angle-sum identities whose result has a name: ((a1, a2), (b1, b2), sign, r)
    for a1 a2 + sign b1 b2 = r.

    c_P c_Q - s_P s_Q = c_{P+Q}, s_P c_Q + c_P s_Q = s_{P+Q}, and the
    differences c_{P-Q}, s_{P-Q}; P +- Q must be a sum kinegen already uses
    (c23 from c2, c3) or a single joint (s3 from s23 and s2).
    """
    pairs = dict(trig.pairs)
    options = []
    for p, (cp, sp) in pairs.items():
        for q, (cq, sq) in pairs.items():
            if p >= q:
                continue
            union = tuple(sorted(p + q))
            if not set(p) & set(q) and union in pairs:
                cr, sr = pairs[union]
                options += [((cp, cq), (sp, sq), -1, cr), ((sp, cq), (cp, sq), 1, sr)]
            for big, small, (cb, sb), (cs, ss) in ((p, q, (cp, sp), (cq, sq)), (q, p, (cq, sq), (cp, sp))):
                rest = tuple(a for a in big if a not in small)
                if set(small) < set(big) and rest in pairs:
                    cr, sr = pairs[rest]
                    options += [((cb, cs), (sb, ss), 1, cr), ((sb, cs), (cb, ss), -1, sr)]
    return options


def contract_sums(expr: sympy.Expr, trig: "TrigTable") -> sympy.Expr:
    """Angle-sum identities (sum_options) on the expansion of `expr`."""
    try:
        return poly.to_expr(poly.contract_sums(poly.terms(expr), sum_options(trig)))
    except poly.NotPolynomial:
        return expr


def pull_common(expr: sympy.Expr) -> sympy.Expr:
    """The content an expanded sum's terms share, pulled out: -2 z (x + 2 y) from
    -2 x z - 4 y z (sympy.factor_terms on an expanded sum, in linear time)."""
    if not expr.is_Add:
        return expr
    coeffs, powers = [], []
    for term in expr.args:
        coeff, rest = term.as_coeff_Mul()
        if not coeff.is_Rational:
            return sympy.factor_terms(expr)
        coeffs.append(coeff)
        powers.append({f.base if f.is_Pow else f: f.exp if f.is_Pow else sympy.Integer(1)
                       for f in sympy.Mul.make_args(rest)})
    common = set(powers[0]).intersection(*powers[1:])
    monomial = {b: min(p[b] for p in powers) for b in common
                if all(p[b].is_Integer and p[b] > 0 for p in powers)}
    # As factor_terms: a common denominator comes out only if no term is whole.
    denominator = 1 if any(c.is_Integer for c in coeffs) else sympy.ilcm(*[c.q for c in coeffs])
    content = sympy.Rational(sympy.igcd(*[c.p for c in coeffs]), denominator)
    if all(c < 0 for c in coeffs):
        content = -content
    if content == 1 and not monomial:
        return expr
    factor = content * sympy.Mul(*[b ** k for b, k in monomial.items()])
    inner = sympy.Add(*[t / factor for t in expr.args])
    return _keep_coeff(content, sympy.Mul(*[b ** k for b, k in monomial.items()]) * inner, sign=True)


def shortest(expr: sympy.Expr, trig: "TrigTable", budget: int = ENTRY_BUDGET) -> sympy.Expr:
    """`expr`, or a shorter form from expansion, c^2 + s^2 = 1 and angle sums.

    For short entries (the Renaud factor's), where products of a rotation
    and a position leave d4 (s3^2 + c3^2) or a2 (c2 s23 - c23 s2) behind.
    `budget`: coefficient products the expansion may take; past it, `expr`.
    """
    try:
        expanded = poly.terms(expr, budget=poly.Budget(budget))
    except poly.NotPolynomial:       # TooLarge too
        return expr
    squared = poly.pythagorean(expanded, trig.trig_pairs(), poly.poly_size(expanded))
    contracted = poly.contract_sums(expanded if squared is None else squared, trig.sum_options())
    if len(contracted) - 1 >= size(expr):    # its additions alone: no form of it is shorter
        return expr
    reduced = poly.to_expr(contracted)
    best = expr
    for candidate in (reduced, pull_common(reduced)):
        if size(candidate) < size(best):
            best = candidate
    return best
