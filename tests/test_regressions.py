"""One named test per defect found in robots nobody had tried (issue 13), each of
which failed before its fix. Oracles: the NumPy DH product and geometric Jacobian
of tests/dh_reference.py, numpy.linalg, the C compiler."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import sympy

from conftest import CC, ROOT, run_cli
from dh_reference import Robot
from generator import pipeline, spec
from generator.derive import geometry, ik, jacobian, kinematics, model
from generator.errors import SpecError
import verify
from reduction import unreduced_sums
from robotgen import generate
from helpers import CIK

ANTHROPOMORPHIC = """\
name: {name}
convention: modified
angle_unit: {unit}
joints:
  - {{type: revolute, alpha: 0,    a: 0,   d: 0}}
  - {{type: revolute, alpha: {q},  a: 0,   d: 0}}
  - {{type: revolute, alpha: 0,    a: {l3}, d: 0}}
  - {{type: revolute, alpha: -{q}, a: 0,   d: {d4}}}
  - {{type: revolute, alpha: {q},  a: 0,   d: 0}}
  - {{type: revolute, alpha: -{q}, a: 0,   d: 0}}
"""


def _anthropomorphic(name, l3="0.45", d4="0.40", unit="rad", twist="pi/2"):
    return ANTHROPOMORPHIC.format(name=name, l3=l3, d4=d4, unit=unit, q=twist)


def _det_checks(built, path, samples=40):
    robot, module = Robot(path), built.module()
    rng = np.random.default_rng(5)
    for q in robot.random_q(rng, samples):
        want = np.linalg.det(robot.jacobian(q))
        assert abs(module.jacobian_det(q) - want) <= 1e-12 * max(1.0, abs(want))
        factors = module.singularity_factors(q)
        constant = float(sympy.sympify(built.meta["determinant_constant"]).subs(   # our own output
            {sympy.Symbol(k): v for k, v in robot.names.items()}))
        assert abs(constant * np.prod(factors) - want) <= 1e-12 * max(1.0, abs(want))


# -- 1. det J = 0 or truncated when lengths are plain numbers ---------------------

@pytest.mark.parametrize("case", [
    dict(l3="0.45", d4="0.40"),                       # datasheet numbers: det J was 0
    dict(l3="1.5", d4="1.5"),                         # constant 3 instead of 3.375
    dict(l3="0.45", d4="0.40", twist="pi/3"),         # sqrt(3)/2 in the constant
    dict(l3="0.45", d4="0.40", twist="60", unit="deg"),
], ids=["decimal-lengths", "one-and-a-half", "twist-pi-3", "twist-60-deg"])
def test_det_constant_is_exact_for_lengths_written_as_numbers(case, tmp_path):
    built = generate(tmp_path, _anthropomorphic("datasheet", **case))
    assert built.meta["determinant_constant"] != "0"
    body = built.files["datasheet.c"].split("datasheet_jacobian_det(const")[1].split("}")[0]
    assert "return 0;" not in body
    _det_checks(built, built.path)


# -- 2, 3. IK with a joint offset (any joint, both conventions, both units) -------

STANDARD_6R = """\
name: {name}
convention: standard
angle_unit: {unit}
joints:
  - {{type: revolute, alpha: -{q}, a: 0.15, d: 0.4{o1}}}
  - {{type: revolute, alpha: 0,    a: 0.6,  d: 0{o2}}}
  - {{type: revolute, alpha: -{q}, a: 0.12, d: 0{o3}}}
  - {{type: revolute, alpha: {q},  a: 0,    d: 0.62{o4}}}
  - {{type: revolute, alpha: -{q}, a: 0,    d: 0{o5}}}
  - {{type: revolute, alpha: 0,    a: 0,    d: 0.1{o6}}}
"""
MODIFIED_6R = """\
name: {name}
convention: modified
angle_unit: {unit}
joints:
  - {{type: revolute, alpha: 0,    a: 0,     d: 0.3{o1}}}
  - {{type: revolute, alpha: -{q}, a: 0,     d: 0{o2}}}
  - {{type: revolute, alpha: 0,    a: 0.43,  d: 0.15{o3}}}
  - {{type: revolute, alpha: -{q}, a: 0.02,  d: 0.43{o4}}}
  - {{type: revolute, alpha: {q},  a: 0,     d: 0{o5}}}
  - {{type: revolute, alpha: -{q}, a: 0,     d: 0{o6}}}
