"""`kinegen diff`: verdicts against an oracle that never reads a formula file.

The oracle generates both versions of a robot, loads their emitted Python and
evaluates every function at random configurations: an entry whose values
differ has changed in meaning, any other has not. The diff reaches its
verdicts from the `.formulas` text alone (its own parser, normal forms and
sampling), so the two can disagree.
"""

from __future__ import annotations

import re
import shutil

import numpy as np
import pytest

from conftest import ROOT, SHIPPED, TEST_ROBOTS, load_module, robot_id, run_cli
from generator import pipeline, spec
from generator.formulas import compare, reader, writer

LABEL = re.compile(r"^(\w+)\.(\w+)((?:\[\d+\])*)$")


def _variant(tmp_path, name: str, edit=None) -> tuple:
    """A robot file rewritten by `edit`, its formula file and its emitted Python."""
    source = (ROOT / "robots" / f"{name}.yaml").read_text()
    text = edit(source) if edit else source
    assert edit is None or text != source, "the edit did not apply"
    path = tmp_path / f"{name}_{abs(hash(text)) % 10**8}.yaml"
    path.write_text(text)
    robot = spec.load(str(path))
    files = pipeline.run(robot).files
    module_path = tmp_path / f"{robot.name}_{path.stem}.py"
    module_path.write_text(files[f"{robot.name}.py"])
    return (path, reader.read(files[f"{robot.name}.formulas"], str(path)),
            load_module(module_path))


def _oracle_changed(formulas, module_a, module_b, ndof: int) -> set[str]:
    """Labels whose emitted values differ between the two versions at random q."""
    outputs: dict[str, list[str]] = {}
    for label in formulas.entries:
        fn, out, _ = LABEL.match(label).groups()
        outputs.setdefault(fn, [])
        if out not in outputs[fn]:
            outputs[fn].append(out)
    changed = set()
    rng = np.random.default_rng(7)
    for q in rng.uniform(-np.pi, np.pi, (12, ndof)):
        results = {}
        for label in formulas.entries:
            fn, out, index = LABEL.match(label).groups()
            if fn not in results:
                results[fn] = (getattr(module_a, fn)(q), getattr(module_b, fn)(q))
            pair = []
            for value in results[fn]:
                if isinstance(value, tuple):
                    value = value[outputs[fn].index(out)]
                idx = tuple(int(i) for i in re.findall(r"\d+", index))
                pair.append(float(np.asarray(value)[idx]) if idx else float(value))
            if abs(pair[0] - pair[1]) > 1e-12 * (1 + abs(pair[0])):
                changed.add(label)
    return changed


def _verdicts(result: compare.RobotDiff, *statuses) -> set[str]:
    return {v.label for v in result.verdicts if v.status in statuses}


@pytest.mark.parametrize("robot, parameter", [("anthropomorphic", "l3"), ("stanford", "d2"),
                                              ("stanford", "d6"), ("puma560", "a3")])
def test_one_parameter_changes_exactly_the_entries_that_depend_on_it(tmp_path, robot, parameter):
    def bump(text):
        return re.sub(rf"(?m)^(  {parameter}: )([0-9.]+)",
                      lambda m: f"{m.group(1)}{float(m.group(2)) + 0.05!r}", text, count=1)
    _, old, module_old = _variant(tmp_path, robot)
    _, new, module_new = _variant(tmp_path, robot, bump)
    expected = _oracle_changed(old, module_old, module_new, len(old.joints))
    result = compare.compare(old, new)
    assert 0 < len(expected) < len(old.entries)
    assert _verdicts(result, compare.CHANGED) == expected
    assert _verdicts(result, compare.IDENTICAL) == set(old.entries) - expected
    assert all(v.how == "symbolic" and v.deviation > 1e-3 for v in result.verdicts
               if v.status == compare.CHANGED)
    assert result.definitions and all(line.startswith("param ") for line in result.definitions)


