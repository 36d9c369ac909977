"""The one place that orders the stages: RobotSpec in, files (as text) out."""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import time
from dataclasses import dataclass, field

import sympy

from . import __version__, stack
from .routines import catalog, forms, optimize
from .derive import ik, jacobian, kinematics, model
from .derive.derived import Derived
from .algebra import exprtools, trig
from .emit.backend import EmitContext, shown_name
from .emit import casadi, report
from .formulas import writer
from .emit.c import CBackend
from .errors import SpecError
from .algebra.exprtools import collect, tree_size
from .emit.cpp import CppBackend
from .emit.python import PythonBackend
from .spec import RobotSpec

BACKENDS = (CBackend, CppBackend, PythonBackend)
PARAM_MODES = ("const", "struct")


@dataclass(frozen=True)
class Options:
    params: str = "const"     # const: numbers in the code; struct: a run-time argument
    renaud: tuple[int, int] | None = None        # overrides the robot file's jacobian.renaud
    jacobian_frames: tuple[int, ...] | None = None
    ik_free: int | None = None    # a 7R arm's given joint (1-based); None: the analysis picks
    urdf: tuple = ()              # a URDF source's import options, as (key, value) pairs
    stack: bool = False           # state each C function's stack, measured (generator/stack.py)


@dataclass
class Result:
    files: dict[str, str]
    timings: dict[str, float] = field(default_factory=dict)
    formulas: writer.Lines | None = None      # the formula file's content, before text


def check_options(robot: RobotSpec, options: Options, origin: str) -> None:
    """Options given from outside the robot file (`origin`) must fit it: frame indices
    that exist, a free joint of a 7-joint arm."""
    frames = list(options.renaud or ()) + list(options.jacobian_frames or ())
    if any(f > robot.ndof for f in frames):
        raise SpecError(f"frame index out of range 0..{robot.ndof} (from {origin})",
                        file=robot.source_name)
    if options.ik_free is not None and (robot.ndof != 7 or not 1 <= options.ik_free <= 7):
        raise SpecError(f"--ik-free {options.ik_free}: a free joint is for 7-joint arms, "
                        f"1..7 (this robot has {robot.ndof} joints; from {origin})",
                        file=robot.source_name)


# The formula file and the report print every entry written out as a tree, about
# 3 bytes a node, and time and memory of the later stages follow that size: 8 joints
# with generic twists (2.1 M nodes) give a 6.5 MB formula file in 14 s, 10 of them
# (17 M) 53 MB and a 47 MB report, 7 generic of 16 joints (262 M) 508 MB and 3 GB.
# Real arms: at most 920 nodes in bTe and 20,000 in all forms of the Jacobian.
FK_BUDGET = 200_000          # bTe, checked first: it is built in a fraction of a second
WRITTEN_BUDGET = 3_000_000   # bTe and every form of the Jacobian


def _runs(numbers: list[int]) -> str:
    """[1, 2, 3, 5] -> '1-3, 5'."""
    runs: list[list[int]] = []
    for k in numbers:
        if runs and k == runs[-1][-1] + 1:
            runs[-1].append(k)
        else:
            runs.append([k])
    return ", ".join(f"{r[0]}-{r[-1]}" if len(r) > 2 else ", ".join(map(str, r)) for r in runs)


def check_size(spec: RobotSpec, kin, jac=None) -> None:
    """Refuse, before the costly stages, a robot whose formulas would not fit: bTe
    alone (as soon as it is built), or, given `jac`, bTe with every Jacobian form."""
    generic = [j.index for j in spec.joints if trig.quarter_turns(j.alpha)[1] != 0]
    where = dict(file=spec.source_name, line=spec.joints[(generic or [1])[0] - 1].line,
                 field="joints")
    twists = f"twists that are not multiples of 90 deg (joints {_runs(generic) or 'none'})"
    if jac is None:
        written = tree_size(list(kin.fk))
        if written > FK_BUDGET:
            raise SpecError(f"too large to generate: bTe written out has {written:,} nodes "
                            f"(budget {FK_BUDGET:,}); each of its {twists} multiplies that by "
                            f"about 2.6: at most about 8 fit", **where)
        return
    matrices = [kin.fk, kin.fk_0n, jac.renaud, jac.at_e, jac.link_n, *jac.base.values(),
                *jac.in_frames.values()]
    written = tree_size([e for m in matrices for e in m])
    if written > WRITTEN_BUDGET:
        raise SpecError(f"too large to generate: its Jacobians written out have {written:,} "
                        f"nodes (budget {WRITTEN_BUDGET:,}), about 3 bytes each in the formula "
                        f"file and the report; {twists} and long chains make them grow", **where)


