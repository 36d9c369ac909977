"""`kinegen import`: a URDF serial chain as a DH robot file (modified or standard).

The stages: `urdf_source` reads the XML safely, `urdf_chain` picks the chain,
`urdf_geometry` finds the DH rows from the joint axes (modified DH) with
exact values snapped, this module names the lengths and joints and writes the
file (converted to standard DH if asked), and `urdf_check` holds the table
against the URDF's own chain product before anything is returned.

Numbers are snapped before the geometry: origin angles within `snap_angle` of a
quarter turn become exact (URDFs write 1.5708, 3.7e-6 off), lengths and axis
components within `snap_length` of 0 become 0. Every snap is listed with its
size. Values within 1e-15 of a shorter decimal (the extraction's own rounding)
are written as that decimal and are not listed.
"""

from __future__ import annotations

import hashlib
import os
import re
from dataclasses import dataclass, field

import numpy as np

from ..errors import SpecError
from . import names, urdf_source
from .convert import convert_rows
from .robot_file import RobotFile
from .urdf_chain import Chain
from .urdf_check import self_check
from .urdf_geometry import CLEAN, Extractor, Snapper, rpy_of, short

SNAP_ANGLE = 1e-5       # rad; 1e-6 would miss 1.5708 (3.7e-6 from pi/2)
SNAP_LENGTH = 1e-9      # m


@dataclass(frozen=True)
class ImportOptions:
    base: str | None = None
    tip: str | None = None
    convention: str = "modified"
    name: str | None = None
    snap_angle: float = SNAP_ANGLE
    snap_length: float = SNAP_LENGTH

    def recorded(self) -> dict:
        """As the JSON's `overrides` records them (defaults left out)."""
        out = {}
        for key, default in (("base", None), ("tip", None), ("convention", "modified"),
                             ("name", None), ("snap_angle", SNAP_ANGLE),
                             ("snap_length", SNAP_LENGTH)):
            if getattr(self, key) != default:
                out[key] = getattr(self, key)
        return out


@dataclass
class Imported:
    text: str                   # the robot file
    sha256: str = ""            # of the URDF
    snaps: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


# -- names -----------------------------------------------------------------------------


def _identifier(text: str) -> str:
    out = re.sub(r"[^A-Za-z0-9_]", "_", text).strip("_")
    return out if out and not out[0].isdigit() else f"j_{out}"


def robot_name(urdf_name: str, path: str) -> str:
    base = _identifier(urdf_name or os.path.splitext(os.path.basename(path))[0]).lower()
    base = re.sub(r"_+", "_", base) or "robot"
    if not base[0].isalpha():
        base = "robot_" + base
    for name in (base, base + "_arm", base + "_robot"):
        if not names.clash(name) and not names.module_clash(name):
            return name
    return "imported_robot"


def joint_names(joints, robot: str, taken: set) -> list[str]:
    out = []
    for index, joint in enumerate(joints, 1):
        raw = _identifier(joint.name)
        stripped = raw[len(robot) + 1:] if raw.lower().startswith(robot + "_") else raw
        for name in (raw, stripped, f"{stripped}_joint", f"joint{index}_{stripped}", f"joint{index}"):
            if name and not names.clash(name, robot) and name not in taken and name not in out:
                out.append(name)
                break
        else:
            raise SpecError(f"no usable name for joint '{joint.name}'")
    return out


# -- the robot file --------------------------------------------------------------------


def _pieces(matrix: np.ndarray, where: str, snap: Snapper) -> list[dict]:
    if np.allclose(matrix, np.eye(4), rtol=0, atol=CLEAN):
        return []
    rpy = [snap.angle_text(v, f"{where} rpy[{k}]") for k, v in enumerate(rpy_of(matrix[:3, :3]))]
    xyz = [snap.length_text(float(v), f"{where} xyz[{k}]") for k, v in enumerate(matrix[:3, 3])]
    piece = {}
    if any(v != "0" for v in xyz):
        piece["xyz"] = xyz
    if any(v != "0" for v in rpy):
        piece["rpy"] = rpy
    return [piece] if piece else []


