"""Warnings: the run goes on (exit 0, files written), and stderr says where and why."""

from __future__ import annotations

import pytest

from conftest import SHIPPED, run_cli

HEAD = "name: w\nconvention: modified\njoints:\n"
ARM = ("  - {type: revolute, alpha: 0, a: 0, d: 0.3}\n"
       "  - {type: revolute, alpha: pi/2, a: 0, d: 0}\n"
       "  - {type: revolute, alpha: 0, a: 0.4, d: 0}\n")

CASES = [
    ("degrees-as-radians", HEAD + ARM.replace("alpha: pi/2", "alpha: 90"),
     "w.yaml:5: joint 2, field 'alpha': 90 rad is more than a full turn: an angle in degrees?"),
    ("near-quarter-turn", HEAD + ARM.replace("alpha: pi/2", "alpha: 1.5708"),
     "w.yaml:5: joint 2, field 'alpha': 1.5708 is 3.7e-06 rad from pi/2: write pi/2"),
    ("near-quarter-turn-deg", "angle_unit: deg\n" + HEAD + ARM.replace("alpha: pi/2", "alpha: 89.99"),
     "w.yaml:6: joint 2, field 'alpha': 89.99 is 0.00017 rad from pi/2"),
    # joints 2..4 parallel (a planar arm), joint 5 on joint 4's axis (a = 0, alpha = 0)
    ("coincident-axes", HEAD + ARM + "  - {type: revolute, alpha: 0, a: 0.3, d: 0}\n"
                                     "  - {type: revolute, alpha: 0, a: 0, d: 0.2}\n",
     "the Jacobian has rank 4 < 5 at every configuration: joints 4 (q4), 5 (q5)"),
    ("parallel-prismatic", HEAD + "  - {type: prismatic, alpha: 0, a: 0, theta: 0}\n"
                                  "  - {type: prismatic, alpha: 0, a: 0.2, theta: 0}\n",
     "the Jacobian has rank 1 < 2 at every configuration: joints 1 (q1), 2 (q2)"),
]


@pytest.mark.parametrize("text, expected", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_warning(text, expected, tmp_path, capsys):
    path = tmp_path / "w.yaml"
    path.write_text(text)
    assert run_cli("generate", path, "--out", tmp_path / "out") == 0
    err = capsys.readouterr().err
    assert "kinegen: warning: " in err and expected in err, err
    assert (tmp_path / "out" / "w" / "w.c").is_file()


def test_shipped_robots_have_no_warnings(capsys):
    assert run_cli("validate", *SHIPPED) == 0
    assert "warning" not in capsys.readouterr().err