FIRST_JOINT = "  - {type: revolute, alpha: 0,     a: 0,  d: 0,  limits: [-pi, pi]}\n"
SAME_ROBOT = [
    # joint 1's angle offset pi/3 moved into the base as a yaw of pi/3
    ("rotation", lambda t: t.replace(FIRST_JOINT, FIRST_JOINT.replace("d: 0,", "d: 0, offset: pi/3,"), 1),
     lambda t: t.replace("joints:", "base: {xyz: [0, 0, 0], rpy: [0, 0, pi/3]}\njoints:")),
    # joint 1's d = 0.3 moved into the base as a lift of 0.3 m, with an irrational yaw too
    ("translation", lambda t: t.replace(FIRST_JOINT, FIRST_JOINT.replace("d: 0,", "d: 0.3, offset: 0.4,"), 1),
     lambda t: t.replace("joints:", "base: {xyz: [0, 0, 0.3], rpy: [0, 0, 0.4]}\njoints:")),
]
WORLD_FUNCTIONS = ("fk", "jacobian", "kinematics", "jacobian_det", "singularity_factors",
                   "jacobian_renaud", "jacobian_frame3")


@pytest.mark.parametrize("case, edit_old, edit_new", SAME_ROBOT, ids=[c[0] for c in SAME_ROBOT])
def test_an_offset_moved_into_the_base_is_equivalent(tmp_path, case, edit_old, edit_new):
    path_old, old, module_old = _variant(tmp_path, "anthropomorphic", edit_old)
    path_new, new, module_new = _variant(tmp_path, "anthropomorphic", edit_new)
    result = compare.compare(old, new)
    # frame 0 itself moved, so what is expressed in it (0Tn, 0T1, 0Jn) does change:
    expected = _oracle_changed(old, module_old, module_new, 6)
    assert _verdicts(result, compare.CHANGED) == expected
    assert {label.split(".")[0] for label in expected} <= {
        "fk_0n", "link_transforms", "link_inverses", "jacobian_n"}
    world = [v for v in result.verdicts if v.label.split(".")[0] in WORLD_FUNCTIONS]
    assert all(v.status in (compare.IDENTICAL, compare.EQUIVALENT) for v in world)
    assert any(v.label.startswith("fk.T[0]") and v.status == compare.EQUIVALENT for v in world)
    assert {v.how for v in world if v.status == compare.EQUIVALENT} == {"symbolic"}
    only = ",".join(WORLD_FUNCTIONS)
    assert run_cli("diff", path_old, path_new, "--only", only) == 0
    assert run_cli("diff", path_old, path_new) == 1


def _file(text: str, joints="joint q1 revolute\njoint q2 prismatic\n"):
    return reader.read(joints + "param l = 0.5  # 1/2\ntrig c1 = cos(q1)\n"
                       "trig s1 = sin(q1)\n" + text, "test.formulas")


