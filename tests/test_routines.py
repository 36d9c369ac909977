"""Routines' typed results: a routine's entries fill its results exactly, and every
backend has a way to write every kind of result."""

from __future__ import annotations

import sympy
import pytest

from conftest import ROOT
from generator import pipeline, spec
from generator.emit.c import CBackend
from generator.emit.cpp import CppBackend
from generator.emit.python import RETURNED as PYTHON_RETURNED
from generator.routines import routine
from generator.routines.routine import (Argument, Filled, NumericDet, Returned, ReturnedDet,
                                        ReturnedSqrtDet, Routine)

X = sympy.Symbol("x")
VECTOR = Argument("v", (2,), "two values")
SCALAR = Argument("s", (), "one value")


def test_entries_must_fill_the_results_exactly():
    Routine("ok", "", (), (), (Filled(VECTOR), Filled(SCALAR)), (X, X, X))
    with pytest.raises(ValueError, match="entries"):
        Routine("long", "", (), (), (Filled(VECTOR),), (X, X, X))
    with pytest.raises(ValueError, match="entries"):
        Routine("short", "", (), (), (Filled(VECTOR), Filled(SCALAR)), (X, X))
    # a numeric determinant takes no entry
    Routine("lu", "", (), (), (Filled(Argument("J", (2, 2), "")), NumericDet(SCALAR, of="J")),
            (X, X, X, X))


def test_a_returned_value_is_the_only_result():
    with pytest.raises(ValueError, match="only result"):
        Routine("two", "", (), (), (Returned(SCALAR), Filled(VECTOR)), (X, X, X))
    r = Routine("one", "", (), (), (Returned(SCALAR),), (X,))
    assert r.returned == Returned(SCALAR) and r.outputs == () and r.filled == (SCALAR,)


def test_every_backend_writes_every_kind_of_result():
    kinds = {Filled, NumericDet, Returned, ReturnedSqrtDet, ReturnedDet}
    assert set(CBackend.RESULTS) == kinds
    assert set(CppBackend.RESULTS) == kinds
    # Python returns its outputs as a tuple; only values it computes need a table.
    assert set(PYTHON_RETURNED) == set(routine.RETURNED)


def test_kinematics_lists_det_once():
    """Regression: `kinematics` appended det J's entry to entries that already ended
    with it. The second copy was never written, but it made CSE hoist det J into a
    temporary (and cost the PUMA 560 two negations). Routine now refuses entries
    that do not fill its results exactly, so generating raises if it recurs."""
    robot = spec.load(str(ROOT / "robots" / "anthropomorphic.yaml"))
    content = pipeline.run(robot, pipeline.Options(), formulas_only=True).formulas
    assert [label for label, _ in content.entries].count("kinematics.det") == 1
