"""Bad robot files: a clear message with file, line, joint and field; exit 2; nothing written."""

from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import ROOT, run_cli

GOOD_HEAD = """\
name: arm
convention: modified
parameters:
  l1: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
"""

# (id, text, line, joint, field, message fragment)
CASES = [
    ("missing-field", GOOD_HEAD + "  - {type: revolute, alpha: 0, d: 0}\n",
     7, "2", "a", "missing field 'a'"),
    ("unknown-field", GOOD_HEAD + "  - type: revolute\n    alpha: 0\n    a: l1\n    d: 0\n    limit: [0, 1]\n",
     11, "2", "limit", "unknown field 'limit' (did you mean 'limits'?"),
    ("duplicate-key", GOOD_HEAD + "  - type: revolute\n    alpha: 0\n    a: l1\n    alpha: 1\n    d: 0\n",
     10, None, None, "duplicate key 'alpha' (first on line 8)"),
    ("wrong-type-list", GOOD_HEAD + "  - {type: revolute, alpha: [1, 2], a: 0, d: 0}\n",
     7, "2", "alpha", "must be a number or an expression"),
    ("wrong-type-bool", GOOD_HEAD + "  - {type: revolute, alpha: no, a: 0, d: 0}\n",
     7, "2", "alpha", "must be a number or an expression, got 'no'"),
    ("wrong-type-name", "name: 5\nconvention: modified\njoints:\n  - {type: revolute, alpha: 0, a: 0, d: 0}\n",
     1, None, "name", "must be a string"),
    ("unknown-joint-type", GOOD_HEAD + "  - {type: spherical, alpha: 0, a: 0, d: 0}\n",
     7, "2", "type", "'spherical' is not one of: revolute, prismatic"),
    ("unknown-convention", "name: arm\nconvention: craig\njoints:\n  - {type: revolute, alpha: 0, a: 0, d: 0}\n",
     2, None, "convention", "'craig' is not one of: modified, standard"),
    ("non-finite-inf", GOOD_HEAD + "  - {type: revolute, alpha: .inf, a: 0, d: 0}\n",
     7, "2", "alpha", "non-finite value '.inf'"),
    ("non-finite-overflow", GOOD_HEAD + "  - {type: revolute, alpha: 0, a: 1e300*1e300, d: 0}\n",
     7, "2", "a", "not a finite real number"),
    ("non-finite-complex", GOOD_HEAD + "  - {type: revolute, alpha: 0, a: sqrt(-1), d: 0}\n",
     7, "2", "a", "not a finite real number"),
    ("division-by-zero", GOOD_HEAD + "  - {type: revolute, alpha: 0, a: l1/0, d: 0}\n",
     7, "2", "a", "division by zero"),
    ("duplicate-joint-name", GOOD_HEAD.replace("{type", "{name: j, type") + "  - {name: j, type: revolute, alpha: 0, a: 0, d: 0}\n",
     7, "2", "name", "name 'j' is already used by a joint"),
    ("joint-named-like-parameter", GOOD_HEAD + "  - {name: l1, type: revolute, alpha: 0, a: 0, d: 0}\n",
     7, "2", "name", "name 'l1' is already used by a parameter"),
    ("reserved-c-keyword", GOOD_HEAD.replace("l1: 0.5", "int: 0.5"),
     4, None, "parameters", "'int' is a C keyword"),
    ("reserved-math-h", GOOD_HEAD.replace("l1: 0.5", "y0: 0.5"),
     4, None, "parameters", "clashes with a name from <math.h>"),
    ("reserved-generated", GOOD_HEAD.replace("l1: 0.5", "c1: 0.5"),
     4, None, "parameters", "reserved for names the generator emits"),
    ("reserved-cpp-local", GOOD_HEAD.replace("l1: 0.5", "Scalar: 0.5"),
     4, None, "parameters", "reserved for names the generator emits"),
    ("reserved-batch-local", GOOD_HEAD.replace("l1: 0.5", "C: 0.5"),
     4, None, "parameters", "reserved for names the generator emits"),
    ("reserved-python", GOOD_HEAD.replace("l1: 0.5", "lambda: 0.5"),
     4, None, "parameters", "Python keyword"),
    ("unknown-name", GOOD_HEAD + "  - {type: revolute, alpha: 0, a: l9, d: 0}\n",
     7, "2", "a", "unknown name 'l9'"),
    ("misspelt-name", GOOD_HEAD + "  - {type: revolute, alpha: 0, a: L1, d: 0}\n",
     7, "2", "a", "unknown name 'L1' in expression 'L1' (did you mean 'l1'?"),
    ("theta-on-revolute", GOOD_HEAD + "  - {type: revolute, alpha: 0, a: 0, d: 0, theta: 1}\n",
     7, "2", "theta", "'theta' is the joint variable of a revolute joint"),
    ("limits-reversed", GOOD_HEAD + "  - {type: revolute, alpha: 0, a: 0, d: 0, limits: [1, -1]}\n",
     7, "2", "limits", "min < max"),
    ("missing-joints", "name: arm\nconvention: modified\n", 1, None, "joints", "missing field 'joints'"),
    ("unknown-top-field", GOOD_HEAD + "colour: red\n", 7, None, "colour", "unknown field 'colour'"),
    ("power-operator", GOOD_HEAD + "  - {type: revolute, alpha: 0, a: 2**3, d: 0}\n",
     7, "2", "a", "unexpected '*'"),
    ("injection", GOOD_HEAD + "  - {type: revolute, alpha: 0, a: \"__import__('os').system('touch PWNED')\", d: 0}\n",
     7, "2", "a", "unexpected character"),
    ("python-tag", GOOD_HEAD + "  - {type: revolute, alpha: !!python/object/apply:os.system [touch PWNED], a: 0, d: 0}\n",
     7, None, None, "YAML tag"),
    ("leading-zero", GOOD_HEAD + "  - {type: revolute, alpha: 0, a: 017, d: 0}\n",
     7, "2", "a", "leading zero"),
    ("jacobian-frame-range", GOOD_HEAD + "jacobian: {renaud: [1, 4]}\n",
     7, None, "jacobian.renaud", "'4' is not a link frame index 0..1"),
    ("jacobian-frames-type", GOOD_HEAD + "jacobian: {frames: 1}\n",
     7, None, "jacobian.frames", "frames must be a list"),
    ("jacobian-unknown", GOOD_HEAD + "jacobian: {split: [0, 1]}\n",
     7, None, "split", "unknown field 'split'"),
    ("alias", GOOD_HEAD + "  - &j {type: revolute, alpha: 0, a: 0, d: 0}\n  - *j\n",
     7, None, None, "anchors and aliases are not supported"),
]


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_bad_file_is_located_and_writes_nothing(case, tmp_path, capsys, monkeypatch):
    _, text, line, joint, field, fragment = case
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    (out / "arm").mkdir(parents=True)
    (out / "arm" / "arm.c").write_text("previous output\n")
    status = run_cli("generate", path, "--out", out)
    message = capsys.readouterr().err
    assert status == 2
    assert f"{path}:{line}:" in message, message
    if joint is not None:
        assert f"joint {joint}" in message, message
    if field is not None:
        assert f"field '{field}'" in message, message
    assert fragment in message, message
    assert sorted(p.name for p in out.rglob("*")) == ["arm", "arm.c"]
    assert (out / "arm" / "arm.c").read_text() == "previous output\n"
    assert not (tmp_path / "PWNED").exists()


