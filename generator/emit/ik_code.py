"""What the IK templates need from the derived IK plan: numbers and printed expressions."""

from __future__ import annotations

import numpy as np
import sympy

from ..algebra import exprtools
from ..derive.derived import Derived
from ..derive.ik import PARALLEL, PLANAR
from . import ik_parallel as parallel, ik_planar as planar
from .printers import float_text, numeric


def _literals(array, literal: str) -> list[str]:
    return [literal.format(float_text(v)) for v in np.asarray(array, dtype=float).ravel()]


def _inverse(t: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = t[:3, :3].T
    out[:3, 3] = -t[:3, :3].T @ t[:3, 3]
    return out


def _joints(spec, literal: str, text, reads: dict | None) -> dict:
    """The joint table every class's template reads; with `reads` (--params struct)
    an offset is the expression of the parameters read at run time."""
    def lit(expr) -> str:
        if reads is not None:
            return text(numeric(expr.xreplace(reads)))
        return literal.format(float_text(exprtools.number(expr, spec.values)))

    return dict(
        offsets=[lit(j.offset) for j in spec.joints],
        revolute=[j.revolute for j in spec.joints],
        limited=[j.limits is not None for j in spec.joints],
        low=[literal.format(float_text(j.limits[0] if j.limits else 0.0)) for j in spec.joints],
        high=[literal.format(float_text(j.limits[1] if j.limits else 0.0)) for j in spec.joints],
    )


def context(derived: Derived, text, literal: str, reads: dict | None = None) -> dict:
    """Template values; `text` prints an expression, `literal` wraps a number; `reads`
    (--params struct): each parameter symbol -> the symbol printed as its run-time read."""
    # max: solutions at most; free: a joint can be free, taken from q_ref by ik_nearest;
    # roots: the solver uses the roots helper
    joints = _joints(derived.spec, literal, text, reads)
    if derived.ik.kind == PARALLEL:
        return dict(kind="parallel", max=8, free=True, roots=True,
                    **parallel.context(derived, text, literal, reads), **joints)
    if derived.ik.kind == PLANAR:
        return dict(kind="planar", max=2, free=True, roots=True,
                    **planar.context(derived, text, literal, reads), **joints)
    return dict(kind="spherical", max=8, free=False, roots=False, **_spherical(derived, text, literal),
                **joints)


def _spherical(derived: Derived, text, literal: str) -> dict:
    kmodel, plan, spec = derived.model, derived.ik, derived.spec
    arm, wrist = plan.arm, plan.wrist
    values = spec.values

    def show(expr):
        return text(sympy.N(expr.xreplace(values), 30))

    def number(expr) -> float:
        return exprtools.number(expr, values)

    def lit(expr) -> str:
        return literal.format(float_text(number(expr)))

    base = exprtools.numbers(derived.kinematics.base, values)
    tool = exprtools.numbers(derived.kinematics.tool, values)
    front = np.eye(4)
    if arm.front is not None:      # modified DH: Rx(alpha1) Tx(a1) before Rz(theta1)
        alpha1, a1 = number(arm.front[0]), number(arm.front[1])
        ca, sa = np.cos(alpha1), np.sin(alpha1)
        front = np.array([[1, 0, 0, a1], [0, ca, -sa, 0], [0, sa, ca, 0], [0, 0, 0, 1.0]])
        front[np.abs(front) < 1e-15] = 0.0
    p64 = np.array([number(e) for e in arm.p64])
    q3 = kmodel.q[2]

    def in_d3(expr):     # the plan's model has no offsets: its q3 is d3 itself
        return expr.xreplace({q3: arm.d3}) if arm.prismatic3 else expr

    a6 = number(wrist.alpha6)
    rx6 = np.array([[1, 0, 0], [0, np.cos(a6), -np.sin(a6)], [0, np.sin(a6), np.cos(a6)]])
    rx6[np.abs(rx6) < 1e-15] = 0.0
    ka, kz = arm.shoulder
    return dict(
        tb_inv=None if np.array_equal(base, np.eye(4)) else _literals(_inverse(base), literal),
        tt_inv=None if np.array_equal(tool, np.eye(4)) else _literals(_inverse(tool), literal),
        front_inv=None if np.array_equal(front, np.eye(4)) else _literals(_inverse(front), literal),
        row=arm.q1_row, k1=lit(arm.q1_const),
        # " - k" after A and B, or nothing where the shoulder constant is 0
        ka=f" - {lit(ka)}" if number(ka) else "",
        kz=f" - {lit(kz)}" if number(kz) else "",
        p64=None if not p64.any() else _literals(p64, literal),
        standard=plan.standard,
        prismatic3=arm.prismatic3,
        g={"K0": lit(arm.k0), "K1": lit(arm.k1), "K2": lit(arm.k2)},
        linear={name: [show(in_d3(e)) for e in (lin.c, lin.s, lin.e)]
                for name, lin in (("a", arm.a), ("z", arm.z))},
        r03=[show(in_d3(e)) for e in arm.r03],
        r35=[show(e) for e in wrist.r35],
        rx6=_literals(rx6, literal),
        wrist=dict(i=wrist.i, k=wrist.k, sign=wrist.sign, c4=wrist.c4, s4=wrist.s4,
                   c6=wrist.c6, s6=wrist.s6),
    )
