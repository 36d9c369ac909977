"""Property-based fuzzing of the loader and the expression parser (hypothesis).

Whatever the input, only the tool's own error type may escape (SpecError
from the loader, ExprError from the parser), and every call returns
quickly. Examples are derandomised so that CI sees the same ones each run.
"""

from __future__ import annotations

import math

import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from generator import spec
from generator.spec import values
from generator.errors import SpecError

FUZZ = settings(max_examples=1500, deadline=2000, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow])

NAMES = {"l1": sympy.Symbol("l1", real=True), "d4": sympy.Symbol("d4", real=True)}
EXPR_ALPHABET = "0123456789.eE+-*/()ld14 pisqrtcoan2_,:'\"[]{}!&*#\\\n\t\u00e9\u2212"
# Fragments that steer the generator towards the grammar's edges.
EXPR_TOKENS = ["pi", "sqrt(", "atan2(", "l1", "d4", "1e308", "1e-400", "0.5", "017", "(", ")",
               "*", "**", "/", "-", "+", ",", "__import__", ".", "lambda", "0/0", "1/0"]


@FUZZ
@given(st.one_of(st.text(alphabet=EXPR_ALPHABET, max_size=80),
                 st.lists(st.sampled_from(EXPR_TOKENS), max_size=30).map("".join)))
def test_parser_returns_an_expression_or_its_error(text):
    try:
        value = values.parse(text, NAMES)
    except values.ExprError:
        return
    assert isinstance(value, sympy.Expr)
    assert value.free_symbols <= set(NAMES.values())


KEYS = ["name", "convention", "angle_unit", "parameters", "joints", "base", "tool", "jacobian",
        "type", "alpha", "a", "d", "theta", "offset", "limits", "xyz", "rpy", "renaud", "frames",
        "description", "l1", "bogus"]
SCALARS = ["0", "1", "-1", "0.5", "pi/2", "-pi/2", "l1", "arm", "modified", "standard", "rad",
           "deg", "revolute", "prismatic", "no", "yes", "~", ".inf", ".nan", "1e3", "017", "1:30",
           "!!python/object/apply:os.system [ls]", "&a 1", "*a", "'quoted'", "\"x\"", "[]", "{}",
           "\u00e9", "2**3", "sqrt(-1)", "1/0"]


def _yaml(value, depth=0) -> str:
    pad = "  " * depth
    if isinstance(value, dict):
        return "".join(f"{pad}{k}:\n{_yaml(v, depth + 1)}" if isinstance(v, (dict, list)) and v
                       else f"{pad}{k}: {_flow(v)}\n" for k, v in value.items())
    if isinstance(value, list):
        return "".join(f"{pad}- {_flow(v)}\n" for v in value)
    return f"{pad}{value}\n"


def _flow(value) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_flow(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(_flow(v) for v in value) + "]"
    return str(value)


TREES = st.recursive(st.sampled_from(SCALARS),
                     lambda inner: st.one_of(st.lists(inner, max_size=5),
                                             st.dictionaries(st.sampled_from(KEYS), inner, max_size=6)),
                     max_leaves=25)
JOINT = st.fixed_dictionaries({"type": st.sampled_from(["revolute", "prismatic", "ball"])},
                              optional={k: st.sampled_from(SCALARS) for k in
                                        ("alpha", "a", "d", "theta", "offset", "limits", "name")})
ROBOTS = st.fixed_dictionaries(
    {"name": st.sampled_from(["arm", "class", "x1", "Arm"]),
     "convention": st.sampled_from(["modified", "standard", "dh"]),
     "joints": st.lists(JOINT, max_size=4)},
    optional={"parameters": st.dictionaries(st.sampled_from(["l1", "d4", "int", "y0", "c1"]),
                                            st.sampled_from(SCALARS), max_size=3),
              "angle_unit": st.sampled_from(["rad", "deg", "grad"]),
              "tool": TREES, "base": TREES, "jacobian": TREES, "bogus": TREES})


def _load(tmp_path_factory, text: str):
    path = tmp_path_factory.mktemp("fuzz") / "robot.yaml"
    path.write_text(text, encoding="utf-8")
    try:
        robot = spec.load(str(path))
    except SpecError as exc:
        assert str(exc).startswith(str(path)), str(exc)     # always located in the file
        return None
    assert robot.ndof >= 1
    for joint in robot.joints:
        for value in (joint.alpha, joint.a, joint.d, joint.theta, joint.offset):
            number = complex(sympy.N(value.xreplace({p.symbol: p.value for p in robot.parameters})))
            assert number.imag == 0 and math.isfinite(number.real)
    return robot


@FUZZ
@given(ROBOTS)
def test_loader_on_structured_robot_files(tmp_path_factory, tree):
    _load(tmp_path_factory, _yaml(tree))


@FUZZ
@given(TREES)
def test_loader_on_arbitrary_yaml_trees(tmp_path_factory, tree):
    _load(tmp_path_factory, _yaml(tree) if isinstance(tree, (dict, list)) else str(tree))


@settings(max_examples=1000, deadline=2000, derandomize=True, database=None)
@given(st.text(max_size=300))
def test_loader_on_arbitrary_text(tmp_path_factory, text):
    _load(tmp_path_factory, text)
