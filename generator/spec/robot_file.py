"""Robot files written by kinegen itself (`import`, `convert`): the shipped files' layout.

Values are texts of the value grammar (`pi/2`, `d1`, `0.089159`) written as
plain YAML scalars where they read back as the same text, quoted otherwise.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import yaml

_PLAIN = re.compile(r"[A-Za-z0-9_.+\-/*() ]+\Z")
JOINT_ORDER = ("name", "type", "alpha", "a", "d", "theta", "offset", "limits", "velocity")


def scalar(text: str) -> str:
    """`text` as a YAML flow scalar that reads back as that text (or that number)."""
    if _PLAIN.match(text) and not text.startswith(("*", " ", "-  ")) and text == text.strip():
        loaded = yaml.safe_load(f"[{text}]")
        if isinstance(loaded, list) and len(loaded) == 1:
            value = loaded[0]
            if isinstance(value, str) and value == text:
                return text
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                return text
    return _quoted(text)


def _quoted(text: str) -> str:
    """A YAML double-quoted scalar of `text`: printable ASCII as it is, anything else
    escaped (\\uXXXX, \\UXXXXXXXX: not JSON's surrogate pairs, which YAML reads as two
    lone surrogates)."""
    out = []
    for char in text:
        code = ord(char)
        if char in '"\\':
            out.append("\\" + char)
        elif 0x20 <= code < 0x7F:
            out.append(char)
        elif code < 0x10000:
            out.append(f"\\u{code:04x}")
        else:
            out.append(f"\\U{code:08x}")
    return '"' + "".join(out) + '"'


_LINE_BREAKS = str.maketrans({c: " " for c in "\r\n\x0b\x0c\x85\u2028\u2029"})


def one_line(text: str) -> str:
    """`text` on one comment line: a line break in a URDF name would end the comment."""
    return text.translate(_LINE_BREAKS)


def _flow(items: dict) -> str:
    parts = []
    for key, value in items.items():
        if isinstance(value, (list, tuple)):
            parts.append(f"{key}: [{', '.join(scalar(v) for v in value)}]")
        else:
            parts.append(f"{key}: {scalar(value)}")
    return "{" + ", ".join(parts) + "}"


@dataclass
class RobotFile:
    """A robot file's content as texts; `fixed` pieces are dicts of xyz/rpy or DH fields."""
    name: str
    convention: str
    angle_unit: str = "rad"
    description: str = ""
    parameters: list[tuple[str, str, str]] = field(default_factory=list)  # name, value, comment
    joints: list[dict] = field(default_factory=list)
    base: list[dict] = field(default_factory=list)
    tool: list[dict] = field(default_factory=list)
    jacobian: dict | None = None        # renaud: [i, h], frames: [...] as texts
    comments: list[str] = field(default_factory=list)

    def text(self) -> str:
        lines = [f"# {one_line(c)}" if c else "#" for c in self.comments]
        lines.append(f"name: {self.name}")
        if self.description:
            lines.append(f"description: {scalar(self.description)}")
        lines += [f"convention: {self.convention}", f"angle_unit: {self.angle_unit}"]
        if self.parameters:
            lines.append("parameters:")
            width = max(len(n) for n, _, _ in self.parameters)
            for name, value, comment in self.parameters:
                note = f"    # {comment}" if comment else ""
                lines.append(f"  {name}:{' ' * (width - len(name))} {scalar(value)}{note}")
        lines.append("joints:")
        for joint in self.joints:
            ordered = {k: joint[k] for k in JOINT_ORDER if k in joint}
            lines.append(f"  - {_flow(ordered)}")
        for key, pieces in (("base", self.base), ("tool", self.tool)):
            if len(pieces) == 1:
                lines.append(f"{key}: {_flow(pieces[0])}")
            elif pieces:
                lines.append(f"{key}:")
                lines += [f"  - {_flow(p)}" for p in pieces]
        if self.jacobian:
            lines.append("jacobian:")
            for key, value in self.jacobian.items():
                lines.append(f"  {key}: [{', '.join(value)}]")
        return "\n".join(lines) + "\n"
