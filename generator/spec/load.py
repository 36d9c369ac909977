"""Robot files to `RobotSpec`: the only reader of robot files.

Every check that can fail names file, line, joint and field; nothing here
guesses. Values are exact SymPy expressions in radians and metres over the
declared parameter symbols.
"""

from __future__ import annotations

import difflib
import hashlib
import math
import os
from dataclasses import dataclass

import sympy

from . import names, values
from ..errors import SpecError
from .yaml_source import Mapping, Scalar, Sequence, read

MAX_JOINTS = 16
MAX_BITS = 2048     # numerator or denominator of an exact value: 616 digits
CONVENTIONS = ("modified", "standard")
JOINT_TYPES = ("revolute", "prismatic")
ANGLE_UNITS = ("rad", "deg")
TOP_FIELDS = {"name", "description", "convention", "angle_unit", "parameters",
              "joints", "base", "tool", "jacobian"}
JACOBIAN_FIELDS = {"renaud", "frames"}
JOINT_FIELDS = {"name", "type", "alpha", "a", "d", "theta", "offset", "limits", "velocity"}
POSE_FIELDS = {"xyz", "rpy"}
DH_FIELDS = {"alpha", "a", "theta", "d"}
MAX_FIXED_PARTS = 8     # base: or tool: as a list


def parameter_symbol(name: str) -> sympy.Symbol:
    return sympy.Symbol(name, real=True)


@dataclass(frozen=True)
class Parameter:
    name: str
    symbol: sympy.Symbol
    value: sympy.Expr   # exact, in SI units and radians
    number: float


@dataclass(frozen=True)
class Joint:
    index: int          # 1-based, as in the chapter
    name: str
    type: str           # revolute | prismatic
    alpha: sympy.Expr
    a: sympy.Expr
    d: sympy.Expr       # constant part for revolute; unused for prismatic
    theta: sympy.Expr   # constant part for prismatic; unused for revolute
    offset: sympy.Expr
    limits: tuple[float, float] | None
    line: int
    velocity: float | None = None   # |qdot| limit, rad/s or m/s

    @property
    def revolute(self) -> bool:
        return self.type == "revolute"


@dataclass(frozen=True)
class Transform:
    """A fixed transform: URDF-style xyz + rpy, a DH row, or a list of those applied
    left to right (`parts`, kind chain: what `kinegen convert` writes where a row of
    one convention is two rows of the other)."""
    kind: str                       # pose | dh | chain
    xyz: tuple[sympy.Expr, ...] = ()
    rpy: tuple[sympy.Expr, ...] = ()
    alpha: sympy.Expr = sympy.Integer(0)
    a: sympy.Expr = sympy.Integer(0)
    theta: sympy.Expr = sympy.Integer(0)
    d: sympy.Expr = sympy.Integer(0)
    parts: tuple["Transform", ...] = ()

    @property
    def pieces(self) -> tuple["Transform", ...]:
        """The single transforms, left to right."""
        return self.parts if self.kind == "chain" else (self,)


@dataclass(frozen=True)
class RobotSpec:
    name: str
    description: str
    convention: str
    parameters: tuple[Parameter, ...]
    joints: tuple[Joint, ...]
    base: Transform | None
    tool: Transform | None
    source_name: str    # file name only: no machine paths in output
    sha256: str
    renaud: tuple[int, int] | None = None      # (i, h) of iJ_{n,h}; None: the chapter's default
    jacobian_frames: tuple[int, ...] | None = None  # link frames to express bJe in
    warnings: tuple[str, ...] = ()  # located like errors; printed, never fatal

    @property
    def ndof(self) -> int:
        return len(self.joints)

    @property
    def values(self) -> dict:
        return {p.symbol: p.value for p in self.parameters}


