"""Operation-count budgets: deterministic, so a regression fails the suite.

The budgets are not kinegen's own figures: every FK, and every combined
FK + J + det, must cost less than CasADi's FK and FK + J built independently
from the same DH table (tests/casadi_reference.py); sharing across FK, J and
det must pay; sine and cosine are called once per revolute joint. The emitted
Jacobian's cost against eq. 19.57 is held in test_jacobian.py.
"""

from __future__ import annotations

import json

import pytest

from conftest import ROOT, SHIPPED, robot_id

casadi_reference = pytest.importorskip("casadi_reference")


def _meta(path):
    return json.loads((ROOT / "generated" / path.stem / f"{path.stem}.json").read_text())


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_fk_and_jacobian_cost_less_than_casadi(path):
    fk, fk_jac = casadi_reference.functions(path)
    ours = _meta(path)["functions"]
    assert ours["fk"]["arithmetic"] < casadi_reference.op_counts(fk)["arithmetic"]
    assert ours["kinematics"]["arithmetic"] < casadi_reference.op_counts(fk_jac)["arithmetic"]
    assert ours["kinematics"]["trig"] <= casadi_reference.op_counts(fk_jac)["trig"]


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_sharing_pays(path):
    f = _meta(path)["functions"]
    separate = f["fk"]["arithmetic"] + f["jacobian"]["arithmetic"] + \
        f.get("jacobian_det", {"arithmetic": 0})["arithmetic"]
    assert f["kinematics"]["arithmetic"] < separate
    assert f["kinematics"]["trig"] == f["fk"]["trig"]     # one sine and cosine per joint


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_one_sine_and_cosine_per_revolute_joint(path):
    from dh_reference import Robot
    revolute = sum(j["revolute"] for j in Robot(path).joints)
    assert _meta(path)["functions"]["fk"]["trig"] == 2 * revolute


def test_anthropomorphic_fk_within_the_hand_derived_closed_form():
    """Issue 5's bound: the hand-derived closed form costs about 44 mul + 19 add = 63."""
    fk = _meta(ROOT / "robots" / "anthropomorphic.yaml")["functions"]["fk"]
    assert fk["arithmetic"] <= 63, fk