def run(spec: RobotSpec, options: Options = Options(), on_stage=None,
        formulas_only: bool = False) -> Result:
    """`on_stage(robot, stage)`, where given, is called as each stage begins.
    `formulas_only`: no files, only the formula file's content in `formulas` (what
    `kinegen diff` of a robot file compares)."""
    timings: dict[str, float] = {}

    @contextlib.contextmanager
    def stage(name):
        if on_stage is not None:
            on_stage(spec.name, name)
        start = time.perf_counter()
        yield
        timings[name] = time.perf_counter() - start

    derived = _derive(spec, options, stage)
    with stage("optimize"):
        optimized, jac_form, form_ops = _routines(derived)
    _check_representable(spec, optimized)
    with stage("emit"):
        context = EmitContext(robot=spec.name, ndof=spec.ndof, source_name=shown_name(spec.source_name),
                              sha256=spec.sha256, params_mode=options.params,
                              parameters=spec.parameters, joint_docs=catalog.joint_docs(spec),
                              derived=derived, jacobian_form=jac_form.label)
        formulas = writer.lines(context, optimized)
        files = {} if formulas_only else _files(context, options, optimized, formulas, form_ops)
    return Result(files=files, timings=timings, formulas=formulas if formulas_only else None)


def _derive(spec: RobotSpec, options: Options, stage) -> Derived:
    """The derive stages, each timed by `stage`, the size budgets checked as they go."""
    with stage("model"):
        kmodel = model.build(spec)
    with stage("derive"):
        kin = kinematics.derive(kmodel)
        check_size(spec, kin)
    with stage("jacobian"):
        split = options.renaud or spec.renaud or jacobian.default_split(spec.ndof)
        frames = options.jacobian_frames if options.jacobian_frames is not None else spec.jacobian_frames
        jac = jacobian.derive(kmodel, split, frames if frames is not None else (split[0],))
        check_size(spec, kin, jac)
        det = jacobian.determinant(kmodel, jac) if spec.ndof == 6 else None
    with stage("ik"):
        plan = ik.plan(kmodel, structural=options.params == "struct",
                       free=options.ik_free - 1 if options.ik_free is not None else None)
    return Derived(model=kmodel, kinematics=kin, jacobians=jac, det=det, ik=plan)


def _routines(derived: Derived):
    """The emitted routines in their cheapest forms, optimised; the bJe form chosen and
    every form's op counts."""
    kmodel, kin, jac, det = derived.model, derived.kinematics, derived.jacobians, derived.det
    cache = {}   # entries -> optimized: candidates costed once, reused when emitted
    jac_form, form_ops = forms.cheapest_jacobian(kmodel, jac, cache)
    fk_forms = forms.fk_forms(kin, jac)
    fk_form = forms.cheapest(kmodel, fk_forms, cache)
    combined = forms.cheapest_combination(kmodel, fk_forms, fk_form, jac, jac_form, det, cache)
    gram = forms.cheapest_gram(kmodel, jac, cache) if det is None else None
    optimized, seen = [], {}
    for routine in (catalog.routines(kin, fk_form) +
                    catalog.jacobian_routines(kmodel, jac, det, jac_form, combined, gram)):
        key = (routine.entries, routine.inputs,
               tuple((type(r), r.argument.shape) for r in routine.results))
        if key in seen:   # e.g. fk and fk_0n of a robot without base and tool
            earlier = seen[key]
            optimized.append(dataclasses.replace(earlier, routine=routine,
                                                 delegate=earlier.routine.name))
            continue
        seen[key] = optimize.optimize(routine, kmodel.trig, kmodel.spec.parameters, cache)
        optimized.append(seen[key])
    return optimized, jac_form, form_ops


def _files(context: EmitContext, options: Options, optimized, formulas, form_ops) -> dict[str, str]:
    """Every file of the robot's directory."""
    derived, name = context.derived, context.robot
    files = {}
    for backend in BACKENDS:
        files.update(backend(context).files(optimized))
    if options.stack:
        header = f"{name}.h"
        files[header] = stack.annotate(files[header], name, stack.measure(name, files[header], files[f"{name}.c"]),
                                       stack.compiler_version())
    files[f"{name}.casadi"] = casadi.serialized(derived.spec)
    files[f"{name}.formulas"] = writer.serialized(formulas)
    files[f"{name}.md"] = report.text(context, optimized)
    files[f"{name}.json"] = _metadata(context, options, optimized, form_ops,
                                      sorted(files) + [f"{name}.json"])
    return files


def _check_representable(spec: RobotSpec, optimized) -> None:
    """Every number the emitted code would hold must be a finite double: lengths of
    1e300 make det J's constant 1e600, which no literal can write."""
    values = spec.values
    for opt in optimized:
        exprs = [a.value.xreplace(values) for a in opt.constants]
        exprs += [a.value for a in opt.trig + opt.temporaries] + list(opt.outputs)
        for expr in exprs:
            numbers = [expr] if expr.is_number else collect([expr], lambda e: e.is_Number)
            for number in numbers:
                value = exprtools.number(number)
                if not math.isfinite(value):
                    raise SpecError(
                        f"{opt.routine.name} needs the constant {sympy.N(number, 4)}, beyond the "
                        f"range of double (write the lengths in another unit)",
                        file=spec.source_name, field="joints")


