"""Safe URDF reading: links and joints with their lines, validated, no geometry yet.

XML is parsed by defusedxml with DTDs, entities and external references
refused (a billion-laughs or XXE file is an error, not a hang or a file read).
Only `<link>` and `<joint>` elements directly under `<robot>` matter; visual,
collision, inertial, gazebo and transmission content is ignored.
"""

from __future__ import annotations

import dataclasses
import math
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field

import defusedxml
import defusedxml.ElementTree

from ..errors import SpecError
from ..files import read_input

MAX_BYTES = 8 << 20
MAX_LENGTH = 1e6        # m, an origin's coordinates
MAX_ANGLE = 1e3         # rad, an origin's angles (beyond, a quarter turn is not resolved)
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")


@dataclass
class _Element:
    tag: str
    attrib: dict
    line: int
    children: list = field(default_factory=list)

    def find(self, tag: str) -> "_Element | None":
        return next((c for c in self.children if c.tag == tag), None)

    def findall(self, tag: str) -> list["_Element"]:
        return [c for c in self.children if c.tag == tag]


class _Builder:
    """An expat target that keeps each element's line (ElementTree's do not)."""

    def __init__(self):
        self.parser = None
        self.stack: list[_Element] = []
        self.root: _Element | None = None

    def start(self, tag, attrib):
        element = _Element(tag, dict(attrib), self.parser.parser.CurrentLineNumber)
        if self.stack:
            self.stack[-1].children.append(element)
        else:
            self.root = element
        self.stack.append(element)
        return element

    def end(self, tag):
        return self.stack.pop()

    def data(self, text):
        pass

    def close(self):
        return self.root


@dataclass(frozen=True)
class UrdfJoint:
    name: str
    type: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]        # unit vector in the joint frame
    limits: tuple[float, float] | None      # revolute and prismatic
    velocity: float | None
    line: int
    mimic: int | None = None                # line of its <mimic>, refused in a chain


@dataclass(frozen=True)
class UrdfRobot:
    name: str
    links: dict                     # link name -> line
    joints: tuple[UrdfJoint, ...]
    path: str
    data: bytes


