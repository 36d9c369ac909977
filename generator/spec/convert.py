"""`kinegen convert`: the same robot in the other DH convention, bTe(q) unchanged.

The texts of the robot file move between rows; nothing is evaluated, so named
parameters and exact values stay as written. Regrouping the product
(Rx Tx and Tz Rz commute among themselves, `Rx(alpha) Tx(a) = Tx(a) Rx(alpha)`):

    modified: B Rx(al1) Tx(a1) [Rz(th1) Tz(d1) Rx(al2) Tx(a2)] ... [Rz(thn) Tz(dn)] E
    standard row i = (th_i, d_i, a_{i+1}, al_{i+1}), row n = (th_n, d_n, 0, 0),
    base = B [alpha: al1, a: a1], tool = E

and the reverse for standard to modified (tool = [alpha: al_n, a: a_n] E).
A fixed DH row of the base or tool is itself two rows of the other convention.
"""

from __future__ import annotations

import hashlib
import os

from ..errors import SpecError
from .load import MAX_FIXED_PARTS, load
from .robot_file import RobotFile
from .yaml_source import Mapping, Scalar, Sequence, read

_MOVING = ("alpha", "a")        # the fields that pass from one row to its neighbour


def _text(node) -> str:
    return node.text if isinstance(node, Scalar) else str(node)


def _is_zero(text: str | None) -> bool:
    return text is None or text.strip() in ("0", "0.0", "+0", "-0", "0.", ".0", "-0.0")


def _texts(node: Mapping) -> dict:
    out = {}
    for key, value in node.items.items():
        if isinstance(value, Sequence):
            out[key] = [_text(v) for v in value.items]
        else:
            out[key] = _text(value)
    return out


def _fixed_rows(convention: str, target: str, pieces: list[dict]) -> list[dict]:
    """Fixed transforms of `convention` as transforms of `target`: a DH row becomes its
    (alpha, a) and (theta, d) halves, in the order the source convention applies them."""
    out = []
    for piece in pieces:
        if "xyz" in piece or "rpy" in piece or convention == target:
            out.append(piece)
            continue
        twist = {k: piece[k] for k in ("alpha", "a") if not _is_zero(piece.get(k))}
        turn = {k: piece[k] for k in ("theta", "d") if not _is_zero(piece.get(k))}
        halves = [twist, turn] if convention == "modified" else [turn, twist]
        out += [h for h in halves if h]
    return out


def _pieces(node) -> list[dict]:
    if node is None:
        return []
    if isinstance(node, Sequence):
        return [_texts(item) for item in node.items]
    return [_texts(node)]


def _leading_comments(data: bytes) -> list[str]:
    out = []
    for line in data.decode("utf-8").splitlines():
        if not line.startswith("#"):
            break
        out.append(line[1:].strip())
    return out


def convert_rows(convention: str, target: str, joints: list[dict], base: list[dict],
                 tool: list[dict]) -> tuple[list[dict], list[dict], list[dict]]:
    """Joint rows and base/tool pieces (dicts of texts) of `convention` in `target`."""
    if convention == target:
        return joints, base, tool
    rows = []
    n = len(joints)
    for i, joint in enumerate(joints):
        row = {k: v for k, v in joint.items() if k not in _MOVING}
        source = i + 1 if target == "standard" else i - 1
        for key in _MOVING:
            row[key] = joints[source].get(key, "0") if 0 <= source < n else "0"
        rows.append(row)
    base = _fixed_rows(convention, target, base)
    tool = _fixed_rows(convention, target, tool)
    end = joints[0] if target == "standard" else joints[-1]
    moved = {k: end[k] for k in _MOVING if not _is_zero(end.get(k))}
    if moved and target == "standard":
        base.append(moved)
    elif moved:
        tool.insert(0, moved)
    for key, pieces in (("base", base), ("tool", tool)):
        if len(pieces) > MAX_FIXED_PARTS:
            raise SpecError(f"in {target} DH the {key} is {len(pieces)} transforms, more than "
                            f"the {MAX_FIXED_PARTS} a robot file may list: merge the {key}'s DH "
                            f"rows first", field=key)
    return rows, base, tool


def convert(path: str, target: str) -> str:
    """The robot file at `path` in convention `target`, as text."""
    spec = load(path)       # validates, and names every mistake first
    if spec.convention == target:
        raise SpecError(f"the robot is already in {target} DH", file=path, field="convention")
    root, data = read(path)
    items = root.items
    convention = spec.convention
    try:
        rows, base, tool = convert_rows(convention, target,
                                        [_texts(node) for node in items["joints"].items],
                                        _pieces(items.get("base")), _pieces(items.get("tool")))
    except SpecError as exc:
        raise SpecError(exc.message, file=path, field=exc.field) from None
    jacobian = None
    if "jacobian" in items:
        jacobian = {k: [_text(v) for v in node.items]
                    for k, node in items["jacobian"].items.items()}
    parameters = [(k, _text(v), "") for k, v in (items.get("parameters").items.items()
                                                 if items.get("parameters") else ())]
    comments = _leading_comments(data) + [
        f"Converted by `kinegen convert --to {target}` from {os.path.basename(path)} "
        f"(sha256 {hashlib.sha256(data).hexdigest()}),",
        f"{convention} to {target} DH: bTe(q) is unchanged; link frames, fk_0n and the",
        "Jacobians in link frames are the new convention's."]
    out = RobotFile(name=spec.name, convention=target,
                    angle_unit=_text(items["angle_unit"]) if "angle_unit" in items else "rad",
                    description=spec.description, parameters=parameters, joints=rows,
                    base=base, tool=tool, jacobian=jacobian, comments=comments)
    return out.text()
