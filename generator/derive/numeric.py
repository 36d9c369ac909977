"""The robot as a CasADi function of q, built from the DH table alone: the
`.casadi` file (emit/casadi.py) and the rank checks (derive/geometry.py).

Built from the DH table alone (a plain product of the link matrices, eq.
19.24 or its standard form), not from kinegen's symbolic formulas; the
Jacobian comes from CasADi's automatic differentiation. So the file is both
a model for optimal-control users and an independent derivation that the
tests hold the emitted Jacobians to.
"""

from __future__ import annotations

import functools
import math

from ..algebra.exprtools import number
from ..spec import RobotSpec

HALF_PI = math.pi / 2


def _cos_sin(ca, angle):
    """cos and sin, exact at whole quarter turns (cos(pi/2) = 0, not 6e-17)."""
    if isinstance(angle, float):
        k = round(angle / HALF_PI)
        if abs(angle - k * HALF_PI) < 1e-12:
            return (1.0, 0.0, -1.0, 0.0)[k % 4], (0.0, 1.0, 0.0, -1.0)[k % 4]
        return math.cos(angle), math.sin(angle)
    return ca.cos(angle), ca.sin(angle)


def _rot_x(ca, angle):
    c, s = _cos_sin(ca, angle)
    return ca.SX(ca.blockcat([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]]))


def _rot_y(ca, angle):
    c, s = _cos_sin(ca, angle)
    return ca.SX(ca.blockcat([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]]))


def _rot_z(ca, angle):
    c, s = _cos_sin(ca, angle)
    return ca.SX(ca.blockcat([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]))


def _trans(ca, x, y, z):
    return ca.SX(ca.blockcat([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]))


def _dh(ca, convention, alpha, a, theta, d):
    if convention == "modified":
        return _rot_x(ca, alpha) @ _trans(ca, a, 0, 0) @ _rot_z(ca, theta) @ _trans(ca, 0, 0, d)
    return _rot_z(ca, theta) @ _trans(ca, 0, 0, d) @ _trans(ca, a, 0, 0) @ _rot_x(ca, alpha)


def _fixed(ca, spec: RobotSpec, transform, values):
    if transform is None:
        return ca.SX.eye(4)
    if transform.kind == "chain":
        out = ca.SX.eye(4)
        for part in transform.parts:
            out = out @ _fixed(ca, spec, part, values)
        return out
    n = lambda e: number(e, values)    # noqa: E731
    if transform.kind == "dh":
        return _dh(ca, spec.convention, n(transform.alpha), n(transform.a),
                   n(transform.theta), n(transform.d))
    (x, y, z), (roll, pitch, yaw) = transform.xyz, transform.rpy
    return _trans(ca, n(x), n(y), n(z)) @ _rot_z(ca, n(yaw)) @ _rot_y(ca, n(pitch)) @ \
        _rot_x(ca, n(roll))


@functools.lru_cache(maxsize=16)     # the CLI's geometry check builds it too
def function(spec: RobotSpec):
    """casadi.Function `<robot>`: q (n) -> T = bTe (4x4), J = bJe (6xn, geometric,
    end-effector origin, base frame; by automatic differentiation)."""
    import casadi as ca
    values = spec.values
    q = ca.SX.sym("q", spec.ndof)
    t = _fixed(ca, spec, spec.base, values)
    for k, joint in enumerate(spec.joints):
        n = lambda e: number(e, values)    # noqa: E731
        if joint.revolute:
            theta, d = q[k] + n(joint.offset), n(joint.d)
        else:
            theta, d = n(joint.theta), q[k] + n(joint.offset)
        t = t @ _dh(ca, spec.convention, n(joint.alpha), n(joint.a), theta, d)
    t = t @ _fixed(ca, spec, spec.tool, values)
    p, rot = t[:3, 3], t[:3, :3]
    linear = ca.jacobian(p, q)
    dvec = ca.jacobian(ca.vec(rot), q)     # d vec(R) / dq, vec column-major
    angular = []
    for k in range(spec.ndof):
        skew = ca.reshape(dvec[:, k], 3, 3) @ rot.T    # S(w_k) = dR/dq_k R^T
        angular.append(ca.vertcat(skew[2, 1], skew[0, 2], skew[1, 0]))
    jac = ca.vertcat(linear, ca.horzcat(*angular))
    return ca.Function(spec.name, [q], [t, jac], ["q"], ["T", "J"])
