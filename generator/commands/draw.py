"""`kinegen draw`: a picture of the links and every DH frame, to check a table by eye.

The frames are kinegen's own link transforms (the matrices the emitted code
multiplies) evaluated at q, so the picture shows what the code computes.
matplotlib's Agg backend renders without a display. Each frame gets its x, y,
z axes (red, green, blue) with labels at their tips; labels that land on the
same point are joined ("z5=z6", "{4,5,6}") so that coincident ones stay readable.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass

import numpy as np

from ..algebra import exprtools
from ..derive import kinematics, model
from ..spec import RobotSpec

COLORS = {"x": "#d62728", "y": "#2ca02c", "z": "#1f77b4"}


@dataclass(frozen=True)
class Frames:
    labels: tuple[str, ...]        # "b", "0", "1", ..., "n", "e"
    poses: tuple[np.ndarray, ...]  # each 4x4, in the base frame b

    def origin(self, label: str) -> np.ndarray:
        return self.poses[self.labels.index(label)][:3, 3]


def frames(spec: RobotSpec, q) -> Frames:
    """bT_b = I, bT0, bT1, ..., bTn and bTe (the last two equal without a tool)."""
    kmodel = model.build(spec)
    kin = kinematics.derive(kmodel)
    values = dict(spec.values)
    values.update({symbol: float(v) for symbol, v in zip(kmodel.q, q)})
    for symbol, definition in kmodel.trig.definitions.items():   # sums after their parts
        values[symbol] = float(definition.xreplace(values).evalf())
    base = exprtools.numbers(kin.base, values)
    tool = exprtools.numbers(kin.tool, values)
    labels, poses = ["b", "0"], [np.eye(4), base]
    for i, link in enumerate(kin.links, start=1):
        labels.append(str(i))
        poses.append(poses[-1] @ exprtools.numbers(link, values))
    labels.append("e")
    poses.append(poses[-1] @ tool)
    return Frames(tuple(labels), tuple(poses))


def axis_length(found: Frames) -> float:
    origins = np.array([p[:3, 3] for p in found.poses])
    extent = float(np.max(np.ptp(origins, axis=0))) if len(origins) > 1 else 0.0
    return 0.12 * extent if extent > 0 else 0.1


def figure(spec: RobotSpec, q, found: Frames | None = None):
    """The matplotlib figure: links as one polyline through the origins, then the axes."""
    from matplotlib.figure import Figure   # no pyplot: the caller's backend is left alone

    found = found or frames(spec, q)
    fig = Figure(figsize=(8, 8), dpi=100)
    ax = fig.add_subplot(projection="3d")
    origins = np.array([p[:3, 3] for p in found.poses])
    ax.plot(*origins.T, color="0.35", linewidth=3, marker="o", label="links", gid="links")
    length = axis_length(found)
    tips: dict[tuple, list[str]] = {}
    places: dict[tuple, list[str]] = {}
    for label, pose in zip(found.labels, found.poses):
        if label == "b" and not spec.base:
            continue                     # frame 0 is the base frame
        if label == "e" and not spec.tool:
            continue
        for k, axis in enumerate("xyz"):
            tip = pose[:3, 3] + length * pose[:3, k]
            ax.plot(*np.array([pose[:3, 3], tip]).T, color=COLORS[axis], linewidth=1.5,
                    gid=f"{axis}{label}")
            tips.setdefault(tuple(np.round(tip, 6)), []).append(f"{axis}{label}")
        places.setdefault(tuple(np.round(pose[:3, 3], 6)), []).append(label)
    for place, names in places.items():
        ax.text(*place, " {" + ",".join(names) + "}", fontsize=8, color="0.2")
    for tip, names in sorted(tips.items(), key=lambda kv: kv[1]):
        ax.text(*tip, "=".join(names), fontsize=7, color=COLORS[names[0][0]])
    lows, highs = origins.min(axis=0) - length, origins.max(axis=0) + length
    centre, half = (lows + highs) / 2, float(np.max(highs - lows)) / 2
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    q_text = ", ".join(f"{math.degrees(v):.4g}°" if joint.revolute else f"{v:.4g} m"
                       for v, joint in zip(q, spec.joints))
    ax.set_title(f"{spec.name}: {spec.convention} DH frames at q = ({q_text})", fontsize=10)
    return fig


def png(spec: RobotSpec, q) -> bytes:
    buffer = io.BytesIO()
    figure(spec, q).savefig(buffer, format="png")
    return buffer.getvalue()
