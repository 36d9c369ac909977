"""Symbols and elementary transforms for a `RobotSpec`, in both DH conventions.

A chain is a list of elementary operations (Rot/Trans about X, Y, Z). The
modified convention (eq. 19.24) gives each link Rot(X, alpha) Trans(X, a)
Rot(Z, theta) Trans(Z, d); the standard one Rot(Z, theta) Trans(Z, d)
Trans(X, a) Rot(X, alpha). Joint variables enter through eq. 19.26.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from ..spec import Joint, RobotSpec, Transform
from ..algebra.trig import Angle, TrigTable, is_full_turn, quarter_turns

PLANAR = ("tx", "ty", "tz", "rz")   # operations that keep the Z axis fixed


@dataclass(frozen=True)
class Op:
    kind: str          # tx ty tz: translation; rz: Angle about Z; rx ry rzc: constant rotation
    value: object      # sympy.Expr, or Angle for rz


def joint_symbol(index: int) -> sympy.Symbol:
    return sympy.Symbol(f"q{index}", real=True)


def _z_rotation(angle: sympy.Expr) -> Op:
    k, rest = quarter_turns(angle)
    return Op("rz", Angle((), k)) if rest == 0 else Op("rzc", angle)


def _dh_ops(convention: str, alpha, a, rz: Op, d) -> list[Op]:
    if convention == "modified":
        return [Op("rx", alpha), Op("tx", a), rz, Op("tz", d)]
    return [rz, Op("tz", d), Op("tx", a), Op("rx", alpha)]


def _fixed_ops(convention: str, transform: Transform | None) -> list[Op]:
    if transform is None:
        return []
    if transform.kind == "chain":
        return [op for part in transform.parts for op in _fixed_ops(convention, part)]
    if transform.kind == "dh":
        return _dh_ops(convention, transform.alpha, transform.a,
                       _z_rotation(transform.theta), transform.d)
    (x, y, z), (roll, pitch, yaw) = transform.xyz, transform.rpy
    # URDF fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll).
    return [Op("tx", x), Op("ty", y), Op("tz", z), _z_rotation(yaw),
            Op("ry", pitch), Op("rx", roll)]


@dataclass(frozen=True)
class KinematicModel:
    spec: RobotSpec
    q: tuple[sympy.Symbol, ...]
    trig: TrigTable
    links: tuple[tuple[Op, ...], ...]    # i-1 T i, i = 1..n
    base: tuple[Op, ...]                 # b T 0
    tool: tuple[Op, ...]                 # n T e

    @property
    def ndof(self) -> int:
        return len(self.q)


def _link_ops(spec: RobotSpec, joint: Joint, q: sympy.Symbol, theta: dict) -> list[Op]:
    if joint.revolute:
        k, rest = quarter_turns(joint.offset)
        theta[joint.index] = q + rest
        rz, d = Op("rz", Angle((joint.index,), k)), joint.d
    else:
        rz, d = _z_rotation(joint.theta), q + joint.offset
    return _dh_ops(spec.convention, joint.alpha, joint.a, rz, d)


def angle_sums(chain) -> set[tuple[int, ...]]:
    """Every sum of joint angles a product of consecutive operations of `chain` can
    hold: the stretches of two or more revolute joints within one run of operations
    about a common Z axis (parallel axes; eq. 19.24 with alpha = 0), which is where
    kinematics folds rotations into one angle. Full-turn twists do not end a run."""
    runs, run = [], []
    for op in chain:
        if op.kind == "rz":
            run.extend(op.value.atoms)
        elif op.kind not in PLANAR and not (op.kind in ("rx", "ry") and is_full_turn(op.value)):
            runs.append(run)
            run = []
    runs.append(run)
    return {tuple(r[a:b]) for r in runs for a in range(len(r)) for b in range(a + 2, len(r) + 1)}


def build(spec: RobotSpec) -> KinematicModel:
    q = tuple(joint_symbol(j.index) for j in spec.joints)
    theta: dict[int, sympy.Expr] = {}
    links = tuple(tuple(_link_ops(spec, j, q[j.index - 1], theta)) for j in spec.joints)
    base = tuple(_fixed_ops(spec.convention, spec.base))
    tool = tuple(_fixed_ops(spec.convention, spec.tool))
    sums = angle_sums(list(base) + [op for ops in links for op in ops] + list(tool))
    return KinematicModel(spec=spec, q=q, trig=TrigTable(theta, sums, spec.ndof), links=links,
                          base=base, tool=tool)


def inverse_ops(ops) -> list[Op]:
    """The operations of the inverse transform: reversed, each negated (eq. 19.25)."""
    return [Op(op.kind, -op.value) for op in reversed(ops)]


def frame_ops(kmodel: KinematicModel, i: int, k: int) -> list[Op]:
    """Operations taking link frame i to link frame k (0..n), so that their product is iTk."""
    if i <= k:
        return [op for ops in kmodel.links[i:k] for op in ops]
    return inverse_ops(frame_ops(kmodel, k, i))


def axis_frame(kmodel: KinematicModel, joint: int) -> int:
    """The link frame whose Z axis is joint `joint`'s axis (1-based joint)."""
    return joint if kmodel.spec.convention == "modified" else joint - 1