@pytest.mark.parametrize("old, new, status, how", [
    ("f.x = c1**2", "f.x = 1 - s1**2", compare.EQUIVALENT, "symbolic"),
    ("f.x = l*c1*s1**3", "f.x = (1 - c1**2)*s1*c1/2", compare.EQUIVALENT, "symbolic"),
    ("f.x = q2*l", "f.x = q2/2", compare.EQUIVALENT, "symbolic"),
    ("f.x = c1*s1", "f.x = cos(q1)*sin(q1)", compare.EQUIVALENT, "symbolic"),
    ("f.x = c1*sqrt(3)/2", "f.x = c1*sqrt(3)*sqrt(3)/(2*sqrt(3))", compare.EQUIVALENT, "symbolic"),
    ("f.x = sqrt(c1**2 + s1**2)", "f.x = 1", compare.EQUIVALENT, "numeric"),
    ("f.x = atan2(s1, c1)", "f.x = atan2(2*s1, 2*c1)", compare.EQUIVALENT, "numeric"),
    ("f.x = c1", "f.x = c1 + 1/1000000000000000", compare.CHANGED, "symbolic"),
    ("f.x = sqrt(1 + c1**2)", "f.x = sqrt(1 + c1**2) + q2/1000", compare.CHANGED, "numeric"),
    # NaN at the same samples on both sides (sqrt of a negative) agrees ...
    ("f.x = sqrt(c1 - 1/2)", "f.x = sqrt(2*c1 - 1)/sqrt(2)", compare.EQUIVALENT, "numeric"),
    # One huge value near a singularity must not hide a 1 mm change elsewhere.
    ("f.x = s1/(c1 - q2)**2 + c1*l", "f.x = s1/(c1 - q2)**2 + c1*(l + 1/1000)",
     compare.CHANGED, "numeric"),
])
def test_verdict_and_how_it_was_reached(old, new, status, how):
    (verdict,) = compare.compare(_file(old + "\n"), _file(new + "\n")).verdicts
    assert (verdict.status, verdict.how) == (status, how)
    if status == compare.CHANGED:
        assert verdict.deviation > 0 and len(verdict.where) == 2


def test_finite_on_one_side_only_is_a_change_and_says_where():
    old, new = _file("f.x = sqrt(c1 - 1/2)\n"), _file("f.x = sqrt((c1 - 1/2)**2)\n")
    (verdict,) = compare.compare(old, new).verdicts
    assert verdict.status == compare.CHANGED and "not finite on the old side only" in verdict.note
    assert np.cos(verdict.where[0]) < 0.5            # where the old one is NaN
    # NaN everywhere on both sides proves nothing: a change, for a person to look at.
    (verdict,) = compare.compare(_file("f.x = sqrt(-1 - c1**2)\n"),
                                 _file("f.x = sqrt(-2 - c1**2)\n")).verdicts
    assert verdict.status == compare.CHANGED and verdict.note.startswith("undecided")


def test_the_reported_deviation_is_the_largest_over_the_samples():
    old = _file("f.x = s1/(c1 - q2)**2 + c1*l\n")
    new = _file("f.x = s1/(c1 - q2)**2 + c1*(l + 1/1000)\n")
    (verdict,) = compare.compare(old, new).verdicts
    points = compare.samples(old, new)
    expected = np.abs(np.cos(points[:, 0])).max() / 1000        # the change is c1/1000
    assert verdict.deviation == pytest.approx(expected, rel=1e-6)
    assert abs(np.cos(verdict.where[0])) / 1000 == pytest.approx(expected, rel=1e-6)


def test_a_joint_revolute_on_either_side_is_sampled_over_a_full_turn():
    revolute, prismatic = _file("f.x = c1\n"), _file("f.x = q1\n", "joint q1 prismatic\n"
                                                                "joint q2 prismatic\n")
    for a, b in ((revolute, prismatic), (prismatic, revolute)):
        assert np.abs(compare.samples(a, b)[:, 0]).max() > 3.0
    assert np.abs(compare.samples(prismatic, prismatic)[:, 0]).max() <= 1.0


def test_joints_are_compared_by_position_not_name():
    renamed = "joint theta1 revolute\njoint d2 prismatic\n"
    old = _file("f.x = l*c1 + q2\n")
    new = reader.read(renamed + "param l = 0.5  # 1/2\ntrig c1 = cos(theta1)\n"
                      "trig s1 = sin(theta1)\nf.x = l*c1 + d2\n", "new.formulas")
    (verdict,) = compare.compare(old, new).verdicts
    assert verdict.status == compare.EQUIVALENT and verdict.how == "symbolic"


def test_added_and_removed_entries():
    result = compare.compare(_file("f.x = c1\nf.y = s1\n"), _file("f.x = c1\ng.z = 1\n"))
    assert [(v.label, v.status) for v in result.verdicts] == [
        ("f.x", compare.IDENTICAL), ("f.y", compare.REMOVED), ("g.z", compare.ADDED)]
    assert result.meaningful


