"""`kinegen convert`: the other DH convention with bTe(q) unchanged.

Oracle: the NumPy DH product (tests/dh_reference.py) of the converted file
against that of the original, at 1,000 random q, for every shipped robot in both
directions and back, and for drawn robot files; the emitted Python of each
converted robot in robots/ against the original's product.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given

import verify
from conftest import ROOT
from dh_reference import Robot
from robotgen import generate
from strategies import budget, drawn_file, robot_files
from generator.spec import convert, load

SHIPPED = sorted((ROOT / "robots").glob("*.yaml")) + sorted((ROOT / "robots" / "catalog").glob("*.yaml"))
OTHER = {"modified": "standard", "standard": "modified"}


def _same_fk(a: Robot, b: Robot, count=1000, seed=0) -> float:
    q = a.random_q(np.random.default_rng(seed), count)
    for k, j in enumerate(a.joints):
        if j["revolute"] and j["limits"] is None:
            q[:, k] = np.random.default_rng(seed + k).uniform(-4, 4, count)
    return float(np.abs(a.fk_batch(q) - b.fk_batch(q)).max()) / verify.scale(a)


def _converted(path: Path, target: str, tmp_path: Path, tag: str = "") -> Path:
    out = tmp_path / f"{path.stem}{tag}_{target}.yaml"
    out.write_text(convert.convert(str(path), target))
    return out


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_convert_keeps_bte_both_ways(path, tmp_path):
    original = Robot(path)
    there = _converted(path, OTHER[original.convention], tmp_path)
    back = _converted(there, original.convention, tmp_path, "_back")
    for converted in (there, back):
        spec = load(str(converted))         # a valid robot file, no warnings added
        assert len(spec.warnings) == len(load(str(path)).warnings), spec.warnings
        robot = Robot(converted)
        assert robot.convention != original.convention or converted == back
        assert [j["limits"] for j in robot.joints] == [j["limits"] for j in original.joints]
        assert _same_fk(original, robot) < 1e-12


@pytest.mark.parametrize("name", ["puma560", "ur5", "panda", "stanford", "scara"])
def test_emitted_code_of_a_converted_robot_computes_the_original_bte(name, tmp_path):
    path = ROOT / "robots" / f"{name}.yaml"
    original = Robot(path)
    text = convert.convert(str(path), OTHER[original.convention])
    built = generate(tmp_path, text)
    module = built.module()
    q = original.random_q(np.random.default_rng(1), 1000)
    got = np.array([module.fk(row) for row in q])
    assert np.abs(got - original.fk_batch(q)).max() < 1e-12 * verify.scale(original)
    # and every other function against the converted file's own oracle
    verify.check_python(module, Robot(built.path), built.meta, q[:6])


@budget(40)
@given(drawn=robot_files(max_joints=16))
def test_convert_keeps_bte_of_drawn_robots(drawn, tmp_path_factory):
    directory, path = drawn_file(tmp_path_factory, drawn, "convert")
    original = Robot(path)
    there = _converted(path, OTHER[original.convention], directory)
    back = _converted(there, original.convention, directory, "_back")
    for converted in (there, back):
        load(str(converted))
        assert _same_fk(original, Robot(converted), count=200) < 1e-12


def test_convert_to_the_same_convention_is_refused(tmp_path):
    run = subprocess.run([sys.executable, "-m", "generator", "convert",
                          str(ROOT / "robots" / "puma560.yaml"), "--to", "modified"],
                         capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 2 and "already in modified DH" in run.stderr


def test_convert_writes_nothing_for_a_bad_file_or_a_missing_directory(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nconvention: modified\njoints:\n  - {type: revolute, alpha: 0}\n")
    out = tmp_path / "out.yaml"
    for args in ([str(bad), "--to", "standard", "-o", str(out)],
                 [str(ROOT / "robots" / "ur5.yaml"), "--to", "modified",
                  "-o", str(tmp_path / "missing" / "x.yaml")]):
        run = subprocess.run([sys.executable, "-m", "generator", "convert", *args],
                             capture_output=True, text=True, cwd=ROOT)
        assert run.returncode == 2, run.stderr
        assert "bad.yaml:4" in run.stderr or "missing" in run.stderr
    assert not out.exists() and not (tmp_path / "missing").exists()


def test_regression_a_conversion_past_eight_base_parts_is_refused(tmp_path):
    """Five fixed DH rows are ten in the other convention: a file validate refuses."""
    rows = "".join(f"  - {{alpha: 0.{k}, a: 0.1, theta: 0.1, d: 0.2}}\n" for k in range(1, 6))
    path = tmp_path / "five.yaml"
    path.write_text("name: five\nconvention: standard\njoints:\n"
                    "  - {type: revolute, alpha: pi/2, a: 0.1, d: 0}\nbase:\n" + rows)
    out = tmp_path / "out.yaml"
    run = subprocess.run([sys.executable, "-m", "generator", "convert", str(path), "--to",
                          "modified", "-o", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 2 and "five.yaml: field 'base': in modified DH the base is 10 " \
        "transforms, more than the 8" in run.stderr, run.stderr
    assert not out.exists()
