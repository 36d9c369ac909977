"""What the IK templates need from the derived IK plan: numbers and printed expressions."""

from __future__ import annotations

import numpy as np
import sympy

from ..algebra import exprtools
from ..derive.derived import Derived
from ..derive.ik import FREE, PARALLEL, PLANAR
from ..derive.ik.common import inverse
from ..derive.ik.parallel import _rx as rx4
from . import ik_free as free, ik_parallel as parallel, ik_planar as planar
from .ik_terms import Terms
from .numeric_ik import reach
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


def context(derived: Derived, text, literal: str, reads: dict | None = None, name: str = "ik") -> dict:
    """Template values; `text` prints an expression, `literal` wraps a number; `reads`
    (--params struct): each parameter symbol -> the symbol printed as its run-time read;
    `name`: of the functions (ik, ik_nearest; ik_nominal, ik_nominal_nearest)."""
    return dict(_context(derived, text, literal, reads), name=name, struct=reads is not None)


def _context(derived: Derived, text, literal: str, reads: dict | None) -> dict:
    # max: solutions at most; free: a joint can be free, taken from q_ref by ik_nearest;
    # roots: the solver uses the roots helper
    joints = _joints(derived.spec, literal, text, reads)
    if derived.ik.kind == PARALLEL:
        return dict(kind="parallel", max=8, free=True, roots=True,
                    **parallel.context(derived, text, literal, reads), **joints)
    if derived.ik.kind == FREE:
        return dict(kind="free", max=8, free=True, roots=True,
                    **free.context(derived, text, literal, reads), **joints)
    if derived.ik.kind == PLANAR:
        return dict(kind="planar", max=2, free=True, roots=True,
                    **planar.context(derived, text, literal, reads), **joints)
    return dict(kind="spherical", max=8, free=False, roots=False,
                **_spherical(derived, text, literal, reads), **joints)


def _spherical(derived: Derived, text, literal: str, reads: dict | None) -> dict:
    kmodel, plan, spec = derived.model, derived.ik, derived.spec
    arm, wrist = plan.arm, plan.wrist
    values = spec.values
    terms = Terms(spec, text, literal, reads)

    def show(expr):
        if reads is not None:
            return terms.raw(terms.exact(expr))
        return text(sympy.N(expr.xreplace(values), 30))

    def zero(expr) -> bool:
        return terms.exact(expr) == 0 if reads is not None else not exprtools.number(expr, values)

    q3 = kmodel.q[2]

    def in_d3(expr):     # the plan's model has no offsets: its q3 is d3 itself
        return expr.xreplace({q3: arm.d3}) if arm.prismatic3 else expr

    ka, kz = arm.shoulder
    constants = (_numeric_constants(derived, literal) if reads is None else
                 _struct_constants(derived, terms))
    return dict(
        constants,
        scale=terms.num(reach(derived, travel=True)),
        row=arm.q1_row, k1=terms.lit(arm.q1_const),
        # " - k" after A and B, or nothing where the shoulder constant is 0
        ka="" if zero(ka) else f" - {terms.lit(ka)}",
        # A = (ux, uy) turned by theta1, one entry: A^2 the same at both roots of theta1
        shared3=zero(ka) and not arm.prismatic3,
        kz="" if zero(kz) else f" - {terms.lit(kz)}",
        standard=plan.standard,
        prismatic3=arm.prismatic3,
        g={"K0": terms.lit(arm.k0), "K1": terms.lit(arm.k1), "K2": terms.lit(arm.k2)},
        beta3=terms.beta(arm.k1, arm.k2),
        linear={name: [show(in_d3(e)) for e in (lin.c, lin.s, lin.e)]
                for name, lin in (("a", arm.a), ("z", arm.z))},
        r03=[show(in_d3(e)) for e in arm.r03],
        r35=[show(e) for e in wrist.r35],
        wrist=dict(i=wrist.i, k=wrist.k, sign=wrist.sign, c4=wrist.c4, s4=wrist.s4,
                   c6=wrist.c6, s6=wrist.s6),
    )


def _front(arm) -> sympy.Matrix:
    """Modified DH: Rx(alpha1) Tx(a1), before Rz(theta1)."""
    return rx4(arm.front[0]) * sympy.Matrix(
        [[1, 0, 0, arm.front[1]], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def _numeric_constants(derived: Derived, literal: str) -> dict:
    """The transforms the spherical solver strips, the wrist centre in frame 6 and
    Rx(alpha6), as numbers (parameters as constants); None for an identity or 0."""
    arm, values = derived.ik.arm, derived.spec.values
    base = exprtools.numbers(derived.kinematics.base, values)
    tool = exprtools.numbers(derived.kinematics.tool, values)
    front = np.eye(4)
    if arm.front is not None:
        front = exprtools.numbers(_front(arm), values)
        front[np.abs(front) < 1e-15] = 0.0
    p64 = np.array([exprtools.number(e, values) for e in arm.p64])
    rx6 = exprtools.numbers(parallel._rx(derived.ik.wrist.alpha6)[:3, :3], values)
    rx6[np.abs(rx6) < 1e-15] = 0.0
    return dict(
        tb_inv=None if np.array_equal(base, np.eye(4)) else _literals(_inverse(base), literal),
        tt_inv=None if np.array_equal(tool, np.eye(4)) else _literals(_inverse(tool), literal),
        front_inv=None if np.array_equal(front, np.eye(4)) else _literals(_inverse(front), literal),
        p64=None if not p64.any() else _literals(p64, literal),
        rx6=_literals(rx6, literal),
    )


def _struct_constants(derived: Derived, terms: Terms) -> dict:
    """The same, as expressions of the parameters read at run time (--params struct)."""
    arm = derived.ik.arm

    def inverted(m) -> list[str] | None:
        m = inverse(m).applyfunc(terms.exact)
        return None if m == sympy.eye(4) else [terms.lit(e) for e in m]

    p64 = [terms.exact(e) for e in arm.p64]
    return dict(
        tb_inv=inverted(derived.kinematics.base), tt_inv=inverted(derived.kinematics.tool),
        front_inv=None if arm.front is None else inverted(_front(arm)),
        p64=None if all(e == 0 for e in p64) else [terms.lit(e) for e in p64],
        rx6=[terms.lit(e) for e in parallel._rx(derived.ik.wrist.alpha6)[:3, :3]],
    )
