"""The same robot as CasADi SX expressions: a peer derivation and its op counts.

Built from the NumPy oracle's numbers (tests/dh_reference.py), never from
kinegen: the DH product with exact cos/sin of quarter-turn angles (as a
careful CasADi user would write it), the geometric Jacobian by eq. 19.57.
"""

from __future__ import annotations

import math

import casadi as ca

from dh_reference import Robot

ARITHMETIC = {ca.OP_ADD, ca.OP_SUB, ca.OP_MUL, ca.OP_DIV, ca.OP_NEG, ca.OP_SQ, ca.OP_TWICE}
TRIG = {ca.OP_SIN, ca.OP_COS}


def _exact(value: float) -> float:
    nearest = round(value)
    return float(nearest) if abs(value - nearest) < 1e-12 else value


def _cs(angle):
    if isinstance(angle, float):
        return _exact(math.cos(angle)), _exact(math.sin(angle))
    return ca.cos(angle), ca.sin(angle)


def _rot_x(a):
    c, s = _cs(a)
    return ca.SX(ca.DM([[1, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1]])) + \
        ca.vertcat(ca.horzcat(0, 0, 0, 0), ca.horzcat(0, c, -s, 0),
                   ca.horzcat(0, s, c, 0), ca.horzcat(0, 0, 0, 0))


def _rot_z(t):
    c, s = _cs(t)
    return ca.vertcat(ca.horzcat(c, -s, 0, 0), ca.horzcat(s, c, 0, 0),
                      ca.horzcat(0, 0, 1, 0), ca.horzcat(0, 0, 0, 1))


def _trans(x, y, z):
    return ca.vertcat(ca.horzcat(1, 0, 0, x), ca.horzcat(0, 1, 0, y),
                      ca.horzcat(0, 0, 1, z), ca.horzcat(0, 0, 0, 1))


def model(path):
    """(q, T, J, frames) as SX: bTe, bJe at the end-effector origin in the base frame."""
    robot = Robot(path)
    q = ca.SX.sym("q", robot.ndof)
    t = ca.SX(robot.base)
    axes = []
    for i, j in enumerate(robot.joints):
        theta = q[i] + j["offset"] if j["revolute"] else j["theta"]
        d = j["d"] if j["revolute"] else q[i] + j["offset"]
        if robot.convention == "modified":
            t = t @ _rot_x(j["alpha"]) @ _trans(j["a"], 0, 0) @ _rot_z(theta) @ _trans(0, 0, d)
            axes.append(t)
        else:
            axes.append(t)
            t = t @ _rot_z(theta) @ _trans(0, 0, d) @ _trans(j["a"], 0, 0) @ _rot_x(j["alpha"])
    t = t @ ca.SX(robot.tool)
    pe = t[:3, 3]
    cols = []
    for j, frame in zip(robot.joints, axes):
        z, p = frame[:3, 2], frame[:3, 3]
        if j["revolute"]:
            cols.append(ca.vertcat(ca.cross(z, pe - p), z))
        else:
            cols.append(ca.vertcat(z, ca.SX.zeros(3)))
    return q, t, ca.horzcat(*cols)


def op_counts(function: ca.Function) -> dict:
    ops = [function.instruction_id(k) for k in range(function.n_instructions())]
    return {"arithmetic": sum(op in ARITHMETIC for op in ops),
            "trig": sum(op in TRIG for op in ops)}


def functions(path, prefix=""):
    q, t, j = model(path)
    return (ca.Function(f"{prefix}fk", [q], [t]), ca.Function(f"{prefix}fk_jac", [q], [t, j]))