@pytest.mark.parametrize("line, message", [
    ("f.x = __import__('os').system('touch MARKER')", "unexpected character"),
    ("f.x = c1.__class__", "unexpected character"),
    ("f.x = c1**q2", "exponent"),
    ("f.x = unknown_name", "unknown name"),
    ("import os", "not a formula line"),
    ("f.x = c1*tan(pi/2)", "not a finite real number"),
    ("f.x = c1*sqrt(-1)", "not a finite real number"),
    ("f.x = atan2(0, 0)*c1", "not a finite real number"),
    ("f.x = ((c1**16)**16)**16", "power of a power"),
    ("f.x = (c1**2 + 1/s1**16)**8", "power of a power"),
    ("trig c9 = cos(2000*q1)", "integer multiple"),
    ("param zz = 0.6  # 1/2", "the number 0.6 is not its exact value 1/2"),
])
def test_a_hostile_formula_file_is_refused_with_its_line(tmp_path, capsys, monkeypatch,
                                                         line, message):
    monkeypatch.chdir(tmp_path)
    good = ROOT / "generated" / "planar3r" / "planar3r.formulas"
    bad = tmp_path / "planar3r.formulas"
    lines = good.read_text().splitlines()
    lines.insert(10, line)
    bad.write_text("\n".join(lines) + "\n")
    assert run_cli("diff", good, bad) == 2
    err = capsys.readouterr().err
    assert f"{bad}:11" in err and message in err and not (tmp_path / "MARKER").exists()


def test_generated_trees_are_paired_by_robot(tmp_path, capsys):
    old, new = tmp_path / "old", tmp_path / "new"
    for robot in ("planar3r", "scara"):
        shutil.copytree(ROOT / "generated" / robot, old / robot)
    shutil.copytree(ROOT / "generated" / "planar3r", new / "planar3r")
    assert run_cli("diff", old, new) == 1                     # scara was removed
    out = capsys.readouterr().out
    assert "robot only in OLD: scara" in out and "0 changed" in out
    assert run_cli("diff", old / "planar3r", new / "planar3r", "--all") == 0
    out = capsys.readouterr().out
    assert "identical" in out and "result: no change in meaning" in out


def test_markdown_report_to_a_file(tmp_path):
    planar = ROOT / "robots" / "planar3r.yaml"
    longer = tmp_path / "planar3r.yaml"
    longer.write_text(planar.read_text().replace("l3: ", "l3: 0.1 + ", 1))
    report = tmp_path / "diff.md"
    assert run_cli("diff", planar, longer, "--format", "markdown", "-o", report) == 1
    text = report.read_text()
    assert text.startswith("# kinegen diff") and "| `fk.T[0][3]` | changed |" in text
    assert "**result: the formulas changed in meaning**" in text
    rows = [line for line in text.splitlines() if line.startswith("| `")]
    assert rows and all(line.count("|") == 4 for line in rows)      # three cells, no stray |


def _chain(levels: int, step) -> str:
    """A formula file whose shorthands nest `levels` deep."""
    lines = ["joint q1 revolute", "trig c1 = cos(q1)", "trig s1 = sin(q1)"]
    for k in range(2, levels + 1):
        lines += step(k)
    return "\n".join(lines + [f"f.x = c{levels}"]) + "\n"