"""


def _six_r(template, name, unit, offsets):
    quarter = "90" if unit == "deg" else "pi/2"
    fields = {f"o{k}": (f", offset: {offsets[k]}" if k in offsets else "") for k in range(1, 7)}
    return template.format(name=name, unit=unit, q=quarter, **fields)


def _ik_reproduces_poses(built, poses=60):
    robot, module = Robot(built.path), built.module()
    rng = np.random.default_rng(8)
    for q in rng.uniform(-math.pi, math.pi, (poses, 6)):
        T = robot.fk(q)
        sols = module.ik(T)
        assert sols, "a reachable pose has solutions"
        for s, _ in sols:
            assert np.abs(robot.fk(s) - T).max() < 1e-10
        gap = min(np.abs(np.angle(np.exp(1j * (s - q)))).max() for s, _ in sols)
        assert gap < 1e-8, "the original q is among the solutions"


# Each joint with a quarter turn in degrees (standard DH) and a generic offset in rad
# (modified DH); the drawn-arm property test covers the rest of the space.
@pytest.mark.parametrize("joint", range(1, 7))
@pytest.mark.parametrize("template, unit, offset", [(STANDARD_6R, "deg", "-90"),
                                                    (MODIFIED_6R, "rad", "0.3")],
                         ids=["standard--90deg", "modified-0.3rad"])
def test_ik_with_an_offset_on_any_joint_reproduces_the_pose(joint, template, unit, offset, tmp_path):
    built = generate(tmp_path, _six_r(template, "offset", unit, {joint: offset}))
    assert built.meta["ik"]["closed_form"], built.meta["ik"]
    _ik_reproduces_poses(built)


def test_ik_with_offset_90_deg_on_joint_2_like_abb_and_kuka_tables(tmp_path):
    built = generate(tmp_path, _six_r(STANDARD_6R, "abbish", "deg", {2: "-90", 3: "0"}))
    _ik_reproduces_poses(built, poses=300)


def test_ik_solves_a_spherical_wrist_with_an_offset_on_joint_5(tmp_path):
    for template in (STANDARD_6R, MODIFIED_6R):
        built = generate(tmp_path / template[:20].split()[-1],
                         _six_r(template, "wrist5", "deg", {5: "90"}))
        assert built.meta["ik"]["closed_form"], built.meta["ik"]
        _ik_reproduces_poses(built)


# -- 4. joint limits past +-pi --------------------------------------------------

PUMA_LIMITS = """\
name: pumalim
convention: modified
angle_unit: deg
parameters: {a2: 0.4318, a3: 0.0203, d3: 0.15, d4: 0.4318}
joints:
  - {type: revolute, alpha: 0,   a: 0,  d: 0,  limits: [-160, 160]}
  - {type: revolute, alpha: -90, a: 0,  d: 0,  limits: [-225, 45]}
  - {type: revolute, alpha: 0,   a: a2, d: d3, limits: [-45, 225]}
  - {type: revolute, alpha: -90, a: a3, d: d4, limits: [-110, 170]}
  - {type: revolute, alpha: 90,  a: 0,  d: 0,  limits: [-100, 100]}
  - {type: revolute, alpha: -90, a: 0,  d: 0,  limits: [-266, 266]}
"""


def test_ik_limits_past_pi_judge_the_in_limit_turn(tmp_path):
    built = generate(tmp_path, PUMA_LIMITS)
    robot, module = Robot(built.path), built.module()
    c = CIK(built.library(), built.name, 6)
    limits = [j["limits"] for j in robot.joints]
    rng = np.random.default_rng(13)
    for q in robot.random_q(rng, 500):
        T = robot.fk(q)
        q_py, flags = module.ik_nearest(T, q)
        assert not flags & module.IK_OUTSIDE_LIMITS
        assert np.abs(q_py - q).max() < 1e-8, (q, q_py)
        status, q_c = c.nearest(T, q)
        assert status >= 0 and np.abs(q_c - q).max() < 1e-8
        for solve in (module.ik, c.ik):
            for s, f in solve(T):
                for value, (low, high) in zip(s, limits):
                    wrapped = math.remainder(value, 2 * math.pi)
                    if low <= wrapped <= high:          # its (-pi, pi] value is allowed
                        assert abs(value - wrapped) < 1e-12 or abs(abs(value) - math.pi) < 1e-12
                    elif low <= value <= high:          # else the allowed turn nearest 0
                        others = [value + k * 2 * math.pi for k in (-1, 1)]
                        assert all(abs(value) <= abs(o) or not low <= o <= high for o in others)
                    else:
                        assert f & module.IK_OUTSIDE_LIMITS


# -- 5. shorthand names with 10 or more joints ---------------------------------

def test_shorthands_of_joint_12_and_of_the_sum_1_2_differ(tmp_path):
    """Joints 1, 2 parallel (c12 for their sum) and a revolute joint 12 (c12 too);
    prismatic joints between them keep the generation short."""
    twists = ["0", "0", "pi/2", "-pi/2", "pi/2", "0", "pi/2", "-pi/2", "pi/2", "-pi/2", "pi/2", "0"]
    rows = ""
    for k, alpha in enumerate(twists):
        kind, constant = ("revolute", "d") if k in (0, 1, 11) else ("prismatic", "theta")
        rows += f"  - {{type: {kind}, alpha: {alpha}, a: {0.1 + 0.01 * k}, {constant}: 0}}\n"
    built = generate(tmp_path, f"name: twelve\nconvention: modified\njoints:\n{rows}")
    text = built.files["twelve.py"]
    assert "c1_2 = c1*c2 - s1*s2" in text and "c12 = c1*c2" not in text and "c12 = cos(q[11])" in text
    lib = built.library()         # c12 was defined twice: did not compile
    assert lib.is_file()
    robot, module = Robot(built.path), built.module()
    for q in robot.random_q(np.random.default_rng(2), 50):
        assert np.abs(module.fk(q) - robot.fk(q)).max() < 1e-12


# -- 6. output independent of what the process generated before -----------------

HISTORY_ROBOT = """\
name: {name}
convention: modified
parameters: {{l1: 0.3, l2: 0.25}}
joints:
  - {{type: revolute, alpha: -pi/2, a: l2, d: 0}}
  - {{type: prismatic, alpha: 0, a: 0, theta: 0}}
  - {{type: revolute, alpha: -pi/2, a: 0, d: 0}}
  - {{type: revolute, alpha: -pi/2, a: 0, d: 0.1}}
  - {{type: prismatic, alpha: 0, a: 0, theta: pi/2}}
  - {{type: prismatic, alpha: 0, a: l2, theta: 0, offset: pi/2}}
  - {{type: prismatic, alpha: 0, a: 0.2, theta: 0, offset: pi/2}}
  - {{type: revolute, alpha: 0, a: l2, d: 0.1}}
  - {{type: prismatic, alpha: 0, a: 0.2, theta: 0}}
  - {{type: revolute, alpha: 0, a: l2, d: 0.1, offset: 0.2}}