class _Loader:
    def __init__(self, path: str):
        self.path = path
        self.unit = "rad"
        self.symbols: dict[str, sympy.Symbol] = {}
        self.values: dict[sympy.Symbol, sympy.Expr] = {}
        self.warnings: list[str] = []
        self.robot_name: str | None = None

    def warn(self, message, line=None, joint=None, field=None) -> None:
        # Same location format as errors; the run goes on.
        self.warnings.append(str(SpecError(message, file=self.path, line=line, joint=joint,
                                           field=field)))

    def fail(self, message, line=None, joint=None, field=None) -> SpecError:
        return SpecError(message, file=self.path, line=line, joint=joint, field=field)

    # -- generic field access ------------------------------------------------
    def check_fields(self, node: Mapping, allowed: set, required: set, joint=None):
        for key in node.items:
            if key not in allowed:
                close = difflib.get_close_matches(key, sorted(allowed), n=1)
                hint = f"did you mean '{close[0]}'? " if close else ""
                if ")" in key or key[:1].isdigit():
                    # {offset: atan2(h, 0.3)}: YAML ends the value at the comma
                    hint = ("a comma inside {...} ends a value: quote an expression with a "
                            "comma, e.g. offset: 'atan2(h, 0.3)'; ")
                raise self.fail(f"unknown field '{key}' ({hint}allowed: {', '.join(sorted(allowed))})",
                                node.key_lines[key], joint, key)
        for key in sorted(required):
            if key not in node.items:
                raise self.fail(f"missing field '{key}'", node.line, joint, key)

    def mapping(self, node, what, joint=None, field=None) -> Mapping:
        if not isinstance(node, Mapping):
            raise self.fail(f"{what} must be a mapping", getattr(node, "line", None), joint, field)
        return node

    def text(self, node, joint=None, field=None) -> str:
        if not isinstance(node, Scalar) or node.kind != "str":
            raise self.fail("must be a string", getattr(node, "line", None), joint, field)
        return node.text

    def choice(self, node, options, joint=None, field=None) -> str:
        value = self.text(node, joint, field) if isinstance(node, Scalar) and node.kind == "str" else None
        if value not in options:
            shown = node.text if isinstance(node, Scalar) else type(node).__name__.lower()
            raise self.fail(f"'{shown}' is not one of: {', '.join(options)}",
                            getattr(node, "line", None), joint, field)
        return value

    def value(self, node, joint=None, field=None, angle=False, limit=False) -> sympy.Expr:
        """A numeric field: a number or an expression over the parameters."""
        line = getattr(node, "line", None)
        if not isinstance(node, Scalar) or node.kind in ("bool", "null"):
            got = node.text if isinstance(node, Scalar) else type(node).__name__.lower()
            raise self.fail(f"must be a number or an expression, got {got!r}", line, joint, field)
        if node.kind == "float" and node.text.lower().lstrip("+-") in (".inf", ".nan"):
            raise self.fail(f"non-finite value {node.text!r}", line, joint, field)
        try:
            result = values.parse(node.text, self.symbols)
        except values.ExprError as exc:
            raise self.fail(str(exc), line, joint, field) from None
        self.number(result, line, joint, field)
        if angle and self.unit == "deg":
            result = result * sympy.pi / 180
        if angle and limit:
            self.check_limit(result, node.text, line, joint, field)
        elif angle:
            self.check_angle(result, node.text, line, joint, field)
        return result

    def check_limit(self, value: sympy.Expr, text: str, line, joint, field) -> None:
        """A joint may turn more than once (a wrist at +-400 deg), but not a dozen times:
        beyond two turns a limit in rad is probably a number of degrees."""
        radians = self.number(value, line, joint, field)
        if self.unit == "rad" and abs(radians) > 4 * math.pi + 1e-9:
            self.warn(f"{text} rad is more than two turns: an angle in degrees? "
                      f"(angle_unit is rad; write angle_unit: deg)", line, joint, field)

    def check_angle(self, value: sympy.Expr, text: str, line, joint, field) -> None:
        """Warn about angles that are probably not what the user meant."""
        radians = self.number(value, line, joint, field)
        if self.unit == "rad" and abs(radians) > 2 * math.pi + 1e-9:
            self.warn(f"{text} rad is more than a full turn: an angle in degrees? "
                      f"(angle_unit is rad; write angle_unit: deg)", line, joint, field)
            return
        quarter = round(radians / (math.pi / 2))
        off = abs(radians - quarter * math.pi / 2)
        if off >= 1e-3:
            return
        diff = value.xreplace(self.values) - quarter * sympy.pi / 2
        if diff != 0 and sympy.N(diff, 50) != 0:     # pi/2 - pi/2 is 0 without N
            multiple = {0: "0", 1: "pi/2", -1: "-pi/2", 2: "pi", -2: "-pi"}.get(
                quarter, f"{quarter}*pi/2")
            self.warn(f"{text} is {off:.2g} rad from {multiple}: write {multiple} for an exact "
                      f"quarter turn (kinegen then simplifies its sine and cosine)",
                      line, joint, field)

    def number(self, value: sympy.Expr, line, joint, field) -> float:
        exact = value.xreplace(self.values)
        if any(max(abs(r.p), r.q).bit_length() > MAX_BITS for r in exact.atoms(sympy.Rational)):
            # p_k = 8 p_{k-1}^8 over a few parameters: millions of digits, and minutes
            raise self.fail(f"the exact value has a fraction of more than {MAX_BITS} bits "
                            f"(about {int(MAX_BITS * 0.30103)} digits): write it as a number",
                            line, joint, field)
        try:
            number = complex(sympy.N(exact, 30))
        except (TypeError, ValueError, OverflowError):
            number = complex("nan")
        if number.imag != 0 or not math.isfinite(number.real):
            raise self.fail("value is not a finite real number", line, joint, field)
        return number.real

    def identifier(self, node, what, joint=None, field=None) -> str:
        name = self.text(node, joint, field)
        why = names.clash(name, self.robot_name)
        if why:
            raise self.fail(f"{what} '{name}' {why}", node.line, joint, field)
        return name

    # -- sections ------------------------------------------------------------
    def parameters(self, node) -> tuple[Parameter, ...]:
        if node is None:
            return ()
        node = self.mapping(node, "'parameters'", field="parameters")
        out = []
        for key, value_node in node.items.items():
            line = node.key_lines[key]
            why = names.clash(key, self.robot_name)
            if why:
                raise self.fail(f"parameter name '{key}' {why}", line, field="parameters")
            value = self.value(value_node, field=f"parameters.{key}")
            symbol = parameter_symbol(key)
            exact = value.xreplace(self.values)
            self.symbols[key] = symbol
            self.values[symbol] = exact
            out.append(Parameter(key, symbol, exact, self.number(exact, line, None, key)))
        return tuple(out)

    def joint(self, node, index: int) -> Joint:
        label = str(index)
        if not isinstance(node, Mapping):
            raise self.fail("each joint must be a mapping", getattr(node, "line", None), label)
        jtype = self.choice(node.items.get("type"), JOINT_TYPES, label, "type") \
            if "type" in node.items else None
        if jtype is None:
            raise self.fail("missing field 'type'", node.line, label, "type")
        variable, constant = ("theta", "d") if jtype == "revolute" else ("d", "theta")
        if variable in node.items:
            raise self.fail(f"'{variable}' is the joint variable of a {jtype} joint; "
                            f"use 'offset' for a constant shift", node.key_lines[variable],
                            label, variable)
        required = {"type", "alpha", "a"} | ({"d"} if jtype == "revolute" else set())
        self.check_fields(node, JOINT_FIELDS, required, label)
        name = f"q{index}"
        if "name" in node.items:
            name = self.identifier(node.items["name"], "joint name", label, "name")
            label = f"{index} ({name})"
        get = node.items.get
        zero = sympy.Integer(0)
        alpha = self.value(get("alpha"), label, "alpha", angle=True)
        a = self.value(get("a"), label, "a")
        fixed = self.value(get(constant), label, constant, angle=(constant == "theta")) \
            if constant in node.items else zero
        offset = self.value(get("offset"), label, "offset", angle=(jtype == "revolute")) \
            if "offset" in node.items else zero
        limits = self.limits(get("limits"), label, jtype == "revolute") if "limits" in node.items else None
        velocity = self.velocity(get("velocity"), label, jtype == "revolute") if "velocity" in node.items else None
        return Joint(index=index, name=name, type=jtype, alpha=alpha, a=a,
                     d=fixed if jtype == "revolute" else zero,
                     theta=fixed if jtype == "prismatic" else zero,
                     offset=offset, limits=limits, line=node.line, velocity=velocity)

    def velocity(self, node, label, angular) -> float:
        """The joint's speed limit, > 0: angle_unit per second (revolute) or m/s."""
        line = getattr(node, "line", None)
        value = self.value(node, label, "velocity")
        speed = self.number(value * (sympy.pi / 180 if angular and self.unit == "deg" else 1), line,
                            label, "velocity")
        if not speed > 0:
            raise self.fail(f"velocity must be a speed limit > 0, got {node.text}", line, label, "velocity")
        return speed

    def limits(self, node, label, angular) -> tuple[float, float]:
        if not isinstance(node, Sequence) or len(node.items) != 2:
            raise self.fail("limits must be a list [min, max]", getattr(node, "line", None),
                            label, "limits")
        low, high = (self.number(self.value(item, label, "limits", angle=angular, limit=True),
                                 item.line, label, "limits") for item in node.items)
        if not low < high:
            raise self.fail(f"limits must satisfy min < max, got [{low}, {high}]",
                            node.line, label, "limits")
        return (low, high)

    def transform(self, node, field) -> Transform | None:
        if node is None:
            return None
        if isinstance(node, Sequence):
            if not 1 <= len(node.items) <= MAX_FIXED_PARTS:
                raise self.fail(f"a list of transforms needs 1 to {MAX_FIXED_PARTS} items",
                                node.line, field=field)
            parts = tuple(self.single_transform(item, f"{field}[{k}]")
                          for k, item in enumerate(node.items))
            return Transform("chain", parts=parts)
        return self.single_transform(node, field)

    def single_transform(self, node, field) -> Transform:
        node = self.mapping(node, f"'{field}'", field=field)
        keys = set(node.items)
        if not keys:
            raise self.fail("must give xyz/rpy or a DH row", node.line, field=field)
        if keys <= POSE_FIELDS:
            triples = {}
            for key in ("xyz", "rpy"):
                item = node.items.get(key)
                if item is None:
                    triples[key] = (sympy.Integer(0),) * 3
                    continue
                if not isinstance(item, Sequence) or len(item.items) != 3:
                    raise self.fail(f"{key} must be a list of three values",
                                    node.key_lines[key], field=f"{field}.{key}")
                triples[key] = tuple(self.value(v, field=f"{field}.{key}", angle=(key == "rpy"))
                                     for v in item.items)
            return Transform("pose", xyz=triples["xyz"], rpy=triples["rpy"])
        if keys <= DH_FIELDS:
            get = node.items.get
            zero = sympy.Integer(0)
            return Transform(
                "dh",
                alpha=self.value(get("alpha"), field=f"{field}.alpha", angle=True) if get("alpha") else zero,
                a=self.value(get("a"), field=f"{field}.a") if get("a") else zero,
                theta=self.value(get("theta"), field=f"{field}.theta", angle=True) if get("theta") else zero,
                d=self.value(get("d"), field=f"{field}.d") if get("d") else zero)
        bad = sorted(keys - POSE_FIELDS - DH_FIELDS) or sorted(keys)
        raise self.fail(f"field '{bad[0]}' does not fit: give either xyz/rpy or alpha/a/theta/d",
                        node.key_lines[bad[0]], field=field)

    def frame_index(self, node, ndof, field) -> int:
        # Decimal digits only: YAML 1.1 also reads 0x3, 0o7 and 3:0 (base 60) as ints.
        if not isinstance(node, Scalar) or node.kind != "int" or not node.text.isdigit() \
                or len(node.text) > 3 or not 0 <= int(node.text) <= ndof:
            shown = node.text if isinstance(node, Scalar) else type(node).__name__.lower()
            raise self.fail(f"'{shown}' is not a link frame index 0..{ndof}",
                            getattr(node, "line", None), field=field)
        return int(node.text)

    def jacobian(self, node, ndof):
        if node is None:
            return None, None
        node = self.mapping(node, "'jacobian'", field="jacobian")
        self.check_fields(node, JACOBIAN_FIELDS, set())
        renaud = frames = None
        if "renaud" in node.items:
            pair = node.items["renaud"]
            if not isinstance(pair, Sequence) or len(pair.items) != 2:
                raise self.fail("renaud must be a list [i, h]", node.key_lines["renaud"],
                                field="jacobian.renaud")
            renaud = tuple(self.frame_index(v, ndof, "jacobian.renaud") for v in pair.items)
        if "frames" in node.items:
            items = node.items["frames"]
            if not isinstance(items, Sequence):
                raise self.fail("frames must be a list of link frame indices",
                                node.key_lines["frames"], field="jacobian.frames")
            frames = tuple(sorted({self.frame_index(v, ndof, "jacobian.frames") for v in items.items}))
        return renaud, frames

    def robot(self, root) -> dict:
        root = self.mapping(root, "the robot file")
        self.check_fields(root, TOP_FIELDS, {"name", "convention", "joints"})
        name_node = root.items["name"]
        robot_name = self.text(name_node, field="name")
        if not names.ROBOT_NAME.match(robot_name):
            raise self.fail(f"robot name '{robot_name}' must match [a-z][a-z0-9_]*",
                            name_node.line, field="name")
        why = names.clash(robot_name) or names.module_clash(robot_name)
        if why:
            raise self.fail(f"robot name '{robot_name}' {why}", name_node.line, field="name")
        self.robot_name = robot_name
        convention = self.choice(root.items["convention"], CONVENTIONS, field="convention")
        if "angle_unit" in root.items:
            self.unit = self.choice(root.items["angle_unit"], ANGLE_UNITS, field="angle_unit")
        description = self.text(root.items["description"], field="description") \
            if "description" in root.items else ""
        parameters = self.parameters(root.items.get("parameters"))
        joints_node = root.items["joints"]
        if not isinstance(joints_node, Sequence) or not joints_node.items:
            raise self.fail("joints must be a non-empty list", getattr(joints_node, "line", None),
                            field="joints")
        if len(joints_node.items) > MAX_JOINTS:
            raise self.fail(f"{len(joints_node.items)} joints; at most {MAX_JOINTS} are supported",
                            joints_node.line, field="joints")
        joints = tuple(self.joint(node, i + 1) for i, node in enumerate(joints_node.items))
        seen = {p.name: "parameter" for p in parameters}
        for joint in joints:
            if joint.name in seen:
                raise self.fail(f"name '{joint.name}' is already used by a {seen[joint.name]}",
                                joint.line, str(joint.index), "name")
            seen[joint.name] = "joint"
        renaud, frames = self.jacobian(root.items.get("jacobian"), len(joints))
        return dict(name=robot_name, description=description, convention=convention,
                    parameters=parameters, joints=joints, renaud=renaud, jacobian_frames=frames,
                    base=self.transform(root.items.get("base"), "base"),
                    tool=self.transform(root.items.get("tool"), "tool"))


def load(path: str, data: bytes | None = None, sha256: str | None = None,
         shown: str | None = None) -> RobotSpec:
    """Read and validate one robot file (or `data`, a robot file's text named `path`: an
    imported URDF, whose own `sha256` is recorded, with messages naming `shown`); raises
    `SpecError` on any problem."""
    root, data = read(shown or path, data)
    loader = _Loader(shown or path)
    fields = loader.robot(root)
    return RobotSpec(**fields, source_name=os.path.basename(path),
                     sha256=sha256 or hashlib.sha256(data).hexdigest(),
                     warnings=tuple(loader.warnings))
