"""Hypothesis strategies that draw valid robot files, as YAML text.

`robot_files` covers the space a user can write: 1-16 joints (mostly short),
either convention, revolute and prismatic joints, values that are numbers,
named parameters or expressions, exact twists (quarter turns, pi/3, pi/4,
whole degrees) and generic ones (on short chains), offsets on any joint,
limits inside and beyond +-pi, base and tool as xyz/rpy or a DH row, rad and
deg. `spherical_wrist_arms` draws 6R arms the closed-form IK must solve.
"""

from __future__ import annotations

import math
import re
import os

from hypothesis import HealthCheck, Phase, note, seed, settings
from hypothesis import strategies as st

# Examples per run: a fixed budget in CI (derandomised), more on demand with
# KINEGEN_PROPERTY_EXAMPLES=2000. A failing robot file is printed as it was drawn;
# KINEGEN_PROPERTY_SHRINK=1 lets Hypothesis shrink it first (that can take minutes).
EXAMPLES = int(os.environ.get("KINEGEN_PROPERTY_EXAMPLES", "0")) or None
SHRINK = os.environ.get("KINEGEN_PROPERTY_SHRINK") == "1"
SEED = os.environ.get("KINEGEN_PROPERTY_SEED")     # another set of examples than CI's


def budget(default: int):
    """Settings for a property test: `default` examples unless the environment asks."""
    phases = [Phase.explicit, Phase.generate] + ([Phase.shrink] if SHRINK else [])
    chosen = settings(max_examples=EXAMPLES or default, deadline=None,
                      derandomize=SEED is None, database=None, print_blob=True, phases=phases,
                      suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                             HealthCheck.function_scoped_fixture])

    def apply(test):
        test = chosen(test)
        return seed(int(SEED))(test) if SEED is not None else test
    return apply


# Joint counts, weighted towards short chains (generation time grows fast with n).
JOINT_COUNTS = [1, 2, 2, 3, 3, 3, 4, 4, 5, 6, 6, 6, 7, 8, 10, 12, 16]
EXACT_RAD = ["0", "0", "pi/2", "-pi/2", "pi", "pi/3", "-pi/3", "pi/4", "-3*pi/4", "2*pi/3"]
EXACT_DEG = ["0", "0", "90", "-90", "180", "60", "-60", "45", "-135", "30"]
NAMES = ["base_yaw", "shoulder", "elbow", "forearm", "wrist_a", "wrist_b", "wrist_c", "flange",
         "slide", "lift", "reach", "tilt", "pan", "roll", "pitch", "yaw"]


def _number(low: float, high: float, digits: int = 3):
    return st.floats(low, high, allow_nan=False).map(lambda x: f"{round(x, digits):g}")


@st.composite
def _angle(draw, unit: str, generic: bool, quarters_only: bool = False):
    """A constant angle as text: an exact multiple, or a generic value when allowed."""
    exact = EXACT_DEG if unit == "deg" else EXACT_RAD
    options = [st.sampled_from(exact[:5] if quarters_only else exact)]
    if generic:
        options.append(_number(-170, 170, 2) if unit == "deg" else _number(-3.1, 3.1, 3))
    return draw(st.one_of(*options))


@st.composite
def _angle_of(draw, unit: str, generic: bool, quarters: bool, params: list[str]):
    """An angle, sometimes an expression over a parameter (every parameter lies in
    (0, 1), so asin and acos are defined): the functions the grammar allows. The
    comma of atan2 must be quoted inside a YAML flow mapping."""
    if params and generic and draw(st.sampled_from([False, False, True])):
        name = draw(st.sampled_from(params))
        return draw(st.sampled_from([f"atan({name})", f"asin({name}/2)", f"acos({name}) - pi/4",
                                     f"'atan2({name}, 0.3)'", f"pi/2 + atan({name})"]))
    return draw(_angle(unit, generic, quarters))