"""


def test_output_does_not_depend_on_what_the_process_generated_before(tmp_path):
    """b alone (a fresh process) and b after a renamed copy of it, in one process:
    SymPy's cache handed back equal objects that `rebuild` re-evaluated."""
    for name in ("first", "second"):
        (tmp_path / f"{name}.yaml").write_text(HISTORY_ROBOT.format(name=name))
    script = textwrap.dedent("""
        import json, sys
        from generator import pipeline, spec
        files = {}
        for path in sys.argv[1:]:
            files = pipeline.run(spec.load(path)).files
        print(json.dumps(files))
    """)
    run = lambda *paths: json.loads(subprocess.run(  # noqa: E731
        [sys.executable, "-c", script, *map(str, paths)], capture_output=True, text=True,
        check=True, cwd=ROOT).stdout)
    alone = run(tmp_path / "second.yaml")
    after = run(tmp_path / "first.yaml", tmp_path / "second.yaml")
    assert alone == after


def test_the_trig_table_is_complete_before_anything_is_derived():
    for path in sorted((ROOT / "robots").glob("*.yaml")):
        kmodel = model.build(spec.load(str(path)))
        before = dict(kmodel.trig.pairs)
        kinematics.derive(kmodel)
        jac = jacobian.derive(kmodel, (2, 3), (0, 1, kmodel.ndof))
        if kmodel.ndof == 6:
            jacobian.determinant(kmodel, jac)
            ik.plan(kmodel)
        assert kmodel.trig.pairs == before
    with pytest.raises(KeyError):
        kmodel.trig.pair((1, 2, 3, 4, 5, 6, 7))


# -- 7. singularity factors independent of the Renaud split ---------------------

def test_singularity_factors_do_not_depend_on_the_renaud_split(tmp_path):
    robot = spec.load(str(ROOT / "robots" / "puma560.yaml"))
    default = json.loads(pipeline.run(robot).files["puma560.json"])
    kinds = {f["kind"] for f in default["singularities"]}
    assert kinds == {"shoulder", "elbow", "wrist"}
    for split in ((2, 3), (3, 3), (4, 5), (1, 2), (0, 6)):
        other = json.loads(pipeline.run(robot, pipeline.Options(renaud=split)).files["puma560.json"])
        assert other["singularities"] == default["singularities"], split
        assert other["determinant_constant"] == default["determinant_constant"]


# -- 8. every emitted entry reduced by c^2 + s^2 = 1 ----------------------------

@pytest.mark.parametrize("name", ["anthropomorphic", "kr6", "panda", "stanford"])
def test_no_emitted_entry_keeps_a_reducible_sum_of_squares(name, tmp_path):
    robot = spec.load(str(ROOT / "robots" / f"{name}.yaml"))
    text = pipeline.run(robot).files[f"{name}.formulas"]
    assert "c23**2 + s23**2" not in text and "c3**2 + s3**2" not in text
    assert unreduced_sums(text) == []


# -- 9. generated code that did not compile although the file validated ---------

