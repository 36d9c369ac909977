"""Equivalent forms of a routine, and choosing the one with the fewest operations.

The FK as the chapter's nested product or as prefix products, either with one
rotation column rebuilt from the other two; FK + J combined in the ways that
share most. Costs are measured after CSE, so the choice is exact, and the
first form wins a tie (the chapter's, where it is among them).
"""

from __future__ import annotations

import sympy

from . import optimize
from .catalog import flat, matrix_entries
from ..derive.kinematics import cross
from .routine import Argument, Filled, OpCount, Routine


def _with_cross_column(matrix, k: int) -> sympy.ImmutableMatrix:
    """The pose with rotation column k rebuilt from the other two (n = s x a,
    s = a x n, a = n x s): an orthonormal right-handed frame allows it, and
    nine operations can undercut computing the column itself."""
    column = cross(matrix[:3, (k + 1) % 3], matrix[:3, (k + 2) % 3])
    m = sympy.Matrix(matrix)
    for r in range(3):
        m[r, k] = column[r]
    return sympy.ImmutableMatrix(m)


FK_FORMS = tuple(f"{product}{column}" for product in (
    "the chapter's nested product (tip to base)", "prefix products (base to tip)")
    for column in ("", ", with n = s x a", ", with s = a x n", ", with a = n x s"))


def fk_forms(kin, jac) -> list[tuple]:
    """FK entry lists to choose from, in the order of FK_FORMS."""
    forms = []
    for matrix in (kin.fk, jac.forward[-1]):
        forms.append(flat([matrix]))
        forms += [flat([_with_cross_column(matrix, k)]) for k in range(3)]
    return forms


def _ops(kmodel, entries, cache) -> OpCount:
    probe = Routine("probe", "", (), (), (Filled(Argument("out", (len(entries),), "")),), entries)
    return optimize.optimize(probe, kmodel.trig, kmodel.spec.parameters, cache).ops


def cheapest(kmodel, candidates, cache) -> int:
    """Index of the candidate entry list with fewest operations after CSE (first on ties).

    Branch and bound: each candidate's CSE gives a lower bound on its final
    count, and only those whose bound can still beat the best are finished.
    """
    bounds = [optimize.lower_bound(entries, kmodel.trig, kmodel.spec.parameters, cache)
              for entries in candidates]
    best, best_cost = None, None
    for index in sorted(range(len(candidates)), key=lambda k: (bounds[k], k)):
        if best is not None and (bounds[index], index) >= (best_cost, best):
            break
        cost = _ops(kmodel, candidates[index], cache).arithmetic
        if best is None or (cost, index) < (best_cost, best):
            best, best_cost = index, cost
    return best


def cheapest_combination(kmodel, fk_forms, fk_best: int, jac, form, det, cache) -> tuple:
    """Entries of FK + J (+ det) for `kinematics`: the nested FK forms with the
    cheapest J, or the prefix-frame FK forms with eq. 19.57 on the same frames
    (which then share every product), whichever costs least after CSE."""
    tail = (det.expr,) if det is not None and not det.numeric else ()
    half = len(fk_forms) // 2
    nested = matrix_entries(jac.base[form])
    direct = matrix_entries(jac.base["direct eq. 19.57"])
    # The rotation column rebuilt by a cross product is the one that pays for the FK.
    best = fk_best % half
    candidates = [fk_forms[best] + nested + tail, fk_forms[0] + nested + tail,
                  fk_forms[half + best] + direct + tail, fk_forms[half] + direct + tail]
    return candidates[cheapest(kmodel, candidates, cache)]


def cheapest_jacobian(kmodel, jac, cache) -> tuple[str, dict]:
    """The label of the cheapest bJe form, and every form's op counts."""
    form_ops = {label: _ops(kmodel, matrix_entries(matrix), cache)
                for label, matrix in jac.base.items()}
    # Ties go to the first form: Renaud's product with the chapter's split.
    return min(form_ops, key=lambda label: form_ops[label].arithmetic), form_ops


def cheapest_gram(kmodel, jac, cache):
    """The Gram matrix of manipulability as built or with every entry reduced by
    c^2 + s^2 = 1, whichever costs fewer operations after CSE (the first on ties)."""
    from ..derive.jacobian import gram
    candidates = [gram(jac, kmodel), gram(jac, kmodel, reduced=True)]
    return candidates[cheapest(kmodel, [matrix_entries(g) for g in candidates], cache)]