@st.composite
def _length(draw, params: list[str], zero_weight: int = 2):
    kinds = ["zero"] * zero_weight + ["number", "number"] + (["param", "expr"] if params else [])
    kind = draw(st.sampled_from(kinds))
    if kind == "zero":
        return "0"
    if kind == "number":
        return draw(_number(-0.9, 0.9).filter(lambda t: float(t) != 0))
    name = draw(st.sampled_from(params))
    if kind == "param":
        return draw(st.sampled_from([name, f"-{name}"]))
    return draw(st.sampled_from([f"{name} + 0.05", f"2*{name}", f"{name}/2",
                                 f"sqrt(2)*{name}/2", f"0.1 - {name}"]))


@st.composite
def _limits(draw, revolute: bool, unit: str):
    if revolute:
        scale = 180 / math.pi if unit == "deg" else 1.0
        low = draw(st.sampled_from([math.pi / 2, math.pi, 1.25 * math.pi, 2 * math.pi, 2.2 * math.pi]))
        high = draw(st.sampled_from([math.pi / 3, math.pi, 1.25 * math.pi, 2 * math.pi]))
        return f"[{-low * scale:.6g}, {high * scale:.6g}]"
    low = draw(st.sampled_from([-0.5, 0.0, 0.1]))
    return f"[{low:g}, {low + draw(st.sampled_from([0.3, 0.8])):g}]"


@st.composite
def _fixed(draw, unit: str, params: list[str]):
    """base: or tool: as xyz/rpy, a DH row, a list of both, or none."""
    kind = draw(st.sampled_from(["none", "none", "pose", "dh", "list"]))
    if kind == "none":
        return None
    if kind == "list":      # [pose, DH row] or [DH row, pose]: what kinegen convert writes
        first, second = draw(st.permutations(["pose", "dh"]))
        return f"[{draw(_single(unit, params, first))}, {draw(_single(unit, params, second))}]"
    return draw(_single(unit, params, kind))


@st.composite
def _single(draw, unit: str, params: list[str], kind: str):
    if kind == "pose":
        xyz = [draw(_length(params)) for _ in range(3)]
        rpy = [draw(_angle(unit, True)) for _ in range(3)]
        return f"{{xyz: [{', '.join(xyz)}], rpy: [{', '.join(rpy)}]}}"
    return (f"{{alpha: {draw(_angle(unit, False))}, a: {draw(_length(params))}, "
            f"theta: {draw(_angle(unit, False))}, d: {draw(_length(params))}}}")


@st.composite
def robot_files(draw, max_joints: int = 16):
    """(YAML text, joint count) of a valid robot file."""
    n = draw(st.sampled_from([k for k in JOINT_COUNTS if k <= max_joints]))
    convention = draw(st.sampled_from(["modified", "standard"]))
    unit = draw(st.sampled_from(["rad", "deg"]))
    # For the suite's time: generic twists on chains of up to 3 joints and pi/3, pi/4
    # twists on up to 6 (an 8-joint chain of generic twists takes 14 s, 10 joints of
    # quarter turns 5 s). Generic 6R arms are drawn by calibrated_arms; longer generic
    # chains are refused by the size budgets (tests/test_regressions.py).
    generic, quarters = n <= 3, n > 6
    params = draw(st.lists(st.sampled_from(["l1", "l2", "d3", "h"]), max_size=3, unique=True))
    lines = ["name: drawn", f"convention: {convention}", f"angle_unit: {unit}"]
    if params:
        lines.append("parameters:")
        for k, name in enumerate(params):
            value = draw(_number(0.05, 0.8)) if k == 0 else draw(st.sampled_from(
                [draw(_number(0.05, 0.8)), f"{params[0]}/2", f"{params[0]} + 0.1"]))
            lines.append(f"  {name}: {value}")
    named = draw(st.booleans())
    lines.append("joints:")
    for k in range(n):
        revolute = draw(st.sampled_from([True, True, True, False]))
        fields = [f"type: {'revolute' if revolute else 'prismatic'}"]
        if named:
            fields.append(f"name: {NAMES[k]}")
        fields.append(f"alpha: {draw(_angle(unit, generic, quarters))}")
        fields.append(f"a: {draw(_length(params))}")
        if revolute:
            fields.append(f"d: {draw(_length(params))}")
        elif draw(st.booleans()):
            fields.append(f"theta: {draw(_angle_of(unit, generic, quarters, params))}")
        if draw(st.sampled_from([False, False, True])):
            offset = draw(_angle_of(unit, True, False, params)) if revolute else \
                draw(_length(params))
            fields.append(f"offset: {offset}")
        if draw(st.booleans()) or not revolute:
            fields.append(f"limits: {draw(_limits(revolute, unit))}")
        if draw(st.sampled_from([False, False, True])):     # speed limits that the checks' twists exceed
            speed = draw(st.sampled_from([0.3, 2.0, 10.0]))
            fields.append(f"velocity: {speed * (180 / math.pi if revolute and unit == 'deg' else 1.0):.6g}")
        lines.append(f"  - {{{', '.join(fields)}}}")
    for key in ("base", "tool"):
        value = draw(_fixed(unit, params))
        if value is not None:
            lines.append(f"{key}: {value}")
    return "\n".join(lines) + "\n", n


