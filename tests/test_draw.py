"""`kinegen draw`: the plotted frames are the DH product's, and the PNG is a real picture.

The oracle is `dh_reference` (PyYAML and NumPy, no generator code). The
check reads the data back from the matplotlib artists that were drawn, not
from the function that computed them.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from conftest import ROOT, run_cli
from dh_reference import Robot
from generator import spec
from generator.commands import draw

ROBOTS = [ROOT / "robots" / f"{r}.yaml" for r in
          ("anthropomorphic", "stanford", "kr6", "panda", "planar3r", "scara")] + \
    [ROOT / "tests" / "robots" / f"{r}.yaml" for r in ("generic", "generic_std")]  # with a base


def _oracle_frames(robot: Robot, q) -> list[np.ndarray]:
    frames = [np.eye(4), robot.base]
    for i, qi in enumerate(q):
        frames.append(frames[-1] @ robot.link(i, qi))
    frames.append(frames[-1] @ robot.tool)
    return frames


def _random_q(robot: Robot, rng) -> np.ndarray:
    q = rng.uniform(-np.pi, np.pi, robot.ndof)
    for i, joint in enumerate(robot.joints):
        if not joint["revolute"]:
            low, high = joint["limits"] or (-1.0, 1.0)
            q[i] = rng.uniform(low, high)
    return q


@pytest.mark.parametrize("path", ROBOTS, ids=lambda p: p.stem)
def test_plotted_frames_are_the_dh_product(path):
    name = path.stem
    robot, loaded = Robot(path), spec.load(str(path))
    rng = np.random.default_rng(21)
    for q in [np.zeros(robot.ndof)] + [_random_q(robot, rng) for _ in range(3)]:
        expected = _oracle_frames(robot, q)
        fig = draw.figure(loaded, q)
        lines = {line.get_gid(): np.array(line.get_data_3d()).T for line in fig.axes[0].lines}
        links = lines["links"]
        assert np.allclose(links, [t[:3, 3] for t in expected], atol=1e-12), name
        labels = ["b", "0"] + [str(i) for i in range(1, robot.ndof + 1)] + ["e"]
        for label, pose in zip(labels, expected):
            if (label == "b" and "base" not in robot.data) or (label == "e" and "tool" not in robot.data):
                assert f"z{label}" not in lines
                continue
            for k, axis in enumerate("xyz"):
                start, tip = lines[f"{axis}{label}"]
                assert np.allclose(start, pose[:3, 3], atol=1e-12), (name, label)
                direction = (tip - start) / np.linalg.norm(tip - start)
                assert np.allclose(direction, pose[:3, k], atol=1e-12), (name, label, axis)
        texts = [t.get_text() for t in fig.axes[0].texts]
        for i in range(1, robot.ndof + 1):       # every frame named, alone or with others
            assert any(f"{{{i}" in t or f",{i}," in t or f",{i}}}" in t for t in texts), (name, i)
            assert any(f"z{i}" in t.split("=") for t in texts), (name, i)


def test_cli_writes_a_real_png(tmp_path):
    import matplotlib.image

    out = tmp_path / "frames.png"
    assert run_cli("draw", ROOT / "robots" / "puma560.yaml", "--q", "0,-45,30,0,60,0", "--deg",
                   "-o", out) == 0
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
    image = matplotlib.image.imread(out)
    assert image.shape[:2] == (800, 800)
    colours = np.unique((image[..., :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0)
    assert len(colours) > 100
    red = (image[..., 0] > 0.7) & (image[..., 1] < 0.35) & (image[..., 2] < 0.35)
    blue = (image[..., 2] > 0.6) & (image[..., 0] < 0.3)
    assert red.sum() > 100 and blue.sum() > 100      # x and z axes were drawn


def test_bad_input_writes_nothing(tmp_path, capsys):
    out = tmp_path / "frames.png"
    out.write_bytes(b"previous")
    assert run_cli("draw", ROOT / "robots" / "puma560.yaml", "--q", "0,1", "-o", out) == 2
    assert "--q has 2 values; 'puma560' has 6 joints" in capsys.readouterr().err
    assert run_cli("draw", ROOT / "tests" / "corpus" / "power-operator.yaml", "-o", out) == 2
    assert "power-operator.yaml:9" in capsys.readouterr().err
    assert out.read_bytes() == b"previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frames.png"]
    with pytest.raises(SystemExit) as exc:
        run_cli("draw", ROOT / "robots" / "puma560.yaml", "--q", "0,nan,0,0,0,0")
    assert exc.value.code == 2


def test_unwritable_or_wrong_output_paths_exit_2(tmp_path, capsys):
    robot = ROOT / "robots" / "planar3r.yaml"
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    assert run_cli("draw", robot, "-o", blocker / "frames.png") == 2
    assert f"{blocker}: is a file, not a directory" in capsys.readouterr().err
    assert run_cli("draw", robot, "-o", tmp_path / "frames.jpg") == 2
    assert "name the file *.png" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]


def test_out_of_limit_values_are_drawn_with_a_warning(tmp_path, capsys):
    out = tmp_path / "stanford.png"
    assert run_cli("draw", ROOT / "robots" / "stanford.yaml", "--q=0,0,-5,0,0,0", "-o", out) == 0
    assert "joint 3 'q3' at -5 is outside its limits" in capsys.readouterr().err
    assert out.read_bytes().startswith(b"\x89PNG")


def test_written_files_get_the_usual_mode(tmp_path):
    """Atomic writes go through a temporary file (mode 0600); the result must not."""
    from generator.output import write_file
    old = os.umask(0o022)
    try:
        write_file(tmp_path / "new.txt", "x")
        existing = tmp_path / "shared.txt"
        existing.write_text("old")
        existing.chmod(0o664)
        write_file(existing, "new")
    finally:
        os.umask(old)
    assert (tmp_path / "new.txt").stat().st_mode & 0o777 == 0o644
    assert existing.stat().st_mode & 0o777 == 0o664 and existing.read_text() == "new"
