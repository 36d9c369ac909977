"""`<robot>.md`: the robot's formulas as a reader checks them, in the chapter's notation.

Markdown with LaTeX in ```math blocks (rendered by GitHub and GitLab): the
DH table, link transforms (eq. 19.24), the direct kinematics by columns n, s,
a, p (eq. 19.29), the Jacobian in the base frame (eq. 19.57), Renaud's factor
(eq. 19.62), det J with its singularity factors (eq. 19.70), the IK plan and
operation counts. Every matrix entry is one `&`-separated cell, so that a
test can read each back and evaluate it (tests/test_report.py).
"""

from __future__ import annotations

import re

import sympy

from ..algebra.exprtools import Walker
from ..derive import jacobian
from . import numeric_ik
from .backend import EmitContext
from .latex import LatexPrinter

_NAME = re.compile(r"^([A-Za-z]+)(\d+)$")
_WIDE_SUM = re.compile(r"^([cs])(\d+(?:_\d+)+)$")      # trig.label of a robot of 10+ joints
_GREEK = frozenset("""alpha beta gamma delta epsilon zeta eta theta iota kappa lambda mu nu xi
    pi rho sigma tau upsilon phi chi psi omega Gamma Delta Theta Lambda Xi Pi Sigma Upsilon
    Phi Psi Omega""".split())


def symbol_names(context: EmitContext) -> dict:
    """c23 -> c_{23}, l3 -> \\ell_{3} (the chapter's), q1 -> q_{1}, other names as SymPy does."""
    kmodel = context.derived.model
    symbols = list(kmodel.q) + [p.symbol for p in context.parameters]
    symbols += [s for pair in kmodel.trig.pairs.values() for s in pair]
    names = {}
    for symbol in symbols:
        wide = _WIDE_SUM.match(symbol.name)
        if wide:            # c9_10: the sum of joints 9 and 10, c_{9,10}
            names[symbol] = f"{wide.group(1)}_{{{wide.group(2).replace('_', ',')}}}"
            continue
        match = _NAME.match(symbol.name)
        if match:
            head = match.group(1)
            head = r"\ell" if head == "l" else "\\" + head if head in _GREEK else head
            names[symbol] = f"{head}_{{{match.group(2)}}}"
    return names


class _Latex:
    def __init__(self, context: EmitContext):
        self.printer = LatexPrinter(symbol_names(context))

    def __call__(self, value) -> str:
        return self.printer(value)

    def matrix(self, rows) -> str:
        body = r" \\ ".join(" & ".join(self(v) for v in row) for row in rows)
        return rf"\begin{{bmatrix}} {body} \end{{bmatrix}}"

    def column(self, values) -> str:
        return self.matrix([[v] for v in values])


def _math(*lines: str) -> list[str]:
    return ["```math", *lines, "```", ""]


def _dh_table(context: EmitContext, tex: _Latex) -> list[str]:
    spec = context.derived.model.spec
    if spec.convention == "modified":
        formula = (r"{}^{i-1}T_i = \mathrm{Rot}_x(\alpha_i)\,\mathrm{Trans}_x(a_i)\,"
                   r"\mathrm{Rot}_z(\vartheta_i)\,\mathrm{Trans}_z(d_i)")
        title = "modified (eq. 19.24)"
    else:
        formula = (r"{}^{i-1}T_i = \mathrm{Rot}_z(\vartheta_i)\,\mathrm{Trans}_z(d_i)\,"
                   r"\mathrm{Trans}_x(a_i)\,\mathrm{Rot}_x(\alpha_i)")
        title = "standard (classical)"
    lines = [f"## Denavit-Hartenberg table: {title} convention", ""] + _math(formula)
    lines += ["| $i$ | joint | type | $\\alpha_i$ | $a_i$ | $\\vartheta_i$ | $d_i$ | limits |",
              "|---|---|---|---|---|---|---|---|"]
    for joint, q in zip(spec.joints, context.derived.model.q):
        theta = q + joint.offset if joint.revolute else joint.theta
        d = joint.d if joint.revolute else q + joint.offset
        unit = "rad" if joint.revolute else "m"
        limits = f"[{joint.limits[0]:.6g}, {joint.limits[1]:.6g}] {unit}" if joint.limits else ""
        lines.append(f"| {joint.index} | `{joint.name}` | {joint.type} | ${tex(joint.alpha)}$ | "
                     f"${tex(joint.a)}$ | ${tex(theta)}$ | ${tex(d)}$ | {limits} |")
    lines.append("")
    if context.parameters:
        lines += ["| parameter | value |", "|---|---|"]
        lines += [f"| ${tex(p.symbol)}$ | ${tex(p.value)}$ = {p.number:.10g} |"
                  for p in context.parameters]
        lines.append("")
    return lines


