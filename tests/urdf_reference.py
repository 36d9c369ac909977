"""An independent URDF oracle: the chain product of a URDF's origins and joint motions.

Nothing here imports the generator. The files are the tests' own (vendored or
written by `urdf_text`), read with the standard library's ElementTree.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ElementTree

import numpy as np

from dh_reference import rot_x, rot_y, rot_z, trans

QUARTER = 1e-5       # the import's default snaps: origin angles to quarter turns,
LENGTH = 1e-9        # lengths to 0 (axis components within QUARTER of 0 to 0)


def _numbers(element, key, default):
    if element is None or element.get(key) is None:
        return list(default)
    return [float(v) for v in element.get(key).split()]


def snap_angle(v: float) -> float:
    k = round(v / (math.pi / 2))
    return k * math.pi / 2 if abs(v - k * math.pi / 2) <= QUARTER else v


class Chain:
    """The joints from `base` to `tip` (default: the root and the only leaf)."""

    def __init__(self, path, base=None, tip=None, snapped=False):
        root = ElementTree.parse(path).getroot()
        self.joints = {}
        parent_of = {}
        for j in root.findall("joint"):
            origin = j.find("origin")
            xyz, rpy = _numbers(origin, "xyz", [0, 0, 0]), _numbers(origin, "rpy", [0, 0, 0])
            axis = np.array(_numbers(j.find("axis"), "xyz", [1, 0, 0]))
            if snapped:
                rpy = [snap_angle(v) for v in rpy]
                xyz = [0.0 if abs(v) <= LENGTH else v for v in xyz]
                axis = np.array([0.0 if abs(v) <= QUARTER else v for v in axis])
            entry = dict(name=j.get("name"), type=j.get("type"), parent=j.find("parent").get("link"),
                         child=j.find("child").get("link"), xyz=xyz, rpy=rpy,
                         axis=axis / np.linalg.norm(axis) if np.linalg.norm(axis) else axis,
                         origin=trans(*xyz) @ rot_z(rpy[2]) @ rot_y(rpy[1]) @ rot_x(rpy[0]),
                         raw_rpy=_numbers(origin, "rpy", [0, 0, 0]),
                         raw_xyz=_numbers(origin, "xyz", [0, 0, 0]))
            limit = j.find("limit")
            entry["limits"] = None if limit is None or j.get("type") == "continuous" else (
                float(limit.get("lower", 0)), float(limit.get("upper", 0)))
            self.joints[entry["name"]] = entry
            parent_of[entry["child"]] = entry
        links = [l.get("name") for l in root.findall("link")]
        if base is None:
            base = next(l for l in links if l not in parent_of)
        if tip is None:
            parents = {j["parent"] for j in self.joints.values()}
            tip = next(l for l in links if l not in parents)
        def from_root(link):
            out = []
            while link in parent_of:
                out.append(parent_of[link])
                link = parent_of[link]["parent"]
            return out[::-1]

        # bTtip = (rootTbase)^-1 rootTtip; the joints above both cancel (taken at 0)
        to_tip, to_base = from_root(tip), from_root(base)
        shared = 0
        while shared < min(len(to_tip), len(to_base)) and to_tip[shared] is to_base[shared]:
            shared += 1
        self.above = to_base[shared:]           # fixed joints from the base up
        self.chain = to_tip[shared:]
        self.moving = [j for j in self.chain if j["type"] != "fixed"]
        self.base, self.tip = base, tip

    @property
    def ndof(self):
        return len(self.moving)

    def fk(self, q) -> np.ndarray:
        t, k = np.eye(4), 0
        for j in self.above:
            t = t @ j["origin"]
        t = np.linalg.inv(t)
        for j in self.chain:
            t = t @ j["origin"]
            if j["type"] == "fixed":
                continue
            x, y, z = j["axis"]
            if j["type"] == "prismatic":
                t = t @ trans(*(q[k] * j["axis"]))
            else:
                skew = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
                motion = np.eye(4)
                motion[:3, :3] = np.eye(3) + math.sin(q[k]) * skew + (1 - math.cos(q[k])) * skew @ skew
                t = t @ motion
            k += 1
        return t

    def reach(self) -> float:
        return 1.0 + sum(np.linalg.norm(j["xyz"]) for j in self.chain + self.above)

    def snap_bound(self) -> float:
        """A bound on |T_raw - T_snapped| (first order, doubled): each snapped angle
        turns the rest of the chain, each snapped length moves it."""
        joints = self.chain + self.above
        angles = sum(abs(a - snap_angle(a)) for j in joints for a in j["raw_rpy"])
        lengths = sum(abs(v) for j in joints for v in j["raw_xyz"] if abs(v) <= LENGTH)
        axes = sum(abs(v) for j in joints for v in j["axis"] if abs(v) <= QUARTER)
        return 2 * ((angles + axes) * self.reach() + lengths) + 1e-13


def snapped_copy(path, out) -> None:
    """The URDF with the import's snaps written in (for Pinocchio to read)."""
    tree = ElementTree.parse(path)
    for j in tree.getroot().findall("joint"):
        origin = j.find("origin")
        if origin is not None:
            if origin.get("rpy"):
                origin.set("rpy", " ".join(repr(snap_angle(float(v))) for v in origin.get("rpy").split()))
            if origin.get("xyz"):
                origin.set("xyz", " ".join(repr(0.0 if abs(float(v)) <= LENGTH else float(v))
                                           for v in origin.get("xyz").split()))
        axis = j.find("axis")
        if axis is not None and axis.get("xyz"):
            axis.set("xyz", " ".join(repr(0.0 if abs(float(v)) <= QUARTER else float(v))
                                     for v in axis.get("xyz").split()))
    tree.write(out)


