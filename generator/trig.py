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

from .exprtools import collect, rebuild, rewrite

HALF_PI = sympy.pi / 2


@dataclass(frozen=True)
class Angle:
    atoms: tuple[int, ...] = ()   # revolute joints (1-based) whose angles add up here
    quarter: int = 0              # plus quarter * pi/2, modulo 4

    def __add__(self, other: "Angle") -> "Angle":
        return Angle(self.atoms + other.atoms, (self.quarter + other.quarter) % 4)


def quarter_turns(angle: sympy.Expr) -> tuple[int, sympy.Expr]:
    """Split `angle` into k*pi/2 (k in 0..3) and an exact remainder."""
    k, rest = 0, sympy.Integer(0)
    for term in sympy.Add.make_args(sympy.expand(angle)):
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


def _label(atoms: tuple[int, ...]) -> str:
    if all(i < 10 for i in atoms):
        return "".join(str(i) for i in atoms)
    return "_".join(str(i) for i in atoms)


class TrigTable:
    """Symbols for cos/sin of joint angles and their sums, with definitions.

    `theta` maps each revolute joint's index to its angle expression
    (q_i plus any offset that is not a quarter turn).
    """

    def __init__(self, theta: dict[int, sympy.Expr]):
        self.theta = dict(theta)
        self.definitions: dict[sympy.Symbol, sympy.Expr] = {}
        self.pairs: dict[tuple[int, ...], tuple[sympy.Symbol, sympy.Symbol]] = {}

    def pair(self, atoms: tuple[int, ...]) -> tuple[sympy.Symbol, sympy.Symbol]:
        if atoms in self.pairs:
            return self.pairs[atoms]
        label = _label(atoms)
        c, s = sympy.Symbol(f"c{label}", real=True), sympy.Symbol(f"s{label}", real=True)
        if len(atoms) == 1:
            theta = self.theta[atoms[0]]
            self.definitions[c], self.definitions[s] = sympy.cos(theta), sympy.sin(theta)
        else:
            c0, s0 = self.pair(atoms[:-1])
            c1, s1 = self.pair(atoms[-1:])
            self.definitions[c] = c0 * c1 - s0 * s1
            self.definitions[s] = s0 * c1 + c0 * s1
        self.pairs[atoms] = (c, s)
        return c, s

    def cos_sin(self, angle: Angle) -> tuple[sympy.Expr, sympy.Expr]:
        if angle.atoms:
            c, s = self.pair(angle.atoms)
        else:
            c, s = sympy.Integer(1), sympy.Integer(0)
        return rotate_quarter(c, s, angle.quarter)

    def trig_pairs(self) -> list[tuple[sympy.Symbol, sympy.Symbol]]:
        return list(self.pairs.values())


def pythagorean(expr: sympy.Expr, pairs) -> sympy.Expr:
    """Use c^2 + s^2 = 1 for each (c, s) pair where that shortens `expr`.

    Only entries that hold a square of a pair's member are expanded, so the
    nested FK entries (which have none) are never touched.
    """
    members = {m for pair in pairs for m in pair}
    squares = collect([expr], lambda e: e.is_Pow and e.exp == 2 and e.base in members)
    if not squares:
        return expr
    best = expr
    for c, s in pairs:
        if not (best.has(c ** 2) or best.has(s ** 2)):
            continue
        for square, other in ((s ** 2, 1 - c ** 2), (c ** 2, 1 - s ** 2)):
            candidate = sympy.expand(sympy.expand(best).subs(square, other))
            if sympy.count_ops(candidate) < sympy.count_ops(best):
                best = candidate
    return best


def _hoist(expr: sympy.Basic, args: tuple) -> sympy.Basic:
    if expr.is_Mul:
        args, sign = list(args), 1
        for i, arg in enumerate(args):
            negative = sum(1 for t in arg.args if t.could_extract_minus_sign()) if arg.is_Add else 0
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
