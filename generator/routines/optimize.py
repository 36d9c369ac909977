"""Common-subexpression elimination, trig sharing and operation counts.

Our own CSE rather than SymPy's: temporaries are named t0, t1, ... in the
order they are first needed, which depends only on the expressions (never
on hash order), and an expression and its negation share one temporary.
"""

from __future__ import annotations

import dataclasses
import functools

import sympy

from ..algebra.exprtools import Walker, collect, minus_sign, rebuild
from .routine import Assignment, OpCount, OptimizedRoutine, Routine
from ..algebra.trig import TrigTable


# Pure functions of an expression, memoised: candidate forms share most subtrees.
@functools.lru_cache(maxsize=1 << 17)
def _normal(expr: sympy.Expr) -> tuple[sympy.Expr, int]:
    if (expr.is_Add or expr.is_Mul) and minus_sign(expr):
        return -expr, -1
    return expr, 1


def name_constants(entries, parameters: set) -> tuple[list[Assignment], list[sympy.Expr]]:
    """Replace constant functions of parameters by symbols k0, k1, ...

    A name keeps SymPy from distributing a numeric value over sums, and lets
    the backend print either the value (parameters as constants) or the
    expression (parameters as a run-time struct).
    """
    walker = Walker()
    named: dict[sympy.Expr, sympy.Symbol] = {}
    constants: list[Assignment] = []

    def is_constant(expr):
        if not walker.free_symbols(expr) <= parameters:
            return False
        return isinstance(expr, (sympy.Function, sympy.NumberSymbol)) or \
            (expr.is_Pow and not expr.exp.is_Integer)

    def name(expr):
        if expr not in named:
            symbol = sympy.Symbol(f"k{len(constants)}", real=True)
            named[expr] = symbol
            constants.append(Assignment(symbol, expr))
        return named[expr]

    done: dict[sympy.Expr, sympy.Expr] = {}

    def walk(expr):
        # Top-down, so that sqrt(2)/2 is named whole before sqrt(2) alone.
        if expr in done:
            return done[expr]
        if is_constant(expr):
            result = name(expr)
        elif expr.is_Mul and any(is_constant(a) for a in expr.args):
            coeff = sympy.Mul(*[a for a in expr.args if a.is_Rational])
            special = sympy.Mul(*[a for a in expr.args if is_constant(a)])
            others = [walk(a) for a in expr.args if not a.is_Rational and not is_constant(a)]
            sign = -1 if coeff < 0 else 1
            result = sign * sympy.Mul(name(abs(coeff) * special), *others)
        else:
            result = rebuild(expr, tuple(walk(a) for a in expr.args))
        done[expr] = result
        return result

    return constants, [walk(e) for e in entries]


def cse(entries) -> tuple[list[Assignment], list[sympy.Expr]]:
    counts: dict[sympy.Expr, int] = {}

    def visit(expr):
        if expr.is_Atom or expr.is_number:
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

    def replace(expr):
        if expr.is_Atom or expr.is_number:
            return expr
        key, sign = _normal(expr)
        if key.is_Atom:
            return expr
        if key in named:
            return sign * named[key]
        value = rebuild(key, tuple(replace(arg) for arg in key.args))
        if counts[key] > 1:
            symbol = sympy.Symbol(f"t{len(temps)}", real=True)
            temps.append(Assignment(symbol, value))
            named[key] = symbol
            return sign * symbol
        return sign * value

    outputs = [replace(entry) for entry in entries]
    return temps, outputs


def _factors(mul: sympy.Expr) -> list:
    """The non-numeric factors of a product, each with power one."""
    return [f for f in mul.args if not f.is_Number and not (f.is_Pow and f.exp != 1)]


def _order(expr):
    """A deterministic sort key, cheap for the symbols that most factors are."""
    return (0, expr.name) if expr.is_Symbol else (1, sympy.default_sort_key(expr))


