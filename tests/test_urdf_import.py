"""`kinegen import`: URDF serial chains as DH robot files.

Oracles: a NumPy product of the URDF's origins and joint motions
(tests/urdf_reference.py, with the import's snaps re-implemented there), and
Pinocchio's own URDF parser (`pin`) on the raw file (within the bound the snaps
allow) and on a copy with the snaps written in (1e-12). The imported file is
read by the NumPy DH product (tests/dh_reference.py); the emitted Python of
each import is checked against Pinocchio too. Round trip: a URDF written from
each shipped robot (and from drawn robot files) imports to the same bTe(q).
"""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, note
from hypothesis import strategies as st

import urdf_reference
import verify
from conftest import ROOT
from dh_reference import Robot
from robotgen import generate
from strategies import budget, drawn_file, robot_files
from generator.errors import SpecError
from generator.spec import load, urdf_import

import pinocchio as pin  # noqa: E402  (the test extra: a missing peer fails, never skips)

DATA = ROOT / "tests" / "data" / "urdf"
# file, --base, --tip, joints
REAL = [("ur3_robot", None, "tool0", 6), ("ur5_robot", "base", "tool0", 6),
        ("ur10_robot", None, "ee_link", 6), ("panda", None, "panda_hand_tcp", 7),
        ("kinova", None, "j2s6s200_end_effector", 6), ("xarm7", None, None, 7),
        ("z1", None, None, 7), ("so100", None, None, 6), ("so101", None, "gripper_frame_link", 5),
        ("finger_edu", None, None, 3), ("double_pendulum", None, None, 2), ("TwoDofs", None, None, 2),
        ("talos_left_arm", None, "gripper_left_base_link", 6),
        ("baxter", "torso", "left_gripper", 7)]
SAMPLES = 1000


def _import(path, tmp_path, base=None, tip=None, convention="modified", tag=""):
    options = urdf_import.ImportOptions(base=base, tip=tip, convention=convention)
    imported = urdf_import.import_urdf(str(path), options)
    out = tmp_path / f"{Path(path).stem}{tag}_{convention}.yaml"
    out.write_text(imported.text)
    return out, imported


def _pin_fk(path, chain: urdf_reference.Chain, qs) -> np.ndarray:
    """bTtip by Pinocchio (continuous joints as (cos, sin) pairs)."""
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    out = []
    for qc in qs:
        q = pin.neutral(model)
        for value, joint in zip(qc, chain.moving):
            jm = model.joints[model.getJointId(joint["name"])]
            if jm.nq == 2:
                q[jm.idx_q], q[jm.idx_q + 1] = math.cos(value), math.sin(value)
            else:
                q[jm.idx_q] = value
        pin.framesForwardKinematics(model, data, q)
        base = pin.SE3.Identity() if chain.base == model.frames[0].name else \
            data.oMf[model.getFrameId(chain.base)]
        out.append((base.inverse() * data.oMf[model.getFrameId(chain.tip)]).homogeneous)
    return np.array(out)


def _qs(chain: urdf_reference.Chain, seed=0, count=SAMPLES):
    rng = np.random.default_rng(seed)
    q = np.empty((count, chain.ndof))
    for k, j in enumerate(chain.moving):
        low, high = j["limits"] if j["limits"] and j["limits"][0] < j["limits"][1] else (-4.0, 4.0)
        q[:, k] = rng.uniform(low, high, count)
    return q


