"""Parameters as a run-time struct: calibrated geometry without regenerating."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest

from conftest import ALL_ROBOTS, ROOT, CRobot, compile_shared, load_module, run_cli
from dh_reference import Robot

ROBOTS = ALL_ROBOTS


@pytest.fixture(scope="module")
def struct_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("struct")
    assert run_cli("generate", *ROBOTS, "--out", out, "--params", "struct") == 0
    return out


def _perturbed(robot: Robot, rng):
    return {k: v * (1 + 0.1 * rng.uniform(-1, 1)) for k, v in robot.names.items()
            if k in (robot.data.get("parameters") or {})}


@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("path", ROBOTS, ids=lambda p: p.stem)
def test_struct_parameters_in_c(path, precision, struct_out, tmp_path):
    nominal = Robot(path)
    name = nominal.name
    rng = np.random.default_rng(3)
    lib = compile_shared([struct_out / name / f"{name}.c"], tmp_path / f"{name}.so",
                         ["KINEGEN_USE_FLOAT"] if precision == "float" else [])
    real = ctypes.c_float if precision == "float" else ctypes.c_double
    names = list(nominal.data.get("parameters") or {})
    if not names:
        pytest.skip("robot without parameters")

    class Params(ctypes.Structure):
        _fields_ = [(n, real) for n in names]

    params = Params()
    c = CRobot(lib, name, nominal.ndof, np.float32 if precision == "float" else np.float64, params)
    c.lib[f"{name}_params_default"](ctypes.byref(params))
    assert [getattr(params, n) for n in names] == pytest.approx(
        [nominal.names[n] for n in names], rel=1e-7)
    tol = 1e-12 if precision == "double" else 1e-5
    for trial in range(3):
        values = _perturbed(nominal, rng) if trial else {}
        robot = Robot(path, overrides=values) if values else nominal
        if values:
            for n in names:
                setattr(params, n, values[n])
        for q in robot.random_q(rng, 40):
            got = c.call("fk", q, 16).reshape(4, 4)
            assert np.max(np.abs(got - robot.fk(q))) < tol * max(1.0, robot.reach())


def test_struct_parameters_in_python(struct_out):
    path = ROOT / "robots" / "ur5.yaml"
    module = load_module(struct_out / "ur5" / "ur5.py")
    robot = Robot(path, overrides={"a2": -0.43, "d6": 0.09})
    params = module.Params(a2=-0.43, d6=0.09)
    for q in robot.random_q(np.random.default_rng(5), 50):
        assert np.allclose(module.fk(q, params), robot.fk(q), atol=1e-12)
        assert np.allclose(module.fk(q), Robot(path).fk(q), atol=1e-12)
