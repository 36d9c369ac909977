"""The IK of arms with every axis parallel (derive/ik/planar.py) as template values:
the pose entries it reads, printed with the robot's constants substituted exactly,
and the planar 2R's constants as numbers."""

from __future__ import annotations

import textwrap

import sympy

from ..derive.derived import Derived
from ..derive.ik.common import inverse
from .ik_parallel import POSE, RP, W
from .ik_terms import Terms
from .numeric_ik import reach

S = sympy.Symbol
PSI1, PSI2, PHI, FREE = sympy.symbols("psi1 psi2 phi theta_free", real=True)
CPSI2, SPSI2, CPHI, SPHI = sympy.symbols("cpsi2 spsi2 cphi sphi", real=True)


def context(derived: Derived, text, literal: str, reads: dict | None = None) -> dict:
    """`reads`: with --params struct, each parameter symbol -> the symbol printed as
    its run-time read (params->l1); then every constant is an expression in them."""
    spec, plan = derived.spec, derived.ik.planar
    terms = Terms(spec, text, literal, reads)
    exact, raw, lit = terms.exact, terms.raw, terms.lit

    front = derived.kinematics.base * plan.front
    reduced = inverse(front) * POSE
    rotation = reduced[:3, :3] * sympy.Matrix(plan.back).T     # Rz(phi) F
    three = len(plan.revolute) == 3      # the yaw is read only where a joint is left to set it
    read = [(RP[r, c], exact(rotation[r, c])) for r, c in
            ((0, 0), (1, 0))[:2 if three else 0] + ((0, 2), (1, 2), (2, 0), (2, 1), (2, 2))]
    read += [(W[r], exact(reduced[r, 3])) for r in range(3)]
    used = set().union(*(x.free_symbols for _, x in read))
    pose = [(str(name), raw(x)) for name, x in read]
    revolute, sigma = plan.revolute, plan.sigma
    (l1x, l1y), (l2x, l2y) = ((exact(x), exact(y)) for x, y in plan.links[:2])
    len1, len2 = sympy.sqrt(l1x ** 2 + l1y ** 2), sympy.sqrt(l2x ** 2 + l2y ** 2)
    gamma = [exact(g) for g in plan.gamma]
    rho = exact(plan.rho)
    # theta of each revolute joint from the turns psi (sigma = +-1: its own inverse)
    thetas = [sigma[revolute[0]] * (PSI1 - gamma[0]), sigma[revolute[1]] * (PSI2 - gamma[1])]
    if three:
        thetas.append(sigma[revolute[2]] * (PHI - rho - PSI1 - PSI2 - gamma[2]))
    values_out = {i: raw(exact(t)) for i, t in zip(revolute, thetas)}
    if plan.prismatic is not None:
        values_out[plan.prismatic] = raw(exact(sigma[plan.prismatic] * (W[2] - plan.height)))
    l3 = plan.links[2] if three else (sympy.Integer(0), sympy.Integer(0))
    l1, l2 = plan.links[:2]
    # the 2R's target (vx, vy): the tool point less b0 and, with three revolute joints,
    # less the last link turned by phi; (vx, vy) = Rz(psi1) k(psi2)
    target = [W[0] - plan.b0[0] - (CPHI * l3[0] - SPHI * l3[1]),
              W[1] - plan.b0[1] - (SPHI * l3[0] + CPHI * l3[1])]
    k = [l1[0] + CPSI2 * l2[0] - SPSI2 * l2[1], l1[1] + SPSI2 * l2[0] + CPSI2 * l2[1]]
    return dict(
        scale=terms.num(reach(derived)),       # > 0: the class has two links
        entries=[(str(POSE[r, c]), 4 * r + c) for r in range(3) for c in range(4)
                 if POSE[r, c] in used],
        pose=pose,
        upright=">" if plan.flip > 0 else "<",      # the sign r33 must have
        three=three,
        prismatic=plan.prismatic is not None,
        dz=raw(exact(W[2] - plan.height)),
        turned=bool(exact(l3[0]) != 0 or exact(l3[1]) != 0),
        vx=raw(exact(target[0])), vy=raw(exact(target[1])),
        kx=raw(exact(k[0])), ky=raw(exact(k[1])),
        # |v|^2 = L1^2 + L2^2 + 2 l1 . Rz(psi2) l2: X s + Y c = Z with these X, Y
        x2=lit(2 * (l1y * l2x - l1x * l2y)), y2=lit(2 * (l1x * l2x + l1y * l2y)),
        beta2=terms.beta(2 * (l1y * l2x - l1x * l2y), 2 * (l1x * l2x + l1y * l2y)),
        sq12=lit(len1 ** 2 + len2 ** 2), y12=lit(2 * len1 * len2),
        stretched=lit(len1 + len2), folded=lit(abs(len1 - len2)),
        # psi1 where the target is on the first axis: from q_ref
        psi1_free=raw(exact(sigma[revolute[0]] * FREE + gamma[0])),
        values=[values_out[i] for i in range(spec.ndof)],
        first=revolute[0],
        task=plan.task,
        doc=_doc(plan),
    )


def _doc(plan) -> list[str]:
    """The solver's summary for every backend's comments, wrapped."""
    three, prismatic = len(plan.revolute) == 3, plan.prismatic is not None
    text = (f"Closed-form inverse kinematics, every axis parallel (planar arm, SCARA): the arm sets {plan.task} of the pose; "
            + ("the prismatic joint from the height, " if prismatic else "")
            + "the revolute joints as a planar 2R (the law of cosines, X s + Y c = Z)"
            + (" and the yaw" if three else "") + ". The pose's "
            + ("tilt" if prismatic else "tilt and height")
            + " must match (within IK_POSE_EPS), else there is no solution"
            + ("." if three else "; the arm does not set the yaw: each solution reaches T's "
               "position at its own yaw.")
            + " A free joint is set to 0 by ik and to q_ref's value by ik_nearest.")
    return textwrap.wrap(text, 84)
