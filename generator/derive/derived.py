"""What the derive stage hands on: one frozen value per robot, the only thing the
routines and emit stages read of the derivation."""

from __future__ import annotations

from dataclasses import dataclass

from .ik import Plan
from .jacobian import Determinant, Jacobians
from .kinematics import Kinematics
from .model import KinematicModel


@dataclass(frozen=True)
class Derived:
    model: KinematicModel           # operations, joint variables, trig shorthands
    kinematics: Kinematics          # link transforms, their inverses, 0Tn, bTe, bT0, nTe
    jacobians: Jacobians            # bJe in every form, 0Jn, frame-k Jacobians, Renaud's factor
    det: Determinant | None         # det J and its factors (6 joints), else None
    ik: Plan                        # the closed-form IK plan, or why there is none

    @property
    def spec(self):
        return self.model.spec