def share_products(temps: list[Assignment], outputs: list) -> tuple[list[Assignment], list]:
    """Name products of two factors that several products contain (c4*c5 in
    c4*c5*c6 and c4*c5*s6), most frequent first: a CSE that looks inside
    SymPy's flat n-ary products."""
    temps, outputs = list(temps), list(outputs)
    fresh = 0
    while True:
        values = [t.value for t in temps] + outputs
        muls = collect(values, lambda e: e.is_Mul and len(_factors(e)) >= 2)
        where: dict = {}     # pair -> the products holding both factors
        for mul in muls:
            factors = sorted(set(_factors(mul)), key=_order)
            for i, a in enumerate(factors):
                for b in factors[i + 1:]:
                    where.setdefault((a, b), []).append(mul)
        counts = {pair: len(holders) for pair, holders in where.items()}
        best = sorted(((n, pair) for pair, n in counts.items() if n >= 2),
                      key=lambda item: (-item[0], _order(item[1][0]), _order(item[1][1])))
        if not best:
            return temps, outputs
        # Most frequent pairs first (ties by canonical order); several per round when
        # they share no factor, so that one round's rewrites cannot conflict.
        chosen, used = [], set()
        for _, (a, b) in best:
            if a not in used and b not in used:
                chosen.append((a, b))
                used |= {a, b}
        existing = {t.value: t.symbol for t in temps}
        swap, new_temps = {}, []
        for a, b in chosen:
            product = a * b
            symbol = existing.get(product)
            if symbol is None:
                symbol = sympy.Symbol(f"u{fresh}", real=True)
                fresh += 1
                new_temps.append(Assignment(symbol, product))
            for mul in where[(a, b)]:
                factors = swap[mul].args if mul in swap else mul.args
                if a in factors and b in factors and mul != product:
                    rest = list(factors)
                    rest.remove(a)
                    rest.remove(b)
                    swap[mul] = sympy.Mul(symbol, *rest)
        if not swap:
            return temps, outputs
        temps = [Assignment(t.symbol, t.value.xreplace(swap)) for t in temps] + new_temps
        outputs = [o.xreplace(swap) for o in outputs]


def prune(temps: list[Assignment], outputs: list) -> list[Assignment]:
    """The temporaries the outputs still need: a rewrite that re-evaluates a sum
    (xreplace) can cancel the only use of one (t0 - t1 + t0' with t0' = t1 - t0)."""
    by_symbol = {t.symbol: t for t in temps}
    needed, stack = set(), [s for o in outputs for s in o.free_symbols if s in by_symbol]
    while stack:
        symbol = stack.pop()
        if symbol not in needed:
            needed.add(symbol)
            stack.extend(s for s in by_symbol[symbol].value.free_symbols if s in by_symbol)
    return [t for t in temps if t.symbol in needed]


def order_and_name(temps: list[Assignment], outputs: list):
    """Dependencies first (stable), then temporaries renamed t0, t1, ... in order."""
    by_symbol = {t.symbol: t for t in temps}
    done, ordered = set(), []

    def place(t):
        if t.symbol in done:
            return
        done.add(t.symbol)
        for s in sorted(t.value.free_symbols, key=lambda x: x.name):
            if s in by_symbol:
                place(by_symbol[s])
        ordered.append(t)

    for t in temps:
        place(t)
    names = {t.symbol: sympy.Symbol(f"t{i}", real=True) for i, t in enumerate(ordered)}
    renamed = [Assignment(names[t.symbol], t.value.xreplace(names)) for t in ordered]
    return renamed, [o.xreplace(names) for o in outputs]


def choose_signs(temps: list[Assignment], outputs: list) -> tuple[list[Assignment], list]:
    """Store the negation of a temporary sum where that saves negations
    (T[1] = -c1*t7 - s1*t8 becomes c1*t7 - s1*t8 with t7 negated)."""
    exprs = [t.value for t in temps] + list(outputs)
    users: dict = {}
    for k, e in enumerate(exprs):
        for sym in e.free_symbols:
            users.setdefault(sym, []).append(k)
    cost = [count_ops([e]).arithmetic for e in exprs]
    negations = [_count(e)[_KINDS.index("neg")] for e in exprs]
    for k, t in enumerate(temps):
        if not exprs[k].is_Add:
            continue
        affected = [k] + [j for j in users.get(t.symbol, []) if j != k]
        # A sign flip moves only negations, so where there are none it cannot pay.
        if not any(negations[j] for j in affected):
            continue
        trial = {k: -exprs[k]}
        swap = {t.symbol: -t.symbol}
        for j in affected[1:]:
            trial[j] = exprs[j].xreplace(swap)
        new_cost = {j: count_ops([trial[j]]).arithmetic for j in affected}
        if sum(new_cost.values()) < sum(cost[j] for j in affected):
            for j in affected:
                exprs[j], cost[j] = trial[j], new_cost[j]
                negations[j] = _count(exprs[j])[_KINDS.index("neg")]
    n = len(temps)
    return [Assignment(t.symbol, exprs[k]) for k, t in enumerate(temps)], exprs[n:]


@functools.lru_cache(maxsize=1 << 17)
def _minus(expr: sympy.Expr) -> bool:
    return minus_sign(expr)


_KINDS = ("mul", "add", "neg", "div", "trig", "call")


def _plus(*tallies) -> tuple:
    return tuple(map(sum, zip(*tallies)))