RANK_DEFICIENT = """\
name: flat6
convention: modified
joints:
  - {type: prismatic, alpha: 0, a: 0}
  - {type: prismatic, alpha: 0, a: 0.1}
  - {type: prismatic, alpha: 0, a: 0}
  - {type: prismatic, alpha: pi/2, a: 0}
  - {type: prismatic, alpha: 0, a: 0}
  - {type: prismatic, alpha: -pi/2, a: 0.2}
"""


def test_a_robot_whose_det_j_is_identically_zero_gets_working_code(tmp_path):
    built = generate(tmp_path, RANK_DEFICIENT)
    assert built.library().is_file()
    assert "singularity_factors" not in built.meta["functions"]
    assert "rank-deficient" in built.meta["jacobian_note"]
    assert "rank-deficient everywhere" in built.files["flat6.md"]
    assert built.module().jacobian_det(np.full(6, 0.2)) == 0
    from helpers import compile_cpp_header
    compile_cpp_header(built.out / "flat6.hpp", tmp_path)


@pytest.mark.parametrize("name", ["FP_NAN", "HUGE_VALL", "M_PI_2", "M_E", "MAXFLOAT",
                                  "math_errhandling", "linux", "unix", "isnan", "errno"])
def test_macros_of_the_included_headers_are_refused(name):
    from generator.spec import names
    assert names.clash(name) is not None


def _macros(command, source):
    result = subprocess.run(command + ["-dM", "-E", "-"], input=source, capture_output=True,
                            text=True)
    if result.returncode:
        pytest.skip(f"{command[0]} cannot preprocess: {result.stderr[:200]}")
    return {line.split()[1].split("(")[0] for line in result.stdout.splitlines()
            if line.startswith("#define ")}


def test_every_macro_the_emitted_code_can_see_is_refused_as_a_name():
    """gcc's and g++'s own lists, for the headers the C and C++ code include, in
    strict and GNU modes; names with a leading underscore are refused by rule."""
    from generator.spec import names
    from helpers import eigen_include
    if CC is None:
        pytest.skip("no C compiler")
    seen = set()
    for std in ("-std=c99", "-std=gnu99"):
        seen |= _macros([CC, std, "-x", "c"], "#include <math.h>\n")
    seen |= _macros(["g++", "-std=c++17", "-x", "c++", f"-I{eigen_include()}"],
                    "#include <array>\n#include <cmath>\n#include <Eigen/Core>\n#include <Eigen/LU>\n")
    accepted = sorted(m for m in seen if names.clash(m) is None)
    assert accepted == []


@pytest.mark.parametrize("name", ["typing", "warnings", "abc", "casadi", "json"])
def test_robot_names_of_python_modules_are_refused(name, tmp_path):
    path = tmp_path / "r.yaml"
    path.write_text(f"name: {name}\nconvention: modified\njoints:\n"
                    "  - {type: revolute, alpha: 0, a: 0, d: 0}\n")
    with pytest.raises(SpecError, match="is the name of a Python module"):
        spec.load(str(path))


def test_integer_coefficients_beyond_int_range_compile(tmp_path):
    built = generate(tmp_path, _anthropomorphic("bigint", l3="4.5e20", d4="4e20"))
    built.library()                               # strict flags, double
    robot, module = Robot(built.path), built.module()
    q = robot.random_q(np.random.default_rng(1), 1)[0]
    assert np.allclose(module.fk(q), robot.fk(q), rtol=1e-12, atol=1e-12 * 1e21)


def test_lengths_beyond_double_are_refused_and_nothing_is_written(tmp_path, capsys):
    path = tmp_path / "huge.yaml"
    path.write_text(_anthropomorphic("huge", l3="1e300", d4="2e300"))
    assert run_cli("generate", path, "--out", tmp_path / "out") == 2
    assert "beyond the range of double" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


# -- 10. warnings that cried wolf ------------------------------------------------

def _warnings(tmp_path, text, capsys):
    path = tmp_path / "w.yaml"
    path.write_text(text)
    assert run_cli("validate", path) == 0
    return capsys.readouterr().err


@pytest.mark.parametrize("unit, limit", [("deg", "400"), ("rad", "6.98"), ("deg", "720")])
def test_limits_over_a_full_turn_are_not_a_mistake(unit, limit, tmp_path, capsys):
    text = _anthropomorphic("lim", unit=unit, twist="90" if unit == "deg" else "pi/2")
    text = text.replace("d: 0}\n", f"d: 0, limits: [-{limit}, {limit}]}}\n")
    assert "warning" not in _warnings(tmp_path, text, capsys)


def test_limits_in_degrees_in_a_rad_file_still_warn(tmp_path, capsys):
    text = _anthropomorphic("lim").replace("d: 0}\n", "d: 0, limits: [-170, 170]}\n")
    assert "more than two turns: an angle in degrees?" in _warnings(tmp_path, text, capsys)


