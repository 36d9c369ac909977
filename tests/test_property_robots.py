"""Property-based: every emitted function over randomly drawn robot files.

Each drawn robot (tests/strategies.py) is generated in process, its C compiled
under the strict flags in double and float (the first drawn robots' C++ header
too), its Python imported, and every
function checked at random configurations against the NumPy DH product and
geometric Jacobian, numpy.linalg and finite differences (tests/verify.py), and
the non-finite policy (tests/nonfinite.py) in C and Python; the
report's det J and FK are read back, and no entry may keep a sum that
c^2 + s^2 = 1 would shorten. Derandomised, with a fixed budget; run thousands
with KINEGEN_PROPERTY_EXAMPLES=2000.
"""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import given, note

from clib import CLibrary
import nonfinite
import verify
from dh_reference import Robot
from helpers import assert_cpp_matches_c, cpp_function_library, declarations
from reduction import unreduced_sums
from robotgen import generate
from strategies import budget, calibrated_arms, robot_files
from test_report import _Reader, _env, _matrix, _named

SAMPLES = 6
CPP_ROBOTS = 10     # drawn robots whose C++ header is compiled too (about 3 s each)
_counter = itertools.count()
_cpp_counter = itertools.count()


def _configurations(robot: Robot, rng, count):
    q = robot.random_q(rng, count)
    for k, j in enumerate(robot.joints):       # limits past +-pi: the whole range
        if j["revolute"] and j["limits"] is None:
            q[:, k] = rng.uniform(-4.0, 4.0, count)
    return q


def _check_report(text: str, robot: Robot, qs, meta) -> None:
    """The report's FK columns and det J (where symbolic), read back from its LaTeX."""
    if r"\begin{gathered}" not in text:
        return          # no shorthands to define: nothing below reads them
    for q in qs[:2]:
        env = _env(text, robot, q)
        fk = robot.fk(q)
        for k, column in enumerate("nsap"):
            got = _matrix(_named(text, rf"{{}}^b\mathbf{{{column}}}_e ="), env)[:, 0]
            assert np.allclose(got, fk[:3, k], atol=1e-12 * verify.scale(robot)), column
        if robot.ndof == 6 and meta.get("determinant") != "numeric":     # numeric: no formula to read
            det = _Reader(_named(text, r"\det J").split(" = ")[-1], env).value()
            want = np.linalg.det(robot.jacobian(q))
            assert abs(det - want) <= 1e-11 * verify.scale(robot) ** 3, (det, want)


@budget(30)
@given(drawn=robot_files(max_joints=16))
def test_every_function_of_a_drawn_robot(drawn, tmp_path_factory):
    text, _ = drawn
    note(text)
    built = generate(tmp_path_factory.mktemp(f"drawn{next(_counter)}"), text)
    robot, module = Robot(built.path), built.module()
    qs = _configurations(robot, np.random.default_rng(len(text)), SAMPLES)
    verify.check_python(module, robot, built.meta, qs)
    header = built.files[f"{built.name}.h"]
    for precision, defines in (("double", ()), ("float", ("KINEGEN_USE_FLOAT",))):
        verify.check_c(built.library(defines), header, built.name, module, robot, qs, precision,
                       built.meta)
    nonfinite.check_library(built.library(), header, built.name, robot, np.float64, seed=len(text))
    nonfinite.check_python(module, header, built.name, robot, seed=len(text))
    if next(_cpp_counter) < CPP_ROBOTS:      # the C++ header: every function and dls as the C
        decls = declarations(header, built.name)
        cpp = CLibrary(str(cpp_function_library({built.out: decls}, "double", built.out / "cpp.so")))
        assert_cpp_matches_c(CLibrary(str(built.library())), cpp, built.name, decls, qs,
                             np.float64, 1e-12 * verify.scale(robot) ** 3)
    _check_report(built.files[f"{built.name}.md"], robot, qs, built.meta)
    assert unreduced_sums(built.files[f"{built.name}.formulas"]) == []


@budget(4)
@given(text=calibrated_arms())
def test_every_function_of_a_drawn_calibrated_arm(text, tmp_path_factory):
    """Generic twists: det J (and every other function) on the routes taken past the
    expansion budgets, against the same oracles."""
    note(text)
    built = generate(tmp_path_factory.mktemp(f"calibrated{next(_counter)}"), text)
    robot, module, meta = Robot(built.path), built.module(), built.meta
    assert meta["determinant"] == "numeric"
    assert "singularity_factors" not in meta["functions"]
    qs = _configurations(robot, np.random.default_rng(len(text)), SAMPLES)
    verify.check_python(module, robot, meta, qs)
    header = built.files[f"{built.name}.h"]
    for precision, defines in (("double", ()), ("float", ("KINEGEN_USE_FLOAT",))):
        verify.check_c(built.library(defines), header, built.name, module, robot, qs, precision,
                       meta)
