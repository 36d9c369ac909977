"""DH rows from a URDF chain's joint axes at q = 0, with exact values snapped.

The frames follow the chapter's rules: z_i on axis i, x_i on the common normal
from axis i to axis i+1, its origin at the normal's foot; for parallel axes the
normal through the previous x (so d_i = 0); for intersecting axes
x_i = +-z_i x z_{i+1}. Of the two directions of each x_i the one nearer x_{i-1}
is taken (theta offsets within +-pi/2). Frame 0 is the base link's frame where
axis 1 allows it (perpendicular to its x axis and meeting it), else a frame on
axis 1 (in `base:`); frame n's origin is the tip's projection on axis n, and the
rest of the tip's pose is `tool:`.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import SpecError
from .urdf_chain import Chain

CLEAN = 1e-15           # below the extraction's rounding: written short, not listed
PARALLEL = 1e-9         # |z_i x z_i+1| below this: parallel axes
NEARLY_PARALLEL = 1e-6  # from PARALLEL to this: refused (an ill-conditioned normal)
QUARTERS = {0: "0", 1: "pi/2", 2: "pi", -1: "-pi/2", -2: "-pi", 3: "3*pi/2", -3: "-3*pi/2"}

# -- numbers -------------------------------------------------------------------------


def _quarter(value: float, tol: float) -> int | None:
    k = round(value / (math.pi / 2))
    return k if abs(value - k * math.pi / 2) <= tol else None


def _cos_sin(angle: float) -> tuple[float, float]:
    k = _quarter(angle, 0.0)
    if k is not None:       # exact for the snapped quarter turns
        return ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[k % 4]
    return math.cos(angle), math.sin(angle)


def _rot(axis: str, angle: float) -> np.ndarray:
    c, s = _cos_sin(angle)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def pose(xyz, rpy) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = _rot("z", rpy[2]) @ _rot("y", rpy[1]) @ _rot("x", rpy[0])
    t[:3, 3] = xyz
    return t


def short(value: float) -> str:
    """The shortest decimal within CLEAN of `value` (the extraction's rounding removed),
    as Python writes it (10, 0.0525, 1e-05 as 1e-5)."""
    if value == 0:
        return "0"
    chosen = value
    for digits in range(1, 18):
        candidate = float(f"{value:.{digits}g}")
        if abs(candidate - value) <= CLEAN:
            chosen = candidate
            break
    text = repr(chosen)
    if text.endswith(".0"):
        text = text[:-2]
    if "e" in text:
        mantissa, exponent = text.split("e")
        text = f"{mantissa.removesuffix('.0')}e{int(exponent)}"
    return text


class Snapper:
    """Origin angles within `angle_tol` of a quarter turn made exact, lengths within
    `length_tol` of 0 made 0; each snap listed with its size."""

    def __init__(self, angle_tol: float, length_tol: float):
        self.angle_tol, self.length_tol = angle_tol, length_tol
        self.snaps: list[str] = []

    def angle(self, value: float, where: str, tol: float | None = None) -> float:
        tol = self.angle_tol if tol is None else tol
        k = _quarter(value, tol)
        if k is None:
            return value
        exact = k * math.pi / 2
        if abs(value - exact) > CLEAN:
            self.snaps.append(f"{where}: {value!r} -> {QUARTERS.get(k, f'{k}*pi/2')} "
                              f"({abs(value - exact):.2g} rad)")
        return exact

    def length(self, value: float, where: str, tol: float | None = None) -> float:
        tol = self.length_tol if tol is None else tol
        if value != 0 and abs(value) <= tol:
            if abs(value) > CLEAN:
                self.snaps.append(f"{where}: {value!r} -> 0 ({abs(value):.2g} m)")
            return 0.0
        return value

    def origin(self, joint) -> np.ndarray:
        """A joint's <origin> as a 4x4 transform, snapped."""
        where = f"joint {joint.name} (line {joint.line}) origin"
        rpy = [self.angle(v, f"{where} rpy[{k}]") for k, v in enumerate(joint.rpy)]
        xyz = [self.length(v, f"{where} xyz[{k}]") for k, v in enumerate(joint.xyz)]
        return pose(xyz, rpy)

    def axis(self, joint) -> np.ndarray:
        """A joint's unit axis in its frame, components within angle_tol of 0 made 0."""
        axis = np.array([self.length(v, f"joint {joint.name} (line {joint.line}) axis[{k}]",
                                     self.angle_tol) for k, v in enumerate(joint.axis)])
        return axis / np.linalg.norm(axis)

    def angle_text(self, value: float, where: str) -> str:
        """An extracted angle: exact where within rounding of a quarter turn."""
        value = self.angle(value, where, max(min(self.angle_tol, 1e-9), 1e-13))
        k = _quarter(value, 0.0)
        return QUARTERS.get(k, f"{k}*pi/2") if k is not None else short(value)

    def length_text(self, value: float, where: str) -> str:
        return short(self.length(value, where, max(min(self.length_tol, 1e-9), 1e-13)))



# -- geometry --------------------------------------------------------------------------


def _angle_about(a: np.ndarray, b: np.ndarray, axis: np.ndarray) -> float:
    """The angle from unit vector a to b about `axis` (both perpendicular to it)."""
    return math.atan2(float(np.dot(np.cross(a, b), axis)), float(np.dot(a, b)))


def _closest(p1, u1, p2, u2) -> tuple[np.ndarray, np.ndarray]:
    """The feet of the common normal of two non-parallel lines, on line 1 and line 2."""
    # By the cross product, not 1 - (u1.u2)^2: that cancels for nearly parallel axes
    # (a twist of 0.003 rad lost 2e-12 m), while |u1 x u2|^2 keeps its relative precision.
    w = p2 - p1
    n = np.cross(u1, u2)
    den = float(np.dot(n, n))
    t1 = float(np.dot(np.cross(w, u2), n)) / den
    t2 = float(np.dot(np.cross(w, u1), n)) / den
    return p1 + t1 * u1, p2 + t2 * u2


def _foot(point, p, u) -> np.ndarray:
    """The projection of `point` on the line (p, u)."""
    return p + float(np.dot(point - p, u)) * u


def rpy_of(rot: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw of a rotation matrix (R = Rz(y) Ry(p) Rx(r))."""
    pitch = math.atan2(-rot[2, 0], math.hypot(rot[0, 0], rot[1, 0]))
    if math.hypot(rot[0, 0], rot[1, 0]) < 1e-12:        # gimbal lock: yaw = 0
        return math.atan2(-rot[1, 2], rot[1, 1]), pitch, 0.0
    return math.atan2(rot[2, 1], rot[2, 2]), pitch, math.atan2(rot[1, 0], rot[0, 0])


class Extractor:
    def __init__(self, chain: Chain, snapper: "Snapper"):
        self.chain, self.snap = chain, snapper
        tol = snapper.length_tol
        self.meet = max(tol, 1e-12)     # lines closer than this meet

    def world(self):
        """Each moving joint's axis line (point, unit direction) at q = 0, and the tip's
        pose, in the base link's frame, from the snapped origins."""
        snap, t, axes = self.snap, np.eye(4), []
        for joint in self.chain.up:         # base -> the chain, up fixed joints
            t = t @ np.linalg.inv(snap.origin(joint))
        for joint in self.chain.joints:
            t = t @ snap.origin(joint)
            if joint.type != "fixed":
                axes.append((joint, t[:3, 3].copy(), t[:3, :3] @ snap.axis(joint)))
        return axes, t

    def table(self):
        """Modified DH rows (dicts of numbers), the base's and the tool's 4x4 transforms."""
        axes, tip = self.world()
        n = len(axes)
        z0, x0, o0 = np.array([0.0, 0, 1]), np.array([1.0, 0, 0]), np.zeros(3)
        p1, u1 = axes[0][1], axes[0][2]
        base = None
        if abs(np.dot(u1, x0)) < PARALLEL:
            normal = np.cross(x0, u1)
            normal /= np.linalg.norm(normal)
            if abs(np.dot(p1 - o0, normal)) <= self.meet:     # axis 1 meets the x axis
                base = np.eye(4)
        frames = []                 # (origin, x, z) of frames 0..n
        if base is not None:
            frames.append((o0, x0, z0))
        rows = []
        for i in range(n):
            joint, p, u = axes[i]
            if frames:
                o_prev, x_prev, z_prev = frames[-1]
                foot = _foot_on(o_prev, x_prev, p, u)
            else:                   # frame 0 on axis 1, at the base origin's projection
                foot = _foot(o0, p, u)
                x_prev = None
            if i + 1 < n:
                self.conditioned(axes[i], axes[i + 1])
                origin, x = self.normal(foot, p, u, axes[i + 1][1], axes[i + 1][2], x_prev)
            else:
                origin = _foot(tip[:3, 3], p, u)
                x = x_prev if x_prev is not None else _perpendicular(u)
            if x_prev is None:      # frame 0 = frame 1 at q = 0, less d1
                x_prev, o_prev, z_prev = x, foot, u
                frames.append((foot, x, u))
                base = _matrix(foot, x, u)
            frames.append((origin, x, u))
            rows.append(dict(joint=joint, alpha=_angle_about(z_prev, u, x_prev),
                             a=float(np.dot(foot - o_prev, x_prev)),
                             d=float(np.dot(origin - foot, u)), theta=_angle_about(x_prev, x, u)))
        tool = np.linalg.inv(_matrix(*frames[-1])) @ tip
        return rows, base, tool

    def conditioned(self, this, following) -> None:
        """Axes a hair from parallel have their common normal kilometres away, where
        rounding moves the table by more than the self-check allows: refused, named."""
        tilt = float(np.linalg.norm(np.cross(this[2], following[2])))
        if PARALLEL <= tilt < NEARLY_PARALLEL:
            raise SpecError(
                f"the axes of joints '{this[0].name}' and '{following[0].name}' are {tilt:.2g} rad "
                f"from parallel: their common normal lies about {1 / tilt:.0e} times their "
                f"distance away, which no DH table reproduces to 1e-9; make them parallel in "
                f"the URDF (or let --snap-angle snap the origin angles that tilt them)",
                file=self.chain.robot.path, line=following[0].line, joint=following[0].name,
                field="axis")

    def normal(self, foot, p, u, p_next, u_next, x_prev):
        """Frame i's origin and x: on the common normal of axes i and i+1."""
        if np.linalg.norm(np.cross(u, u_next)) < PARALLEL:
            origin = foot                       # d_i = 0: the normal through x_{i-1}
            v = p_next - origin
            v = v - np.dot(v, u) * u
            if np.linalg.norm(v) <= self.meet:   # the same line
                x = x_prev if x_prev is not None else _perpendicular(u)
                return origin, x
            x = v / np.linalg.norm(v)
        else:
            origin, other = _closest(p, u, p_next, u_next)
            v = other - origin
            if np.linalg.norm(v) <= self.meet:   # the axes meet
                x = np.cross(u, u_next)
            else:
                x = v
            x = x / np.linalg.norm(x)
        if x_prev is not None and np.dot(x, x_prev) < -1e-12:
            x = -x                              # the nearer of the two directions
        return origin, x


def _foot_on(o_prev, x_prev, p, u) -> np.ndarray:
    """Where the line (o_prev, x_prev), perpendicular to axis (p, u), meets it."""
    if np.linalg.norm(np.cross(x_prev, u)) < PARALLEL:     # cannot happen: x _|_ z
        return _foot(o_prev, p, u)
    return _closest(o_prev, x_prev, p, u)[1]


def _perpendicular(u: np.ndarray) -> np.ndarray:
    helper = np.array([1.0, 0, 0]) if abs(u[0]) < 0.9 else np.array([0.0, 1, 0])
    x = helper - np.dot(helper, u) * u
    return x / np.linalg.norm(x)


def _matrix(origin, x, z) -> np.ndarray:
    t = np.eye(4)
    t[:3, 0], t[:3, 1], t[:3, 2], t[:3, 3] = x, np.cross(z, x), z, origin
    return t


