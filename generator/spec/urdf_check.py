"""The import's self-check: the written table against the URDF's own chain product."""

from __future__ import annotations

import math

import numpy as np

from .urdf_chain import Chain
from .urdf_geometry import Snapper, pose


def _axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    x, y, z = axis
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def urdf_fk(chain: Chain, snap: Snapper, q) -> np.ndarray:
    """bTtip of the snapped URDF chain at q: origins times joint motions."""
    t, k = np.eye(4), 0
    for joint in chain.up:
        t = t @ np.linalg.inv(snap.origin(joint))
    for joint in chain.joints:
        t = t @ snap.origin(joint)
        if joint.type == "fixed":
            continue
        axis = snap.axis(joint)
        motion = np.eye(4)
        if joint.type == "prismatic":
            motion[:3, 3] = q[k] * axis
        else:
            motion[:3, :3] = _axis_rotation(axis, q[k])
        t, k = t @ motion, k + 1
    return t


def dh_fk(spec, q) -> np.ndarray:
    """bTe of a loaded robot file at q, by a NumPy DH product."""
    values = spec.values

    def num(e):
        return float(e.xreplace(values).evalf(30))

    def dh(alpha, a, theta, d):
        ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
        rx = np.array([[1, 0, 0, 0], [0, ca, -sa, 0], [0, sa, ca, 0], [0, 0, 0, 1.0]])
        rz = np.array([[ct, -st, 0, 0], [st, ct, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
        tx, tz = np.eye(4), np.eye(4)
        tx[0, 3], tz[2, 3] = a, d
        return rx @ tx @ rz @ tz if spec.convention == "modified" else rz @ tz @ tx @ rx

    def fixed(transform):
        out = np.eye(4)
        for part in (transform.pieces if transform is not None else ()):
            if part.kind == "dh":
                out = out @ dh(num(part.alpha), num(part.a), num(part.theta), num(part.d))
            else:
                out = out @ pose([num(v) for v in part.xyz], [num(v) for v in part.rpy])
        return out

    t = fixed(spec.base)
    for value, joint in zip(q, spec.joints):
        if joint.revolute:
            t = t @ dh(num(joint.alpha), num(joint.a), value + num(joint.offset), num(joint.d))
        else:
            t = t @ dh(num(joint.alpha), num(joint.a), num(joint.theta), value + num(joint.offset))
    return t @ fixed(spec.tool)


def self_check(text: str, path: str, chain: Chain, options) -> None:
    """The written table reproduces the snapped URDF chain at random q, or an internal
    error: a wrong table must never reach a user."""
    from .load import load
    snap = Snapper(options.snap_angle, options.snap_length)
    spec = load(path, text.encode(), shown=f"{path} (as `kinegen import` writes it)")
    scale = 1.0 + sum(abs(v) for j in chain.joints + chain.up for v in j.xyz)
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = rng.uniform(-math.pi, math.pi, spec.ndof)
        error = np.abs(urdf_fk(chain, snap, q) - dh_fk(spec, q)).max()
        if not error <= 1e-9 * scale:
            raise AssertionError(f"imported table misses the URDF by {error:.3g} at q = {q}")
