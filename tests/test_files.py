"""Never lose a user's file: what `generate` replaces, what it refuses, and that exit 2
changes nothing; concurrent runs on one output root serialise (issue 14)."""

from __future__ import annotations

import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from conftest import ROOT, run_cli

TINY = (ROOT / "tests" / "robots" / "tiny.yaml").read_text()
OURS = sorted(["CMakeLists.txt"] + [f"tiny.{ext}" for ext in ("c", "casadi", "formulas", "h", "hpp", "json", "md", "py")])


def _snapshot(root: Path) -> dict:
    """Every path below root (links not followed) with its kind and content."""
    out = {}
    for path in sorted(root.rglob("*")):
        key = str(path.relative_to(root))
        if path.is_symlink():
            out[key] = ("link", os.readlink(path))
        elif path.is_dir():
            out[key] = ("dir", oct(path.stat().st_mode & 0o777))
        else:
            out[key] = ("file", path.read_bytes())
    return out


@pytest.fixture
def robot(tmp_path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY)
    return path


def test_a_users_file_in_the_output_directory_is_never_deleted(robot, tmp_path, capsys):
    out = tmp_path / "out"
    assert run_cli("generate", robot, "--out", out) == 0
    (out / "tiny" / "notes.txt").write_text("my notes")
    (out / "tiny" / ".git").mkdir()
    (out / "tiny" / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    before = _snapshot(out)
    capsys.readouterr()
    assert run_cli("generate", robot, "--out", out) == 2
    err = capsys.readouterr().err
    assert f"{out / 'tiny'}: holds 2 entries kinegen did not write" in err
    assert ".git/" in err and "notes.txt" in err and "--force" in err
    assert _snapshot(out) == before
    # Its own files it replaces; --force replaces the rest too.
    assert run_cli("generate", robot, "--out", out, "--force") == 0
    assert sorted(p.name for p in (out / "tiny").iterdir()) == OURS


@pytest.mark.parametrize("name", ["src", "tests", "robots"])
def test_out_dot_with_a_robot_named_like_a_source_folder(name, tmp_path, capsys, monkeypatch):
    """--out . and a robot named src: ./src/main.c was deleted, or the robot file itself."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "main.c").write_text("int main(void) { return 0; }\n")
    (tmp_path / "tests").mkdir()
    (tmp_path / "tests" / "test_main.py").write_text("def test(): pass\n")
    (tmp_path / "robots").mkdir()
    robot = tmp_path / "robots" / f"{name}.yaml"
    robot.write_text(TINY.replace("name: tiny", f"name: {name}"))
    (tmp_path / "robots" / "other.yaml").write_text(TINY)
    before = _snapshot(tmp_path)
    assert run_cli("generate", Path("robots") / f"{name}.yaml", "--out", ".") == 2
    err = capsys.readouterr().err
    assert (f"{name}: holds" in err), err
    assert _snapshot(tmp_path) == before


def test_the_robot_file_inside_the_directory_it_replaces_is_refused_even_with_force(
        tmp_path, capsys):
    folder = tmp_path / "out" / "tiny"
    folder.mkdir(parents=True)
    robot = folder / "tiny.yaml"
    robot.write_text(TINY)
    before = _snapshot(tmp_path)
    assert run_cli("generate", robot, "--out", tmp_path / "out", "--force") == 2
    assert "a robot file being read" in capsys.readouterr().err
    assert _snapshot(tmp_path) == before


@pytest.mark.parametrize("kind", ["symlink", "file"])
def test_a_link_or_a_file_in_the_robots_place_is_refused_and_nothing_changes(
        kind, robot, tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "precious.txt").write_text("keep")
    if kind == "symlink":
        (out / "tiny").symlink_to(elsewhere)
    else:
        (out / "tiny").write_text("a user's file")
    before = _snapshot(tmp_path)
    assert run_cli("generate", robot, "--out", out) == 2
    err = capsys.readouterr().err
    assert f"{out / 'tiny'}: is a" in err and ".new-" not in err
    assert _snapshot(tmp_path) == before       # no hidden leftovers either


def test_a_read_only_output_directory_is_refused_and_nothing_changes(
        robot, tmp_path, capsys, monkeypatch):
    """Exit 2 must mean nothing changed: no new tree, no hidden leftovers. Root may
    write anywhere, so as root the denial is simulated where kinegen asks for it."""
    out = tmp_path / "out"
    assert run_cli("generate", robot, "--out", out) == 0
    os.chmod(out / "tiny", 0o555)
    if os.geteuid() == 0:
        real = os.access
        monkeypatch.setattr(os, "access", lambda path, mode: real(path, mode) and
                            (Path(path) != out / "tiny" or not mode & os.W_OK))
    try:
        before = _snapshot(tmp_path)
        capsys.readouterr()
        assert run_cli("generate", robot, "--out", out) == 2
        assert f"{out / 'tiny'}: is not writable" in capsys.readouterr().err
        assert _snapshot(tmp_path) == before
    finally:
        os.chmod(out / "tiny", 0o755)


def test_a_failure_while_writing_leaves_the_old_tree_and_no_leftovers(
        robot, tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    assert run_cli("generate", robot, "--out", out) == 0
    before = _snapshot(tmp_path)
    real_open, calls = open, []

    def failing_open(path, *args, **kwargs):
        if ".tiny.new-" in str(path):
            calls.append(path)
            if len(calls) == 3:
                raise OSError(28, "No space left on device", str(path))
        return real_open(path, *args, **kwargs)
    import builtins
    monkeypatch.setattr(builtins, "open", failing_open)
    assert run_cli("generate", robot, "--out", out) == 2
    monkeypatch.undo()
    assert "No space left on device" in capsys.readouterr().err
    assert _snapshot(tmp_path) == before


def _generate(robot: Path, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "generator", "generate", str(robot),
                           "--out", str(out)], capture_output=True, text=True, cwd=ROOT)


def test_fifty_concurrent_pairs_on_one_robot_all_succeed_with_complete_trees(robot, tmp_path):
    out = tmp_path / "out"
    with ThreadPoolExecutor(max_workers=2) as pool:
        for _ in range(50):
            results = list(pool.map(lambda _: _generate(robot, out), range(2)))
            assert [r.returncode for r in results] == [0, 0], [r.stderr for r in results]
            assert sorted(p.name for p in (out / "tiny").iterdir()) == OURS
            assert sorted(p.name for p in out.iterdir()) == ["tiny"]     # no leftovers
    assert run_cli("check", robot, "--out", out) == 0


WRITER = r"""
import sys
sys.path.insert(0, sys.argv[1])
from generator.output import write_directory
files = {f"f{k}.txt": sys.argv[3] * 50_000 for k in range(8)}
for _ in range(int(sys.argv[4])):
    write_directory(sys.argv[2], files)
"""


def test_two_writers_never_install_an_incomplete_tree(tmp_path):
    """Each writer removed the other's staging directory as a leftover: 0-7 of 8 files."""
    target = tmp_path / "robot"
    procs = [subprocess.Popen([sys.executable, "-c", WRITER, str(ROOT), str(target), text, "100"],
                              stderr=subprocess.PIPE, text=True) for text in ("A", "B")]
    errors = [p.communicate()[1] for p in procs]
    assert [p.returncode for p in procs] == [0, 0], errors
    assert sorted(p.name for p in target.iterdir()) == [f"f{k}.txt" for k in range(8)]
    assert len({p.read_text() for p in target.iterdir()}) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robot"]