IK_METHODS = {ik.SPHERICAL: "decoupled, spherical wrist",
              ik.PARALLEL: "axes 2, 3, 4 parallel, axes 5 and 6 meeting: theta1, theta5, "
                           "theta6, phi = theta2 + theta3 + theta4 (up to signs), planar 2R",
              ik.PLANAR: "every axis parallel",
              ik.FREE: "one joint given (q_free), the six others as a chain with two meeting "
                       "axes at one end and three at the other"}


def _method(plan: ik.Plan) -> str:
    """How the closed form solves: the class's method, the steps of this robot."""
    if plan.free is not None:
        j = [i + 1 for i in plan.free.order]
        return (f"{IK_METHODS[plan.kind]}: joint {plan.free.joint + 1} given"
                + (", T^-1 solved (the chain reversed)" if plan.free.reversed else "")
                + f"; joint {j[2]} from the distance of the meeting points, joints {j[1]}, "
                  f"{j[0]} from its direction, joints {j[4]}, {j[3]}, {j[5]} from the orientation")
    if plan.planar is None:
        return IK_METHODS[plan.kind]
    return (f"{IK_METHODS[plan.kind]}: "
            + ("the prismatic joint from the height, " if plan.planar.prismatic is not None else "")
            + "a planar 2R by the law of cosines"
            + (", the third revolute joint from the yaw" if len(plan.planar.revolute) == 3 else ""))


def _no_ik(plan: ik.Plan) -> str:
    """Why no closed-form IK is emitted."""
    if plan.reason is not None:
        return plan.reason
    return (f"with --params struct: the class ({plan.kind}) holds for the robot file's "
            "values only (a twist or a length that must be 0 is a parameter), so a "
            "calibration can break it; ik_numeric is the IK, seeded by ik_nominal, the "
            "closed form of the robot file's values")


def _metadata(context: EmitContext, options: Options, optimized, form_ops, names) -> str:
    derived = context.derived
    spec, jac, det = derived.spec, derived.jacobians, derived.det
    data = {
        # What this run writes in the robot's directory: a later run may replace them.
        "files": sorted(names),
        "robot": spec.name,
        "generator": f"kinegen {__version__}",
        "source": spec.source_name,
        "sha256": spec.sha256,
        "ndof": spec.ndof,
        "convention": spec.convention,
        "params": options.params,
        # The command line's choices, so that `kinegen diff` regenerates a robot file
        # the same way (the robot file's own settings it reads itself).
        "overrides": {"renaud": list(options.renaud) if options.renaud else None,
                      "jacobian_frames": (list(options.jacobian_frames)
                                          if options.jacobian_frames is not None else None),
                      "ik_free": options.ik_free,
                      **({"stack": True} if options.stack else {}),
                      **({"urdf": dict(options.urdf)} if spec.source_name.endswith(".urdf")
                         else {})},
        "functions": {opt.routine.name: opt.ops.as_dict() for opt in optimized},
        # bJe by every form derived; the cheapest is emitted as `jacobian`.
        "jacobian_forms": {label: ops.as_dict() for label, ops in form_ops.items()},
        "jacobian_form": context.jacobian_form,
        "renaud": {"i": jac.i, "h": jac.h},
        "ik": {"closed_form": True, "class": derived.ik.kind,
               "method": _method(derived.ik),
               # the pose components the arm sets (the others must match)
               **({"task": derived.ik.planar.task} if derived.ik.planar else {}),
               # the joint given to ik (1-based): q_free, ik(T, q_free)
               **({"free_joint": derived.ik.free.joint + 1} if derived.ik.free else {})}
              if context.has_ik else
              {"closed_form": False, "reason": _no_ik(derived.ik)},
    }
    if det is not None and det.numeric:
        data["determinant"] = "numeric"
        data["jacobian_note"] = (f"det J is evaluated numerically (LU of Renaud's factor): its "
                                 f"symbolic expansion would take up to {det.bound} products, "
                                 f"past kinegen's budget of {jacobian.DET_BUDGET}; no "
                                 f"singularity factors")
        data["singularities"] = []
    elif det is not None:
        data["determinant"] = "symbolic"
        data["singularities"] = [
            {"factor": sympy.sstr(f.expr), "kind": f.kind, "multiplicity": f.multiplicity,
             "joints": list(f.joints)} for f in det.factors]
        data["determinant_constant"] = sympy.sstr(det.constant)
        if det.constant == 0:
            data["jacobian_note"] = ("det J = 0 at every configuration: the Jacobian is "
                                     "rank-deficient everywhere (coincident or parallel axes?), "
                                     "so there are no singularity factors")
    return json.dumps(data, indent=2, sort_keys=True) + "\n"