def test_deep_shorthands_are_refused_and_shared_ones_are_linear(tmp_path, capsys):
    deep = tmp_path / "deep.formulas"
    deep.write_text(_chain(300, lambda k: [f"trig c{k} = c{k - 1}*c1"]))
    assert run_cli("diff", deep, deep) == 2
    assert "nest deeper than" in capsys.readouterr().err
    # Each level uses the previous one twice, as c12...k of parallel axes does:
    # followed naively that is 2^40 visits; kept whole it is sampled, not expanded.
    dag = _chain(40, lambda k: [f"trig c{k} = c{k - 1}*c1 - s{k - 1}*s1",
                                f"trig s{k} = s{k - 1}*c1 + c{k - 1}*s1"])
    old, new = tmp_path / "old.formulas", tmp_path / "new.formulas"
    old.write_text(dag)
    assert run_cli("diff", old, old) == 0           # identical: definitions followed through
    capsys.readouterr()
    reverse = tmp_path / "reverse.formulas"          # deepest first: no RecursionError
    lines = deep.read_text().splitlines()
    reverse.write_text("\n".join(lines[:3] + lines[3:-1][::-1] + lines[-1:]) + "\n")
    assert run_cli("diff", reverse, reverse) == 2
    assert "nest deeper than" in capsys.readouterr().err
    new.write_text(dag.replace("f.x = c40", "f.x = c40*1"))
    assert run_cli("diff", old, new) == 0
    out = capsys.readouterr().out
    assert "equivalent" in out and "result: no change in meaning" in out
    (verdict,) = compare.compare(reader.read(dag, "a"),
                                 reader.read(dag.replace("= c40", "= c39"), "b")).verdicts
    assert verdict.status == compare.CHANGED


def test_formula_files_without_joint_lines_still_compare(tmp_path):
    """kinegen 0.1.0 (2026-12-12) wrote no joint lines: joints come from the trig lines
    and the bare names of prismatic joints (stanford's q3)."""
    current = ROOT / "generated" / "stanford" / "stanford.formulas"
    legacy = tmp_path / "stanford.formulas"
    legacy.write_text("".join(line for line in current.read_text().splitlines(keepends=True)
                              if not line.startswith("joint ")))
    read = reader.read(legacy.read_text(), str(legacy))
    assert [kind for _, kind in read.joints] == [kind for _, kind in
                                                 reader.read(current.read_text(), "x").joints]
    assert run_cli("diff", legacy, ROOT / "robots" / "stanford.yaml") == 0


def test_bad_paths_exit_2_not_1(tmp_path, capsys):
    good = ROOT / "generated" / "planar3r" / "planar3r.formulas"
    assert run_cli("diff", tmp_path / "missing.formulas", good) == 2
    assert "missing.formulas: cannot read file: No such file or directory" in capsys.readouterr().err
    assert run_cli("diff", good, good, "-o", tmp_path) == 2        # a directory
    assert str(tmp_path) in capsys.readouterr().err
    dangling = tmp_path / "gone" / "x.formulas"
    dangling.parent.mkdir()
    dangling.symlink_to(tmp_path / "nowhere.formulas")
    assert run_cli("diff", dangling.parent, good) == 2


def test_roots_pair_by_name_and_refuse_two_files_for_one_robot(tmp_path, capsys):
    a, b = tmp_path / "a", tmp_path / "b"
    shutil.copytree(ROOT / "generated" / "planar3r", a / "planar3r")
    shutil.copytree(ROOT / "generated" / "scara", b / "scara")
    assert run_cli("diff", a, b) == 1
    out = capsys.readouterr().out
    assert "robot only in OLD: planar3r" in out and "robot only in NEW: scara" in out
    shutil.copytree(ROOT / "generated" / "planar3r", b / "again" )
    (b / "again" / "planar3r.formulas").rename(b / "again" / "scara.formulas")
    assert run_cli("diff", a, b) == 2
    assert "two formula files for robot 'scara'" in capsys.readouterr().err


def test_a_robot_file_is_generated_as_the_directory_was(tmp_path, capsys):
    robot = ROOT / "robots" / "puma560.yaml"
    assert run_cli("generate", robot, "--out", tmp_path, "--renaud", "2,3",
                   "--jacobian-frames", "0,2") == 0
    capsys.readouterr()
    for old, new in ((tmp_path / "puma560", robot), (robot, tmp_path / "puma560")):
        assert run_cli("diff", old, new) == 0, capsys.readouterr().out
        assert "0 added, 0 removed" in capsys.readouterr().out
    assert run_cli("diff", tmp_path / "puma560", robot, "--renaud", "3,4") == 1
    assert "removed" in capsys.readouterr().out