def _shorthands(context: EmitContext, tex: _Latex, shown) -> list[str]:
    """Each joint's c and s, and the angle sums the report's formulas use (`shown`:
    the symbols they hold; the model's table has every sum a chain could need)."""
    trig = context.derived.model.trig
    lines = []
    for atoms, (c, s) in sorted(trig.pairs.items(), key=lambda kv: (len(kv[0]), kv[0])):
        if len(atoms) > 1 and not {c, s} & shown:
            continue
        angle = sympy.Add(*[trig.theta[k] for k in atoms])
        lines.append(rf"{tex(c)} = {tex(sympy.cos(angle))}, \quad {tex(s)} = {tex(sympy.sin(angle))}")
    if not lines:
        return []
    return (["Shorthands, as in the chapter (an angle sum where consecutive axes are "
             "parallel):", ""] + _math(r" \\ ".join(lines).join([r"\begin{gathered} ",
                                                                  r" \end{gathered}"])))


def _transform(label: str, matrix, tex: _Latex) -> list[str]:
    rows = [[matrix[r, c] for c in range(4)] for r in range(4)]
    return _math(f"{label} = {tex.matrix(rows)}")


def _kinematics(context: EmitContext, tex: _Latex) -> list[str]:
    derived, n, form = context.derived, context.ndof, context.jacobian_form
    kmodel, kin, jac, det = derived.model, derived.kinematics, derived.jacobians, derived.det
    spec = kmodel.spec
    lines = ["## Link transforms " + ("(eq. 19.24)" if spec.convention == "modified"
                                       else "(classical DH, as in the table above)"), ""]
    for i, link in enumerate(kin.links, start=1):
        lines += _transform(f"{{}}^{{{i - 1}}}T_{{{i}}}", link, tex)
    for label, matrix, present in ((r"{}^{b}T_{0}", kin.base, spec.base),
                                   (f"{{}}^{{{n}}}T_{{e}}", kin.tool, spec.tool)):
        if present:
            lines += _transform(label, matrix, tex)
    lines += ["## Direct kinematics (eq. 19.28, 19.29)", "",
              "In the chapter's notation" +
              ("" if spec.base else "; here b = 0 (no base)") +
              ("" if spec.tool else f", e = {n} (no tool)") + ":", ""]
    lines += _math(f"{{}}^bT_e = {{}}^bT_0\\,{{}}^0T_{{{n}}}(\\mathbf{{q}})\\,{{}}^{{{n}}}T_e = "
                   r"\begin{bmatrix} \mathbf{n} & \mathbf{s} & \mathbf{a} & \mathbf{p} \\ "
                   r"0 & 0 & 0 & 1 \end{bmatrix}")
    for k, name in enumerate("nsap"):
        values = [kin.fk[r, k] for r in range(3)]
        lines += _math(rf"{{}}^b\mathbf{{{name}}}_e = {tex.column(values)}")
    walker, shown = Walker(), set()     # memoised: SymPy's free_symbols is exponential here
    shown_det = [det.expr] if det is not None and not det.numeric else []
    for entry in [e for m in [*kin.links, kin.fk, jac.base[form], jac.renaud] for e in m] + shown_det:
        shown |= walker.free_symbols(entry)
    lines += _shorthands(context, tex, shown)
    return lines


