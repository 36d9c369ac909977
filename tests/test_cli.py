"""The command line: generate, check, validate; determinism; atomic output."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from conftest import ALL_ROBOTS, ROOT, SHIPPED, require_cross, run_cli


def _tree(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def test_committed_output_is_current(capsys):
    """generated/ in the repository is what the current generator writes (with --stack,
    as its .json records)."""
    require_cross()
    assert run_cli("check", *SHIPPED, "--out", ROOT / "generated") == 0, capsys.readouterr().out


def test_every_shipped_robot_has_committed_output():
    for path in SHIPPED:
        files = sorted(p.name for p in (ROOT / "generated" / path.stem).iterdir())
        assert files == sorted(["CMakeLists.txt"] + [f"{path.stem}.{ext}" for ext in
                                                     ("c", "h", "hpp", "casadi", "formulas", "json", "md", "py")])


def test_check_reports_stale_output_with_a_diff(tmp_path, capsys):
    robot = ROOT / "robots" / "planar3r.yaml"
    assert run_cli("generate", robot, "--out", tmp_path) == 0
    assert run_cli("check", robot, "--out", tmp_path) == 0
    source = tmp_path / "planar3r" / "planar3r.c"
    source.write_text(source.read_text().replace("c123*l3", "c12*l3"))
    capsys.readouterr()
    assert run_cli("check", robot, "--out", tmp_path) == 1
    out = capsys.readouterr().out
    assert "stale" in out and "-    T[3] = c1*l1 + c12*l2 + c12*l3;" in out
    assert "+    T[3] = c1*l1 + c12*l2 + c123*l3;" in out


def test_check_reports_orphaned_files_and_directories(tmp_path, capsys):
    """A file kinegen does not write, and the output of a robot whose file is gone."""
    robots, out = tmp_path / "robots", tmp_path / "out"
    robots.mkdir()
    for name in ("planar3r", "scara"):
        (robots / f"{name}.yaml").write_bytes((ROOT / "robots" / f"{name}.yaml").read_bytes())
    assert run_cli("generate", robots / "planar3r.yaml", robots / "scara.yaml", "--out", out) == 0
    capsys.readouterr()
    # Checking one robot does not accuse the other, whose file is still beside it.
    assert run_cli("check", robots / "planar3r.yaml", "--out", out) == 0
    assert not [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("orphaned")]

    (out / "planar3r" / "notes.txt").write_text("hand edit")
    (robots / "scara.yaml").rename(robots / "scara_v2.yaml")
    (out / "scratch").mkdir()
    (out / "README").write_text("x")
    assert run_cli("check", robots / "planar3r.yaml", "--out", out) == 1
    lines = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("orphaned")]
    assert lines == [
        f"orphaned: {out / 'README'} (not a robot's output directory)",
        f"orphaned: {out / 'planar3r' / 'notes.txt'} (kinegen does not write it; "
        "generate keeps it and refuses to replace the directory, unless --force)",
        f"orphaned: {out / 'scara'}/ (generated from scara.yaml, which is not beside the "
        "robot files checked: removed or renamed?)",
        f"orphaned: {out / 'scratch'}/ (not kinegen output)"]
    # The robot's own files are current: only the orphans made it fail. Regenerating
    # keeps the user's file unless told to delete it.
    assert run_cli("generate", robots / "planar3r.yaml", "--out", out) == 2
    assert run_cli("generate", robots / "planar3r.yaml", "--out", out, "--force") == 0
    assert not (out / "planar3r" / "notes.txt").exists()
    # Renaming the robot inside its file leaves the old directory behind.
    for stray in ("scara", "scratch", "README"):
        shutil.rmtree(out / stray) if (out / stray).is_dir() else (out / stray).unlink()
    robot = robots / "planar3r.yaml"
    robot.write_text(robot.read_text().replace("name: planar3r", "name: planar"))
    assert run_cli("generate", robot, "--out", out) == 0
    capsys.readouterr()
    assert run_cli("check", robot, "--out", out) == 1
    assert f"orphaned: {out / 'planar3r'}/ (generated from planar3r.yaml, whose robot is now " \
           "named 'planar')" in capsys.readouterr().out


def test_a_nested_output_root_is_left_to_its_own_check(tmp_path, capsys):
    """generated/catalog/ holds only robots' output directories: another root, not an
    orphan of generated/; a directory with anything else in it still is one."""
    robots, out = tmp_path / "robots", tmp_path / "out"
    (robots / "catalog").mkdir(parents=True)
    for name, where in (("planar3r", robots), ("scara", robots / "catalog")):
        (where / f"{name}.yaml").write_bytes((ROOT / "robots" / f"{name}.yaml").read_bytes())
    assert run_cli("generate", robots / "planar3r.yaml", "--out", out) == 0
    assert run_cli("generate", robots / "catalog" / "scara.yaml", "--out", out / "catalog") == 0
    capsys.readouterr()
    assert run_cli("check", robots / "planar3r.yaml", "--out", out) == 0
    assert run_cli("check", robots / "catalog" / "scara.yaml", "--out", out / "catalog") == 0
    (out / "catalog" / "notes").mkdir()
    capsys.readouterr()
    assert run_cli("check", robots / "planar3r.yaml", "--out", out) == 1
    assert f"orphaned: {out / 'catalog'}/ (not kinegen output)" in capsys.readouterr().out


def test_check_reports_missing_output(tmp_path, capsys):
    assert run_cli("check", ROOT / "robots" / "planar3r.yaml", "--out", tmp_path) == 1
    out = capsys.readouterr().out
    assert out.startswith(f"stale: {tmp_path / 'planar3r'} differs from planar3r.yaml:")
    for name in ("c", "h", "hpp", "py", "md", "formulas", "json", "casadi"):
        assert f"--- /dev/null\n+++ {tmp_path / 'planar3r' / ('planar3r.' + name)} (generated)" in out


def test_validate(capsys):
    assert run_cli("validate", *SHIPPED) == 0
    assert "ok: panda.yaml: 'panda', 7 joints" in capsys.readouterr().out


def test_byte_identical_across_hash_seeds_and_directories(tmp_path):
    runs = []
    for seed, cwd in (("0", ROOT), ("4242", tmp_path)):     # side by side: 2 cores
        out = tmp_path / f"out{seed}"
        env = dict(os.environ, PYTHONHASHSEED=seed, PYTHONPATH=str(ROOT))
        runs.append((out, subprocess.Popen([sys.executable, "-m", "generator", "generate",
                                            *map(str, ALL_ROBOTS), "--out", str(out)],
                                           cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                                           stderr=subprocess.PIPE, text=True)))
    trees = []
    for out, process in runs:
        _, err = process.communicate()
        assert process.returncode == 0, err
        trees.append(_tree(out))
    assert trees[0] == trees[1]
    banner = trees[0]["panda/panda.c"].decode().splitlines()[0]
    assert "panda.yaml (sha256 " in banner and str(tmp_path) not in banner
    for text in trees[0].values():
        assert str(ROOT).encode() not in text and str(tmp_path).encode() not in text


def test_regeneration_replaces_the_directory_exactly(tmp_path):
    robot = ROOT / "robots" / "planar3r.yaml"
    target = tmp_path / "planar3r"
    target.mkdir()
    (target / "orphan.txt").write_text("old")
    assert run_cli("generate", robot, "--out", tmp_path) == 2     # not kinegen's: kept
    assert (target / "orphan.txt").read_text() == "old"
    assert run_cli("generate", robot, "--out", tmp_path, "--force") == 0
    assert sorted(p.name for p in target.iterdir()) == [
        "CMakeLists.txt", "planar3r.c", "planar3r.casadi", "planar3r.formulas", "planar3r.h", "planar3r.hpp",
        "planar3r.json", "planar3r.md", "planar3r.py"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["planar3r"]   # no staging left


def test_installed_package_generates_outside_the_source_tree(tmp_path):
    """`pip install .` carries the templates: the installed command works anywhere."""
    probe = subprocess.run([sys.executable, "-c", "import generator; print(generator.__file__)"],
                           cwd=tmp_path, capture_output=True, text=True,
                           env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"})
    if probe.returncode != 0:
        import pytest
        pytest.skip("kinegen is not installed in this interpreter")
    import json
    robot = ROOT / "robots" / "panda.yaml"
    stack = json.loads((ROOT / "generated" / "panda" / "panda.json").read_text())["overrides"].get("stack")
    if stack:
        require_cross()           # the committed header's stack figures
    result = subprocess.run([sys.executable, "-m", "generator", "generate", str(robot),
                             "--out", str(tmp_path / "out"), *(["--stack"] if stack else [])], cwd=tmp_path,
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert _tree(tmp_path / "out" / "panda") == _tree(ROOT / "generated" / "panda")


def test_renaud_split_and_frames_from_the_command_line(tmp_path, capsys):
    import json
    robot = ROOT / "robots" / "puma560.yaml"
    assert run_cli("generate", robot, "--out", tmp_path, "--renaud", "2,3",
                   "--jacobian-frames", "0,6") == 0
    meta = json.loads((tmp_path / "puma560" / "puma560.json").read_text())
    assert meta["renaud"] == {"i": 2, "h": 3}
    assert {"jacobian_frame0", "jacobian_frame6"} <= set(meta["functions"])
    assert "jacobian_frame2" not in meta["functions"]
    assert run_cli("generate", robot, "--out", tmp_path, "--renaud", "2,9") == 2
    assert "frame index out of range 0..6" in capsys.readouterr().err


def test_check_of_a_corrupt_file_is_stale_not_a_crash(tmp_path, capsys):
    robot = ROOT / "robots" / "planar3r.yaml"
    assert run_cli("generate", robot, "--out", tmp_path) == 0
    (tmp_path / "planar3r" / "planar3r.c").write_bytes(b"\xff\xfe not UTF-8")
    assert run_cli("check", robot, "--out", tmp_path) == 1
    assert "stale" in capsys.readouterr().out


def test_a_closed_pipe_does_not_hide_stale_output(tmp_path):
    """`kinegen check ... | head -1` under pipefail: still exit 1."""
    process = subprocess.Popen([sys.executable, "-m", "generator", "check",
                                str(ROOT / "robots" / "panda.yaml"), "--out", str(tmp_path)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert process.stdout.readline().startswith(b"stale: ")
    process.stdout.close()              # the reader goes away; the diff is far longer
    process.wait()
    assert process.returncode == 1, process.stderr.read().decode()


def test_output_directories_get_the_usual_mode(tmp_path):
    old = os.umask(0o022)
    try:
        assert run_cli("generate", ROOT / "robots" / "planar3r.yaml", "--out", tmp_path) == 0
    finally:
        os.umask(old)
    assert (tmp_path / "planar3r").stat().st_mode & 0o777 == 0o755
    assert (tmp_path / "planar3r" / "planar3r.c").stat().st_mode & 0o777 == 0o644


def test_an_ambiguous_robot_file_name_is_not_a_crash(tmp_path, capsys):
    """Two checked folders both hold the recorded source file name: no orphan claim."""
    a, b, out = tmp_path / "a", tmp_path / "b", tmp_path / "out"
    a.mkdir(), b.mkdir()
    planar = (ROOT / "robots" / "planar3r.yaml").read_text()
    (a / "planar3r.yaml").write_text(planar)
    (b / "planar3r.yaml").write_text(planar)
    (b / "scara.yaml").write_bytes((ROOT / "robots" / "scara.yaml").read_bytes())
    assert run_cli("generate", a / "planar3r.yaml", b / "scara.yaml", "--out", out) == 0
    (a / "planar3r.yaml").write_text(planar.replace("name: planar3r", "name: planar"))
    assert run_cli("generate", a / "planar3r.yaml", "--out", out) == 0
    capsys.readouterr()
    assert run_cli("check", a / "planar3r.yaml", b / "scara.yaml", "--out", out) == 0
    assert "orphaned" not in "".join(l for l in capsys.readouterr().out.splitlines()
                                     if l.startswith("orphaned"))


def _on_a_terminal(*args, env=None) -> str:
    """The CLI with stderr on a pseudo-terminal; what it wrote there."""
    import pty
    master, slave = pty.openpty()
    try:
        subprocess.run([sys.executable, "-m", "generator", *map(str, args)], cwd=ROOT,
                       stdout=subprocess.DEVNULL, stderr=slave, timeout=120, check=True,
                       env={**os.environ, **(env or {})})
        os.close(slave)
        chunks = []
        while True:
            try:
                chunk = os.read(master, 4096)
            except OSError:
                break
            if not chunk:
                break
            chunks.append(chunk)
        return b"".join(chunks).decode()
    finally:
        os.close(master)


def test_a_long_run_shows_its_stages_on_a_terminal_unless_quiet(tmp_path):
    """The threshold (2 s) is lowered to 0 here so that a small robot shows them."""
    robot = ROOT / "tests" / "robots" / "tiny.yaml"
    fast = {"KINEGEN_PROGRESS_AFTER": "0"}
    shown = _on_a_terminal("generate", robot, "--out", tmp_path / "a", env=fast)
    assert [line.strip() for line in shown.splitlines()] == [
        f"kinegen: tiny: {stage}..." for stage in ("model", "derive", "jacobian", "ik", "optimize", "emit")]
    assert _on_a_terminal("generate", robot, "--out", tmp_path / "b", "--quiet", env=fast) == ""
    assert _on_a_terminal("generate", robot, "--out", tmp_path / "c") == ""     # under 2 s
    piped = subprocess.run([sys.executable, "-m", "generator", "generate", str(robot), "--out",
                            str(tmp_path / "d")], cwd=ROOT, capture_output=True, text=True,
                           env={**os.environ, **fast})
    assert piped.stderr == ""
