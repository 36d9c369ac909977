"""Warnings about a robot's geometry: joints whose axes make the Jacobian
rank-deficient at every configuration (coincident revolute axes, parallel
prismatic axes, ...), found numerically from the CasADi model."""

from __future__ import annotations

import numpy as np

from .errors import SpecError
from .spec import RobotSpec

SAMPLES = 4


def dependent_joints(jacobians) -> tuple[int, list[int]]:
    """(rank, 1-based joints in a dependent set) from Jacobians at several q."""
    ranks = [np.linalg.matrix_rank(j, tol=1e-9 * max(1.0, np.abs(j).max())) for j in jacobians]
    rank = max(ranks)
    full = min(jacobians[0].shape)
    if rank == full:
        return rank, []
    joints = []
    for k in range(jacobians[0].shape[1]):
        without = [np.delete(j, k, axis=1) for j in jacobians]
        if max(np.linalg.matrix_rank(w, tol=1e-9 * max(1.0, np.abs(w).max())) for w in without) == rank:
            joints.append(k + 1)
    return rank, joints


def geometry_warnings(robot: RobotSpec, path: str | None = None) -> list[str]:
    from .emit import casadi_model
    function = casadi_model.function(robot)
    rng = np.random.default_rng(0)     # fixed: the same warnings every run
    jacobians = [np.array(function(q)[1]) for q in rng.uniform(-np.pi, np.pi, (SAMPLES, robot.ndof))]
    rank, joints = dependent_joints(jacobians)
    if not joints:
        return []
    full = min(6, robot.ndof)
    names = ", ".join(f"{k} ({robot.joints[k - 1].name})" for k in joints)
    return [str(SpecError(
        f"the Jacobian has rank {rank} < {full} at every configuration: joints {names} "
        f"move the end effector in dependent ways (coincident or parallel axes?)",
        file=path or robot.source_name, line=robot.joints[joints[0] - 1].line, field="joints"))]
