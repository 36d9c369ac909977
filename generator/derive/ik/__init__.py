"""Closed-form inverse kinematics by decoupling (section 19.4): the analysis.

For a 6-joint arm whose last three axes meet in a point (a spherical wrist,
eq. 19.37), the wrist centre depends on q1..q3 only. Its equations are solved
by equation types rather than by formulas for one robot, one module per step:

  `arm`    the wrist centre: theta1 from X s1 + Y c1 = Z, joint 3 from A^2 + B^2
           (eq. 19.41-19.42, or a quadratic in d3), theta2 from a 2x2 linear system;
  `wrist`  M = 0R3^T 0R6 = 3R6(q4, q5, q6): q5 from the entry +-c5 and its column,
           q4, then q6 from Rz(q6) = Rx(alpha6)^T 3R5^T M (eq. 19.44-19.52).

Joint offsets change no axis: the analysis runs on the same robot with every
offset removed (`without_offsets`), so it solves for theta_i (d_i for a
prismatic joint), and the emitted code subtracts each joint's whole offset. On
the robot itself a quarter-turn offset would turn the wrist's c5 into s5 and
hide the structure. A 6-joint robot that is not a spherical-wrist arm is tried as
the other class (`parallel`: axes 2, 3, 4 parallel, the UR family), a shorter one as
an arm with every axis parallel (`planar`: planar 2R and 3R, SCARA), a 7R arm as
six joints with one given (`free`: the iiwa, the Panda). Anything else
gets a plan with both reasons, and no IK is emitted. Every result is frozen.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import sympy

from ..jacobian import Frames
from ..model import KinematicModel, build
from .arm import Arm, solve_arm
from .free import CLASS as FREE, Free, solve_free
from .parallel import CLASS as PARALLEL, Parallel, solve_parallel
from .planar import CLASS as PLANAR, Planar, solve_planar
from .wrist import Wrist, solve_wrist

SPHERICAL = "spherical wrist"


@dataclass(frozen=True)
class Plan:
    reason: str | None = None            # why there is no closed form, or None
    kind: str | None = None              # SPHERICAL, PARALLEL or PLANAR where there is one
    model: KinematicModel | None = None  # the robot without offsets, analysed
    standard: bool = False               # standard DH (else modified)
    arm: Arm | None = None
    wrist: Wrist | None = None
    parallel: Parallel | None = None
    planar: Planar | None = None
    free: Free | None = None
    structural: bool = False             # the class holds for every parameter value (checked
                                         # for --params struct: a calibrated robot)


def without_offsets(kmodel: KinematicModel) -> KinematicModel:
    """The same robot with every joint offset 0: its joint variables are theta_i, d_i."""
    spec = kmodel.spec
    zero = sympy.Integer(0)
    joints = tuple(dataclasses.replace(j, offset=zero) for j in spec.joints)
    return build(dataclasses.replace(spec, joints=joints))


def wrist_is_spherical(spec) -> bool:
    """Six joints, the last three revolute with axes meeting in one point (eq. 19.37)."""
    if spec.ndof != 6:
        return False
    j, values = spec.joints, spec.values

    def zero(e):
        return sympy.simplify(e.xreplace(values)) == 0

    if spec.convention == "modified":     # frames 4, 5, 6 share their origin
        spherical = zero(j[4].a) and zero(j[4].d) and zero(j[5].a) and zero(j[5].d)
    else:                                 # z3, z4, z5 meet at the origin of frame 4
        spherical = zero(j[3].a) and zero(j[4].a) and zero(j[4].d)
    return spherical and all(x.revolute for x in j[3:])


def _spherical_wrist(kmodel: KinematicModel) -> str | None:
    """Why the robot is not a 6R... arm with a spherical wrist, or None if it is."""
    spec = kmodel.spec
    if spec.ndof != 6:
        return (f"{spec.ndof} joints: closed-form IK is for 6-joint arms and for 2-4-joint arms "
                f"with every axis parallel (the others need numerical IK)")
    if not wrist_is_spherical(spec):
        return "no spherical wrist: axes 4, 5, 6 do not meet in one point (eq. 19.37)"
    if not (spec.joints[0].revolute and spec.joints[1].revolute):
        return "joints 1 and 2 must be revolute for the decoupled solver"
    return None


def _spherical(kmodel: KinematicModel, standard: bool) -> Plan:
    reason = _spherical_wrist(kmodel)
    if reason is not None:
        return Plan(reason=reason, model=kmodel, standard=standard)
    frames = Frames(kmodel)
    arm = solve_arm(kmodel, frames)
    if isinstance(arm, str):
        return Plan(reason=arm, model=kmodel, standard=standard)
    wrist = solve_wrist(kmodel, frames)
    if isinstance(wrist, str):
        return Plan(reason=wrist, model=kmodel, standard=standard)
    return Plan(kind=SPHERICAL, model=kmodel, standard=standard, arm=arm, wrist=wrist)


def plan(robot: KinematicModel, structural: bool = False, free: int | None = None) -> Plan:
    """The closed-form analysis of `robot`, done on `without_offsets(robot)`; with
    `structural`, also whether its class survives any change of the parameters;
    `free`: the given joint of a 7R arm (0-based; None: the analysis picks)."""
    if not structural:        # the parameters are constants: a parameter 0 is a 0
        return _plan(_zeroed(robot), free)
    found = _plan(robot, free)
    if found.reason is None:
        moved = _plan(_moved(robot), found.free.joint if found.free else free)
        if moved.kind == found.kind:
            return dataclasses.replace(found, structural=True)
    # a calibration can break the class: the robot file's own values decide (ik_nominal)
    return found if found.reason is None else _plan(_zeroed(robot), free)


def _zeroed(robot: KinematicModel) -> KinematicModel:
    """The robot with every parameter whose value is 0 written as 0 in the joint table,
    base and tool: the analysis keeps the other parameters symbolic, and would read
    a5 = 0 given as a parameter as a length that can be anything."""
    spec = robot.spec
    zero = {p.symbol: sympy.Integer(0) for p in spec.parameters if p.value == 0}
    if not zero:
        return robot

    def put(item):
        if item is None:
            return None
        def zeroed(v):
            if isinstance(v, sympy.Basic):
                return v.xreplace(zero)
            if dataclasses.is_dataclass(v):
                return put(v)
            return tuple(zeroed(x) for x in v) if isinstance(v, tuple) else v

        return dataclasses.replace(item, **{f.name: zeroed(getattr(item, f.name))
                                            for f in dataclasses.fields(item)})

    return build(dataclasses.replace(spec, joints=tuple(put(j) for j in spec.joints),
                                     base=put(spec.base), tool=put(spec.tool)))


def _moved(robot: KinematicModel) -> KinematicModel:
    """The robot with every parameter moved off its value to a generic one (exact and
    irrational, so a zero stays zero only where it is written as 0): a calibration."""
    spec = robot.spec
    parameters = []
    for p in spec.parameters:
        value = p.value * (1 + sympy.sqrt(2) / 97) + sympy.sqrt(3) / 89
        parameters.append(dataclasses.replace(p, value=value, number=float(sympy.N(value, 30))))
    return build(dataclasses.replace(spec, parameters=tuple(parameters)))


def _plan(robot: KinematicModel, free: int | None = None) -> Plan:
    kmodel = without_offsets(robot)
    standard = kmodel.spec.convention == "standard"
    if kmodel.spec.ndof == 7:
        solved = solve_free(kmodel, free)
        if isinstance(solved, str):
            return Plan(reason=f"not {FREE}: {solved}", model=kmodel, standard=standard)
        return Plan(kind=FREE, model=kmodel, standard=standard, free=solved)
    found = _spherical(kmodel, standard)
    if found.reason is None:
        return found
    if kmodel.spec.ndof != 6:
        if not 2 <= kmodel.spec.ndof <= 4:
            return found
        planar = solve_planar(kmodel)
        if isinstance(planar, str):
            return Plan(reason=f"{found.reason}; not {PLANAR}: {planar}", model=kmodel,
                        standard=standard)
        return Plan(kind=PLANAR, model=kmodel, standard=standard, planar=planar)
    parallel = solve_parallel(kmodel)
    if isinstance(parallel, str):
        return Plan(reason=f"{found.reason}; not {PARALLEL}: {parallel}", model=kmodel,
                    standard=standard)
    return Plan(kind=PARALLEL, model=kmodel, standard=standard, parallel=parallel)