def test_huge_lengths_give_no_rank_warning_but_a_float_range_warning(tmp_path, capsys):
    text = ("name: huge4\nconvention: modified\njoints:\n"
            "  - {type: revolute, alpha: 0, a: 0, d: 1e300}\n"
            "  - {type: revolute, alpha: pi/2, a: 0, d: 0}\n"
            "  - {type: revolute, alpha: 0, a: 1e300, d: 0}\n"
            "  - {type: revolute, alpha: -pi/2, a: 0, d: 2e300}\n")
    err = _warnings(tmp_path, text, capsys)
    assert "has rank" not in err
    assert "in a float build (KINEGEN_USE_FLOAT)" in err


def test_a_float_build_that_overflows_is_named(tmp_path, capsys):
    err = _warnings(tmp_path, _anthropomorphic("big", l3="4.5e20", d4="4e20"), capsys)
    assert "in a float build (KINEGEN_USE_FLOAT) det J reaches about 1e62" in err
    assert "in double" not in err


def test_ordinary_robots_have_no_range_warning():
    for path in sorted((ROOT / "robots").glob("*.yaml")):
        robot = spec.load(str(path))
        assert geometry.range_warnings(robot, 2.0, path.name) == []


# -- found by the drawn-robot property tests -------------------------------------

def test_no_temporary_is_left_unused_after_cse(tmp_path):
    """A sum re-evaluated by xreplace cancelled the only use of t15 in jacobian_n:
    'unused variable' under -Werror."""
    built = generate(tmp_path, """\
name: cancel
convention: modified
joints:
  - {type: revolute, alpha: 0, a: 0.201, d: 0.9}
  - {type: revolute, alpha: 0, a: -0.058, d: 0.405, offset: -0.317}
  - {type: revolute, alpha: 2.067, a: 0, d: 0}
base: {alpha: -3*pi/4, a: 0.71, theta: 0, d: 0.358}
tool: {alpha: pi, a: -0.779, theta: 0, d: -0.485}
""")
    built.library()


def test_python_arrays_are_float_where_every_entry_is_an_integer(tmp_path):
    """Six coaxial joints: J is all 0 and 1, np.array made it an integer array, and
    jacobian_analytical truncated the floats it wrote into it to 0."""
    rows = "".join("  - {type: revolute, alpha: 0, a: 0, d: 0}\n" for _ in range(6))
    built = generate(tmp_path, f"name: coaxial\nconvention: modified\njoints:\n{rows}")
    module = built.module()
    q = np.array([0.5, 0.4, 0.3, 0.9, 0.2, 0.8])
    assert module.jacobian(q).dtype == float and isinstance(module.jacobian_det(q), float)
    assert np.allclose(module.jacobian_analytical(q)[5], np.ones(6))


def test_a_sum_of_squares_among_other_terms_is_merged(tmp_path):
    """3 c3^2/4 + 3 s3^2/4 + (...)^2 + 1/4 in a Gram entry: the whole sum expanded is
    longer, but the two terms alone merge into 3/4."""
    built = generate(tmp_path, """\
name: gramsum
convention: modified
parameters: {d3: 0.05, l2: d3 + 0.1}
joints:
  - {type: revolute, alpha: 2*pi/3, a: 0, d: -d3}
  - {type: revolute, alpha: -pi/3, a: 0.621, d: 2*d3}
  - {type: revolute, alpha: pi/2, a: 0, d: -0.674}
  - {type: revolute, alpha: pi/3, a: -0.348, d: 2*d3, offset: -3*pi/4}
  - {type: revolute, alpha: 0, a: 0.614, d: -l2}
tool: {xyz: [0.107, -0.464, 0], rpy: [0, -pi/2, pi]}
""")
    assert unreduced_sums(built.files["gramsum.formulas"]) == []


def test_the_report_names_sums_of_joints_past_nine_readably(tmp_path):
    """s9_10 was printed s_{9 10}: neither readable nor read back; now s_{9,10}."""
    rows = "".join("  - {type: prismatic, alpha: pi/2, a: 0.1}\n" for _ in range(8))
    rows += ("  - {type: revolute, alpha: pi/2, a: 0.2, d: 0}\n"
             "  - {type: revolute, alpha: 0, a: 0.3, d: 0}\n")
    built = generate(tmp_path, f"name: tenth\nconvention: modified\njoints:\n{rows}")
    text = built.files["tenth.md"]
    assert r"c_{9,10} = \cos\left(q_{10} + q_{9}\right)" in text and "s_{9 10}" not in text


