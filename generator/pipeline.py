"""The one place that orders the stages: RobotSpec in, files (as text) out."""

from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass, field

import sympy

from . import __version__, jacobian, kinematics, model, optimize
from .emit.backend import EmitContext
from .emit.c import CBackend
from .emit.python import PythonBackend
from .routine import Argument, Routine
from .spec import RobotSpec

BACKENDS = (CBackend, PythonBackend)
PARAM_MODES = ("const", "struct")


@dataclass(frozen=True)
class Options:
    params: str = "const"     # const: numbers in the code; struct: a run-time argument
    renaud: tuple[int, int] | None = None        # overrides the robot file's jacobian.renaud
    jacobian_frames: tuple[int, ...] | None = None


@dataclass
class Result:
    files: dict[str, str]
    timings: dict[str, float] = field(default_factory=dict)


def _flat(matrices) -> tuple[sympy.Expr, ...]:
    return tuple(m[r, c] for m in matrices for r in range(4) for c in range(4))


def _joint_docs(spec: RobotSpec) -> tuple[str, ...]:
    docs = [f"{spec.convention} DH (eq. 19.24{'' if spec.convention == 'modified' else ', classical form'})"]
    for j in spec.joints:
        unit = "rad" if j.revolute else "m"
        limits = f", limits [{j.limits[0]:.6g}, {j.limits[1]:.6g}] {unit}" if j.limits else ""
        docs.append(f"q[{j.index - 1}] = {j.name}: {j.type}, {unit}{limits}")
    return tuple(docs)


def routines(kin: kinematics.Kinematics, fk_entries, fk_form: str) -> list[Routine]:
    spec = kin.model.spec
    n = kin.model.ndof
    q = Argument("q", (n,), "joint positions (rad for revolute, m for prismatic joints)")
    base = "b (the robot file's base)" if spec.base else "b (here frame 0: the robot file has no base)"
    tool = "e (the robot file's tool)" if spec.tool else "e (here frame n: the robot file has no tool)"
    pose = "4x4 homogeneous transform [R p; 0 0 0 1]"
    return [
        Routine("fk", "Direct kinematics bTe = bT0 0Tn(q) nTe (eq. 19.29).",
                (f"Pose of end-effector frame {tool}", f"in base frame {base}.",
                 f"Evaluated as {fk_form}: the cheapest form kinegen derives."),
                (q,), Argument("T", (4, 4), pose), fk_entries),
        Routine("fk_0n", "Direct kinematics 0Tn(q) = 0T1 1T2 ... n-1Tn (eq. 19.28).",
                ("Pose of link frame n in frame 0, without base and tool transforms.",),
                (q,), Argument("T", (4, 4), pose), _flat([kin.fk_0n])),
        Routine("link_transforms", "Link transforms i-1Ti(q_i), i = 1..n (eq. 19.24).",
                ("Pose of frame i in frame i-1, one matrix per joint, in joint order.",),
                (q,), Argument("T", (n, 4, 4), f"{n} transforms i-1Ti, i = 1..{n}"),
                _flat(kin.links)),
        Routine("link_inverses", "Inverse link transforms iTi-1(q_i), i = 1..n (eq. 19.25).",
                ("Pose of frame i-1 in frame i, one matrix per joint, in joint order.",),
                (q,), Argument("T", (n, 4, 4), f"{n} inverse transforms iTi-1, i = 1..{n}"),
                _flat(kin.inverses)),
    ]


def _matrix_entries(m) -> tuple[sympy.Expr, ...]:
    return tuple(m[r, c] for r in range(m.shape[0]) for c in range(m.shape[1]))