def test_injection_never_runs_even_through_the_installed_command(tmp_path):
    """The whole command, in a subprocess: nothing is executed, exit status 2."""
    path = tmp_path / "evil.yaml"
    marker = tmp_path / "PWNED"
    path.write_text(GOOD_HEAD + f"  - {{type: revolute, alpha: 0, a: \"__import__('os').system('touch {marker}')\", d: 0}}\n"
                    + f"base: {{xyz: [\"(lambda: __import__('os').system('touch {marker}'))()\", 0, 0]}}\n")
    result = subprocess.run([sys.executable, "-m", "generator", "validate", str(path)],
                            capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 2, result.stderr
    assert "evil.yaml:7: joint 2, field 'a'" in result.stderr
    assert not marker.exists()


def test_one_bad_file_among_several_writes_nothing(tmp_path, capsys):
    good = tmp_path / "good.yaml"
    good.write_text(GOOD_HEAD)
    bad = tmp_path / "bad.yaml"
    bad.write_text(GOOD_HEAD.replace("name: arm", "name: other") + "  - {type: revolute}\n")
    out = tmp_path / "out"
    assert run_cli("generate", good, bad, "--out", out) == 2
    assert not out.exists()


def test_error_names_file_even_when_unreadable(tmp_path, capsys):
    assert run_cli("validate", tmp_path / "missing.yaml") == 2
    assert "missing.yaml: cannot read file" in capsys.readouterr().err