class _Reader:
    def __init__(self, path: str):
        self.path = path

    def fail(self, message: str, line: int | None = None, joint: str | None = None,
             field: str | None = None) -> SpecError:
        return SpecError(message, file=self.path, line=line, joint=joint, field=field)

    def numbers(self, element: _Element, key: str, count: int, default, joint: str,
                bound: float | None = None) -> tuple:
        text = element.attrib.get(key)
        if text is None:
            return default
        parts = text.split()
        what = f"<{element.tag} {key}>"
        if len(parts) != count:
            raise self.fail(f"{what} needs {count} numbers, got {text!r}", element.line, joint, key)
        try:
            values = tuple(float(p) for p in parts)
        except ValueError:
            raise self.fail(f"{what} is not a list of numbers: {text!r}", element.line, joint,
                            key) from None
        if not all(math.isfinite(v) for v in values):
            raise self.fail(f"{what} holds a non-finite value: {text!r}", element.line, joint, key)
        if bound is not None and any(abs(v) > bound for v in values):
            raise self.fail(f"{what} holds a value beyond +-{bound:g}: {text!r} (an arm's "
                            f"lengths in m and angles in rad are far smaller)", element.line,
                            joint, key)
        return values

    def joint(self, node: _Element) -> UrdfJoint:
        name = node.attrib.get("name")
        if not name:
            raise self.fail("<joint> without a name", node.line)
        kind = node.attrib.get("type")
        if kind not in JOINT_TYPES:
            raise self.fail(f"type {kind!r} is not one of {', '.join(JOINT_TYPES)}", node.line,
                            name, "type")
        ends = {}
        for tag in ("parent", "child"):
            element = node.find(tag)
            if element is None or not element.attrib.get("link"):
                raise self.fail(f"missing <{tag} link=...>", node.line, name, tag)
            ends[tag] = element.attrib["link"]
        origin = node.find("origin")
        xyz = rpy = (0.0, 0.0, 0.0)
        if origin is not None:
            xyz = self.numbers(origin, "xyz", 3, xyz, name, MAX_LENGTH)
            rpy = self.numbers(origin, "rpy", 3, rpy, name, MAX_ANGLE)
        axis = (1.0, 0.0, 0.0)      # URDF's default
        element = node.find("axis")
        if element is not None:
            axis = self.numbers(element, "xyz", 3, axis, name)
        if kind in ("revolute", "continuous", "prismatic"):
            largest = max(abs(v) for v in axis)
            if largest < 1e-12:
                raise self.fail(f"the axis {axis} is zero", (element or node).line, name, "axis")
            scaled = [v / largest for v in axis]    # no overflow in the norm of 1e300s
            norm = math.sqrt(sum(v * v for v in scaled))
            axis = tuple(v / norm for v in scaled)    # as urdfdom and Pinocchio do
        limits = velocity = None
        limit = node.find("limit")
        if kind in ("revolute", "prismatic"):
            if limit is None:
                raise self.fail(f"a {kind} joint needs <limit lower=... upper=...>", node.line,
                                name, "limit")
            low, = self.numbers(limit, "lower", 1, (0.0,), name)
            high, = self.numbers(limit, "upper", 1, (0.0,), name)
            if low > high:
                raise self.fail(f"<limit> needs lower < upper, got [{low}, {high}]", limit.line,
                                name, "limit")
            # lower = upper (often both left at 0): urdfdom reads it; no range to carry over
            limits = (low, high) if low < high else None
        if limit is not None and kind in ("revolute", "prismatic", "continuous"):
            speed, = self.numbers(limit, "velocity", 1, (0.0,), name)
            velocity = speed if speed > 0 else None
        return UrdfJoint(name, kind, ends["parent"], ends["child"], xyz, rpy, axis, limits,
                         velocity, node.line)

    def robot(self, data: bytes) -> UrdfRobot:
        builder = _Builder()
        parser = defusedxml.ElementTree.DefusedXMLParser(
            target=builder, forbid_dtd=True, forbid_entities=True, forbid_external=True)
        builder.parser = parser
        try:
            parser.feed(data)
            root = parser.close()
        except defusedxml.DefusedXmlException as exc:
            what = "a DTD (<!DOCTYPE>)" if isinstance(exc, defusedxml.DTDForbidden) else \
                "an entity declaration" if isinstance(exc, defusedxml.EntitiesForbidden) else \
                "an external reference"
            raise self.fail(f"refused XML: {what} is not allowed (kinegen expands no entities "
                            f"and reads no other file)", parser.parser.CurrentLineNumber) from None
        except ElementTree.ParseError as exc:
            raise self.fail(f"invalid XML: {exc}", exc.position[0]) from None
        if root is None or root.tag != "robot":
            raise self.fail("the root element must be <robot>", root.line if root else None)
        links = {}
        for node in root.findall("link"):
            name = node.attrib.get("name")
            if not name:
                raise self.fail("<link> without a name", node.line)
            if name in links:
                raise self.fail(f"duplicate link name '{name}' (first on line {links[name]})",
                                node.line)
            links[name] = node.line
        joints, seen = [], {}
        for node in root.findall("joint"):
            joint = self.joint(node)
            if joint.name in seen:
                raise self.fail(f"duplicate joint name (first on line {seen[joint.name]})",
                                joint.line, joint.name)
            seen[joint.name] = joint.line
            for tag, link in (("parent", joint.parent), ("child", joint.child)):
                if link not in links:
                    raise self.fail(f"{tag} link '{link}' is not a <link> of the robot",
                                    joint.line, joint.name, tag)
            mimic = node.find("mimic")
            if mimic is not None:
                joint = dataclasses.replace(joint, mimic=mimic.line)
            joints.append(joint)
        if not links:
            raise self.fail("the robot has no <link>", root.line)
        return UrdfRobot(root.attrib.get("name", ""), links, tuple(joints), self.path, data)


def read(path: str) -> UrdfRobot:
    """The links and joints of the URDF at `path`; raises `SpecError` on any problem."""
    data = read_input(path, MAX_BYTES)
    return _Reader(path).robot(data)
