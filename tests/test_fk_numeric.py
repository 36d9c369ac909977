"""Emitted C (double and float) and Python against the NumPy DH product."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ALL_ROBOTS, STRICT_BOTH, CRobot, compile_shared, robot_id
from dh_reference import Robot

SAMPLES = 200


def _reference(path, q):
    robot = Robot(path)
    inv = lambda t: np.linalg.inv(t)  # noqa: E731
    return dict(
        fk=np.array([robot.fk(x).ravel() for x in q]),
        fk_0n=np.array([robot.fk_0n(x).ravel() for x in q]),
        link_transforms=np.array([np.concatenate([robot.link(i, x[i]).ravel()
                                                  for i in range(robot.ndof)]) for x in q]),
        link_inverses=np.array([np.concatenate([inv(robot.link(i, x[i])).ravel()
                                                for i in range(robot.ndof)]) for x in q]),
    )


def _samples(path):
    robot = Robot(path)
    return robot, robot.random_q(np.random.default_rng(20261212), SAMPLES)


def _split_error(got, want, reach):
    """Largest rotation-entry error, and largest translation error relative to reach."""
    got = got.reshape(len(got), -1, 4, 4)
    want = want.reshape(len(want), -1, 4, 4)
    rot = np.max(np.abs(got[..., :3, :3] - want[..., :3, :3]))
    pos = np.max(np.abs(got[..., :3, 3] - want[..., :3, 3])) / reach
    bottom = np.max(np.abs(got[..., 3, :] - want[..., 3, :]))
    return max(rot, bottom), pos


@pytest.mark.parametrize("precision", ["double", "float", "double-fast", "float-fast"])
@pytest.mark.parametrize("path", ALL_ROBOTS, ids=robot_id)
def test_c_matches_dh_product(path, precision, generated, tmp_path):
    """-fast: with <ROBOT>_FAST_SINCOS, the emitted polynomial sine and cosine."""
    robot, q = _samples(path)
    source = generated / robot.name / f"{robot.name}.c"
    defines = ["KINEGEN_USE_FLOAT"] if precision.startswith("float") else []
    if precision.endswith("fast"):
        defines.append(f"{robot.name.upper()}_FAST_SINCOS")
    precision = precision.split("-")[0]
    lib = compile_shared([source], tmp_path / f"{robot.name}_{'_'.join(defines)}.so", defines)
    real = np.float32 if precision == "float" else np.float64
    c = CRobot(lib, robot.name, robot.ndof, real)
    want = _reference(path, q)
    sizes = dict(fk=16, fk_0n=16, link_transforms=16 * robot.ndof, link_inverses=16 * robot.ndof)
    for function, size in sizes.items():
        got = np.array([c.call(function, x, size) for x in q])
        rot, pos = _split_error(got, want[function], robot.reach())
        if precision == "double":
            assert rot < 1e-12 and pos < 1e-12, (function, rot, pos)
        else:
            assert rot < 1e-5 and pos < 1e-5, (function, rot, pos)


@pytest.mark.parametrize("path", ALL_ROBOTS, ids=robot_id)
def test_python_matches_dh_product(path, python_module):
    robot, q = _samples(path)
    module = python_module(robot.name)
    want = _reference(path, q)
    assert module.NDOF == robot.ndof
    for function in want:
        got = np.array([getattr(module, function)(x).ravel() for x in q])
        rot, pos = _split_error(got, want[function], robot.reach())
        assert rot < 1e-12 and pos < 1e-12, (function, rot, pos)
    assert getattr(module, "fk")(q[0]).shape == (4, 4)
    assert getattr(module, "link_transforms")(q[0]).shape == (robot.ndof, 4, 4)


@pytest.mark.parametrize("path", ALL_ROBOTS, ids=robot_id)
def test_c_compiles_as_cxx(path, generated, tmp_path):
    """Firmware teams build the C inside C++ projects too."""
    import shutil
    import subprocess
    cxx = shutil.which("g++") or shutil.which("c++")
    if cxx is None:
        pytest.skip("no C++ compiler")
    name = Robot(path).name
    for define in ([], ["-DKINEGEN_USE_FLOAT"]):
        cmd = [cxx, "-x", "c++", "-std=c++11", "-pedantic-errors", "-Wall", "-Wextra", "-Werror",
               "-Wconversion", "-Wdouble-promotion", "-Wshadow", *STRICT_BOTH,
               "-Wmissing-declarations", "-O2", "-c", *define,
               str(generated / name / f"{name}.c"), "-o", str(tmp_path / f"{name}.o")]
        result = subprocess.run(cmd, capture_output=True, text=True)
        assert result.returncode == 0, result.stderr
