"""`kinegen diff`: which formula entries changed in meaning between two versions.

Per entry label (`fk.T[0][3]`) the verdict is one of
- identical: the same text over the same definitions (joint, parameter and
  trig lines it uses, followed through);
- equivalent, proved symbolically: both sides reduce to the same normal form,
  a polynomial in c_k, s_k, prismatic q_k with exact parameter values and
  s_k^2 rewritten as 1 - c_k^2 (a canonical form modulo c_k^2 + s_k^2 = 1),
  whose constant coefficients (sqrt(3)/2, pi) SymPy proves equal;
- equivalent, numerically: where no such proof is found (an entry that is
  not a polynomial, too large to expand, a coefficient SymPy cannot decide),
  the two agree at SAMPLES random configurations, each within TOLERANCE
  relative to max(1, |old|, |new|) there (NaN on both sides agrees; finite on
  one side only is a change);
- changed: otherwise, with the largest deviation found and where;
- added / removed: the entry exists on one side only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy

from ..algebra import poly
from ..spec.values import NOT_FINITE
from .reader import (EXPANSION_BUDGET, NAME, FormulaFile, joint_symbol, joint_trig_symbols,
                     trig_symbols)

SAMPLES = 256
TOLERANCE = 1e-9
SEED = 20261213
MAX_SIMPLIFY_OPS = 60      # larger constant coefficients are left to sampling (simplify is slow)

IDENTICAL, EQUIVALENT, CHANGED, ADDED, REMOVED = (
    "identical", "equivalent", "changed", "added", "removed")


@dataclass(frozen=True)
class Verdict:
    label: str
    status: str
    how: str = ""                     # symbolic | numeric, for equivalent and changed
    deviation: float | None = None    # largest |new - old| over the samples
    where: tuple[float, ...] = ()     # the configuration where it occurred
    note: str = ""                    # why a numeric verdict is what it is, where not plain

    @property
    def meaningful(self) -> bool:
        return self.status in (CHANGED, ADDED, REMOVED)


@dataclass(frozen=True)
class RobotDiff:
    old_name: str
    new_name: str
    verdicts: tuple[Verdict, ...]
    definitions: tuple[str, ...]      # joint / param / trig lines that differ, for context

    def count(self, status: str, how: str | None = None) -> int:
        return sum(v.status == status and (how is None or v.how == how) for v in self.verdicts)

    @property
    def meaningful(self) -> bool:
        return any(v.meaningful for v in self.verdicts)


def _uses_same_definitions(label: str, old: FormulaFile, new: FormulaFile) -> bool:
    names = set(NAME.findall(old.entries[label][0]))
    return all(old.definition(n) == new.definition(n) for n in names)


class _Side:
    """One file's entries as normal forms and as sampled values."""

    def __init__(self, formulas: FormulaFile, samples: np.ndarray):
        self.file = formulas
        self.params = formulas.param_values()
        self.trig = formulas.trig_exprs()
        self.count = samples.shape[0]
        self.env = {joint_symbol(k + 1): samples[:, k] for k in range(samples.shape[1])}
        for k in range(samples.shape[1]):
            c, s = trig_symbols(k + 1)
            self.env[c], self.env[s] = np.cos(samples[:, k]), np.sin(samples[:, k])
        self.memo: dict = {}
        self.joint_trig = joint_trig_symbols(len(formulas.joints))   # cos(q1) written out

    def normal_form(self, label: str) -> dict | None:
        """{monomial in joint atoms: exact constant coefficient}, or None where the
        entry is not a polynomial in them (then only sampling can compare)."""
        value = self.file.entry(label).xreplace(self.trig).xreplace(self.params)
        value = value.xreplace(self.joint_trig)
        if value.has(*NOT_FINITE):
            return None            # 1/0 or sqrt(-1) once shorthands are in: sampling tells
        try:
            terms = poly.terms(value, budget=poly.Budget(EXPANSION_BUDGET))
        except poly.NotPolynomial:
            return None            # not a polynomial, or too large to expand: sample
        ndof = len(self.file.joints)
        reduced = _reduce_squares(terms, [trig_symbols(k) for k in range(1, ndof + 1)])
        joint_atoms = {joint_symbol(k) for k in range(1, ndof + 1)}
        joint_atoms |= {x for k in range(1, ndof + 1) for x in trig_symbols(k)}
        form: dict = {}
        for mono, coeff in reduced.items():
            variables = frozenset((a, e) for a, e in mono if a in joint_atoms)
            constant = sympy.Mul(*[a ** e for a, e in mono if a not in joint_atoms])
            if constant.free_symbols:
                return None        # e.g. cos(2 q1) left whole: not a polynomial in c1, s1
            form[variables] = form.get(variables, 0) + poly.to_expr({poly.ONE: coeff}) * constant
        return form

    def values(self, label: str) -> np.ndarray:
        value = self.file.entry(label).xreplace(self.trig).xreplace(self.params)
        with np.errstate(all="ignore"):     # NaN and inf are judged in _judge
            result = _evaluate(value, self.env, self.memo)
        return np.broadcast_to(np.asarray(result, dtype=float), (self.count,))


