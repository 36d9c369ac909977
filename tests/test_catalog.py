"""The catalogue of real arms (robots/catalog/): a lighter tier than the shipped
robots. The committed output is current (kinegen check), every arm's C is
compiled once, all arms in one library per precision, and every function of
every arm is checked numerically (tests/verify.py); arms with a closed-form IK
get it checked at random poses, in Python, C and C++."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

import verify
from conftest import CATALOG, ROOT, compile_shared, load_module, require_cross, run_cli
from dh_reference import Robot
from helpers import CIK, CppIK, cpp_ik_library, free_joint
from verify import in_limit_turn

OUT = ROOT / "generated" / "catalog"
SAMPLES = 8
POSES = 100


def _meta(path):
    return json.loads((OUT / path.stem / f"{path.stem}.json").read_text())


def test_the_catalogue_has_at_least_twenty_arms():
    assert len(CATALOG) >= 20


@pytest.mark.parametrize("path", CATALOG, ids=lambda p: p.stem)
def test_each_arm_cites_its_sources(path):
    """The maker's document, and the machine-readable description it was checked with."""
    head = " ".join(line for line in path.read_text().splitlines() if line.startswith("#"))
    assert re.search(r"(?i)specification|data ?sheet|manual|user guide|DH parameters|"
                     r"kinematic and dynamic", head), head
    assert re.search(r"[\w.-]+/[\w./-]+\.(xacro|urdf|yaml|py|m|cs|md)\b", head), head


def test_the_committed_output_is_current(capsys):
    require_cross()               # the headers' stack figures (--stack)
    assert run_cli("check", *CATALOG, "--out", OUT) == 0, capsys.readouterr().out


@pytest.fixture(scope="module")
def libraries():
    sources = [OUT / p.stem / f"{p.stem}.c" for p in CATALOG]
    return {"double": compile_shared(sources, OUT / "unused.so"),
            "float": compile_shared(sources, OUT / "unused.so", ["KINEGEN_USE_FLOAT"])}


@pytest.mark.parametrize("path", CATALOG, ids=lambda p: p.stem)
def test_every_function_of_a_catalogue_arm(path, libraries):
    name = path.stem
    robot, module, meta = Robot(path), load_module(OUT / name / f"{name}.py"), _meta(path)
    qs = robot.random_q(np.random.default_rng(17), SAMPLES)
    verify.check_python(module, robot, meta, qs)
    header = (OUT / name / f"{name}.h").read_text()
    for precision, library in libraries.items():
        verify.check_c(library, header, name, module, robot, qs, precision, meta)


WITH_IK = [p for p in CATALOG if _meta(p)["ik"]["closed_form"]] if OUT.is_dir() else []


@pytest.fixture(scope="module")
def cpp_ik(tmp_path_factory):
    """The C++ IK of every catalogue arm that has one, in one library."""
    return cpp_ik_library([OUT / p.stem for p in WITH_IK], tmp_path_factory.mktemp("cpp") / "ik.so")


@pytest.mark.parametrize("path", WITH_IK, ids=lambda p: p.stem)
def test_closed_form_ik_of_a_catalogue_arm(path, libraries, cpp_ik):
    name = path.stem
    robot, module = Robot(path), load_module(OUT / name / f"{name}.py")
    free = free_joint(_meta(path))          # a 7R arm: ik(T, q_free)
    c, cpp = (CIK(libraries["double"], name, robot.ndof, free=free),
              CppIK(cpp_ik, name, robot.ndof, free=free))
    limits = [j["limits"] for j in robot.joints]
    scale = max(1.0, robot.reach())
    for q in robot.random_q(np.random.default_rng(23), POSES):
        T = robot.fk(q)
        given = () if free is None else (q[free],)
        sols = module.ik(T, *given)
        header = cpp.ik(T, *given)
        assert [f for _, f in sols] == [f for _, f in c.ik(T, *given)] == [f for _, f in header]
        assert all(np.abs(a - b).max() < 1e-9 for (a, _), (b, _) in zip(sols, header))
        for s, _ in sols:
            miss = np.abs(robot.fk(s) - T)
            assert miss[:3, :3].max() < 1e-10 and miss[:3, 3].max() < 1e-10 * scale
        reported = np.array([in_limit_turn(v, lim) for v, lim in zip(q, limits)])
        if free is not None:
            reported[free] = q[free]        # q_free is copied as given
        assert min(np.abs(s - reported).max() for s, _ in sols) < 1e-8
        near, _ = module.ik_nearest(T, q)
        assert np.abs(near - q).max() < 1e-8
        for nearest in (c.nearest, cpp.nearest):
            status, near = nearest(T, q)
            assert status >= 0 and np.abs(near - q).max() < 1e-8
