"""The IK of the one-free-joint class (derive/ik/free.py) as template values: the
chain D0..D6 of the six joints solved, base and tool folded in, each entry printed
with the robot's constants substituted (with --params struct, the parameters read)
and the free joint's cos and sin as cf, sf where it enters."""

from __future__ import annotations

import textwrap

import sympy

from ..derive.derived import Derived
from ..derive.ik.common import inverse
from ..derive.ik.free import THETA_F
from .ik_terms import Terms
from .numeric_ik import reach

CF, SF = sympy.symbols("cf sf", real=True)


def chain(derived: Derived) -> list[sympy.Matrix]:
    """D0..D6 of the chain solved, the base and tool included: T = D0 Rz(v1) ... D6, or
    T^-1 for a reversed chain."""
    plan = derived.ik.free
    base, tool = sympy.Matrix(derived.kinematics.base), sympy.Matrix(derived.kinematics.tool)
    ds = [sympy.Matrix(d) for d in plan.chain]
    if plan.reversed:
        ds[0], ds[6] = inverse(tool) * ds[0], ds[6] * inverse(base)
    else:
        ds[0], ds[6] = base * ds[0], ds[6] * tool
    return ds


def context(derived: Derived, text, literal: str, reads: dict | None = None) -> dict:
    """`reads`: with --params struct, each parameter symbol -> the symbol printed as
    its run-time read; then every constant is an expression in them."""
    spec, plan = derived.spec, derived.ik.free
    terms = Terms(spec, text, literal, reads)
    trig = {sympy.cos(THETA_F): CF, sympy.sin(THETA_F): SF}

    def entry(e) -> sympy.Expr:
        return terms.exact(e.xreplace(trig))

    matrices = []
    for d in chain(derived):
        values = [entry(d[r, c]) for r in range(3) for c in range(4)]
        matrices.append(dict(entries=[terms.raw(v) for v in values],
                             dynamic=any(v.has(CF, SF) for v in values)))
    pair_base = not plan.reversed      # which end's bits the pair sets
    return dict(
        scale=terms.num(reach(derived)),
        joint=plan.joint,
        order=list(plan.order),
        reversed=plan.reversed,
        chain=matrices,
        s0=terms.lit(plan.s0), s1=terms.lit(plan.s1), w3=terms.lit(plan.w3), w5=terms.lit(plan.w5),
        # flag bits: the pair's block is the shoulder for a forward chain, the wrist reversed
        pair_bits=("SHOULDER" if pair_base else "WRIST"),
        triple_bits=("WRIST" if pair_base else "SHOULDER"),
        elbow=plan.order[2],
        pair=[plan.order[0], plan.order[1]],
        triple=list(plan.order[3:]),
        doc=doc(plan),
    )


def doc(plan) -> list[str]:
    """The solver's summary for every backend's comments, wrapped."""
    j = [i + 1 for i in plan.order]
    text = (f"Closed-form inverse kinematics of a 7R arm with joint {plan.joint + 1} given "
            f"(q_free, the free joint): the six others solve "
            + ("T^-1 (the chain reversed, angles negated; so S is at the tool's end and W "
               "at the base's): " if plan.reversed else "T: ")
            + f"axes {j[0]} and {j[1]} meet in a point S, axes {j[3]}, {j[4]}, {j[5]} in W; "
            f"joint {j[2]} from |W - S| (X s + Y c = Z), joints {j[1]}, {j[0]} from the "
            f"direction of W - S, joints {j[4]}, {j[3]}, {j[5]} from the orientation left, "
            "each an equation type. Up to 8 solutions for each q_free. An angle left free "
            "at a singularity is set to 0 by ik and to q_ref's value by ik_nearest.")
    return textwrap.wrap(text, 84)