def _jacobians(context: EmitContext, tex: _Latex) -> list[str]:
    jac, det, form = context.derived.jacobians, context.derived.det, context.jacobian_form
    n = context.ndof
    base = jac.base[form]
    lines = ["## Geometric Jacobian in the base frame (eq. 19.57)", "",
             r"$`\mathbf{v}_e = [\dot{\mathbf{p}}_e;\ \boldsymbol{\omega}_e] = "
             r"{}^bJ_e(\mathbf{q})\,\dot{\mathbf{q}}`$, at the origin of frame e, "
             f"column $k$ for joint $k$, as emitted (form `{form}`):", ""]
    for k in range(n):
        lines += _math(rf"\mathbf{{j}}_{{{k + 1}}} = {tex.column(base[:, k])}")
    i, h = jac.i, jac.h
    h_label = "e" if h > n else str(h)
    lines += [f"## Renaud's form ${{}}^{{{i}}}J_{{{n},{h_label}}}$ (eq. 19.62, 19.65)", "",
              f"Velocity of the point of link {n} at the origin of frame {h_label}, "
              f"in link frame {i}; the same rank as ${{}}^bJ_e$ and the shortest entries.", ""]
    rows = [[jac.renaud[r, c] for c in range(n)] for r in range(6)]
    lines += _math(f"{{}}^{{{i}}}J_{{{n},{h_label}}} = {tex.matrix(rows)}")
    lines += ["## Determinant and singularities (section 19.5.3)", ""]
    if det is None:
        lines += [f"With {n} joints the Jacobian is not square: there is no determinant. "
                  "Singularities are where $\\det(J J^T)$ (or $J^T J$) vanishes; "
                  "`manipulability` computes its square root.", ""]
        return lines
    i, h = jacobian.default_split(n)       # det J is factored on the chapter's split
    h_label = "e" if h > n else str(h)
    if det.numeric:
        return lines + [f"The symbolic determinant of ${{}}^{{{i}}}J_{{{n},{h_label}}}$ would take "
                        f"up to {det.bound} products to expand (kinegen's budget is "
                        f"{jacobian.DET_BUDGET}; generic twists make it so): `jacobian_det` "
                        f"evaluates it numerically, by LU with partial pivoting of Renaud's "
                        f"factor, and there are no singularity factors.", ""]
    lines += _math(rf"\det J = \det {{}}^{{{i}}}J_{{{n},{h_label}}} = {tex(det.expr)}")
    if det.constant == 0:
        return lines + ["The determinant vanishes at every configuration: the Jacobian is "
                        "rank-deficient everywhere (coincident or parallel axes?), so there "
                        "are no singularity factors.", ""]
    if not det.factors:
        return lines + ["The determinant is a non-zero constant: the Jacobian has full rank "
                        "at every configuration.", ""]
    lines += ["| factor $= 0$ | kind | joints | multiplicity |", "|---|---|---|---|"]
    lines += [f"| ${tex(f.expr)} = 0$ | {f.kind} | {', '.join(map(str, f.joints))} | "
              f"{f.multiplicity} |" for f in det.factors]
    lines.append("")
    return lines


