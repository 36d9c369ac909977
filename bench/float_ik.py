#!/usr/bin/env python3
"""The closed-form IK built in float (KINEGEN_USE_FLOAT), run on purpose: for each
shipped robot with one, how often a pose the arm takes (T = fk(q) in double, rounded
to float) gets no solution, at random q and at q bisected onto each singular set
(singularity_factors in double), how often the singular set's flag is set there,
and the worst miss of a returned solution (rotation entries, position over the
robot's scale; the NumPy DH product in double is the oracle).

    .venv/bin/python bench/float_ik.py [--random 20000] [--singular 500] [-D NAME=VALUE ...] [robot ...]

-D is passed to the float build (an overridden tolerance, e.g. -D PUMA560_IK_EPS=1e-6f).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "tests"), str(ROOT)]

from conftest import CRobot  # noqa: E402
from dh_reference import Robot  # noqa: E402
from helpers import CIK, free_joint  # noqa: E402
from test_jacobian import _singular_configuration  # noqa: E402
from verify import SINGULAR_FLAG as FLAG, ik_misses  # noqa: E402

def _library(robot: str, work: pathlib.Path, defines=()) -> pathlib.Path:
    out = work / f"{robot}_{len(list(work.iterdir()))}.so"
    subprocess.run(["cc", "-std=c99", "-O2", "-fPIC", "-shared", *[f"-D{d}" for d in defines],
                    str(ROOT / "generated" / robot / f"{robot}.c"), "-o", str(out), "-lm"], check=True)
    return out


def _solve(ik: CIK, free, T, q):
    return ik.ik(T) if free is None else ik.ik(T, q[free])


def measure(robot_name: str, random: int, singular: int, defines, work: pathlib.Path) -> list[str]:
    meta = json.loads((ROOT / "generated" / robot_name / f"{robot_name}.json").read_text())
    robot = Robot(ROOT / "robots" / f"{robot_name}.yaml")
    robot.singular_joints = [f["joints"] for f in meta.get("singularities", [])]
    double = CRobot(_library(robot_name, work), robot_name, robot.ndof, np.float64)
    free = free_joint(meta)
    single = CIK(_library(robot_name, work, ["KINEGEN_USE_FLOAT", *defines]), robot_name, robot.ndof,
                 np.float32, free=free)
    rng = np.random.default_rng(19)
    rows = []
    sets = [("random", None, robot.random_q(rng, random))]
    for index, factor in enumerate(meta.get("singularities", [])):
        qs = [_singular_configuration(robot, double, index, len(robot.singular_joints), rng)
              for _ in range(singular)]
        sets.append((factor["kind"], index, qs))
    for kind, _, qs in sets:
        empty, flagged, worst = 0, 0, 0.0
        for q in qs:
            T = robot.fk(q).astype(np.float32).astype(float)
            sols = _solve(single, free, T, q)
            if not sols:
                empty += 1
                continue
            worst = max(worst, float(ik_misses(robot, [s for s, _ in sols], T).max()))
            flagged += kind in FLAG and any(f & FLAG[kind] for _, f in sols)
        flag = f"{flagged:6d}" if kind in FLAG else "     -"
        rows.append(f"{robot_name:16s} {kind:9s} {len(qs):6d} {empty:8d} {flag} {worst:10.2e}")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--random", type=int, default=20000)
    parser.add_argument("--singular", type=int, default=500)
    parser.add_argument("-D", dest="defines", action="append", default=[])
    parser.add_argument("robots", nargs="*")
    args = parser.parse_args()
    names = args.robots or sorted(
        p.parent.name for p in (ROOT / "generated").glob("*/*.json")
        if json.loads(p.read_text())["ik"].get("closed_form"))
    work = pathlib.Path(tempfile.mkdtemp())
    print(f"{'robot':16s} {'poses':9s} {'count':>6s} {'no sol.':>8s} {'flag':>6s} {'worst miss':>10s}")
    for name in names:
        for row in measure(name, args.random, args.singular, args.defines, work):
            print(row, flush=True)


if __name__ == "__main__":
    main()