def _positive(low=0.05, high=0.9):
    return _number(low, high).filter(lambda t: float(t) > 0)


@st.composite
def spherical_wrist_arms(draw):
    """A 6R arm whose last three axes meet (eq. 19.37), joints 2 and 3 parallel:
    random lengths, shoulder and elbow offsets, offsets on any joint, both
    conventions and units, limits past +-pi, sometimes base and tool."""
    convention = draw(st.sampled_from(["modified", "standard"]))
    unit = draw(st.sampled_from(["rad", "deg"]))
    q = "90" if unit == "deg" else "pi/2"
    sign = lambda: draw(st.sampled_from(["", "-"]))   # noqa: E731
    maybe = lambda: draw(st.sampled_from(["0", "0", draw(_positive(0.02, 0.3))]))  # noqa: E731
    if convention == "modified":
        alpha = [draw(st.sampled_from(["0", "0", f"{sign()}{q}"])), f"{sign()}{q}", "0",
                 f"{sign()}{q}", f"{sign()}{q}", f"{sign()}{q}"]
        a = [maybe(), maybe(), draw(_positive(0.2, 0.9)), maybe(), "0", "0"]
        d = [draw(_positive(0.0, 0.6)) if draw(st.booleans()) else "0", maybe(), maybe(),
             draw(_positive(0.2, 0.9)), "0", "0"]
    else:
        alpha = [f"{sign()}{q}", "0", f"{sign()}{q}", f"{sign()}{q}", f"{sign()}{q}",
                 draw(st.sampled_from(["0", "0", f"{sign()}{q}"]))]
        a = [maybe(), draw(_positive(0.2, 0.9)), maybe(), "0", "0", maybe()]
        d = [draw(_positive(0.0, 0.6)) if draw(st.booleans()) else "0", maybe(), maybe(),
             draw(_positive(0.2, 0.9)), "0", maybe()]
    return _revolute_file(draw, convention, unit, list(zip(alpha, a, d)))


def _revolute_file(draw, convention: str, unit: str, rows) -> str:
    """A robot file of revolute joints with these (alpha, a, d) rows: offsets on some
    joints, limits (past +-pi) on some, sometimes a base and a tool."""
    lines = ["name: arm", f"convention: {convention}", f"angle_unit: {unit}", "joints:"]
    for alpha_k, a_k, d_k in rows:
        fields = [f"type: revolute, alpha: {alpha_k}, a: {a_k}, d: {d_k}"]
        if draw(st.sampled_from([False, False, True])):
            fields.append(f"offset: {draw(_angle(unit, True))}")
        if draw(st.sampled_from([False, True])):
            fields.append(f"limits: {draw(_limits(True, unit))}")
        lines.append(f"  - {{{', '.join(fields)}}}")
    for key in ("base", "tool"):
        value = draw(_fixed(unit, []))
        if value is not None:
            lines.append(f"{key}: {value}")
    return "\n".join(lines) + "\n"