def test_offsets_with_atan_asin_and_acos_work_in_every_language(tmp_path):
    """Found writing the catalogue (xArm 6): atan(l2/l1) over parameters was emitted as
    a call the C did not define, the Python did not import, the C++ did not bring in."""
    built = generate(tmp_path, """\
name: arcs
convention: modified
parameters: {l1: 0.3, l2: 0.4}
joints:
  - {type: revolute, alpha: 0, a: l1, d: 0, offset: atan(l2/l1)}
  - {type: revolute, alpha: 0, a: l2, d: 0, offset: asin(l1/l2) - acos(l1/l2)}
  - {type: prismatic, alpha: pi/2, a: 0, theta: atan(l1)}
""")
    for defines in ((), ("KINEGEN_USE_FLOAT",)):
        built.library(defines)
    from helpers import compile_cpp_header
    compile_cpp_header(built.out / "arcs.hpp", tmp_path)
    robot, module = Robot(built.path), built.module()
    for q in robot.random_q(np.random.default_rng(4), 20):
        assert np.abs(module.fk(q) - robot.fk(q)).max() < 1e-12


def test_powers_of_square_roots_are_rational_when_reducing(tmp_path):
    """45 deg twists put sqrt(2) in the expansion; sqrt(2)^2 stayed an atom squared, so
    c2^2 m and s2^2 m (printed alike) never paired and a Renaud entry kept both."""
    built = generate(tmp_path, """\
name: roots
convention: standard
angle_unit: deg
parameters: {l1: 0.5}
joints:
  - {type: revolute, alpha: -135, a: -0.39, d: 0.834}
  - {type: revolute, alpha: 45, a: 2*l1, d: 0, offset: -90.57}
  - {type: revolute, alpha: 0, a: l1, d: -l1}
  - {type: revolute, alpha: 180, a: 0, d: -l1, offset: acos(l1) - pi/4}
  - {type: revolute, alpha: 180, a: 0, d: 0}
  - {type: revolute, alpha: 60, a: -0.566, d: 0.356}
""")
    assert unreduced_sums(built.files["roots.formulas"]) == []


def test_products_of_different_square_roots_are_canonical_when_reducing(tmp_path):
    """pi/4 and 2 pi/3 twists: sqrt(3) sqrt(6) stayed two atoms (SymPy writes 3 sqrt(2)),
    and a jacobian_n entry kept sqrt(2) c2^2/2 + sqrt(2) s2^2/2."""
    built = generate(tmp_path, """name: rootprod
convention: standard
parameters: {l1: 0.333, l2: l1 + 0.1, d3: l1/2}
joints:
  - {type: revolute, alpha: pi/4, a: 0, d: -0.051}
  - {type: revolute, alpha: 2*pi/3, a: 0.1 - d3, d: -l2, offset: 0.685}
  - {type: revolute, alpha: 0, a: d3, d: 0, offset: 1.94}
  - {type: revolute, alpha: pi/4, a: 0, d: 0, offset: pi/2 + atan(l1)}
base: {alpha: -pi/3, a: 0, theta: pi/4, d: -0.309}
""")
    assert unreduced_sums(built.files["rootprod.formulas"]) == []


def test_singularity_factors_of_lengths_written_as_numbers_keep_their_units(tmp_path):
    """factor_list scaled a factor of numbers to integer coefficients (9 c2 - 8 s23 for
    0.45 c2 - 0.40 s23): its values, a distance to the singularity, were 20 times too
    large. The anthropomorphic arm's factors are eq. 19.70's (the sign as in the errata)."""
    built = generate(tmp_path, _anthropomorphic("units"))
    module, rng = built.module(), np.random.default_rng(9)
    kinds = [f["kind"] for f in built.meta["singularities"]]
    assert kinds == ["shoulder", "elbow", "wrist"]
    for q in rng.uniform(-math.pi, math.pi, (20, 6)):
        shoulder, elbow, wrist = module.singularity_factors(q)
        assert abs(abs(shoulder) - abs(0.45 * math.cos(q[1]) - 0.40 * math.sin(q[1] + q[2]))) < 1e-12
        assert abs(abs(elbow) - abs(math.cos(q[2]))) < 1e-12
        assert abs(abs(wrist) - abs(math.sin(q[4]))) < 1e-12
    assert sympy.sympify(built.meta["determinant_constant"]) == sympy.Rational(18, 100)


# -- issue 14: bounded work -------------------------------------------------------

GENERIC_6R = """\
name: generic
convention: modified
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0.33}
  - {type: revolute, alpha: 0.3, a: 0.05, d: 0.02}
  - {type: revolute, alpha: 0.7, a: 0.44, d: 0.03}
  - {type: revolute, alpha: 1.1, a: 0.04, d: 0.42}
  - {type: revolute, alpha: 1.3, a: 0, d: 0}
  - {type: revolute, alpha: 0.9, a: 0, d: 0}
"""