@pytest.mark.parametrize("convention", ["modified", "standard"])
@pytest.mark.parametrize("case", REAL, ids=[c[0] for c in REAL])
def test_a_real_urdf_imports_to_the_same_chain(case, convention, tmp_path):
    name, base, tip, ndof = case
    path = DATA / f"{name}.urdf"
    written, imported = _import(path, tmp_path, base, tip, convention)
    robot = Robot(written)
    assert robot.ndof == ndof and robot.convention == convention
    raw = urdf_reference.Chain(path, base, tip)
    snapped = urdf_reference.Chain(path, base, tip, snapped=True)
    qs = _qs(raw)
    got = robot.fk_batch(qs)
    scale = raw.reach()
    assert np.abs(got - np.array([snapped.fk(q) for q in qs])).max() < 1e-12 * scale
    copy = tmp_path / f"{name}_snapped.urdf"
    urdf_reference.snapped_copy(path, copy)
    assert np.abs(got - _pin_fk(copy, snapped, qs)).max() < 1e-12 * scale
    assert np.abs(got - _pin_fk(path, raw, qs)).max() < raw.snap_bound()
    # limits as the URDF gives them; continuous joints and [0, 0] without
    for j, u in zip(robot.joints, raw.moving):
        want = u["limits"] if u["limits"] and u["limits"][0] < u["limits"][1] else None
        assert j["limits"] == (pytest.approx(want, abs=1e-15) if want else None)
    assert bool(imported.snaps) == (raw.snap_bound() > 1e-12)


EMITTED = ["ur10_robot", "panda", "kinova", "xarm7", "z1", "so101", "finger_edu", "baxter"]


@pytest.mark.parametrize("name", EMITTED)
def test_the_emitted_code_of_an_imported_urdf_matches_pinocchio(name, tmp_path):
    base, tip = next((c[1], c[2]) for c in REAL if c[0] == name)
    path = DATA / f"{name}.urdf"
    written, _ = _import(path, tmp_path, base, tip)
    built = generate(tmp_path / "out", written.read_text())
    module, robot = built.module(), Robot(built.path)
    snapped = urdf_reference.Chain(path, base, tip, snapped=True)
    copy = tmp_path / "snapped.urdf"
    urdf_reference.snapped_copy(path, copy)
    qs = _qs(snapped, seed=3)
    got = np.array([module.fk(q) for q in qs])
    assert np.abs(got - _pin_fk(copy, snapped, qs)).max() < 1e-12 * snapped.reach()
    verify.check_python(module, robot, built.meta, qs[:6])


def test_an_imported_ur5_is_the_published_table_and_as_short(tmp_path):
    """From UR's controller frame `base` (a fixed child of base_link, climbed up) to the
    flange tool0: the maker's standard DH table (robots/ur5.yaml), as cheap to compute."""
    written, _ = _import(DATA / "ur5_robot.urdf", tmp_path, "base", "tool0", "standard")
    mine_robot, published = Robot(written), Robot(ROOT / "robots" / "ur5.yaml")
    assert mine_robot.data.get("base") is None and mine_robot.data.get("tool") is None
    for ours, theirs in zip(mine_robot.joints, published.joints):
        for key in ("alpha", "a", "d", "offset"):
            assert ours[key] == pytest.approx(theirs[key], abs=1e-15), key
    built = generate(tmp_path / "out", written.read_text())
    mine = built.meta["functions"]
    shipped = json.loads((ROOT / "generated" / "ur5" / "ur5.json").read_text())["functions"]
    assert mine.keys() == shipped.keys()
    for function in shipped:
        ours, theirs = mine[function], shipped[function]
        assert sum(ours.values()) <= sum(theirs.values()), (function, ours, theirs)


