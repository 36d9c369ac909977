"""An independent numeric oracle: robot files read with PyYAML and a NumPy DH product.

Nothing here imports the generator. Values are evaluated by a small
allow-listed walk over Python's AST (test code, on the repository's own
robot files), and every transform is a plain product of 4x4 matrices.
"""

from __future__ import annotations

import ast
import math
import operator

import numpy as np
import yaml

_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv}
_FUNCS = {name: getattr(math, name) for name in
          ("sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "atan2")}


def evaluate(text, names) -> float:
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        return float(text)

    def walk(node):
        if isinstance(node, ast.Expression):
            return walk(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return float(node.value)
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            return _BINARY[type(node.op)](walk(node.left), walk(node.right))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            value = walk(node.operand)
            return -value if isinstance(node.op, ast.USub) else value
        if isinstance(node, ast.Name):
            return math.pi if node.id == "pi" else names[node.id]
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            return _FUNCS[node.func.id](*[walk(a) for a in node.args])
        raise ValueError(f"oracle cannot evaluate {ast.dump(node)}")

    return walk(ast.parse(str(text), mode="eval"))


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def trans(x, y, z):
    t = np.eye(4)
    t[:3, 3] = (x, y, z)
    return t


def dh(convention, alpha, a, theta, d):
    if convention == "modified":      # Rot(X, alpha) Trans(X, a) Rot(Z, theta) Trans(Z, d)
        return rot_x(alpha) @ trans(a, 0, 0) @ rot_z(theta) @ trans(0, 0, d)
    return rot_z(theta) @ trans(0, 0, d) @ trans(a, 0, 0) @ rot_x(alpha)


class Robot:
    """The numbers of a robot file, and its kinematics by matrix products."""

    def __init__(self, path, overrides=None):
        with open(path) as handle:
            data = yaml.safe_load(handle)
        self.data = data
        self.name = data["name"]
        self.convention = data["convention"]
        scale = math.pi / 180 if data.get("angle_unit", "rad") == "deg" else 1.0
        self.names = {}
        for key, value in (data.get("parameters") or {}).items():
            self.names[key] = evaluate(value, self.names)
        self.names.update(overrides or {})
        ev = lambda v: evaluate(v, self.names)  # noqa: E731
        self.joints = []
        for j in data["joints"]:
            revolute = j["type"] == "revolute"
            offset = ev(j.get("offset", 0)) * (scale if revolute else 1.0)
            limits = None
            if "limits" in j:
                limits = tuple(ev(v) * (scale if revolute else 1.0) for v in j["limits"])
            velocity = ev(j["velocity"]) * (scale if revolute else 1.0) if "velocity" in j else None
            self.joints.append(dict(
                revolute=revolute, alpha=ev(j["alpha"]) * scale, a=ev(j["a"]),
                d=ev(j.get("d", 0)), theta=ev(j.get("theta", 0)) * scale,
                offset=offset, limits=limits, velocity=velocity))
        self.base = self._fixed(data.get("base"), scale, ev)
        self.tool = self._fixed(data.get("tool"), scale, ev)

    def saturated(self, qdot) -> np.ndarray:
        """qdot divided by max(1, max_j |qdot_j| / velocity_j) over the joints with a
        speed limit (the robot file's `velocity`): the fastest at its limit."""
        qdot = np.asarray(qdot, dtype=float)
        ratios = [abs(x) / j["velocity"] for x, j in zip(qdot, self.joints) if j["velocity"]]
        return qdot / max([1.0] + ratios)

    def _fixed(self, node, scale, ev):
        if node is None:
            return np.eye(4)
        if isinstance(node, list):      # transforms applied left to right
            out = np.eye(4)
            for part in node:
                out = out @ self._fixed(part, scale, ev)
            return out
        if set(node) <= {"xyz", "rpy"}:
            x, y, z = (ev(v) for v in node.get("xyz", [0, 0, 0]))
            r, p, w = (ev(v) * scale for v in node.get("rpy", [0, 0, 0]))
            return trans(x, y, z) @ rot_z(w) @ rot_y(p) @ rot_x(r)
        return dh(self.convention, ev(node.get("alpha", 0)) * scale, ev(node.get("a", 0)),
                  ev(node.get("theta", 0)) * scale, ev(node.get("d", 0)))

    @property
    def ndof(self):
        return len(self.joints)

    def link(self, i, qi):
        """i-1 T i for joint index i (0-based) at joint value qi."""
        j = self.joints[i]
        if j["revolute"]:
            return dh(self.convention, j["alpha"], j["a"], qi + j["offset"], j["d"])
        return dh(self.convention, j["alpha"], j["a"], j["theta"], qi + j["offset"])

    def fk_0n(self, q):
        t = np.eye(4)
        for i, qi in enumerate(q):
            t = t @ self.link(i, qi)
        return t

    def fk(self, q):
        return self.base @ self.fk_0n(q) @ self.tool

    def frames(self, q):
        """bT0, bT1, ..., bTn."""
        out = [self.base]
        for i, qi in enumerate(q):
            out.append(out[-1] @ self.link(i, qi))
        return out

    def jacobian(self, q):
        """Geometric bJe (6xn) from each joint's axis and a point on it, in the base frame:
        z (x) (p_e - p) and z for a revolute joint, z and 0 for a prismatic one. The axis
        of joint i is z of frame i (modified DH) or of frame i-1 (standard DH)."""
        frames = self.frames(q)
        pe = (frames[-1] @ self.tool)[:3, 3]
        columns = []
        for i, j in enumerate(self.joints):
            f = frames[i + 1] if self.convention == "modified" else frames[i]
            z, p = f[:3, 2], f[:3, 3]
            if j["revolute"]:
                columns.append(np.concatenate([np.cross(z, pe - p), z]))
            else:
                columns.append(np.concatenate([z, np.zeros(3)]))
        return np.array(columns).T

    def fk_batch(self, q):
        """bTe for each row of q (N x n), by the same products, vectorised."""
        q = np.atleast_2d(q)
        t = np.broadcast_to(self.base, (len(q), 4, 4)).copy()
        for i, j in enumerate(self.joints):
            t = t @ _dh_batch(self.convention, j, q[:, i])
        return t @ self.tool

    def reach(self):
        """A bound on the distance of any frame origin from the base."""
        total = np.linalg.norm(self.base[:3, 3]) + np.linalg.norm(self.tool[:3, 3])
        for j in self.joints:
            total += abs(j["a"]) + abs(j["d"])
            if not j["revolute"]:
                low, high = j["limits"] or (-1.0, 1.0)
                total += max(abs(low), abs(high)) + abs(j["offset"])
        return total

    def random_q(self, rng, count):
        out = np.empty((count, self.ndof))
        for i, j in enumerate(self.joints):
            low, high = j["limits"] or ((-math.pi, math.pi) if j["revolute"] else (-0.5, 0.5))
            out[:, i] = rng.uniform(low, high, count)
        return out


def _dh_batch(convention, j, qi):
    """N link transforms of joint j at the values qi."""
    n = len(qi)
    theta = qi + j["offset"] if j["revolute"] else np.full(n, j["theta"])
    d = np.full(n, j["d"]) if j["revolute"] else qi + j["offset"]
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = math.cos(j["alpha"]), math.sin(j["alpha"])
    a = j["a"]
    out = np.zeros((n, 4, 4))
    out[:, 3, 3] = 1.0
    if convention == "modified":    # Rx(alpha) Tx(a) Rz(theta) Tz(d)
        out[:, 0, 0], out[:, 0, 1], out[:, 0, 3] = ct, -st, a
        out[:, 1, 0], out[:, 1, 1], out[:, 1, 2], out[:, 1, 3] = ca * st, ca * ct, -sa, -sa * d
        out[:, 2, 0], out[:, 2, 1], out[:, 2, 2], out[:, 2, 3] = sa * st, sa * ct, ca, ca * d
    else:                           # Rz(theta) Tz(d) Tx(a) Rx(alpha)
        out[:, 0, 0], out[:, 0, 1], out[:, 0, 2], out[:, 0, 3] = ct, -st * ca, st * sa, a * ct
        out[:, 1, 0], out[:, 1, 1], out[:, 1, 2], out[:, 1, 3] = st, ct * ca, -ct * sa, a * st
        out[:, 2, 1], out[:, 2, 2], out[:, 2, 3] = sa, ca, d
    return out
