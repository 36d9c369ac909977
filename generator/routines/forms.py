"""Equivalent forms of a routine, and choosing the one with the fewest operations.

The FK as the chapter's nested product or as prefix products, either with one
rotation column rebuilt from the other two; FK + J combined in the ways that
share most. Costs are measured after CSE, so the choice is exact, and the
first form wins a tie (the chapter's, where it is among them).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from . import optimize
from .catalog import flat, matrix_entries
from ..derive.jacobian import DIRECT
from ..derive.kinematics import cross
from .routine import OpCount


def _with_cross_column(matrix, k: int) -> sympy.ImmutableMatrix:
    """The pose with rotation column k rebuilt from the other two (n = s x a,
    s = a x n, a = n x s): an orthonormal right-handed frame allows it, and
    nine operations can undercut computing the column itself."""
    column = cross(matrix[:3, (k + 1) % 3], matrix[:3, (k + 2) % 3])
    m = sympy.Matrix(matrix)
    for r in range(3):
        m[r, k] = column[r]
    return sympy.ImmutableMatrix(m)


@dataclass(frozen=True)
class Form:
    """One of several equivalent entry lists for a routine, and what it is."""
    label: str                          # as the docs and the JSON name it
    entries: tuple[sympy.Expr, ...]
    prefix: bool = False                # FK: on the prefix products (base to tip)
    column: int | None = None           # FK: the rotation column rebuilt by a cross product


_COLUMNS = ("", ", with n = s x a", ", with s = a x n", ", with a = n x s")


def fk_forms(kin, jac) -> tuple[Form, ...]:
    """The FK forms to choose from: the chapter's nested product first."""
    forms = []
    for prefix, matrix, product in ((False, kin.fk, "the chapter's nested product (tip to base)"),
                                    (True, jac.forward[-1], "prefix products (base to tip)")):
        forms.append(Form(product, flat([matrix]), prefix))
        forms += [Form(product + _COLUMNS[k + 1], flat([_with_cross_column(matrix, k)]), prefix, k)
                  for k in range(3)]
    return tuple(forms)


def _fk(forms, prefix: bool, column: int | None) -> Form:
    return next(f for f in forms if f.prefix == prefix and f.column == column)


def _ops(kmodel, entries, cache) -> OpCount:
    return optimize.cost(entries, kmodel.trig, kmodel.spec.parameters, cache)


def cheapest(kmodel, candidates, cache):
    """The Form with fewest operations after CSE, the first on ties.

    Branch and bound: each candidate's CSE gives a lower bound on its final
    count, and only those whose bound can still beat the best are finished.
    """
    entries = [c.entries for c in candidates]
    bounds = [optimize.lower_bound(e, kmodel.trig, kmodel.spec.parameters, cache) for e in entries]
    best, best_cost = None, None
    for index in sorted(range(len(candidates)), key=lambda k: (bounds[k], k)):
        if best is not None and (bounds[index], index) >= (best_cost, best):
            break
        cost = _ops(kmodel, entries[index], cache).arithmetic
        if best is None or (cost, index) < (best_cost, best):
            best, best_cost = index, cost
    return candidates[best]


def cheapest_combination(kmodel, fk_forms, fk_best: Form, jac, jac_form: Form, det, cache) -> Form:
    """FK + J (+ det) for `kinematics`: the nested FK forms with the cheapest J, or
    the prefix-frame FK forms with eq. 19.57 on the same frames (which then share
    every product), whichever costs least after CSE."""
    tail = (det.expr,) if det is not None and not det.numeric else ()
    direct = matrix_entries(jac.base[DIRECT])
    # The rotation column rebuilt by a cross product is the one that pays for the FK.
    candidates = []
    for prefix, j_entries, j_label in ((False, jac_form.entries, jac_form.label),
                                       (True, direct, DIRECT)):
        for column in (fk_best.column, None):
            fk = _fk(fk_forms, prefix, column)
            candidates.append(Form(f"{fk.label}; {j_label}", fk.entries + j_entries + tail))
    return cheapest(kmodel, candidates, cache)


def jacobian_forms(jac) -> tuple[Form, ...]:
    """bJe by every form derived, Renaud's product with the chapter's split first."""
    return tuple(Form(label, matrix_entries(matrix)) for label, matrix in jac.base.items())


def cheapest_jacobian(kmodel, jac, cache) -> tuple[Form, dict]:
    """The cheapest bJe form, and every form's op counts by label."""
    forms = jacobian_forms(jac)
    form_ops = {f.label: _ops(kmodel, f.entries, cache) for f in forms}
    # Ties go to the first form: Renaud's product with the chapter's split.
    best = min(forms, key=lambda f: form_ops[f.label].arithmetic)
    return best, form_ops


def cheapest_gram(kmodel, jac, cache):
    """The Gram matrix of manipulability as built or with every entry reduced by
    c^2 + s^2 = 1, whichever costs fewer operations after CSE (the first on ties)."""
    from ..derive.jacobian import gram
    candidates = [gram(jac, kmodel), gram(jac, kmodel, reduced=True)]
    forms = [Form(label, matrix_entries(g)) for label, g in zip(("as built", "reduced"), candidates)]
    return candidates[forms.index(cheapest(kmodel, forms, cache))]
