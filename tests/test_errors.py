"""Bad robot files: a clear message with file, line, joint and field; exit 2; nothing written."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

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

CORPUS = sorted((Path(__file__).parent / "corpus").glob("*.yaml"))
EXPECT = re.compile(r"^# expect: line (\d+), joint (\S+), field (\S+): (.*)$", re.M)


def expectation(path: Path) -> tuple[int, str | None, str | None, str]:
    """(line, joint, field, message fragment) from the file's '# expect:' comment."""
    match = EXPECT.search(path.read_text(encoding="utf-8"))
    assert match, f"{path.name} has no '# expect:' line"
    line, joint, field, fragment = match.groups()
    return int(line), None if joint == "-" else joint, None if field == "-" else field, fragment


def test_corpus_is_large_enough():
    assert len(CORPUS) >= 50


@pytest.mark.parametrize("source", CORPUS, ids=lambda p: p.stem)
def test_bad_file_is_located_and_writes_nothing(source, tmp_path, capsys, monkeypatch):
    line, joint, field, fragment = expectation(source)
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "bad.yaml"
    path.write_bytes(source.read_bytes())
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


def test_oversized_file_is_refused_before_parsing(tmp_path, capsys):
    path = tmp_path / "big.yaml"
    path.write_text(GOOD_HEAD + "# " + "x" * (1 << 20) + "\n")
    assert run_cli("validate", path) == 2
    assert f"{path}: file is larger than 1048576 bytes" in capsys.readouterr().err


def test_yaml_1_1_surprises_read_as_numbers(tmp_path):
    """1e3 (a string to YAML 1.1) is the number 1000 here; 0.5e-1 and +2 likewise."""
    from generator import spec
    path = tmp_path / "n.yaml"
    path.write_text(GOOD_HEAD + "  - {type: revolute, alpha: 0, a: 1e3, d: +2, offset: 0.5e-1}\n")
    joint = spec.load(str(path)).joints[1]
    assert (float(joint.a), float(joint.d), float(joint.offset)) == (1000.0, 2.0, 0.05)
