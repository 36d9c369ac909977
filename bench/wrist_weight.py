"""The wrist weight of eq. 19.105-19.106 at work (a measurement, not a test).

    python bench/wrist_weight.py [--count 200] [--damping 0.05] [--w-min 0.1]

For each shipped arm with a spherical wrist, `count` configurations are drawn at
random and q5 is bisected onto the wrist singularity (axes 4 and 6 aligned). At
each, a random twist v is inverted by plain DLS and by DLS weighted with
wrist_weight(q, sigma_min, eps = 0.1, w_min); printed: how often the weighted
solution tracks the five feasible task directions (those orthogonal to [0; u],
u = axis 4 x axis 5) better, and the median errors along them and along u.
"""

from __future__ import annotations

import argparse
import importlib.util
import math
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
WRISTS = ("anthropomorphic", "kr6", "puma560", "stanford")


def _module(robot: str):
    spec = importlib.util.spec_from_file_location(robot, ROOT / "generated" / robot / f"{robot}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _wrist_singular(module, rng):
    q = rng.uniform(-math.pi, math.pi, 6)

    def f(x):
        y = q.copy()
        y[4] = x
        w = module.jacobian(y)[3:]
        return float(np.cross(w[:, 3], w[:, 5]) @ w[:, 4])
    grid = np.linspace(-math.pi, math.pi, 65)
    a, b = next((a, b) for a, b in zip(grid, grid[1:]) if f(a) * f(b) <= 0)
    for _ in range(80):
        m = (a + b) / 2
        a, b = (a, m) if f(a) * f(m) <= 0 else (m, b)
    q[4] = (a + b) / 2
    return q


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=200)
    parser.add_argument("--damping", type=float, default=0.05)
    parser.add_argument("--w-min", type=float, default=0.1)
    args = parser.parse_args()
    print(f"{'robot':16} {'weighted better':>16} {'feasible err: DLS':>18} {'weighted':>9} "
          f"{'along u: DLS':>13} {'weighted':>9}")
    for robot in WRISTS:
        module = _module(robot)
        rng = np.random.default_rng(105)
        better, plain, weighted, plain_u, weighted_u = 0, [], [], [], []
        for _ in range(args.count):
            q = _wrist_singular(module, rng)
            J = module.jacobian(q)
            W, _ = module.wrist_weight(q, module.sigma_min(q), 0.1, args.w_min)
            u = np.cross(J[3:, 3], J[3:, 4])
            u = np.concatenate([np.zeros(3), u / np.linalg.norm(u)])
            feasible = np.eye(6) - np.outer(u, u)
            v = rng.normal(size=6)
            e1 = J @ module.dls_task(q, v, module.ROWS_ALL, None, args.damping) - v
            e2 = J @ module.dls_task(q, v, module.ROWS_ALL, W, args.damping) - v
            plain.append(np.linalg.norm(feasible @ e1))
            weighted.append(np.linalg.norm(feasible @ e2))
            plain_u.append(abs(u @ e1))
            weighted_u.append(abs(u @ e2))
            better += weighted[-1] < plain[-1]
        print(f"{robot:16} {better:>9} / {args.count:<4} {np.median(plain):>18.3g} {np.median(weighted):>9.3g} "
              f"{np.median(plain_u):>13.3g} {np.median(weighted_u):>9.3g}")


if __name__ == "__main__":
    main()