@st.composite
def parallel_axes_arms(draw):
    """A 6R arm with axes 2, 3, 4 parallel (each twist between them 0 or pi) and axes 5,
    6 meeting, d5 != 0 (no spherical wrist): twists of a quarter turn or pi/3 elsewhere,
    random lengths and signs, offsets on any joint, both conventions and units, limits
    past +-pi, sometimes base and tool."""
    convention = draw(st.sampled_from(["modified", "standard"]))
    unit = draw(st.sampled_from(["rad", "deg"]))
    turn = lambda: draw(st.sampled_from(["90", "-90", "60", "-120"] if unit == "deg" else   # noqa: E731
                                        ["pi/2", "-pi/2", "pi/3", "-2*pi/3"]))
    flat = lambda: draw(st.sampled_from(["0", "0", "180" if unit == "deg" else "pi"]))   # noqa: E731
    maybe = lambda: draw(st.sampled_from(["0", "0", draw(_positive(0.02, 0.2))]))  # noqa: E731
    sign = lambda: draw(st.sampled_from(["", "-"]))   # noqa: E731
    # screw form (alpha_i, a_i, d_i), i = 1..5, then the last row's own part
    alpha = [turn(), flat(), flat(), turn(), turn()]
    a = [maybe(), sign() + draw(_positive(0.2, 0.6)), sign() + draw(_positive(0.15, 0.5)), maybe(), "0"]
    d = [draw(_positive(0.05, 0.4)), maybe(), maybe(), draw(_positive(0.05, 0.2)),
         draw(_positive(0.05, 0.15)), draw(_positive(0.0, 0.15))]
    if convention == "modified":
        rows = [(draw(st.sampled_from(["0", turn()])), maybe(), d[0])]
        rows += [(alpha[i], a[i], d[i + 1]) for i in range(5)]
    else:
        rows = [(alpha[i], a[i], d[i]) for i in range(5)]
        rows.append((draw(st.sampled_from(["0", turn()])), maybe(), d[5]))
    return _revolute_file(draw, convention, unit, rows)


@st.composite
def free_joint_arms(draw):
    """A 7R arm of the one-free-joint class: axes 1, 2, 3 meeting in a shoulder point,
    an elbow (joint 4) with random offsets and twists, then either axes 5, 6, 7 meeting
    (the iiwa's S-R-S, solved forward) or axes 5 and 6 meeting and axis 7 off them (the
    Panda's, solved reversed with joint 7 given). Written in screw form C_i = Tz(d_i)
    Tx(a_i) Rx(alpha_i) and set down in either convention and unit; twists a quarter
    turn or pi/3 or -2 pi/3, offsets on any joint, limits past +-pi, base and tool."""
    convention = draw(st.sampled_from(["modified", "standard"]))
    unit = draw(st.sampled_from(["rad", "deg"]))
    panda = draw(st.booleans())
    turn = lambda: draw(st.sampled_from(["90", "-90", "60", "-120"] if unit == "deg" else   # noqa: E731
                                        ["pi/2", "-pi/2", "pi/3", "-2*pi/3"]))
    maybe = lambda: draw(st.sampled_from(["0", "0", draw(_positive(0.02, 0.12))]))  # noqa: E731
    sign = lambda: draw(st.sampled_from(["", "-"]))   # noqa: E731
    # screw form (alpha_i, a_i, d_i), i = 1..6; d_i is joint i's d, d7 the last row's
    alpha = [turn() for _ in range(6)]
    a = ["0", "0", sign() + maybe(), sign() + maybe(), "0",
         sign() + draw(_positive(0.04, 0.12)) if panda else "0"]
    d = [draw(_positive(0.1, 0.4)), "0", draw(_positive(0.2, 0.5)), sign() + maybe(),
         draw(_positive(0.2, 0.5)), maybe() if panda else "0", draw(_positive(0.0, 0.15))]
    if convention == "modified":
        rows = [(draw(st.sampled_from(["0", turn()])), maybe(), d[0])]
        rows += [(alpha[i], a[i], d[i + 1]) for i in range(6)]
    else:
        rows = [(alpha[i], a[i], d[i]) for i in range(6)]
        rows.append((draw(st.sampled_from(["0", turn()])), maybe(), d[6]))
    return _revolute_file(draw, convention, unit, rows)


