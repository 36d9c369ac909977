"""The emitted API: each function's name, arguments, shapes and documentation.

Builds language-neutral `Routine`s from the derived kinematics; which of
several equivalent forms fills a routine is decided in `forms`.
"""

from __future__ import annotations

import sympy

from ..derive import jacobian, kinematics
from .routine import Argument, Filled, NumericDet, Returned, ReturnedDet, ReturnedSqrtDet, Routine
from ..spec import RobotSpec


def flat(matrices) -> tuple[sympy.Expr, ...]:
    return tuple(m[r, c] for m in matrices for r in range(4) for c in range(4))


def matrix_entries(m) -> tuple[sympy.Expr, ...]:
    return tuple(m[r, c] for r in range(m.shape[0]) for c in range(m.shape[1]))


_Q_DOC = "joint positions (rad for revolute, m for prismatic joints)"


def joint_docs(spec: RobotSpec) -> tuple[str, ...]:
    docs = [f"{spec.convention} DH (eq. 19.24{'' if spec.convention == 'modified' else ', classical form'})"]
    for j in spec.joints:
        unit = "rad" if j.revolute else "m"
        limits = f", limits [{j.limits[0]:.6g}, {j.limits[1]:.6g}] {unit}" if j.limits else ""
        docs.append(f"q[{j.index - 1}] = {j.name}: {j.type}, {unit}{limits}")
    return tuple(docs)


def routines(kin: kinematics.Kinematics, fk_form) -> list[Routine]:
    """`fk_form`: the `forms.Form` that `fk` is evaluated in."""
    spec = kin.model.spec
    n = kin.model.ndof
    q = Argument("q", (n,), _Q_DOC)
    base = "b (the robot file's base)" if spec.base else "b (here frame 0: the robot file has no base)"
    tool = "e (the robot file's tool)" if spec.tool else "e (here frame n: the robot file has no tool)"
    pose = "4x4 homogeneous transform [R p; 0 0 0 1]"
    return [
        Routine("fk", "Direct kinematics bTe = bT0 0Tn(q) nTe (eq. 19.29).",
                (f"Pose of end-effector frame {tool}", f"in base frame {base}.",
                 f"Evaluated as {fk_form.label}: the cheapest form kinegen derives."),
                (q,), (Filled(Argument("T", (4, 4), pose)),), fk_form.entries),
        Routine("fk_0n", "Direct kinematics 0Tn(q) = 0T1 1T2 ... n-1Tn (eq. 19.28).",
                ("Pose of link frame n in frame 0, without base and tool transforms.",),
                (q,), (Filled(Argument("T", (4, 4), pose)),), flat([kin.fk_0n])),
        Routine("link_transforms", "Link transforms i-1Ti(q_i), i = 1..n (eq. 19.24).",
                ("Pose of frame i in frame i-1, one matrix per joint, in joint order.",),
                (q,), (Filled(Argument("T", (n, 4, 4), f"{n} transforms i-1Ti, i = 1..{n}")),),
                flat(kin.links)),
        Routine("link_inverses", "Inverse link transforms iTi-1(q_i), i = 1..n (eq. 19.25).",
                ("Pose of frame i-1 in frame i, one matrix per joint, in joint order.",),
                (q,), (Filled(Argument("T", (n, 4, 4), f"{n} inverse transforms iTi-1, i = 1..{n}")),),
                flat(kin.inverses)),
    ]


def jacobian_routines(kmodel, jac: jacobian.Jacobians, det, form, combined,
                      gram=None) -> list[Routine]:
    """`form`, `combined`: the `forms.Form`s of `jacobian` and `kinematics`; `gram`:
    the Gram matrix for manipulability (n != 6), as `forms` chose it."""
    out = _jacobians(kmodel, jac, form) + [_kinematics(kmodel, det, combined)]
    if det is not None:
        return out + _determinant(kmodel, jac, det)
    return out + [_manipulability(kmodel, jac, gram)]


def _jacobians(kmodel, jac: jacobian.Jacobians, form) -> list[Routine]:
    spec, n = kmodel.spec, kmodel.ndof
    q = Argument("q", (n,), _Q_DOC)
    six = f"6x{n} matrix, rows vx vy vz wx wy wz, column k for joint k+1"
    base = "base frame b" + ("" if spec.base else " (here frame 0: the robot file has no base)")
    point = "origin of the end-effector frame e" + (
        "" if spec.tool else " (here frame n: the robot file has no tool)")
    out = [
        Routine("jacobian", "Geometric Jacobian bJe (eq. 19.57, 19.61): v = [p_dot; omega] = J q_dot.",
                (f"Reference point: {point}. Frame: {base}.",
                 f"Evaluated as {form.label}: the cheapest of the forms kinegen derives."),
                (q,), (Filled(Argument("J", (6, n), six)),), form.entries),
        Routine("jacobian_n", f"Geometric Jacobian 0J{n} of link frame {n} (eq. 19.57).",
                (f"Reference point: origin of frame {n}. Frame: link frame 0; no base or tool.",),
                (q,), (Filled(Argument("J", (6, n), six)),), matrix_entries(jac.link_n)),
        Routine("jacobian_renaud",
                f"Renaud's simple factor {jac.i}J_{{{n},{jac.h}}} (eq. 19.62, 19.65).",
                (f"Velocity of the point of link {n} at the origin of frame {jac.h}, "
                 f"expressed in link frame {jac.i}.",
                 "Same rank as the Jacobian, with the shortest entries; det equals det J (n = 6)."),
                (q,), (Filled(Argument("J", (6, n), six)),), matrix_entries(jac.renaud)),
    ]
    for k, matrix in sorted(jac.in_frames.items()):
        out.append(Routine(f"jacobian_frame{k}", f"Geometric Jacobian {k}Je in link frame {k} (eq. 19.60).",
                           (f"Reference point: {point}. Frame: link frame {k}.",),
                           (q,), (Filled(Argument("J", (6, n), six)),), matrix_entries(matrix)))
    return out