def test_expansions_are_bounded_in_all_and_inside_functions():
    """Sympy folds a repeated factor into one power; atan() hides a product: both are
    left to sampling instead of expanding without end."""
    for body in ("*".join(["(q1 + q2 + c1 + 1)"] * 80),
                 "*".join(["atan((q2 + c1 + 1)**16*(q2 + s1 + 2)**16)"] * 3)):
        old, new = _file(f"f.x = {body}\n"), _file(f"f.x = {body}*1\n")
        (verdict,) = compare.compare(old, new).verdicts
        assert (verdict.status, verdict.how) == (compare.EQUIVALENT, "numeric")


def test_a_constant_that_becomes_imaginary_is_sampled_not_a_crash(tmp_path, capsys):
    head = "joint q1 revolute\ntrig c1 = cos(q1)\ntrig t9 = 2*c1**2 + 2*(1 - c1**2)\n"
    old, new = tmp_path / "old.formulas", tmp_path / "new.formulas"
    old.write_text(head + "f.x = sqrt(t9 - 3)*c1\n")
    new.write_text(head + "f.x = sqrt(t9 - 5)*c1\n")
    assert run_cli("diff", old, new) == 1
    assert "undecided" in capsys.readouterr().out


def test_the_robot_files_own_jacobian_settings_count(tmp_path, capsys):
    """The .json records command-line overrides only: a robot file that now asks for
    other Jacobian frames is a change against output generated without them."""
    robot = tmp_path / "planar3r.yaml"
    robot.write_text((ROOT / "robots" / "planar3r.yaml").read_text()
                     + "jacobian: {renaud: [2, 3], frames: [0, 2]}\n")
    assert run_cli("diff", ROOT / "generated" / "planar3r", robot) == 1
    out = capsys.readouterr().out
    assert "added" in out and "jacobian_frame2" in out


@pytest.mark.parametrize("robot", ["puma560", "scara"])
def test_a_robot_file_is_compared_without_emitting_code(robot, monkeypatch, capsys):
    """diff needs the formula file only: no backend runs, and the formulas are the
    ones generate writes."""
    path = ROOT / "robots" / f"{robot}.yaml"
    full = pipeline.run(spec.load(str(path))).files[f"{robot}.formulas"]
    from generator.emit import c, casadi, report

    def refuse(*args, **kwargs):
        raise AssertionError("diff emitted code")
    for target, name in ((c.CBackend, "files"), (casadi, "serialized"), (report, "text")):
        monkeypatch.setattr(target, name, refuse)
    only = pipeline.run(spec.load(str(path)), formulas_only=True)
    assert only.files == {} and writer.serialized(only.formulas) == full
    assert run_cli("diff", path, ROOT / "generated" / robot / f"{robot}.formulas") == 0
    assert "no change in meaning" in capsys.readouterr().out


def same_formula_file(memory, text_file) -> None:
    """An in-memory formula file is what reading its text gives: the same lines,
    line numbers and, entry by entry, the same expression trees."""
    assert memory.joints == text_file.joints
    assert memory.params == text_file.params and memory.trig == text_file.trig
    assert memory.entries == text_file.entries
    for label in text_file.entries:
        assert memory.entry(label) == text_file.entry(label), label


@pytest.mark.parametrize("path", SHIPPED + TEST_ROBOTS, ids=robot_id)
def test_a_robot_file_compares_as_its_formula_file_reads(path):
    """`diff` of a robot file compares formulas built in memory: they must be what
    the written file reads back as, or a robot file and its own .formulas would
    compare differently."""
    content = pipeline.run(spec.load(str(path)), formulas_only=True).formulas
    same_formula_file(writer.formula_file(content, str(path)),
                      reader.read(writer.serialized(content), str(path)))