def _ik(context: EmitContext, tex: _Latex) -> list[str]:
    plan = context.derived.ik
    lines = ["## Inverse kinematics (section 19.4)", ""]
    if plan is None or plan.reason is not None:
        return lines + [f"No closed form: {plan.reason if plan else 'not analysed'}.", ""]
    if plan.parallel is not None:
        return lines + _ik_parallel(plan.parallel, tex)
    if plan.planar is not None:
        return lines + _ik_planar(plan.planar, tex)
    if plan.free is not None:
        return lines + _ik_free(plan.free, tex)
    kmodel, arm = context.derived.model, plan.arm
    c2, s2 = kmodel.trig.pairs[(2,)]
    k0, k1, k2 = arm.k0, arm.k1, arm.k2
    var = arm.d3
    if var is not None:
        tex.printer.names[var] = r"d_{3}"      # the prismatic joint's d3 = q3 + offset
    relation = (tex(k0 + k1 * var + k2 * var ** 2) if arm.prismatic3 else
                tex(k0 + k1 * kmodel.trig.pairs[(3,)][1] + k2 * kmodel.trig.pairs[(3,)][0]))
    (ac, as_, ae), (zc, zs, ze) = (arm.a.c, arm.a.s, arm.a.e), (arm.z.c, arm.z.s, arm.z.e)
    lines += ["Decoupled, spherical wrist (eq. 19.37): the wrist centre "
              r"$`\mathbf{p}_w = {}^0\mathbf{p}_6 + {}^0R_6\,{}^6\mathbf{p}_w`$ depends on "
              "$q_1, q_2, q_3$ only; up to 8 solutions.", ""]
    lines += _math(rf"{{}}^6\mathbf{{p}}_w = {tex.column(arm.p64)}")
    lines += [f"1. $q_1$: in frame 1 the wrist centre's {arm.q1_row} coordinate is the "
              f"constant ${tex(arm.q1_const)}$: an equation $X s_1 + Y c_1 = Z$, "
              "two solutions.",
              "2. " + ("$d_3$" if arm.prismatic3 else "$q_3$") + ": with $A$, $B$ the "
              "other two coordinates relative to the shoulder point, "
              f"$A^2 + B^2 = {relation}$" + (" (eq. 19.41, 19.42), two solutions." if not
                                               arm.prismatic3 else ", two solutions."),
              f"3. $q_2$: $A = {tex(ac * c2 + as_ * s2 + ae)}$ and "
              f"$B = {tex(zc * c2 + zs * s2 + ze)}$, a 2x2 linear system in "
              f"$({tex(c2)}, {tex(s2)})$.",
              "4. $q_4, q_5, q_6$ from $`{}^3R_6 = {}^0R_3^T\\,R`$ (eq. 19.45-19.52): "
              "$c_5$ is one of its entries, two branches $\\pm s_5$; at $s_5 = 0$ only "
              "$q_4 \\pm q_6$ is defined, $q_4 = 0$ is chosen and reported.", ""]
    return lines


def _ik_parallel(plan, tex: _Latex) -> list[str]:
    phi = (rf"\vartheta_2 {'+' if plan.e2 > 0 else '-'} \vartheta_3 "
           rf"{'+' if plan.e > 0 else '-'} \vartheta_4")
    return (["Axes 2, 3, 4 parallel and axes 5, 6 meeting in a point $W$ (Pieper's second "
             "case, the Universal Robots family); the chain is rewritten as "
             r"$C_0 R_z(\vartheta_1) C_1 \cdots R_z(\vartheta_6) C_6$ with "
             r"$C_i = \mathrm{Trans}_z(d_i) \mathrm{Trans}_x(a_i) \mathrm{Rot}_x(\alpha_i)$ "
             r"in either convention, and $T' = C_0^{-1} T C_6^{-1}$ (rotation $R'$, position "
             r"$W$) is solved; up to 8 solutions. $u$ is the direction of axes 2-4.", ""] +
            _math(rf"u^T W = K = {tex(plan.k)}") +
            ["and the angle about axes 2-4 is phi:", ""] + _math(phi) +
            [r"1. $\vartheta_1$: $u(\vartheta_1) \cdot W = K$, an equation $X s_1 + Y c_1 = Z$, "
             "two solutions; a double root where the line through $W$ parallel to axes 2-4 "
             "meets axis 1 (shoulder singularity).",
             r"2. $\vartheta_5$: $u \cdot z_6$ read from $R'$ fixes $\cos$ of the angle between "
             "axes 6 and 2-4, $X s_5 + Y c_5 = Z$ with $X = 0$, two solutions; where axis 6 is "
             r"parallel to axes 2-4 (wrist singularity) $\vartheta_6$ is free and taken from "
             "`q_ref` (0 in `ik`).",
             r"3. $\vartheta_6$: $R'^T u$ turned by $\vartheta_6$ is known in $\vartheta_5$: "
             "atan2 of a pair.",
             r"4. $\varphi$: $R_z(\varphi)$ is $R'$ with joints 1, 5, 6 and the constant twists "
             "removed: atan2.",
             r"5. $\vartheta_3$, $\vartheta_2$: $W$ in the frame before joint 2, less the link "
             rf"$({', '.join(tex(x) for x in plan.s)})$ turned by $\varphi$, is reached by a planar 2R with "
             f"links ${tex(plan.a[1])}$ and ${tex(plan.a[2])}$: the law of cosines (two "
             r"solutions, a double root stretched or folded: elbow singularity), then atan2; "
             r"$\vartheta_4$ from $\varphi$.", ""])