@st.composite
def calibrated_arms(draw):
    """A 6R as calibration leaves it: every twist a nominal quarter turn (or 0) plus a
    small error, or a generic value; every a and d non-zero. Its det J is past the
    symbolic budget, so it takes the numeric route."""
    convention = draw(st.sampled_from(["modified", "standard"]))
    unit = draw(st.sampled_from(["rad", "deg"]))
    lines = ["name: calibrated", f"convention: {convention}", f"angle_unit: {unit}", "joints:"]
    for k in range(6):
        nominal = draw(st.sampled_from([0.0, 90.0, -90.0, None]))
        error = draw(st.sampled_from([-1, 1])) * float(draw(_number(0.05, 2.0, 2)))
        twist = draw(_number(-170, 170, 2).filter(lambda t: float(t) % 90)) \
            if nominal is None else f"{nominal + error:g}"
        if unit == "rad":
            twist = f"{float(twist) * 3.141592653589793 / 180:.4f}"
        fields = [f"type: revolute, alpha: {twist}, a: {draw(_positive(0.01, 0.5))}, "
                  f"d: {draw(_positive(0.01, 0.5))}"]
        if draw(st.sampled_from([False, False, True])):
            fields.append(f"offset: {draw(_angle(unit, True))}")
        lines.append(f"  - {{{', '.join(fields)}}}")
    return "\n".join(lines) + "\n"


@st.composite
def planar_arms(draw, parametric: bool = False):
    """An arm with every axis parallel: 2 or 3 revolute joints and at most one prismatic
    one (along the axes) in any order (planar 2R and 3R, SCARA, a lift first or last);
    the twists between axes 0 or pi (flipped axes), a tilt before the first axis
    (modified) or after the last (standard), random lengths and signs, a prismatic
    joint's constant theta, offsets on any joint, both conventions and units, limits
    past +-pi, sometimes base and tool. The link after each revolute joint is drawn
    from [0.2, 0.6] and a tool's x from [0.05, 0.15], so no two of them cancel.
    parametric: every non-zero link length is a parameter (l1, l2, ...), for
    --params struct."""
    convention = draw(st.sampled_from(["modified", "standard"]))
    unit = draw(st.sampled_from(["rad", "deg"]))
    revolute = draw(st.sampled_from([2, 3]))
    types = ["revolute"] * revolute
    if draw(st.booleans()):
        types.insert(draw(st.integers(0, revolute)), "prismatic")
    n = len(types)
    flat = lambda: draw(st.sampled_from(["0", "0", "180" if unit == "deg" else "pi"]))   # noqa: E731
    tilt = lambda: draw(st.sampled_from(["0", "90", "-60"] if unit == "deg" else ["0", "pi/2", "-pi/3"]))  # noqa: E731
    sign = lambda: draw(st.sampled_from(["", "-"]))   # noqa: E731
    maybe = lambda: draw(st.sampled_from(["0", "0", sign() + draw(_positive(0.02, 0.15))]))  # noqa: E731
    # screw form: after joint i, a'_i (the link) and alpha'_i (flat); the last has none
    links = [sign() + draw(_positive(0.2, 0.6)) if t == "revolute" else maybe() for t in types]
    parameters = {}
    if parametric:
        for k, value in enumerate(links):
            if value != "0":
                parameters[f"l{k + 1}"] = value
                links[k] = f"l{k + 1}"
    twists = [flat() for _ in range(n - 1)]
    tool_x = None
    if convention == "modified":
        rows = [(tilt(), maybe())] + list(zip(twists, links[:-1]))
        tool_x = links[-1] if types[-1] == "revolute" else None    # the last link: in the tool
    else:
        rows = list(zip(twists, links[:-1])) + [(tilt(), links[-1])]
    lines = ["name: flat", f"convention: {convention}", f"angle_unit: {unit}"]
    if parameters:
        lines += ["parameters:"] + [f"  {k}: {v}" for k, v in parameters.items()]
    lines.append("joints:")
    for (alpha, a), kind in zip(rows, types):
        fields = [f"type: {kind}, alpha: {alpha}, a: {a}"]
        if kind == "revolute":
            fields.append(f"d: {maybe()}")
        elif draw(st.booleans()):
            fields.append(f"theta: {draw(_angle(unit, True))}")
        if draw(st.sampled_from([False, False, True])):
            fields.append(f"offset: {draw(_angle(unit, True)) if kind == 'revolute' else maybe()}")
        if draw(st.booleans()) or kind == "prismatic":
            fields.append(f"limits: {draw(_limits(kind == 'revolute', unit))}")
        lines.append(f"  - {{{', '.join(fields)}}}")
    base = draw(_fixed(unit, []))
    if base is not None:
        lines.append(f"base: {base}")
    if tool_x is not None:
        rpy = ", ".join(draw(_angle(unit, True)) for _ in range(3))
        lines.append(f"tool: {{xyz: [{tool_x}, {maybe()}, {maybe()}], rpy: [{rpy}]}}")
    elif draw(st.booleans()):
        x = draw(_positive(0.05, 0.15))
        rpy = ", ".join(draw(_angle(unit, True)) for _ in range(3))
        lines.append(f"tool: {{xyz: [{x}, {maybe()}, {maybe()}], rpy: [{rpy}]}}")
    return "\n".join(lines) + "\n"


