"""Single precision against double, every shipped robot (the figures in docs/accuracy.md).

Both builds get the same float-representable q, so the difference is the
float build's rounding alone. Bounds: float's unit roundoff is 6e-8 (ulp of 1
is 1.2e-7); an entry of an n-joint chain passes through about n rounded
products and sums, so errors of a few 1e-7 are expected, and the bounds are
1e-6 relative to the reach (position, linear Jacobian rows), 1e-6 for the
angular rows and 4e-6 (32 ulp) for the orthonormality of R.
"""

from __future__ import annotations

import numpy as np
import pytest

from conftest import SHIPPED, CRobot, robot_id
from dh_reference import Robot

BOUND = {"position": 1e-6, "orthonormality": 4e-6, "jacobian_linear": 1e-6, "jacobian_angular": 1e-6}
SAMPLES = 10_000


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_float_accuracy(path, c_library, capsys):
    robot = path.stem
    n = Robot(path).ndof
    double = CRobot(c_library(robot), robot, n, np.float64)
    single = CRobot(c_library(robot, ["KINEGEN_USE_FLOAT"]), robot, n, np.float32)
    rng = np.random.default_rng(8)
    qs = rng.uniform(-np.pi, np.pi, (SAMPLES, n)).astype(np.float32).astype(np.float64)
    reach, worst = 0.0, dict.fromkeys(BOUND, 0.0)
    for q in qs:
        td, tf = double.call("fk", q, 16).reshape(4, 4), single.call("fk", q, 16).reshape(4, 4)
        jd, jf = double.call("jacobian", q, 6 * n).reshape(6, n), single.call("jacobian", q, 6 * n).reshape(6, n)
        reach = max(reach, float(np.linalg.norm(td[:3, 3])))
        worst["position"] = max(worst["position"], np.abs(tf[:3, 3] - td[:3, 3]).max())
        worst["orthonormality"] = max(worst["orthonormality"],
                                      np.abs(tf[:3, :3].T @ tf[:3, :3] - np.eye(3)).max())
        worst["jacobian_linear"] = max(worst["jacobian_linear"], np.abs(jf[:3] - jd[:3]).max())
        worst["jacobian_angular"] = max(worst["jacobian_angular"], np.abs(jf[3:] - jd[3:]).max())
    measured = dict(worst, position=worst["position"] / reach,
                    jacobian_linear=worst["jacobian_linear"] / reach)
    with capsys.disabled():
        print(f"\n{robot}: reach {reach:.3f} m, float vs double over {SAMPLES} q: " +
              ", ".join(f"{k} {v:.2e}" for k, v in measured.items()))
    for key, bound in BOUND.items():
        assert measured[key] < bound, (key, measured[key])
