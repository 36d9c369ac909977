"""The README's quick start as a new user runs it (issue 19): each snippet marked
`<!-- quickstart: FILE -->` is written to FILE, each marked `run` is run with bash
in that directory (beside this run's `generated/`), and what the C, Python and C++
programs print is checked against the NumPy DH product: the position and, by
central differences, the first column of the Jacobian's linear part."""

from __future__ import annotations

import os
import re
import subprocess
import sys

import numpy as np

from conftest import ROOT
from dh_reference import Robot
from helpers import eigen_include

SNIPPET = re.compile(r"<!-- quickstart: (\S+) -->\n```\w*\n(.*?)```", re.S)
PRINTED = re.compile(r"^p = (\S+) (\S+) (\S+)\nJ\[0:3, 0\] = (\S+) (\S+) (\S+)\n$")


def test_the_quick_start_builds_runs_and_prints_the_pose(generated, tmp_path):
    snippets = SNIPPET.findall((ROOT / "README.md").read_text())
    files = [name for name, _ in snippets if name != "run"]
    assert files == ["main.c", "main.py", "main.cpp"], files
    (tmp_path / "generated").symlink_to(generated, target_is_directory=True)
    env = dict(os.environ, CPATH=os.pathsep.join(filter(None, [str(eigen_include()), os.environ.get("CPATH")])))
    outputs = []
    for name, body in snippets:
        if name != "run":
            (tmp_path / name).write_text(body)
            continue
        command = body.strip().replace(".venv/bin/python", sys.executable)   # the README's venv is this one
        run = subprocess.run(["bash", "-c", command], cwd=tmp_path, env=env, capture_output=True, text=True)
        assert run.returncode == 0, (command, run.stdout, run.stderr)
        outputs.append(run.stdout)

    q = np.array(re.search(r"q\[6\] = \{([^}]*)\}", dict(snippets)["main.c"]).group(1).split(","), dtype=float)
    robot, h = Robot(ROOT / "robots" / "puma560.yaml"), 1e-6
    step = np.eye(6)[0] * h
    column = (robot.fk(q + step)[:3, 3] - robot.fk(q - step)[:3, 3]) / (2 * h)
    want = np.concatenate([robot.fk(q)[:3, 3], column])
    assert len(outputs) == 3
    for out in outputs:
        match = PRINTED.match(out)
        assert match, out
        got = np.array(match.groups(), dtype=float)
        assert np.abs(got - want).max() <= 5e-7 + 1e-9, (out, want)     # 6 decimals printed