def _reduce_squares(terms: dict, pairs) -> dict:
    """Every s^k with k >= 2 written as s^(k mod 2) (1 - c^2)^(k div 2)."""
    for c, s in pairs:
        terms = poly.substitute_square(terms, s, {poly.ONE: 1, frozenset(((c, 2),)): -1}, odd=True)
    return terms


_FUNCTIONS = {sympy.cos: np.cos, sympy.sin: np.sin, sympy.tan: np.tan, sympy.asin: np.arcsin,
              sympy.acos: np.arccos, sympy.atan: np.arctan, sympy.atan2: np.arctan2,
              sympy.Abs: np.abs}       # SymPy writes sqrt(x**2) of a real x as Abs(x)


def _evaluate(expr: sympy.Expr, env: dict, memo: dict):
    """A SymPy tree of the formula grammar at every sample, with NumPy: no code is built."""
    done = memo.get(expr)
    if done is not None:
        return done
    if expr in env:
        value = env[expr]
    elif expr is sympy.zoo:              # 1/0 once a shorthand is substituted
        value = np.nan
    elif expr.is_Number or expr.is_NumberSymbol:
        value = float(expr)
    elif expr.is_number:                 # a constant such as sqrt(-1) after substitution
        z = complex(expr.evalf())
        value = z.real if z.imag == 0 else np.nan
    elif expr.is_Add:
        value = sum(_evaluate(a, env, memo) for a in expr.args)
    elif expr.is_Mul:
        value = 1.0
        for a in expr.args:
            value = value * _evaluate(a, env, memo)
    elif expr.is_Pow:
        value = np.power(_evaluate(expr.base, env, memo), float(expr.exp))
    elif expr.func in _FUNCTIONS:
        value = _FUNCTIONS[expr.func](*[_evaluate(a, env, memo) for a in expr.args])
    else:
        raise ValueError(f"cannot evaluate {expr.func.__name__} in a formula")
    memo[expr] = value
    return value


def samples(old: FormulaFile, new: FormulaFile) -> np.ndarray:
    """Random configurations: revolute in [-pi, pi] rad, prismatic in [-1, 1] m (a joint
    revolute on either side gets the wider range)."""
    n = max(len(old.joints), len(new.joints))
    kinds = [{side.joints[k][1] for side in (old, new) if k < len(side.joints)} for k in range(n)]
    rng = np.random.default_rng(SEED)
    span = np.array([np.pi if "revolute" in kind else 1.0 for kind in kinds])
    return rng.uniform(-1.0, 1.0, (SAMPLES, n)) * span


