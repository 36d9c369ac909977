"""Emitted Python: time per scalar call and for a NumPy batch (a benchmark, not a test).

    python bench/python_speed.py [--robots anthropomorphic panda] [--batch 100000]
"""

from __future__ import annotations

import argparse
import importlib.util
import time
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "generated" / name / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--robots", nargs="+", default=["anthropomorphic", "panda"])
    parser.add_argument("--batch", type=int, default=100_000)
    args = parser.parse_args()
    print(f"{'robot':16} {'fk(q) us':>9} {'kinematics(q) us':>17} "
          f"{'fk_batch ms':>12} {'kinematics_batch ms':>20}   (N = {args.batch}, best of 5)")
    for name in args.robots:
        m = load(name)
        q = list(np.random.default_rng(0).uniform(-3, 3, m.NDOF))
        one = lambda f: min(timeit.repeat(lambda: f(q), number=2000, repeat=5)) / 2000 * 1e6  # noqa: E731
        Q = np.random.default_rng(1).uniform(-3, 3, (args.batch, m.NDOF))

        def batch(f):
            f(Q)
            best = float("inf")
            for _ in range(5):
                start = time.perf_counter()
                f(Q)
                best = min(best, time.perf_counter() - start)
            return best * 1e3
        print(f"{name:16} {one(m.fk):9.2f} {one(m.kinematics):17.2f} "
              f"{batch(m.fk_batch):12.1f} {batch(m.kinematics_batch):20.1f}")


if __name__ == "__main__":
    main()