def _ik_free(plan, tex: _Latex) -> list[str]:
    j = [i + 1 for i in plan.order]
    sign = "-" if plan.reversed else ""
    return ([f"A 7R arm with joint {plan.joint + 1} given: `ik(T, q_free)` solves the six "
             "others, up to 8 solutions for each value of $q_{" + str(plan.joint + 1) + "}$ "
             "(the arm's self-motion is the choice of it). With it given, its turn is one of "
             "the constant transforms of the chain "
             + (r"$T^{-1}$ (the chain reversed: its angles are $-\vartheta_k$)" if plan.reversed else "$T$")
             + r" $= D_0 R_z(v_1) D_1 \cdots R_z(v_6) D_6$, where "
             rf"$v_1$ to $v_6$ are joints {', '.join(map(str, j))}. Axes {j[0]} and {j[1]} meet "
             f"in a point $S$, axes {j[3]}, {j[4]}, {j[5]} in a point $W$:", "",
             f"1. joint {j[2]}: rotations about axes through $S$ or $W$ keep $|W - S|$, so it "
             "depends on this joint alone: $X s + Y c = Z$, two solutions (a double root: "
             "the elbow stretched or folded).",
             f"2. joints {j[1]}, {j[0]}: $R_z(v_1) R_1 R_z(v_2) g = W - S$, whose third row is "
             f"$X s + Y c = Z$ in $v_2$ (two solutions), then atan2 for $v_1$; where $W$ is on "
             "an axis that joint is free, taken from `q_ref` (0 in `ik`).",
             f"3. joints {j[4]}, {j[3]}, {j[5]}: the orientation left, "
             r"$N = R_z(v_4) R_4 R_z(v_5) R_5 R_z(v_6)$; its third column is the same "
             "two-angle problem, then atan2 for the last joint; where the first and last of "
             "these axes line up (a double root) the first is free.", ""])