def test_det_j_of_generic_twists_is_evaluated_numerically_and_right(tmp_path):
    """A calibrated 6R (every twist generic): the symbolic det J took gigabytes. Past
    the budget it is the LU determinant of Renaud's factor, in every language."""
    built = generate(tmp_path, GENERIC_6R)
    meta = built.meta
    assert meta["determinant"] == "numeric" and meta["singularities"] == []
    assert "singularity_factors" not in meta["functions"]
    assert "evaluates it numerically" in built.files["generic.md"]
    assert "jacobian_det.J[5][5] = " in built.files["generic.formulas"]
    robot, module = Robot(built.path), built.module()
    qs = robot.random_q(np.random.default_rng(3), 20)
    verify.check_python(module, robot, meta, qs)
    header = built.files["generic.h"]
    for precision, defines in (("double", ()), ("float", ("KINEGEN_USE_FLOAT",))):
        verify.check_c(built.library(defines), header, "generic", module, robot, qs, precision,
                       meta)
    from helpers import compile_cpp_header
    compile_cpp_header(built.out / "generic.hpp", tmp_path)


def _generic_chain(n: int) -> str:
    twists = [0.3, 0.7, 1.1, 0.5, 0.9, 1.3, 0.2, 0.6, 1.0, 0.4, 0.8, 1.2, 0.35, 0.75, 1.15, 0.55]
    rows = [f"  - {{type: revolute, alpha: {twists[k]}, a: 0.1, d: 0.05}}" for k in range(n)]
    return "name: chain\nconvention: modified\njoints:\n" + "\n".join(rows) + "\n"


def _naive_tree_size(expr) -> int:
    return 1 + sum(_naive_tree_size(a) for a in expr.args)


def test_tree_size_counts_every_occurrence():
    kin = kinematics.derive(model.build(spec.load(str(ROOT / "robots" / "puma560.yaml"))))
    from generator.algebra.exprtools import tree_size
    assert tree_size(list(kin.fk)) == sum(_naive_tree_size(e) for e in kin.fk)


def test_eight_generic_joints_fit_the_size_budgets(tmp_path):
    path = tmp_path / "chain.yaml"
    path.write_text(_generic_chain(8))
    robot = spec.load(str(path))
    kmodel = model.build(robot)
    split = jacobian.default_split(8)
    pipeline.check_size(robot, kinematics.derive(kmodel), jacobian.derive(kmodel, split, (split[0],)))


