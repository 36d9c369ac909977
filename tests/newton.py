"""A numerical inverse kinematics written in the tests: multi-start damped Newton
(Levenberg-Marquardt) on the NumPy DH product, vectorised over the starts. It knows
nothing of kinegen; the closed-form IK must contain every solution it finds."""

from __future__ import annotations

import numpy as np

from dh_reference import Robot


def _error(robot: Robot, q: np.ndarray, target: np.ndarray) -> np.ndarray:
    """N x 6: position error and the orientation error 1/2 (n x n_t + s x s_t + a x a_t)."""
    t = robot.fk_batch(q)
    position = target[:3, 3] - t[:, :3, 3]
    orientation = 0.5 * sum(np.cross(t[:, :3, k], target[:3, k]) for k in range(3))
    return np.concatenate([position, orientation], axis=1)


def solve(robot: Robot, target: np.ndarray, starts: np.ndarray, iterations: int = 80,
          step: float = 1e-7, fixed: tuple[int, float] | None = None) -> np.ndarray:
    """The distinct solutions (angles wrapped into (-pi, pi]) Newton reaches from `starts`;
    `fixed` (joint, value): that joint held at the value (a 7R arm's free joint)."""
    q = np.array(starts, dtype=float)
    n = q.shape[1]
    if fixed is not None:
        q[:, fixed[0]] = fixed[1]
    for _ in range(iterations):
        e = _error(robot, q, target)
        jac = np.zeros((len(q), 6, n))
        for k in range(n):
            if fixed is not None and k == fixed[0]:
                continue          # a zero column: the damped step leaves the joint alone
            dq = np.zeros(n)
            dq[k] = step
            jac[:, :, k] = (_error(robot, q - dq, target) - _error(robot, q + dq, target)) / (2 * step)
        damping = 1e-6 + 0.1 * np.minimum(1.0, np.linalg.norm(e, axis=1) ** 2)[:, None, None]
        normal = np.einsum("bki,bkj->bij", jac, jac) + damping * np.eye(n)
        q = q + np.linalg.solve(normal, np.einsum("bki,bk->bi", jac, e)[..., None])[..., 0]
    scale = max(1.0, robot.reach())
    # The whole pose: the orientation error also vanishes half a turn away.
    misses = np.abs(robot.fk_batch(q) - target)
    done = q[np.maximum(misses[:, :3, :3].max(axis=(1, 2)),
                        misses[:, :3, 3].max(axis=1) / scale) < 1e-10]
    revolute = np.array([j["revolute"] for j in robot.joints])
    done[:, revolute] = np.angle(np.exp(1j * done[:, revolute]))
    distinct: list[np.ndarray] = []
    for candidate in done:
        if all(_wrapped_gap(candidate, d, revolute) > 1e-6 for d in distinct):
            distinct.append(candidate)
    return np.array(distinct).reshape(-1, n)


def _wrapped_gap(a, b, revolute) -> float:
    d = np.asarray(a, float) - np.asarray(b, float)
    d[revolute] = np.angle(np.exp(1j * d[revolute]))
    return float(np.abs(d).max())