def compare(old: FormulaFile, new: FormulaFile, only: frozenset[str] | None = None) -> RobotDiff:
    """Every entry of both files, or only those of the functions named in `only`."""
    points = samples(old, new)
    left, right = _Side(old, points), _Side(new, points)
    verdicts = []
    labels = list(old.entries) + [label for label in new.entries if label not in old.entries]
    if only is not None:
        labels = [label for label in labels if label.split(".")[0] in only]
    for label in labels:
        if label not in new.entries:
            verdicts.append(Verdict(label, REMOVED))
        elif label not in old.entries:
            verdicts.append(Verdict(label, ADDED))
        elif (old.entries[label][0] == new.entries[label][0]
              and _uses_same_definitions(label, old, new)):
            verdicts.append(Verdict(label, IDENTICAL))
        else:
            verdicts.append(_judge(label, left, right, points))
    return RobotDiff(old_name=old.path, new_name=new.path, verdicts=tuple(verdicts),
                     definitions=_changed_definitions(old, new))


def _same_form(a: dict | None, b: dict | None) -> bool | None:
    """True: proved equal; False: proved different; None: not decided exactly."""
    if a is None or b is None:
        return None
    decided = True
    for mono in set(a) | set(b):
        difference = sympy.expand(a.get(mono, 0) - b.get(mono, 0))
        if difference != 0 and sympy.count_ops(difference) <= MAX_SIMPLIFY_OPS:
            difference = sympy.simplify(difference)      # exact: sqrt(3)**2, cos(pi/3)
        if difference == 0:
            continue
        if difference.is_zero is False:
            return False
        decided = False
    return True if decided else None


def _judge(label: str, left: _Side, right: _Side, points: np.ndarray) -> Verdict:
    same = _same_form(left.normal_form(label), right.normal_form(label))
    if same:
        return Verdict(label, EQUIVALENT, "symbolic")
    how = "symbolic" if same is False else "numeric"
    x, y = left.values(label), right.values(label)
    finite = np.isfinite(x) & np.isfinite(y)
    # NaN on both sides (sqrt of a negative, atan2(0, 0)) or the same infinity agree.
    alike = (np.isnan(x) & np.isnan(y)) | (np.isinf(x) & (x == y))
    lonely = ~finite & ~alike
    if lonely.any():
        k = int(np.argmax(lonely))
        side = "old" if np.isfinite(y[k]) else "new" if np.isfinite(x[k]) else "each"
        return Verdict(label, CHANGED, how, float(abs(y[k] - x[k])), _point(points, k),
                       f"not finite on the {side} side only, at {int(lonely.sum())} of "
                       f"{len(x)} samples")
    if not finite.any():
        return Verdict(label, CHANGED, how, None, (), f"undecided: not finite at any of "
                       f"{len(x)} samples on either side")
    # Per sample, relative to the values there: one huge value near a singularity
    # must not loosen the test at every other configuration.
    error = np.where(finite, np.abs(y - x), 0.0)
    excess = error / np.maximum(1.0, np.maximum(np.abs(x), np.abs(y)))
    k = int(np.argmax(error))           # reported: the largest deviation and where
    note = "" if finite.all() else f"not finite on both sides at {int((~finite).sum())} samples"
    if same is False or excess.max() > TOLERANCE:
        return Verdict(label, CHANGED, how, float(error[k]), _point(points, k), note)
    return Verdict(label, EQUIVALENT, "numeric", float(error[k]), _point(points, k), note)


def _point(points: np.ndarray, k: int) -> tuple[float, ...]:
    return tuple(float(v) for v in points[k])


def _changed_definitions(old: FormulaFile, new: FormulaFile) -> tuple[str, ...]:
    lines = []
    for k in range(max(len(old.joints), len(new.joints))):
        a = old.joints[k] if k < len(old.joints) else None
        b = new.joints[k] if k < len(new.joints) else None
        if a != b:
            lines.append(f"joint {k + 1}: {_show(a)} -> {_show(b)}")
    for kind, table_old, table_new in (("param", old.params, new.params),
                                       ("trig", old.trig, new.trig)):
        for name in list(table_old) + [n for n in table_new if n not in table_old]:
            a, b = table_old.get(name), table_new.get(name)
            if (a and a[0]) != (b and b[0]):
                lines.append(f"{kind} {name}: {a[0] if a else '(none)'} -> "
                             f"{b[0] if b else '(none)'}")
    return tuple(lines)


def _show(joint) -> str:
    return f"{joint[0]} ({joint[1]})" if joint else "(none)"
