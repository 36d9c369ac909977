"""The one place that orders the stages: RobotSpec in, files (as text) out."""

from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass, field

import sympy

from . import __version__, kinematics, model, optimize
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


def routines(kin: kinematics.Kinematics) -> list[Routine]:
    spec = kin.model.spec
    n = kin.model.ndof
    q = Argument("q", (n,), "joint positions (rad for revolute, m for prismatic joints)")
    base = "b (the robot file's base:)" if spec.base else "b = frame 0 (no base: given)"
    tool = "e (the robot file's tool:)" if spec.tool else "e = frame n (no tool: given)"
    pose = "4x4 homogeneous transform [R p; 0 0 0 1]"
    return [
        Routine("fk", "Direct kinematics bTe = bT0 0Tn(q) nTe (eq. 19.29).",
                (f"Pose of end-effector frame {tool}", f"in base frame {base}."),
                (q,), Argument("T", (4, 4), pose), _flat([kin.fk])),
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


def run(spec: RobotSpec, options: Options = Options()) -> Result:
    timings = {}
    start = time.perf_counter()
    kmodel = model.build(spec)
    timings["model"] = time.perf_counter() - start

    start = time.perf_counter()
    kin = kinematics.derive(kmodel)
    timings["derive"] = time.perf_counter() - start

    start = time.perf_counter()
    optimized, seen = [], {}
    for routine in routines(kin):
        key = (routine.entries, routine.inputs, routine.output.shape)
        if key in seen:   # e.g. fk and fk_0n of a robot without base and tool
            earlier = seen[key]
            optimized.append(dataclasses.replace(earlier, routine=routine,
                                                 delegate=earlier.routine.name))
            continue
        seen[key] = optimize.optimize(routine, kmodel.trig, spec.parameters)
        optimized.append(seen[key])
    timings["optimize"] = time.perf_counter() - start

    start = time.perf_counter()
    context = EmitContext(robot=spec.name, ndof=spec.ndof, source_name=spec.source_name,
                          sha256=spec.sha256, params_mode=options.params,
                          parameters=spec.parameters, joint_docs=_joint_docs(spec))
    files = {}
    for backend in BACKENDS:
        files.update(backend(context).files(optimized))
    files[f"{spec.name}.json"] = _metadata(spec, options, optimized)
    timings["emit"] = time.perf_counter() - start
    return Result(files=files, timings=timings)


def _metadata(spec: RobotSpec, options: Options, optimized) -> str:
    data = {
        "robot": spec.name,
        "generator": f"kinegen {__version__}",
        "source": spec.source_name,
        "sha256": spec.sha256,
        "ndof": spec.ndof,
        "convention": spec.convention,
        "params": options.params,
        "functions": {opt.routine.name: opt.ops.as_dict() for opt in optimized},
    }
    return json.dumps(data, indent=2, sort_keys=True) + "\n"
