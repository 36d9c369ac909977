"""What the numerical IK templates need: the task rows a robot reaches, the seeds'
ranges, the defaults of the options."""

from __future__ import annotations

import math

import numpy as np

from ..algebra import exprtools
from ..derive.derived import Derived
from ..derive.ik import wrist_is_spherical
from .printers import float_text

ROW_NAMES = ("x", "y", "z", "wx", "wy", "wz")
PRIMES = (2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97)

# Defaults of the options, chosen by bench/ik_numeric.py.
ITERATIONS = 50
STARTS = 200
DAMPING = "0.0"
# lambda^2 = LAMBDA_SCALE |e|^2 / 2 + damping: Sugihara's |e|^2 / 2 over-damps steps far from
# the solution (PUMA 560: 37.6 iterations a solve at 1, 25.6 at 0.1, no failure in 10,000).
LAMBDA_SCALE = "0.1"


def task_rows(derived: Derived) -> int:
    """Bit k set where row k of bJe is not identically zero: the rows any pose of the
    robot can be asked to reach (SCARA: x, y, z, wz; a planar arm: x, y, wz)."""
    jac = next(iter(derived.jacobians.base.values()))
    mask = 0
    for k in range(6):
        if any(entry != 0 for entry in jac[k, :]):
            mask |= 1 << k
    return mask


def wrist_weighted(spec) -> bool:
    """A spherical wrist whose axes 4 and 5 are not parallel, so that axis 4 x axis 5
    (the direction eq. 19.105 weights) is defined: wrist_weight is emitted."""
    if not wrist_is_spherical(spec):
        return False
    alpha = spec.joints[4 if spec.convention == "modified" else 3].alpha     # between axes 4 and 5
    return abs(math.sin(exprtools.number(alpha, spec.values))) > 1e-9


def reach(derived: Derived, travel: bool = False) -> float:
    """An upper bound of the distance from base to tool: every constant length summed;
    with `travel`, and each prismatic joint's largest |limit| (none without limits)."""
    spec, values = derived.spec, derived.spec.values
    total = 0.0
    for joint in spec.joints:
        total += abs(exprtools.number(joint.a, values))
        if joint.revolute:
            total += abs(exprtools.number(joint.d, values))
        elif travel and joint.limits is not None:
            total += max(abs(joint.limits[0]), abs(joint.limits[1]))
    for matrix in (derived.kinematics.base, derived.kinematics.tool):
        total += float(np.linalg.norm(exprtools.numbers(matrix, values)[:3, 3]))
    return total


def context(derived: Derived, literal: str) -> dict:
    """Template values; `literal` wraps a number in the language's float literal."""
    spec = derived.spec
    if spec.ndof > len(PRIMES):
        raise ValueError(f"numerical IK seeds for at most {len(PRIMES)} joints")
    rows = task_rows(derived)
    span = max(reach(derived), 1e-3)
    low, high = [], []
    for joint in spec.joints:
        if joint.limits is not None:
            lo, hi = joint.limits
        elif joint.revolute:
            lo, hi = -math.pi, math.pi
        else:
            lo, hi = -span, span
        low.append(literal.format(float_text(lo)))
        high.append(literal.format(float_text(hi)))
    return dict(
        rows=rows,
        rows_doc=", ".join(name for k, name in enumerate(ROW_NAMES) if rows & (1 << k)),
        reach=f"{span:.6g}",
        seed_low=low, seed_high=high,
        limited=[int(j.limits is not None) for j in spec.joints],
        wrapped=[int(j.limits is None and j.revolute) for j in spec.joints],
        revolute=[j.revolute for j in spec.joints],
        primes=list(PRIMES[:spec.ndof]),
        iterations=ITERATIONS, starts=STARTS, damping=DAMPING, lambda_scale=LAMBDA_SCALE,
        wrist_weight=wrist_weighted(spec),
        velocity=[literal.format(float_text(j.velocity or 0.0)) for j in spec.joints],
        velocity_limited=any(j.velocity is not None for j in spec.joints),
    )