def jacobian_routines(kmodel, jac: jacobian.Jacobians, det, form: str, combined) -> list[Routine]:
    spec, n = kmodel.spec, kmodel.ndof
    q = Argument("q", (n,), "joint positions (rad for revolute, m for prismatic joints)")
    six = f"6x{n} matrix, rows vx vy vz wx wy wz, column k for joint k+1"
    base = "base frame b" + ("" if spec.base else " (here frame 0: the robot file has no base)")
    point = "origin of the end-effector frame e" + (
        "" if spec.tool else " (here frame n: the robot file has no tool)")
    out = [
        Routine("jacobian", "Geometric Jacobian bJe (eq. 19.57, 19.61): v = [p_dot; omega] = J q_dot.",
                (f"Reference point: {point}. Frame: {base}.",
                 f"Evaluated as {form}: the cheapest of the forms kinegen derives."),
                (q,), Argument("J", (6, n), six), _matrix_entries(jac.base[form])),
        Routine("jacobian_n", f"Geometric Jacobian 0J{n} of link frame {n} (eq. 19.57).",
                (f"Reference point: origin of frame {n}. Frame: link frame 0; no base or tool.",),
                (q,), Argument("J", (6, n), six), _matrix_entries(jac.link_n)),
        Routine("jacobian_renaud",
                f"Renaud's simple factor {jac.i}J_{{{n},{jac.h}}} (eq. 19.62, 19.65).",
                (f"Velocity of the point of link {n} at the origin of frame {jac.h}, "
                 f"expressed in link frame {jac.i}.",
                 "Same rank as the Jacobian, with the shortest entries; det equals det J (n = 6)."),
                (q,), Argument("J", (6, n), six), _matrix_entries(jac.renaud)),
    ]
    for k, matrix in sorted(jac.in_frames.items()):
        out.append(Routine(f"jacobian_frame{k}", f"Geometric Jacobian {k}Je in link frame {k} (eq. 19.60).",
                           (f"Reference point: {point}. Frame: link frame {k}.",),
                           (q,), Argument("J", (6, n), six), _matrix_entries(matrix)))
    outputs = [Argument("T", (4, 4), "bTe, as fk"), Argument("J", (6, n), "bJe, as jacobian")]
    entries = combined
    if det is not None:
        outputs.append(Argument("det", (), "det J, as jacobian_det"))
        entries += (det.expr,)
    out.append(Routine("kinematics", "FK, Jacobian" + (" and its determinant" if det else "") +
                       " in one call: each joint's sine and cosine computed once.",
                       ("The same values as fk, jacobian" + (" and jacobian_det" if det else "") +
                        ", sharing every common subexpression.",),
                       (q,), outputs[0], entries, more=tuple(outputs[1:])))
    if det is not None:
        formula = " * ".join([sympy.sstr(det.constant)] + [
            f"f[{k}]" + (f"^{f.multiplicity}" if f.multiplicity > 1 else "")
            for k, f in enumerate(det.factors)])
        out.append(Routine("jacobian_det", "Determinant of the geometric Jacobian (n = 6).",
                           ("det J = det iJ_{n,h}: the front factors of eq. 19.65 have unit "
                            "determinant, so it depends on neither frame nor reference point.",
                            f"det J = {formula}, with f from singularity_factors."),
                           (q,), Argument("det", (), "det J"), (det.expr,), returns="scalar"))
        docs = tuple(f"f[{k}]: {f.kind} singularity when {f.condition}" +
                     (f" (multiplicity {f.multiplicity})" if f.multiplicity > 1 else "")
                     for k, f in enumerate(det.factors))
        out.append(Routine("singularity_factors", "Factors of det J; J loses rank where one is 0.",
                           docs, (q,), Argument("f", (len(det.factors),),
                                                f"{len(det.factors)} factor values"),
                           tuple(f.expr for f in det.factors)))
    else:
        g = jacobian.gram(jac, kmodel)
        which = "J J^T (6x6)" if n > 6 else f"J^T J ({n}x{n}: J J^T is singular for n < 6)"
        out.append(Routine("manipulability", "Manipulability measure (eq. 19.82).",
                           (f"sqrt(det({which})), computed on Renaud's factor; 0 at singularities.",),
                           (q,), Argument("G", g.shape, "Gram matrix"), _matrix_entries(g),
                           returns="sqrt_det"))
    return out


def _with_cross_column(matrix, k: int) -> sympy.ImmutableMatrix:
    """The pose with rotation column k rebuilt from the other two (n = s x a,
    s = a x n, a = n x s): an orthonormal right-handed frame allows it, and
    nine operations can undercut computing the column itself."""
    u, v = matrix[:3, (k + 1) % 3], matrix[:3, (k + 2) % 3]
    cross = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    m = sympy.Matrix(matrix)
    for r in range(3):
        m[r, k] = cross[r]
    return sympy.ImmutableMatrix(m)


FK_FORMS = tuple(f"{product}{column}" for product in (
    "the chapter's nested product (tip to base)", "prefix products (base to tip)")
    for column in ("", ", with n = s x a", ", with s = a x n", ", with a = n x s"))


def _fk_forms(kin, jac) -> list[tuple]:
    """FK entry lists to choose from, in the order of FK_FORMS."""
    forms = []
    for matrix in (kin.fk, jac.forward[-1]):
        forms.append(_flat([matrix]))
        forms += [_flat([_with_cross_column(matrix, k)]) for k in range(3)]
    return forms


def _cheapest(kmodel, candidates, cache) -> tuple:
    """The candidate entry list that costs fewest operations after CSE (first on ties)."""
    costs = []
    for entries in candidates:
        probe = Routine("probe", "", (), (), Argument("out", (len(entries),), ""), entries)
        costs.append(optimize.optimize(probe, kmodel.trig, kmodel.spec.parameters, cache).ops.arithmetic)
    return candidates[costs.index(min(costs))]