def _rpy(rot):
    pitch = math.atan2(-rot[2, 0], math.hypot(rot[0, 0], rot[1, 0]))
    if math.hypot(rot[0, 0], rot[1, 0]) < 1e-12:
        return math.atan2(-rot[1, 2], rot[1, 1]), pitch, 0.0
    return math.atan2(rot[2, 1], rot[2, 2]), pitch, math.atan2(rot[1, 0], rot[0, 0])


def _origin(t) -> str:
    xyz = " ".join(repr(float(v)) for v in t[:3, 3])
    rpy = " ".join(repr(float(v)) for v in _rpy(t[:3, :3]))
    return f'<origin xyz="{xyz}" rpy="{rpy}"/>'


def turns(count: int, rng, generic: bool):
    """A rotation per joint: quarter turns (axes along -z, x, -y, ...) or any."""
    out = []
    for _ in range(count):
        if generic:
            r, p, y = rng.uniform(-math.pi, math.pi, 3)
        else:
            r, p, y = (math.pi / 2 * k for k in rng.integers(-2, 3, 3))
        out.append(rot_z(y) @ rot_y(p) @ rot_x(r))
    return out


def urdf_text(robot, name="written", turned=None) -> str:
    """A URDF of a robot file (a dh_reference.Robot): one joint per DH row, with axis z,
    the row's constant part in the joint origins, base and tool as fixed joints.
    `turned`: a 4x4 rotation M per joint; the joint frame is then turned by M and its
    axis is M^-1 z (Rz(q) = M Rot(M^-1 z, q) M^-1), the same chain."""
    lines = [f'<robot name="{name}">', '  <link name="base_link"/>']
    pending, link = robot.base, "base_link"
    for i, j in enumerate(robot.joints):
        theta = j["offset"] if j["revolute"] else j["theta"]
        fixed = j["d"] if j["revolute"] else j["offset"]
        if robot.convention == "modified":
            origin = pending @ rot_x(j["alpha"]) @ trans(j["a"], 0, 0) @ rot_z(theta)
            if j["revolute"]:
                after = trans(0, 0, fixed)
            else:
                origin, after = origin @ trans(0, 0, fixed), np.eye(4)
        else:
            origin = pending @ rot_z(theta)
            if not j["revolute"]:
                origin = origin @ trans(0, 0, fixed)
                after = trans(j["a"], 0, 0) @ rot_x(j["alpha"])
            else:
                after = trans(0, 0, fixed) @ trans(j["a"], 0, 0) @ rot_x(j["alpha"])
        axis = "0 0 1"
        if turned is not None:
            m = turned[i]
            origin, after = origin @ m, m.T @ after
            axis = " ".join(repr(float(v)) for v in m[:3, :3].T @ np.array([0.0, 0, 1]))
        kind = "prismatic" if not j["revolute"] else ("revolute" if j["limits"] else "continuous")
        limits = j["limits"] or (-0.5, 0.5)
        limit = (f'<limit lower="{limits[0]!r}" upper="{limits[1]!r}" effort="1" velocity="1"/>'
                 if kind != "continuous" else "")
        lines += [f'  <link name="link{i + 1}"/>',
                  f'  <joint name="j{i + 1}" type="{kind}"><parent link="{link}"/>'
                  f'<child link="link{i + 1}"/>{_origin(origin)}<axis xyz="{axis}"/>{limit}</joint>']
        pending, link = after, f"link{i + 1}"
    lines += ['  <link name="tool"/>',
              f'  <joint name="tool_joint" type="fixed"><parent link="{link}"/><child link="tool"/>'
              f'{_origin(pending @ robot.tool)}</joint>', "</robot>"]
    return "\n".join(lines) + "\n"