def _ik_planar(plan, tex: _Latex) -> list[str]:
    three = len(plan.revolute) == 3
    joints = [str(i + 1) for i in plan.revolute]
    other = ["the tilt"] + ([] if plan.prismatic is not None else ["the height"])
    lines = [f"Every axis parallel (a planar arm or a SCARA): the arm sets {plan.task} of the "
             "pose, up to 2 solutions; " + " and ".join(other) + " must match the arm's "
             "(within `IK_POSE_EPS`), else there is no solution"
             + ("" if three else "; the arm does not set the yaw: each solution reaches the "
                "pose's position at its own yaw") + ". The chain is rewritten as "
             r"$C_0 \prod_i R_z(\vartheta_i) T_z(d_i) T_x(a_i') R_x(\alpha_i') C_n$ with every "
             r"$\alpha_i'$ 0 or $\pi$ between the axes; the flips move to the end, so that "
             r"$C_0^{-1} T$ has the yaw $\varphi = \sum_i \sigma_i \vartheta_i$ (a prismatic "
             r"joint's constant $\vartheta_i$ included) and the height $\sum_i \sigma_i d_i$ "
             r"($\sigma_i = \pm 1$; the tool's offset included).", ""]
    steps = []
    if plan.prismatic is not None:
        z = sympy.Symbol("z", real=True)
        steps.append(f"$d_{{{plan.prismatic + 1}}}$ from the height $z$ of $C_0^{{-1}} T$: "
                     f"$d_{{{plan.prismatic + 1}}} = "
                     f"{tex(plan.sigma[plan.prismatic] * (z - plan.height))}$.")
    l1, l2 = plan.links[:2]
    steps.append(f"Joints {joints[0]} and {joints[1]}: a planar 2R with links "
                 f"$({tex(l1[0])}, {tex(l1[1])})$ and $({tex(l2[0])}, {tex(l2[1])})$ to the tool "
                 "point" + (" less the last link turned by the yaw" if three and any(
                     x != 0 for x in plan.links[2]) else "") +
                 ": the law of cosines, an equation $X s + Y c = Z$ (two solutions, one where "
                 "the arm is stretched or folded: elbow singularity), then atan2 for the first "
                 "joint (free where the target is on its axis).")
    if three:
        steps.append(f"Joint {joints[2]} from the yaw $\\varphi$.")
    return lines + [f"{k}. {step}" for k, step in enumerate(steps, 1)] + [""]


def _speed_limits(context: EmitContext) -> list[str]:
    joints = context.derived.spec.joints
    if all(j.velocity is None for j in joints):
        return []
    limits = ", ".join(f"{j.name} {j.velocity:.6g} {'rad/s' if j.revolute else 'm/s'}"
                       for j in joints if j.velocity is not None)
    return [f"Joint speed limits (the robot file's `velocity`): {limits}. Every qdot above, and "
            "`clik_step`'s, is scaled uniformly where a joint would exceed its limit (the "
            "fastest joint then at it, the direction kept); the C returns 1 then.", ""]