def _cheapest_combination(kmodel, fk_forms, jac, form, det, cache) -> tuple:
    """Entries of FK + J (+ det) for `kinematics`: the nested FK forms with the
    cheapest J, or the prefix-frame FK forms with eq. 19.57 on the same frames
    (which then share every product), whichever costs least after CSE."""
    tail = (det.expr,) if det is not None else ()
    half = len(fk_forms) // 2
    nested = _matrix_entries(jac.base[form])
    direct = _matrix_entries(jac.base["direct eq. 19.57"])
    # The rotation column rebuilt by a cross product is the one that pays for the FK.
    best = fk_forms.index(_cheapest(kmodel, fk_forms, cache)) % half
    return _cheapest(kmodel, [fk_forms[best] + nested + tail, fk_forms[0] + nested + tail,
                              fk_forms[half + best] + direct + tail, fk_forms[half] + direct + tail],
                     cache)


def run(spec: RobotSpec, options: Options = Options()) -> Result:
    timings = {}
    start = time.perf_counter()
    kmodel = model.build(spec)
    timings["model"] = time.perf_counter() - start

    start = time.perf_counter()
    kin = kinematics.derive(kmodel)
    timings["derive"] = time.perf_counter() - start

    start = time.perf_counter()
    split = options.renaud or spec.renaud
    frames = options.jacobian_frames if options.jacobian_frames is not None else spec.jacobian_frames
    split = split or jacobian.default_split(spec.ndof)
    jac = jacobian.derive(kmodel, split, frames if frames is not None else (split[0],))
    det = jacobian.determinant(kmodel, jac) if spec.ndof == 6 else None
    timings["jacobian"] = time.perf_counter() - start

    start = time.perf_counter()
    form_ops, cache = {}, {}
    for label, matrix in jac.base.items():
        probe = Routine("jacobian", "", (), (), Argument("J", (6, spec.ndof), ""),
                        _matrix_entries(matrix))
        form_ops[label] = optimize.optimize(probe, kmodel.trig, spec.parameters, cache).ops
    # Ties go to the first form: Renaud's product with the chapter's split.
    form = min(form_ops, key=lambda label: form_ops[label].arithmetic)
    fk_forms = _fk_forms(kin, jac)
    combined = _cheapest_combination(kmodel, fk_forms, jac, form, det, cache)
    optimized, seen = [], {}
    # The chapter's nested FK unless the prefix product is cheaper.
    fk_entries = _cheapest(kmodel, fk_forms, cache)
    fk_form = FK_FORMS[fk_forms.index(fk_entries)]
    for routine in routines(kin, fk_entries, fk_form) + jacobian_routines(kmodel, jac, det, form, combined):
        key = (routine.entries, routine.inputs, tuple(a.shape for a in routine.outputs))
        if key in seen:   # e.g. fk and fk_0n of a robot without base and tool
            earlier = seen[key]
            optimized.append(dataclasses.replace(earlier, routine=routine,
                                                 delegate=earlier.routine.name))
            continue
        seen[key] = optimize.optimize(routine, kmodel.trig, spec.parameters, cache)
        optimized.append(seen[key])
    timings["optimize"] = time.perf_counter() - start

    start = time.perf_counter()
    context = EmitContext(robot=spec.name, ndof=spec.ndof, source_name=spec.source_name,
                          sha256=spec.sha256, params_mode=options.params,
                          parameters=spec.parameters, joint_docs=_joint_docs(spec))
    files = {}
    for backend in BACKENDS:
        files.update(backend(context).files(optimized))
    files[f"{spec.name}.json"] = _metadata(spec, options, optimized, jac, det, form, form_ops)
    timings["emit"] = time.perf_counter() - start
    return Result(files=files, timings=timings)


def _metadata(spec: RobotSpec, options: Options, optimized, jac, det, form, form_ops) -> str:
    data = {
        "robot": spec.name,
        "generator": f"kinegen {__version__}",
        "source": spec.source_name,
        "sha256": spec.sha256,
        "ndof": spec.ndof,
        "convention": spec.convention,
        "params": options.params,
        "functions": {opt.routine.name: opt.ops.as_dict() for opt in optimized},
        # bJe by every form derived; the cheapest is emitted as `jacobian`.
        "jacobian_forms": {label: ops.as_dict() for label, ops in form_ops.items()},
        "jacobian_form": form,
        "renaud": {"i": jac.i, "h": jac.h},
    }
    if det is not None:
        data["singularities"] = [
            {"factor": sympy.sstr(f.expr), "kind": f.kind, "multiplicity": f.multiplicity,
             "joints": list(f.joints)} for f in det.factors]
        data["determinant_constant"] = sympy.sstr(det.constant)
    return json.dumps(data, indent=2, sort_keys=True) + "\n"