@functools.lru_cache(maxsize=1 << 17)
def _count(expr, absorbed: bool = False) -> tuple:
    """Operations as the printers write `expr`, in the order of _KINDS; a
    negated term of a sum is a subtraction."""
    mul = add = neg = div = trig = call = 0
    parts = []
    if expr.is_Atom:
        return (0,) * 6
    if expr.is_Add:
        add = len(expr.args) - 1
        if all(_minus(arg) for arg in expr.args):
            neg = 1
        parts = [_count(-arg if _minus(arg) else arg, True) for arg in expr.args]
    elif expr.is_Mul:
        coeff, rest = expr.as_coeff_Mul()
        factors = sympy.Mul.make_args(rest)
        if coeff == -1:
            if not absorbed:
                neg = 1
            coeff = sympy.Integer(1)
        numerators = [f for f in factors if not (f.is_Pow and f.exp.is_negative)]
        denominators = [f for f in factors if f.is_Pow and f.exp.is_negative]
        mul = max(len(numerators) + (0 if coeff == 1 else 1) - 1, 0)
        div = len(denominators)
        parts = [_count(f) for f in numerators] + [_count(1 / f) for f in denominators]
    elif expr.is_Pow:
        if expr.exp == sympy.Rational(1, 2):
            call = 1
        elif expr.exp.is_Integer and expr.exp > 1:
            mul = int(expr.exp) - 1
        elif expr.exp == -1:
            div = 1
        else:
            call = 1
        parts = [_count(expr.base)]
    else:
        if isinstance(expr, (sympy.cos, sympy.sin, sympy.tan)):
            trig = 1
        else:
            call = 1
        parts = [_count(arg) for arg in expr.args]
    return _plus((mul, add, neg, div, trig, call), *parts)


def count_ops(values) -> OpCount:
    return OpCount(**dict(zip(_KINDS, _plus((0,) * 6, *[_count(v) for v in values]))))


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


@dataclasses.dataclass(frozen=True)
class Shared:
    """A routine after CSE and product sharing, before naming and sign choice."""
    constants: list
    temps: list
    outputs: list
    trig: list
    lower_bound: int


def share(entries, trig: TrigTable, parameters) -> Shared:
    constants, entries = name_constants(entries, {p.symbol for p in parameters})
    temps, outputs = cse(entries)
    temps, outputs = share_products(temps, outputs)
    temps = prune(temps, outputs)
    used = set()
    for value in [a.value for a in temps] + outputs:
        used |= value.free_symbols
    trig_defs = _trig_closure(used, trig)
    ops = count_ops([a.value for a in trig_defs] + [a.value for a in temps] + outputs)
    # Naming and sign choice change negations only (a test holds this), so
    # the other operations bound the final count from below.
    return Shared(constants, temps, outputs, trig_defs, ops.arithmetic - ops.neg)


def lower_bound(entries, trig: TrigTable, parameters, cache: dict) -> int:
    """What `optimize(...).ops.arithmetic` of these entries is at least."""
    return _shared(entries, trig, parameters, cache).lower_bound


def _shared(entries, trig, parameters, cache) -> Shared:
    key = ("shared", entries)
    if key not in cache:
        cache[key] = share(entries, trig, parameters)
    return cache[key]


def optimize(routine: Routine, trig: TrigTable, parameters, cache: dict | None = None) -> OptimizedRoutine:
    """CSE, constants, trig closure and op counts of one routine.

    `cache` lets a caller that costs candidate forms reuse the work when it
    emits the chosen one.
    """
    return dataclasses.replace(_optimized(routine.entries, trig, parameters, cache), routine=routine)


def cost(entries, trig: TrigTable, parameters, cache: dict | None = None) -> OpCount:
    """The op counts `optimize` gives a routine of these entries."""
    return _optimized(entries, trig, parameters, cache).ops


def _optimized(entries, trig, parameters, cache) -> OptimizedRoutine:
    """The optimised entries, for no routine yet (`routine` None), memoised in `cache`."""
    cache = {} if cache is None else cache
    if entries not in cache:
        cache[entries] = _finish(None, trig, parameters, _shared(entries, trig, parameters, cache))
    return cache[entries]


def _finish(routine: Routine | None, trig: TrigTable, parameters, shared: Shared) -> OptimizedRoutine:
    temps, outputs = order_and_name(shared.temps, shared.outputs)
    temps, outputs = choose_signs(temps, outputs)
    pruned = prune(temps, outputs)
    if len(pruned) < len(temps):     # names stay t0, t1, ... without gaps
        temps, outputs = order_and_name(pruned, outputs)
    used = set()
    for value in [a.value for a in temps] + outputs:
        used |= value.free_symbols
    constants = [a for a in shared.constants if a.symbol in used]
    trig_defs = shared.trig
    for a in trig_defs:
        used |= a.value.free_symbols
    in_constants = set().union(*[a.value.free_symbols for a in constants])
    params = tuple(p for p in parameters if p.symbol in used)
    constant_params = tuple(p for p in parameters if p.symbol in in_constants - used)
    # Constants are not counted: with parameters as constants they are literals.
    ops = count_ops([a.value for a in trig_defs] + [a.value for a in temps] + outputs)
    return OptimizedRoutine(routine=routine, parameters=params,
                            constant_parameters=constant_params, constants=tuple(constants),
                            trig=tuple(trig_defs),
                            temporaries=tuple(temps), outputs=tuple(outputs), ops=ops)
