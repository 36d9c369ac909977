"""Warnings about a robot's geometry, found numerically from the CasADi model:
joints whose axes make the Jacobian rank-deficient at every configuration
(coincident revolute axes, parallel prismatic axes, ...), and lengths whose
kinematics float or double cannot hold."""

from __future__ import annotations

import math

import numpy as np

from . import numeric
from ..errors import SpecError
from ..spec import RobotSpec

SAMPLES = 4
FLT_MAX, FLT_MIN = 3.4028234663852886e38, 1.1754943508222875e-38
DBL_MAX, DBL_MIN = 1.7976931348623157e308, 2.2250738585072014e-308


def scaled(jacobian: np.ndarray, length: float) -> np.ndarray:
    """J with its linear rows divided by the robot's length scale: the rank test then
    compares metres with radians on equal terms, whatever unit the lengths are in."""
    out = np.array(jacobian, dtype=float)
    out[:3] /= length
    return out


def dependent_joints(jacobians) -> tuple[int, list[int]]:
    """(rank, 1-based joints in a dependent set) from Jacobians at several q."""
    linear = max(np.abs(j[:3]).max() for j in jacobians)
    length = linear if linear > 0 else 1.0
    jacobians = [scaled(j, length) for j in jacobians]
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


def _constants(robot: RobotSpec) -> list[float]:
    """Every number of the robot file, in metres and radians."""
    values = [p.number for p in robot.parameters]
    values += [float(v.xreplace(robot.values).evalf(30)) for j in robot.joints
               for v in (j.alpha, j.a, j.d, j.theta, j.offset)]
    for fixed in (robot.base, robot.tool):
        for t in (fixed.pieces if fixed is not None else ()):
            values += [float(v.xreplace(robot.values).evalf(30))
                       for v in (*t.xyz, *t.rpy, t.alpha, t.a, t.theta, t.d)]
    return [abs(v) for v in values if v != 0]


def range_warnings(robot: RobotSpec, length: float, path: str) -> list[str]:
    """Float (and double) builds whose constants or results leave the type's range.

    `length` is the robot's length scale (its largest linear Jacobian entry). The
    largest results grow as a power of it: det J as length^3 (n = 6), and the Gram
    determinant inside manipulability as length^(2 min(n, 3)).
    """
    power = 3 if robot.ndof == 6 else 2 * min(robot.ndof, 3)
    which = "det J" if robot.ndof == 6 else "det(J^T J) in manipulability" if robot.ndof < 6 \
        else "det(J J^T) in manipulability"
    constants = _constants(robot)
    out = []
    for label, flag, high, low in (("a float build (KINEGEN_USE_FLOAT)", "float", FLT_MAX, FLT_MIN),
                                   ("double", "double", DBL_MAX, DBL_MIN)):
        problems = []
        big = [v for v in constants if v > high]
        tiny = [v for v in constants if v < low]
        if big:
            problems.append(f"the robot file's values up to {max(big):.3g} are beyond "
                            f"{flag}'s largest value {high:.3g}")
        if tiny:
            problems.append(f"the robot file's values down to {min(tiny):.3g} are below "
                            f"{flag}'s smallest normal value {low:.3g}")
        if length > 0:
            log = power * math.log10(length)
            if log > math.log10(high):
                problems.append(f"{which} reaches about 1e{log:.0f}, beyond {flag}'s largest "
                                f"value {high:.3g}")
            elif log < math.log10(low):
                problems.append(f"{which} falls to about 1e{log:.0f}, below {flag}'s smallest "
                                f"normal value {low:.3g}")
        if problems:
            out.append(str(SpecError(
                f"lengths of about {length:.3g} m: in {label} " + "; ".join(problems) +
                " (write the lengths in another unit?)", file=path, field="joints")))
    return out


def geometry_warnings(robot: RobotSpec, path: str | None = None) -> list[str]:
    path = path or robot.source_name
    function = numeric.function(robot)
    rng = np.random.default_rng(0)     # fixed: the same warnings every run
    jacobians = [np.array(function(q)[1]) for q in rng.uniform(-np.pi, np.pi, (SAMPLES, robot.ndof))]
    length = max(np.abs(j[:3]).max() for j in jacobians)
    out = range_warnings(robot, length, path)
    if not all(np.isfinite(j).all() for j in jacobians):
        return out     # the rank of an overflowed Jacobian says nothing
    rank, joints = dependent_joints(jacobians)
    if not joints:
        return out
    full = min(6, robot.ndof)
    names = ", ".join(f"{k} ({robot.joints[k - 1].name})" for k in joints)
    return out + [str(SpecError(
        f"the Jacobian has rank {rank} < {full} at every configuration: joints {names} "
        f"move the end effector in dependent ways (coincident or parallel axes?)",
        file=path, line=robot.joints[joints[0] - 1].line, field="joints"))]