def import_urdf(path: str, options: ImportOptions = ImportOptions()) -> Imported:
    """The robot file of the URDF at `path`; raises `SpecError` on any problem."""
    robot = urdf_source.read(path)
    chain = Chain(robot, options.base, options.tip)
    snap = Snapper(options.snap_angle, options.snap_length)
    rows, base, tool = Extractor(chain, snap).table()
    name = options.name or robot_name(robot.name, path)
    if options.name and (not names.ROBOT_NAME.match(name) or names.clash(name)
                         or names.module_clash(name)):
        raise SpecError(f"'{name}' cannot name a robot (it must match [a-z][a-z0-9_]* and not "
                        f"be a keyword or module name)", file="(command line)", field="--name")
    moving = [r["joint"] for r in rows]
    joint_texts = []
    for k, (row, label) in enumerate(zip(rows, joint_names(moving, name, set())), 1):
        joint = row["joint"]
        where = f"joint {joint.name} (row {k})"
        text = {"name": label, "type": "prismatic" if joint.type == "prismatic" else "revolute",
                "alpha": snap.angle_text(row["alpha"], f"{where} alpha"),
                "a": snap.length_text(row["a"], f"{where} a")}
        if joint.type == "prismatic":
            text["theta"] = snap.angle_text(row["theta"], f"{where} theta")
            offset = snap.length_text(row["d"], f"{where} d")
        else:
            text["d"] = snap.length_text(row["d"], f"{where} d")
            offset = snap.angle_text(row["theta"], f"{where} theta")
        if offset != "0":
            text["offset"] = offset
        if joint.limits is not None:
            text["limits"] = [short(v) for v in joint.limits]
        if joint.velocity is not None:
            text["velocity"] = short(joint.velocity)
        joint_texts.append(text)
    base_pieces = _pieces(base, "base", snap)
    tool_pieces = _pieces(tool, "tool", snap)
    joint_texts, base_pieces, tool_pieces = convert_rows(
        "modified", options.convention, joint_texts, base_pieces, tool_pieces)
    parameters = _name_lengths(joint_texts, {t["name"] for t in joint_texts}, name)
    data = robot.data
    notes = []
    if chain.ignored:
        notes.append(f"ignored branches (joints off the chain): {', '.join(chain.ignored)}")
    comments = [f"Imported by `kinegen import` from {os.path.basename(path)}",
                f"(sha256 {hashlib.sha256(data).hexdigest()}): links {chain.base} -> {chain.tip}, "
                f"{len(rows)} joints, {options.convention} DH.",
                "Joint values are the URDF's: same zero, same direction."]
    if snap.snaps:
        comments += ["Snapped to exact values (the change in brackets):"]
        comments += [f"  {s}" for s in snap.snaps]
    comments += [note[0].upper() + note[1:] + "." for note in notes]
    file = RobotFile(name=name, convention=options.convention, angle_unit="rad",
                     description=f"{robot.name or name} (imported from {os.path.basename(path)})",
                     parameters=parameters, joints=joint_texts, base=base_pieces,
                     tool=tool_pieces, comments=comments)
    text = file.text()
    self_check(text, path, chain, options)
    return Imported(text, hashlib.sha256(data).hexdigest(), list(snap.snaps), notes)


def _name_lengths(joints: list[dict], taken: set, robot: str) -> list[tuple[str, str, str]]:
    """Each non-zero a and revolute d becomes a parameter a<i>, d<i> (the chapter's
    names; p_a<i>... where the robot's own name is a2 or a joint's is)."""
    parameters = []
    for index, joint in enumerate(joints, 1):
        for key in ("a", "d"):
            value = joint.get(key)
            if value is None or value == "0" or (key == "d" and joint["type"] == "prismatic"):
                continue
            name = f"{key}{index}"
            if name in taken or names.clash(name, robot):
                name = f"p_{key}{index}"
            while name in taken or names.clash(name, robot):
                name += "_"
            taken.add(name)
            parameters.append((name, value, ""))
            joint[key] = name
    return parameters