def _kinematics(kmodel, det, combined) -> Routine:
    n, q = kmodel.ndof, Argument("q", (kmodel.ndof,), _Q_DOC)
    results = [Filled(Argument("T", (4, 4), "bTe, as fk")), Filled(Argument("J", (6, n), "bJe, as jacobian"))]
    if det is not None:     # `combined` ends with det J's entry unless det is numeric
        det_out = Argument("det", (), "det J, as jacobian_det")
        results.append(NumericDet(det_out, of="J") if det.numeric else Filled(det_out))
    details = ["The same values as fk, jacobian" + (" and jacobian_det" if det else "") +
               ", sharing every common subexpression."]
    if det is not None and det.numeric:
        details.append("det is the determinant of J by LU with partial pivoting (see jacobian_det).")
    return Routine("kinematics", "FK, Jacobian" + (" and its determinant" if det else "") +
                   " in one call: each joint's sine and cosine computed once.",
                   tuple(details), (q,), tuple(results), combined.entries)


def _determinant(kmodel, jac: jacobian.Jacobians, det) -> list[Routine]:
    """jacobian_det, numeric past the budget; else symbolic, with its factors."""
    n, q, out = kmodel.ndof, Argument("q", (kmodel.ndof,), _Q_DOC), []
    if det.numeric:
        out.append(Routine(
            "jacobian_det", "Determinant of the geometric Jacobian (n = 6), evaluated numerically.",
            ("det J = det iJ_{n,h} for any split: the front factors of eq. 19.65 have unit "
             "determinant, so it depends on neither frame nor reference point.",
             f"Here the determinant of Renaud's factor {jac.i}J_{{{n},{jac.h}}} by LU with "
             f"partial pivoting: its symbolic expansion would take up to {det.bound} products "
             f"(kinegen's budget is {jacobian.DET_BUDGET}), so there are no singularity factors."),
            (q,), (ReturnedDet(Argument("J", (6, 6), "Renaud's factor, as jacobian_renaud"),
                               "det J, by LU of Renaud's factor"),),
            matrix_entries(jac.renaud)))
    else:
        formula = " * ".join([sympy.sstr(det.constant)] + [
            f"f[{k}]" + (f"^{f.multiplicity}" if f.multiplicity > 1 else "")
            for k, f in enumerate(det.factors)])
        if det.constant == 0:
            formula = "0 at every configuration: J is rank-deficient everywhere"
        elif not det.factors:
            formula = f"{formula}, never 0: J has full rank everywhere"
        else:
            formula += ", with f from singularity_factors"
        out.append(Routine("jacobian_det", "Determinant of the geometric Jacobian (n = 6).",
                           ("det J = det iJ_{n,h} for any split: the front factors of eq. 19.65 "
                            "have unit determinant, so it depends on neither frame nor "
                            "reference point.",
                            f"det J = {formula}."),
                           (q,), (Returned(Argument("det", (), "det J")),), (det.expr,)))
        docs = tuple(f"f[{k}]: {f.kind} singularity when {f.condition}" +
                     (f" (multiplicity {f.multiplicity})" if f.multiplicity > 1 else "")
                     for k, f in enumerate(det.factors))
        if det.factors:    # a robot without factors has no array to fill
            out.append(Routine("singularity_factors",
                               "Factors of det J; J loses rank where one is 0.",
                               docs, (q,), (Filled(Argument("f", (len(det.factors),),
                                                            f"{len(det.factors)} factor values")),),
                               tuple(f.expr for f in det.factors)))
    return out


def _manipulability(kmodel, jac: jacobian.Jacobians, gram) -> Routine:
    n, q = kmodel.ndof, Argument("q", (kmodel.ndof,), _Q_DOC)
    g = gram if gram is not None else jacobian.gram(jac, kmodel)
    which = "J J^T (6x6)" if n > 6 else f"J^T J ({n}x{n}: J J^T is singular for n < 6)"
    return Routine("manipulability", "Manipulability measure (eq. 19.82).",
                   (f"sqrt(det({which})), computed on Renaud's factor; 0 at singularities.",),
                   (q,), (ReturnedSqrtDet(Argument("G", g.shape, "Gram matrix"),
                                          "w = sqrt(det G), the manipulability (G: the Gram matrix)"),),
                   matrix_entries(g))
