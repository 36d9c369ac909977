"""Tree walks that visit each distinct subexpression once.

Kinematic entries are DAGs: the tip-to-base product reuses every inner
entry in several outer ones, so a plain recursive walk (or SymPy's uncached
`free_symbols`, `has`, `atoms`) is exponential in the number of joints.
These helpers memoise on the subexpression, which makes them linear.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import sympy


class Walker:
    """Memoised bottom-up rewriting and free-symbol queries."""

    def __init__(self):
        self._symbols: dict[sympy.Basic, frozenset] = {}

    def free_symbols(self, expr: sympy.Basic) -> frozenset:
        found = self._symbols.get(expr)
        if found is None:
            if expr.is_Symbol:
                found = frozenset((expr,))
            elif not expr.args:
                found = frozenset()
            else:
                found = frozenset().union(*(self.free_symbols(a) for a in expr.args))
            self._symbols[expr] = found
        return found


def rewrite(exprs, node: Callable[[sympy.Basic, tuple], sympy.Basic]) -> list:
    """Apply `node(original, new_args)` bottom-up to every distinct subexpression."""
    cache: dict[sympy.Basic, sympy.Basic] = {}

    def walk(expr):
        done = cache.get(expr)
        if done is not None:
            return done
        args = tuple(walk(a) for a in expr.args)
        result = node(expr, args)
        cache[expr] = result
        return result

    return [walk(e) for e in exprs]


def rebuild(expr: sympy.Basic, args: tuple) -> sympy.Basic:
    """`expr` with new arguments, or `expr` itself when they did not change.

    Equal, not identical: SymPy's cache may hand back an equal object built
    earlier in the process, and re-evaluating an unevaluated node (-(a + b))
    would change its structure, so the output would depend on what the
    process generated before.
    """
    if args == expr.args:
        return expr
    return expr.func(*args)


def collect(exprs, predicate: Callable[[sympy.Basic], bool]) -> list:
    """Distinct subexpressions satisfying `predicate`, in first-visit order."""
    seen: set = set()
    found: list = []

    def walk(expr):
        if expr in seen:
            return
        seen.add(expr)
        if predicate(expr):
            found.append(expr)
        for a in expr.args:
            walk(a)

    for e in exprs:
        walk(e)
    return found


def size(expr: sympy.Basic) -> int:
    """Operations in `expr` as a tree (n-ary sums and products count n - 1): a fast
    stand-in for sympy.count_ops when comparing two forms of one entry."""
    if not expr.args:
        return 0
    own = len(expr.args) - 1 if (expr.is_Add or expr.is_Mul) else 1
    return own + sum(size(a) for a in expr.args)


def minus_sign(expr: sympy.Basic) -> bool:
    """expr.could_extract_minus_sign(), without its deep comparisons.

    SymPy's Mul version first compares the product with its negation (only
    zoo*x equals it, which kinematics never holds); on a long chain's nested
    entries that comparison walks the whole tree. A sum keeps SymPy's rule:
    more negative terms than positive, ties decided by sort_key.
    """
    if expr.is_Mul:
        first = expr.args[0]
        return bool(first.is_Number and first.is_extended_negative)
    if expr.is_Add:
        negative = sum(1 for t in expr.args if minus_sign(t))
        if 2 * negative != len(expr.args):
            return 2 * negative > len(expr.args)
    return expr.could_extract_minus_sign()


def tree_size(exprs) -> int:
    """Nodes of `exprs` written out as trees (every shared subtree counted each time
    it occurs), computed in time linear in the distinct subexpressions."""
    memo: dict[int, int] = {}

    def count(expr):
        key = id(expr)          # the objects stay alive while counted
        found = memo.get(key)
        if found is None:
            found = memo[key] = 1 + sum(count(a) for a in expr.args)
        return found

    return sum(count(e) for e in exprs)


def number(expr: sympy.Expr, values: dict | None = None) -> float:
    """`expr` with `values` substituted, as the nearest double (evaluated to 30 digits,
    so that the last bit does not depend on the order of operations)."""
    return float(sympy.N(expr.xreplace(values) if values else expr, 30))


def numbers(matrix, values: dict):
    """A matrix of expressions with `values` substituted, as a NumPy array of the
    nearest doubles (30-digit evaluation, as `number`)."""
    return np.array(sympy.N(sympy.Matrix(matrix).xreplace(values), 30), dtype=float)