SHIPPED = sorted((ROOT / "robots").glob("*.yaml")) + sorted((ROOT / "robots" / "catalog").glob("*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_a_urdf_written_from_a_shipped_robot_imports_to_the_same_bte(path, tmp_path):
    original = Robot(path)
    qs = original.random_q(np.random.default_rng(5), SAMPLES)
    want = original.fk_batch(qs)
    # axis z in every joint frame, then frames turned by quarter turns (axes -z, x, -y...)
    quarter = urdf_reference.turns(original.ndof, np.random.default_rng(len(path.stem)), False)
    for tag, turned in (("", None), ("_turned", quarter)):
        urdf = tmp_path / f"{path.stem}{tag}.urdf"
        urdf.write_text(urdf_reference.urdf_text(original, turned=turned))
        chain = urdf_reference.Chain(urdf)
        assert np.abs(_pin_fk(urdf, chain, qs) - want).max() < 1e-12 * verify.scale(original)
        for convention in ("modified", "standard"):
            written, imported = _import(urdf, tmp_path, convention=convention, tag=tag)
            assert not imported.snaps       # exact quarter turns are written as such
            assert np.abs(Robot(written).fk_batch(qs) - want).max() < 1e-12 * verify.scale(original)


@budget(60)
@given(drawn=robot_files(max_joints=16), frames=st.sampled_from(["z", "quarter", "generic"]),
       seed=st.integers(0, 2 ** 16))
def test_a_urdf_written_from_a_drawn_robot_imports_to_the_same_bte(drawn, frames, seed,
                                                                    tmp_path_factory):
    """Joint frames with axis z, turned by quarter turns (axes along -z, x, ...) or by
    any rotation (axes in any direction)."""
    directory, path = drawn_file(tmp_path_factory, drawn, "urdf")
    original = Robot(path)
    turned = None if frames == "z" else urdf_reference.turns(
        original.ndof, np.random.default_rng(seed), frames == "generic")
    urdf = directory / "robot.urdf"
    urdf.write_text(urdf_reference.urdf_text(original, turned=turned))
    note(urdf.read_text())
    q = original.random_q(np.random.default_rng(len(path.read_text())), 200)
    for convention in ("modified", "standard"):
        written, imported = _import(urdf, directory, convention=convention)
        note(written.read_text())
        error = np.abs(Robot(written).fk_batch(q) - original.fk_batch(q)).max()
        assert error < 1e-12 * verify.scale(original) + _listed(imported, original), error


def _listed(imported, robot) -> float:
    """What the listed snaps may move the tip by: each length, each angle times the
    reach. Axes a few 1e-4 rad from parallel leave the feet of their normal to within
    ~1e-16 L / angle^2 in the URDF's own numbers (3.5e-11 m at 3.5e-4 rad): the import
    then snaps such a d to 0, and says so."""
    total = 0.0
    for line in imported.snaps:
        size, unit = re.search(r"\(([0-9.e+-]+) (m|rad)\)$", line).groups()
        assert float(size) <= (1e-9 if unit == "m" else 1e-5), line     # within the tolerances
        total += float(size) * (1.0 if unit == "m" else robot.reach())
    return 1.01 * total


# -- names, snaps and the command line ---------------------------------------------


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "generator", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd or ROOT, timeout=120)


def test_import_writes_the_robot_file_on_stdout_and_snaps_on_stderr():
    run = _cli("import", DATA / "xarm7.urdf")
    assert run.returncode == 0, run.stderr
    text = run.stdout
    assert text.startswith("# Imported by `kinegen import` from xarm7.urdf")
    sha = __import__("hashlib").sha256((DATA / "xarm7.urdf").read_bytes()).hexdigest()
    assert sha in text
    snaps = [l for l in run.stderr.splitlines() if l.startswith("kinegen: snapped:")]
    assert snaps and all(s.split("snapped: ")[1] in text for s in snaps)
    assert re.search(r"1\.5708 -> pi/2 \(3\.7e-06 rad\)", run.stderr)
    # lengths are named parameters, as in the chapter; angles exact
    assert re.search(r"^  d1: 0\.267$", text, re.M) and "alpha: -pi/2" in text
    assert "1.5708" not in text.split("name:")[1]


def test_import_names_a_robot_and_joints_validly(tmp_path):
    """<robot name="panda">'s joints panda_joint1... would be in the API's namespace."""
    out = tmp_path / "panda.yaml"
    run = _cli("import", DATA / "panda.urdf", "--tip", "panda_hand_tcp", "-o", out)
    assert run.returncode == 0, run.stderr
    text = out.read_text()
    assert "name: panda\n" in text
    assert [m for m in re.findall(r"name: (\w+), type", text)] == [f"joint{k}" for k in range(1, 8)]
    for line in ("kinegen validate", ):
        assert _cli("validate", out).returncode == 0


def test_continuous_joints_get_no_limits_and_lower_equal_upper_none(tmp_path):
    written, _ = _import(DATA / "double_pendulum.urdf", tmp_path)
    assert "limits" not in written.read_text().split("joints:")[1]


@pytest.mark.parametrize("args, message", [
    ([], "3 leaf links below 'world' (base, ee_link, tool0): choose the tip with --tip"),
    (["--tip", "nowhere"], "no link 'nowhere' in the URDF"),
    (["--base", "tool0", "--tip", "base_link"], "the tip 'base_link' is not below the base 'tool0'"),
    (["--tip", "tool0", "--name", "Bad-Name"], "'Bad-Name' cannot name a robot"),
])
def test_bad_chain_choices_exit_2_and_write_nothing(args, message, tmp_path):
    out = tmp_path / "out.yaml"
    run = _cli("import", DATA / "ur5_robot.urdf", *args, "-o", out)
    assert run.returncode == 2 and message in run.stderr, run.stderr
    assert not out.exists()


CORPUS = ROOT / "tests" / "corpus_urdf"
HOSTILE = {
    "billion-laughs.urdf": "refused XML",
    "xxe.urdf": "refused XML",
    "dtd.urdf": "refused XML",
    "malformed.urdf": "invalid XML",
    "not-a-robot.urdf": "the root element must be <robot>",
    "no-links.urdf": "the robot has no <link>",
    "missing-link.urdf": ":6: joint j1, field 'child': child link 'ghost' is not a <link>",
    "duplicate-link.urdf": ":4: duplicate link name 'a' (first on line 3)",
    "duplicate-joint.urdf": ":10: joint j1: duplicate joint name (first on line 6)",
    "cycle.urdf": "is on a cycle of links",
    "two-parents.urdf": "has two parents",
    "nan.urdf": ":9: joint j1, field 'xyz': <origin xyz> holds a non-finite value",
    "infinite-limit.urdf": "field 'lower': <limit lower> holds a non-finite value",
    "non-numeric.urdf": "field 'rpy': <origin rpy> is not a list of numbers",
    "short-xyz.urdf": "<origin xyz> needs 3 numbers",
    "zero-axis.urdf": "field 'axis': the axis (0.0, 0.0, 0.0) is zero",
    "floating.urdf": "a floating joint is not a DH joint",
    "planar.urdf": "a planar joint is not a DH joint",
    "mimic.urdf": "mimic joints are not supported",
    "bad-type.urdf": "type 'hinge' is not one of",
    "reversed-limits.urdf": "<limit> needs lower < upper",
    "no-limit.urdf": "a revolute joint needs <limit",
    "only-fixed.urdf": "no revolute, continuous or prismatic joint",
    "two-roots.urdf": "2 root links (a, b): choose one with --base",
    "empty.urdf": "invalid XML",
}


@pytest.mark.parametrize("name", sorted(HOSTILE))
def test_a_hostile_urdf_exits_2_with_a_located_error_and_writes_nothing(name, tmp_path):
    out = tmp_path / "out.yaml"
    for command in (["import", CORPUS / name, "-o", out],
                    ["generate", CORPUS / name, "--out", tmp_path / "gen"]):
        run = _cli(*command)
        assert run.returncode == 2, (command, run.stdout, run.stderr)
        assert HOSTILE[name] in run.stderr and name in run.stderr, run.stderr
        assert "Traceback" not in run.stderr
    assert not out.exists() and not (tmp_path / "gen").exists()


def test_the_corpus_is_what_the_table_names():
    assert sorted(p.name for p in CORPUS.glob("*.urdf")) == sorted(HOSTILE)


def test_an_xxe_file_is_not_read(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOPSECRET")
    urdf = tmp_path / "xxe.urdf"
    urdf.write_text(f'<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY x SYSTEM "file://{secret}">]>\n'
                    '<robot name="r"><link name="&x;"/></robot>\n')
    run = _cli("import", urdf)
    assert run.returncode == 2 and "TOPSECRET" not in run.stdout + run.stderr


def test_generate_takes_a_urdf_and_check_and_diff_regenerate_it_the_same(tmp_path):
    out = tmp_path / "gen"
    urdf = DATA / "ur5_robot.urdf"
    run = _cli("generate", urdf, "--base", "base", "--tip", "tool0", "--convention", "standard",
               "--out", out)
    assert run.returncode == 0, run.stderr
    meta = json.loads((out / "ur5" / "ur5.json").read_text())
    assert meta["source"] == "ur5_robot.urdf"
    assert meta["sha256"] == __import__("hashlib").sha256(urdf.read_bytes()).hexdigest()
    assert meta["overrides"]["urdf"] == {"base": "base", "tip": "tool0", "convention": "standard"}
    assert meta["convention"] == "standard"
    assert "from ur5_robot.urdf (sha256 " in (out / "ur5" / "ur5.h").read_text()
    check = _cli("check", urdf, "--out", out)          # the recorded options
    assert check.returncode == 0 and "up to date" in check.stdout, check.stdout + check.stderr
    stale = _cli("check", urdf, "--tip", "ee_link", "--out", out)
    assert stale.returncode == 1
    for old, new in ((urdf, out / "ur5"), (out / "ur5", urdf)):
        diff = _cli("diff", old, new)
        assert diff.returncode == 0 and "0 changed" in diff.stdout, diff.stdout + diff.stderr
    # the same robot through the intermediate file: the same code
    written = tmp_path / "ur5.yaml"
    assert _cli("import", urdf, "--base", "base", "--tip", "tool0", "--convention", "standard",
                "-o", written).returncode == 0
    assert _cli("validate", written).returncode == 0
    diff = _cli("diff", written, out / "ur5")
    assert diff.returncode == 0 and " 0 changed" in diff.stdout


@pytest.mark.parametrize("case", REAL, ids=[c[0] for c in REAL])
def test_without_snaps_a_real_urdf_imports_to_its_raw_chain(case, tmp_path):
    """--snap-angle 0 --snap-length 0: the numbers as written. Axes within 1e-9 rad of
    parallel are still parallel rows (their normal would lie kilometres away): the
    self-check's bound, 1e-9 of the reach; where nothing is listed, 1e-12."""
    name, base, tip, _ = case
    path = DATA / f"{name}.urdf"
    imported = urdf_import.import_urdf(str(path), urdf_import.ImportOptions(
        base=base, tip=tip, snap_angle=0, snap_length=0))
    written = tmp_path / "raw.yaml"
    written.write_text(imported.text)
    raw = urdf_reference.Chain(path, base, tip)
    qs = _qs(raw, seed=7, count=300)
    error = np.abs(Robot(written).fk_batch(qs) - _pin_fk(path, raw, qs)).max()
    assert error < (1e-12 if not imported.snaps else 1e-9) * raw.reach(), (error, imported.snaps)


def _chain_urdf(path: Path, count: int, rpy: str = "0 0 0", axis: str = "0 0 1") -> Path:
    lines = ['<robot name="chain">', '  <link name="l0"/>']
    for i in range(count):
        lines += [f'  <link name="l{i + 1}"/>',
                  f'  <joint name="j{i + 1}" type="continuous"><parent link="l{i}"/>'
                  f'<child link="l{i + 1}"/><origin xyz="0.1 0 0" rpy="{rpy}"/>'
                  f'<axis xyz="{axis}"/></joint>']
    path.write_text("\n".join(lines + ["</robot>"]) + "\n")
    return path


def test_a_chain_of_more_than_16_moving_joints_is_refused(tmp_path):
    run = _cli("import", _chain_urdf(tmp_path / "long.urdf", 17))
    assert run.returncode == 2 and "has 17 moving joints; at most 16" in run.stderr


def test_warnings_about_a_urdf_name_the_file_import_writes(tmp_path):
    """Three coincident axes (x, twisted about x): the rank warning, located in the
    robot file `kinegen import` writes, not at a line of the URDF."""
    urdf = _chain_urdf(tmp_path / "coincident.urdf", 3, rpy="1.5707 0 0", axis="1 0 0")
    run = _cli("validate", urdf)
    assert run.returncode == 0, run.stderr
    assert f"{urdf} (as `kinegen import` writes it):" in run.stderr
    assert "rank 1 < 3 at every configuration" in run.stderr
    assert "j1_joint" in run.stderr          # j1 is a Bessel function of <math.h>


def test_numbers_are_written_as_python_writes_them(tmp_path):
    text = urdf_import.import_urdf(str(DATA / "so101.urdf"),
                                   urdf_import.ImportOptions(tip="gripper_frame_link")).text
    assert "velocity: 10}" in text and "1e1" not in text
    for number in re.findall(r"(?<![\w.])-?\d[\d.]*(?:e-?\d+)?(?![\w.])", text.split("name:", 1)[1]):
        python = repr(float(number))        # Python's shortest form that reads back
        assert number == python.removesuffix(".0").replace("e-0", "e-").replace("e+", "e")


def test_regression_nearly_parallel_intersecting_axes_import_to_1e_15(tmp_path):
    """Axes 1 and 2 0.18 deg apart and meeting (a2 = 0): the feet of their normal by
    1 - (u1.u2)^2 lost 2.4e-12 m (the suite's first run of the drawn check); by the
    cross product 3e-15."""
    text = ("name: drawn\nconvention: modified\nangle_unit: deg\nparameters:\n  l1: 0.183\njoints:\n"
            "  - {type: revolute, alpha: -135, a: 0.883, d: -l1}\n"
            "  - {type: prismatic, alpha: 0.18, a: 0, theta: 45, limits: [0.1, 0.4]}\n"
            "  - {type: revolute, alpha: -135, a: l1 + 0.05, d: 0.183, offset: 180}\n")
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    original = Robot(path)
    urdf = tmp_path / "robot.urdf"
    urdf.write_text(urdf_reference.urdf_text(original))
    q = original.random_q(np.random.default_rng(0), 500)
    for convention in ("modified", "standard"):
        written, _ = _import(urdf, tmp_path, convention=convention)
        error = np.abs(Robot(written).fk_batch(q) - original.fk_batch(q)).max()
        assert error < 2e-14 * verify.scale(original), error


_SMALL = (DATA / "double_pendulum.urdf").read_text()


@budget(200)
@given(cut=st.integers(0, len(_SMALL)), length=st.integers(0, 40),
       insert=st.text(alphabet='<>/="&;!- \n0123456789.eEnaifNxyzrp', max_size=30))
def test_any_mangled_urdf_imports_or_gets_a_located_error(cut, length, insert, tmp_path_factory):
    """A real URDF with a stretch cut out and other text put in: a robot file that
    matches its chain, or a SpecError naming the file, never another exception."""
    text = _SMALL[:cut] + insert + _SMALL[cut + length:]
    note(text)
    path = tmp_path_factory.mktemp("mangled") / "mangled.urdf"
    path.write_text(text)
    try:
        imported = urdf_import.import_urdf(str(path))
    except SpecError as exc:
        assert str(exc).startswith(str(path)), exc
        return
    written = path.with_suffix(".yaml")
    written.write_text(imported.text)
    chain = urdf_reference.Chain(path, snapped=True)
    q = _qs(chain, count=20)
    assert np.abs(Robot(written).fk_batch(q) - np.array([chain.fk(x) for x in q])).max() < 1e-12 * chain.reach()


# -- found by review (each once an exit 3, a refused valid URDF or a file that would
# not read back) ---------------------------------------------------------------------


def _two_joints(name="r", first="j1", second="j2", xyz="0.1 0 0.2", rpy="0 0 0", axis="0 1 0",
                link="l0") -> str:
    return (f'<robot name="{name}">\n  <link name="{link}"/>\n  <link name="l1"/>\n'
            f'  <link name="l2"/>\n'
            f'  <joint name="{first}" type="continuous"><parent link="{link}"/><child link="l1"/>'
            f'<axis xyz="0 0 1"/></joint>\n'
            f'  <joint name="{second}" type="continuous"><parent link="l1"/><child link="l2"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/></joint>\n</robot>\n')


def test_regression_a_name_outside_the_bmp_reads_back_and_generates(tmp_path):
    urdf = tmp_path / "emoji.urdf"
    urdf.write_text(_two_joints(name="arm \U0001f916"), encoding="utf-8")
    written, _ = _import(urdf, tmp_path)
    robot = load(str(written))
    assert robot.description.startswith("arm \U0001f916 ")
    out = tmp_path / "out"
    assert _cli("generate", written, "--out", out).returncode == 0
    assert "arm \U0001f916" in (out / "arm" / "arm.md").read_text(encoding="utf-8")


@pytest.mark.parametrize("field, origin", [("xyz", dict(xyz="1e300 0 0")), ("xyz", dict(xyz="0 2e6 0")),
                                           ("rpy", dict(rpy="1e300 0 0")), ("rpy", dict(rpy="0 1e20 0"))])
def test_regression_huge_origins_are_refused_not_a_crash_or_a_silent_snap(field, origin, tmp_path):
    urdf = tmp_path / "huge.urdf"
    urdf.write_text(_two_joints(**origin))
    run = _cli("import", urdf)
    assert run.returncode == 2 and f"huge.urdf:6: joint j2, field '{field}'" in run.stderr, run.stderr
    assert "beyond" in run.stderr


def test_regression_an_axis_of_1e300s_is_normalised():
    robot = urdf_import.urdf_source._Reader("x.urdf").robot(
        _two_joints(axis="0 1e300 1e300").encode())
    assert robot.joints[1].axis == pytest.approx((0, 2 ** -0.5, 2 ** -0.5), abs=1e-15)


def test_regression_nearly_parallel_axes_without_snaps_are_refused_by_name(tmp_path):
    """A tilt of 1e-8 rad: a common normal 1e8 times away, the self-check's exit 3."""
    urdf = tmp_path / "tilt.urdf"
    urdf.write_text(_two_joints(axis="0 1e-8 1"))
    run = _cli("import", urdf, "--snap-angle", "0", "--snap-length", "0")
    assert run.returncode == 2, run.stderr
    assert "tilt.urdf:6: joint j2, field 'axis': the axes of joints 'j1' and 'j2' are 1e-08 rad " \
           "from parallel" in run.stderr
    assert _cli("import", urdf).returncode == 0        # snapped: the component 1e-8 is 0


def test_regression_line_breaks_in_urdf_names_stay_in_their_comment(tmp_path):
    urdf = tmp_path / "breaks.urdf"
    urdf.write_text(_two_joints(link="l0&#10;x: 1").replace(
        "</robot>", '  <link name="side"/>\n  <joint name="s&#x2028;y: 2" type="fixed">'
                    '<parent link="l1"/><child link="side"/></joint>\n</robot>'))
    out = tmp_path / "breaks.yaml"
    run = _cli("import", urdf, "--tip", "l2", "-o", out)
    assert run.returncode == 0, run.stderr
    assert _cli("validate", out).returncode == 0
    assert "# Ignored branches (joints off the chain): s y: 2." in out.read_text()


def test_regression_a_robot_named_like_a_length_renames_the_parameter(tmp_path):
    urdf = tmp_path / "d1.urdf"
    urdf.write_text(_two_joints(name="d1", xyz="0.1 0 0.2", axis="1 0 0"))
    written, _ = _import(urdf, tmp_path)
    robot = load(str(written))          # d1 would be in robot d1's API namespace
    assert robot.name == "d1" and [p.name for p in robot.parameters] == ["p_d1", "d2"]