def _generate_refused(text: str, tmp_path) -> str:
    """generate's stderr for a robot it must refuse with exit 2, leaving an earlier
    run's output as it was."""
    path = tmp_path / "chain.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    (out / "chain").mkdir(parents=True)
    (out / "chain" / "chain.h").write_text("/* an earlier run's */\n")
    run = subprocess.run([sys.executable, "-m", "generator", "generate", str(path), "--out",
                          str(out)], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert run.returncode == 2, run.stderr
    assert sorted(p.name for p in (out / "chain").iterdir()) == ["chain.h"]
    assert (out / "chain" / "chain.h").read_text() == "/* an earlier run's */\n"
    assert len(run.stderr) < 300
    return run.stderr


@pytest.mark.parametrize("n", [9, 16])
def test_a_chain_past_the_size_budget_is_refused_at_once_and_changes_nothing(n, tmp_path):
    """16 joints with generic twists ran for hours and past 6 GB (12 passed 2.5 GB, 10
    wrote a 53 MB formula file): now exit 2 from the direct kinematics alone."""
    stderr = _generate_refused(_generic_chain(n), tmp_path)
    assert "chain.yaml:4: field 'joints': too large to generate: bTe written out" in stderr
    assert f"(joints 1-{n})" in stderr and "at most about 8 fit" in stderr
    assert run_cli("validate", tmp_path / "chain.yaml") == 2      # validate says so too


def test_a_long_chain_whose_jacobians_are_past_the_budget_is_refused(tmp_path):
    """3 generic twists among 16 joints: bTe is small, its Jacobians written out are
    not (6.8 M nodes; 7 generic of 16 wrote a 508 MB formula file in 3 GB)."""
    rows = [f"  - {{type: revolute, alpha: {t}, a: 0.1, d: 0.05}}" for t in
            ["0.3", "0.7", "1.1"] + ["pi/2", "-pi/2", "0", "pi/2"] * 3 + ["0"]]
    stderr = _generate_refused("name: chain\nconvention: modified\njoints:\n" +
                               "\n".join(rows) + "\n", tmp_path)
    assert "chain.yaml:4: field 'joints': too large to generate: its Jacobians" in stderr
    assert "(joints 1-3)" in stderr


def test_degree_limits_are_the_exact_value_rounded_once(generated):
    """A drawn robot's C ik_numeric returned q4 = 1.0471975511965979 for a 60 deg limit,
    which the oracle, converting 60 * pi / 180 in floats, read as 1 ulp past
    1.0471975511965976: the emitted limits are the exact values (pi/3) correctly rounded
    (the oracle's within_limits now allows 2 ulps). Checked on PUMA 560's limits in deg."""
    import re
    text = (generated / "puma560" / "puma560.c").read_text()
    lows = re.search(r"puma560_seed_low\[6\] = \{ (.*) \};", text).group(1)
    got = [float(x) for x in re.findall(r"PUMA560_R\(([-0-9.e]+)\)", lows)]
    degrees = [j["limits"][0] * 180 / math.pi for j in Robot(ROOT / "robots" / "puma560.yaml").joints]
    want = [float(sympy.N(sympy.Rational(round(d)) * sympy.pi / 180, 40)) for d in degrees]
    assert got == want


# -- float checks near XYZ Euler's gimbal lock --------------------------------------

NOVEL6 = """\
name: novel6
description: a drawn 6R arm, standard DH, offsets on every joint, limits past 180 deg, a tool
convention: standard
angle_unit: deg
joints:
  - {name: axis1, type: revolute, alpha: -90, a: 0.15, d: 0.45, offset: 10, limits: [-200, 200]}
  - {name: axis2, type: revolute, alpha: 0, a: 0.61, d: 0, offset: -90, limits: [-190, 250]}
  - {name: axis3, type: revolute, alpha: -90, a: 0.11, d: 0, offset: 25, limits: [-270, 100]}
  - {name: axis4, type: revolute, alpha: 90, a: 0, d: 0.66, offset: -40, limits: [-350, 350]}
  - {name: axis5, type: revolute, alpha: -90, a: 0, d: 0, offset: 15, limits: [-125, 125]}
  - {name: axis6, type: revolute, alpha: 0, a: 0, d: 0.1, offset: 120, limits: [-360, 360]}
tool: {xyz: [0.01, 0.0, 0.05], rpy: [0, 0, 0]}
"""


def _cos_beta(robot, q):
    rotation = robot.fk(q)[:3, :3]
    return math.hypot(rotation[0, 0], rotation[0, 1])


def _near_gimbal_lock(robot, rng, targets, directions=6):
    """Joint vectors with XYZ Euler's |cos beta| at each target: a q at the lock
    (r00 = r01 = 0 by minimum-norm Gauss-Newton on the NumPy DH product), then
    bisection along a random direction out of it."""
    found = []
    for _ in range(directions):
        q = robot.random_q(rng, 1)[0]
        for _ in range(50):
            f = robot.fk(q)[0, :2]
            if np.abs(f).max() < 1e-14:
                break
            jac = np.array([(robot.fk(q + 1e-7 * e)[0, :2] - robot.fk(q - 1e-7 * e)[0, :2]) / 2e-7
                            for e in np.eye(robot.ndof)]).T
            q = q - np.linalg.pinv(jac) @ f
        assert _cos_beta(robot, q) < 1e-12
        d = rng.normal(size=robot.ndof)
        d /= np.linalg.norm(d)
        for target in targets:
            lo, hi = 0.0, 0.01
            while _cos_beta(robot, q + hi * d) < target:
                lo, hi = hi, hi + 0.01
            for _ in range(60):
                mid = (lo + hi) / 2
                lo, hi = (mid, hi) if _cos_beta(robot, q + mid * d) < target else (lo, mid)
            found.append(q + hi * d)
    return found


def test_float_euler_checks_allow_for_the_conditioning_near_gimbal_lock(tmp_path):
    """check_c held float jacobian_analytical to a flat 10 * 32 n eps * size; this drawn
    arm's missed it at cos beta = 0.0108 (1.1e-3 > 4.9e-4) with the C as accurate as
    float allows: T(phi)^-1's entries go as 1/cos beta and their derivatives as
    1/cos^2 beta, so the angular rows' roundoff does (measured err cos^2 beta / eps
    0.3-5.5 from cos beta 0.3 to 0.011). The bound now grows so (fk_euler's alpha and
    gamma: 1/cos beta); here the C passes it, and misses the flat one."""
    built = generate(tmp_path, NOVEL6)
    robot, module = Robot(built.path), built.module()
    library = built.library(("KINEGEN_USE_FLOAT",))
    qs = _near_gimbal_lock(robot, np.random.default_rng(7), (0.3, 0.03, 0.011))
    header = (built.out / "novel6.h").read_text()
    verify.check_c(library, header, "novel6", module, robot, qs, "float", built.meta)
    import ctypes
    fn = ctypes.CDLL(str(library)).novel6_jacobian_analytical_f32
    fp = ctypes.POINTER(ctypes.c_float)
    flat = 10 * 32 * 6 * verify.FLOAT_EPS * verify.scale(robot)
    worst = 0.0
    for q in qs:
        qa, out = np.ascontiguousarray(q, np.float32), np.zeros(36, np.float32)
        assert fn(qa.ctypes.data_as(fp), out.ctypes.data_as(fp)) == 0
        worst = max(worst, np.abs(out - np.asarray(module.jacobian_analytical(q)).ravel()).max())
    assert worst > flat, (worst, flat)
