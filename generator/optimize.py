"""Common-subexpression elimination, trig sharing and operation counts.

Our own CSE rather than SymPy's: temporaries are named t0, t1, ... in the
order they are first needed, which depends only on the expressions (never
on hash order), and an expression and its negation share one temporary.
"""

from __future__ import annotations

import sympy

from .routine import Assignment, OpCount, OptimizedRoutine, Routine
from .trig import TrigTable


def _normal(expr: sympy.Expr) -> tuple[sympy.Expr, int]:
    if (expr.is_Add or expr.is_Mul) and expr.could_extract_minus_sign():
        return -expr, -1
    return expr, 1


def cse(entries) -> tuple[list[Assignment], list[sympy.Expr]]:
    counts: dict[sympy.Expr, int] = {}

    def visit(expr):
        if expr.is_Atom:
            return
        key, _ = _normal(expr)
        if key.is_Atom:
            return
        counts[key] = counts.get(key, 0) + 1
        if counts[key] == 1:
            for arg in key.args:
                visit(arg)

    for entry in entries:
        visit(entry)

    temps: list[Assignment] = []
    named: dict[sympy.Expr, sympy.Symbol] = {}

    def rebuild(expr):
        if expr.is_Atom:
            return expr
        key, sign = _normal(expr)
        if key.is_Atom:
            return expr
        if key in named:
            return sign * named[key]
        value = key.func(*[rebuild(arg) for arg in key.args])
        if counts[key] > 1:
            symbol = sympy.Symbol(f"t{len(temps)}", real=True)
            temps.append(Assignment(symbol, value))
            named[key] = symbol
            return sign * symbol
        return sign * value

    outputs = [rebuild(entry) for entry in entries]
    return temps, outputs


def _count(expr, tally: dict, absorbed: bool = False) -> None:
    """Operations as the printers write `expr`; a negated term of a sum is a subtraction."""
    if expr.is_Atom:
        if expr.is_Number and expr.is_negative and not absorbed:
            return  # a negative literal costs nothing
        return
    if expr.is_Add:
        tally["add"] += len(expr.args) - 1
        if all(arg.could_extract_minus_sign() for arg in expr.args):
            tally["neg"] += 1
        for arg in expr.args:
            _count(-arg if arg.could_extract_minus_sign() else arg, tally, absorbed=True)
        return
    if expr.is_Mul:
        coeff, rest = expr.as_coeff_Mul()
        factors = sympy.Mul.make_args(rest)
        if coeff == -1:
            if not absorbed:
                tally["neg"] += 1
            coeff = sympy.Integer(1)
        numerators = [f for f in factors if not (f.is_Pow and f.exp.is_negative)]
        denominators = [f for f in factors if f.is_Pow and f.exp.is_negative]
        n = len(numerators) + (0 if coeff == 1 else 1)
        tally["mul"] += max(n - 1, 0)
        tally["div"] += len(denominators)
        for f in numerators:
            _count(f, tally)
        for f in denominators:
            _count(1 / f, tally)
        return
    if expr.is_Pow:
        if expr.exp == sympy.Rational(1, 2):
            tally["call"] += 1
        elif expr.exp.is_Integer and expr.exp > 1:
            tally["mul"] += int(expr.exp) - 1
        elif expr.exp == -1:
            tally["div"] += 1
        else:
            tally["call"] += 1
        _count(expr.base, tally)
        return
    if isinstance(expr, (sympy.cos, sympy.sin, sympy.tan)):
        tally["trig"] += 1
    else:
        tally["call"] += 1
    for arg in expr.args:
        _count(arg, tally)


def count_ops(values) -> OpCount:
    tally = dict(mul=0, add=0, neg=0, div=0, trig=0, call=0)
    for value in values:
        _count(value, tally)
    return OpCount(**tally)


def _trig_closure(used: set, trig: TrigTable) -> list[Assignment]:
    """Definitions of the trig symbols `used` needs, dependencies first."""
    # Joint pairs first, then sums by length: each after what it is built from.
    order = [symbol for atoms in sorted(trig.pairs, key=lambda a: (len(a), a))
             for symbol in trig.pairs[atoms]]
    needed = set()
    stack = [s for s in used if s in trig.definitions]
    while stack:
        symbol = stack.pop()
        if symbol in needed:
            continue
        needed.add(symbol)
        stack.extend(s for s in trig.definitions[symbol].free_symbols if s in trig.definitions)
    return [Assignment(s, trig.definitions[s]) for s in order if s in needed]


def optimize(routine: Routine, trig: TrigTable, parameters) -> OptimizedRoutine:
    temps, outputs = cse(routine.entries)
    used = set()
    for value in [a.value for a in temps] + outputs:
        used |= value.free_symbols
    trig_defs = _trig_closure(used, trig)
    for a in trig_defs:
        used |= a.value.free_symbols
    params = tuple(p for p in parameters if p.symbol in used)
    ops = count_ops([a.value for a in trig_defs] + [a.value for a in temps] + outputs)
    return OptimizedRoutine(routine=routine, parameters=params, trig=tuple(trig_defs),
                            temporaries=tuple(temps), outputs=tuple(outputs), ops=ops)