def _inverse_differential(context: EmitContext) -> list[str]:
    n = context.ndof
    formula = (r"\dot{\mathbf{q}} = J^T (J J^T + \lambda^2 I_6)^{-1} \mathbf{v}" if n >= 6 else
               rf"\dot{{\mathbf{{q}}}} = (J^T J + \lambda^2 I_{{{n}}})^{{-1}} J^T \mathbf{{v}}")
    rows = numeric_ik.task_rows(context.derived)
    names = ", ".join(name for k, name in enumerate(numeric_ik.ROW_NAMES) if rows & (1 << k))
    return (["## Inverse differential kinematics (section 19.6)", "",
             f"`dls(q, v, damping)`: damped least squares, eq. {'19.86' if n >= 6 else '19.87'}, "
             "with J the Jacobian in the base frame above and lambda the damping; lambda = 0 "
             "is the pseudo-inverse (eq. 19.72-19.78) where J has full rank.", ""] +
            _math(formula) +
            ["`sigma_min(q)`: the smallest singular value of J; `sigma_min_estimate(q, damping, "
             "state)`: its recursive estimate (eq. 19.93-19.99); `dls_variable(q, v, eps, "
             "damping_max)`: DLS with the variable damping of eq. 19.92.", "",
             "`dls_nullspace(q, v, damping, qdot0)`: the null-space term of eq. 19.79; "
             "`manipulability_gradient(q)` and `joint_limit_gradient(q)`: the gradients of "
             "eq. 19.82 and 19.83 (its denominator corrected to the joint range) for eq. 19.81.",
             "",
             "`dls_task(q, v, rows, W, damping)`: DLS on the chosen task rows of W J and W v "
             "(the weighted DLS of eq. 19.100-19.104); `dls_priority(q, v, rows1, rows2, "
             "damping)`: the rows1 task first and the rows2 task in its null space (eq. 19.122; "
             "position over orientation by default)" +
             ("; `wrist_weight(q, sigma, eps, w_min)`: the weight of eq. 19.105-19.106 for the "
              "wrist singularity (axis 4 x axis 5 weighted by w)." if numeric_ik.wrist_weighted(
                  context.derived.spec) else "."),
             "",
             "`jacobian_dot_qdot(q, qdot)`: the velocity-product term (d/dt J) qdot, so that "
             "the end-effector acceleration is J qddot + (d/dt J) qdot, exact from J's columns.",
             ""] + _speed_limits(context) +
            ["## Closed-loop and numerical inverse kinematics (section 19.7)", "",
             "Orientation errors between a desired Rd and the current Re: "
             "`orientation_error_euler` (eq. 19.131), `orientation_error_euler_alt` (the Euler "
             "angles of Re^T Rd, eq. 19.133-19.137), `orientation_error_axis_angle` "
             "(sin(theta) r and L, eq. 19.139-19.142) and `orientation_error_quat` (eq. 19.145, "
             "the sign making eta_de >= 0).", "",
             "`clik_step(q, Td, vd, Kp, Ko, dt, inverse, damping, orient_error, rows)`: one "
             "forward-Euler step of CLIK in its geometric form (eq. 19.124-19.147) on the chosen "
             "task rows, the inverse the pseudo-inverse, DLS or the transpose (eq. 19.110).", "",
             f"`ik_numeric(T, q0)`: Levenberg-Marquardt steps with lambda^2 = {numeric_ik.LAMBDA_SCALE} |e|^2 / 2 + damping "
             f"on the task rows {names} (the rows of J not identically zero), within the joint "
             "limits (a revolute joint stepped past one moved to its nearest turn within them), "
             + ("" if not context.has_ik else "first from the closed-form solution nearest q0 "
                "(`ik_nearest`, refined; option `closed_form`), then ")
             + f"from q0 and then from up to {numeric_ik.STARTS - 1} Halton seeds over the "
             "joint ranges; " + ("the IK for this robot." if not context.has_ik else
                                 "the refinement and fallback of the closed-form `ik`."), ""])


def _op_counts(optimized) -> list[str]:
    lines = ["## Operation counts (after common-subexpression elimination)", "",
             "| function | mul | add | neg | div | sin/cos | other calls | arithmetic |",
             "|---|---|---|---|---|---|---|---|"]
    for opt in optimized:
        ops = opt.ops
        lines.append(f"| `{opt.routine.name}` | {ops.mul} | {ops.add} | {ops.neg} | {ops.div} | "
                     f"{ops.trig} | {ops.call} | {ops.arithmetic} |")
    return lines + [""]


def text(context: EmitContext, optimized) -> str:
    spec = context.derived.model.spec
    tex = _Latex(context)
    lines = [f"# {spec.name}: kinematics", "", f"<!-- {context.banner} -->", ""]
    if spec.description:
        # The user's prose, not Markdown: no math, emphasis, links or HTML from it.
        prose = re.sub(r"([\\`*_{}\[\]<>#|$~])", r"\\\1", spec.description.rstrip("."))
        lines += [f"{prose}.", ""]
    lines += [f"{spec.ndof} joints, {spec.convention} DH. Equation numbers are the "
              "chapter's; the functions named are those of the emitted C, C++ and Python.", ""]
    lines += _dh_table(context, tex)
    lines += _kinematics(context, tex)
    lines += _jacobians(context, tex)
    lines += _ik(context, tex)
    lines += _inverse_differential(context)
    lines += _op_counts(optimized)
    return "\n".join(lines)