_LENGTH_FIELD = re.compile(r"\b(a|d): (-?[0-9.]+)(?=[,}])")


@st.composite
def with_length_parameters(draw, arms):
    """An arm drawn by `arms` with every non-zero length of its joint table written as a
    parameter (p1, p2, ...): for --params struct, where the closed form must hold for
    any calibrated value of them."""
    text = draw(arms)
    names: dict[str, str] = {}

    def parameter(match):
        if float(match.group(2)) == 0:
            return match.group(0)
        name = f"p{len(names) + 1}"
        names[name] = match.group(2)
        return f"{match.group(1)}: {name}"

    lines = [_LENGTH_FIELD.sub(parameter, line) if line.startswith("  - {") else line
             for line in text.splitlines()]
    at = lines.index("joints:")
    block = ["parameters:"] + [f"  {k}: {v}" for k, v in names.items()] if names else []
    return "\n".join(lines[:at] + block + lines[at:]) + "\n"


@st.composite
def with_a_zero_as_parameter(draw, arms):
    """An arm drawn by `arms` (every non-zero length a parameter, as with_length_parameters)
    with one zero a of its last three rows also written as a parameter, z0: 0 — the
    kind of length the class needs to be 0 (Pieper's condition), so that a calibration
    can break it and --params struct emits the robot file's closed form as ik_nominal."""
    text = draw(with_length_parameters(arms))
    lines = text.splitlines()
    rows = [i for i, line in enumerate(lines) if line.startswith("  - {")][-3:]
    spots = [(i, m) for i in rows for m in re.finditer(r"\b(a): 0\b(?![.\d])", lines[i])]
    if not spots:
        return text
    i, m = draw(st.sampled_from(spots))
    lines[i] = lines[i][:m.start()] + f"{m.group(1)}: z0" + lines[i][m.end():]
    if "parameters:" in lines:
        lines.insert(lines.index("parameters:") + 1, "  z0: 0")
    else:
        lines[lines.index("joints:"):lines.index("joints:")] = ["parameters:", "  z0: 0"]
    return "\n".join(lines) + "\n"


def drawn_file(tmp_path_factory, drawn, tag: str):
    """(directory, path) of a drawn robot file (`robot_files`' example) written to disk;
    the text is noted for hypothesis' report."""
    text, _ = drawn
    note(text)
    directory = tmp_path_factory.mktemp(tag)
    path = directory / "robot.yaml"
    path.write_text(text)
    return directory, path
