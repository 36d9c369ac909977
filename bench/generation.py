"""Generation time per robot and per stage (a benchmark, not a test).

    python bench/generation.py [--repeat 5] [--with-trigsimp]

Prints the median over --repeat runs of each stage of the pipeline for each
shipped robot, each run in a fresh process so that no cache is warm, the wall time of one `kinegen generate` process for all of
them (SymPy's import included), and, with --with-trigsimp, the time SymPy's
general trigsimp takes on the same anthropomorphic FK, side by side.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from generator import pipeline, spec  # noqa: E402


_WORKER = """
import json, sys, time
sys.path.insert(0, sys.argv[1])
from generator import pipeline, spec
start = time.perf_counter()
robot = spec.load(sys.argv[2])
load = time.perf_counter() - start
result = pipeline.run(robot)
print(json.dumps(dict(load=load, **result.timings)))
"""


def cold_run(path: Path) -> dict:
    """Stage timings of one generation in a fresh process (SymPy imported, caches empty):
    what a user waits for, SymPy's import aside."""
    out = subprocess.run([sys.executable, "-c", _WORKER, str(ROOT), str(path)],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def stage_table(repeat: int) -> None:
    rows_out = []
    for path in sorted((ROOT / "robots").glob("*.yaml")):
        rows = [cold_run(path) for _ in range(repeat)]
        totals = [sum(r.values()) for r in rows]
        med = {k: statistics.median(r[k] for r in rows) * 1000 for k in rows[0]}
        rows_out.append((path.stem, spec.load(str(path)).ndof, med,
                         statistics.median(totals) * 1000, min(totals) * 1000))
    stages = list(rows_out[0][2])
    print(f"cold generation, one fresh process per run (ms; median of {repeat}, min of total)")
    print(f"{'robot':16} {'n':>2} " + " ".join(f"{s:>9}" for s in stages) +
          f" {'total':>9} {'min':>7}")
    for name, ndof, med, total, low in rows_out:
        print(f"{name:16} {ndof:>2} " + " ".join(f"{med[s]:9.1f}" for s in stages) +
              f" {total:9.1f} {low:7.1f}")


def process_time() -> None:
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "generator", "generate",
                        *map(str, sorted((ROOT / "robots").glob("*.yaml"))), "--out", out],
                       check=True, cwd=ROOT, capture_output=True)
        print(f"one 'kinegen generate' process, all shipped robots: "
              f"{(time.perf_counter() - start) * 1000:.0f} ms wall (imports included)")


def trigsimp_baseline() -> None:
    import sympy
    from generator.derive import kinematics, model
    robot = spec.load(str(ROOT / "robots" / "anthropomorphic.yaml"))
    start = time.perf_counter()
    kinematics.derive(model.build(robot))
    ours = time.perf_counter() - start
    q = sympy.symbols("q1:7", real=True)
    l3, d4 = sympy.symbols("l3 d4", real=True)
    rows = [(0, 0, 0), (sympy.pi / 2, 0, 0), (0, l3, 0), (-sympy.pi / 2, 0, d4),
            (sympy.pi / 2, 0, 0), (-sympy.pi / 2, 0, 0)]
    start = time.perf_counter()
    t = sympy.eye(4)
    for (alpha, a, d), qi in zip(rows, q):
        ca, sa, ct, st = sympy.cos(alpha), sympy.sin(alpha), sympy.cos(qi), sympy.sin(qi)
        t = t * sympy.Matrix([[ct, -st, 0, a], [ca * st, ca * ct, -sa, -d * sa],
                              [sa * st, sa * ct, ca, d * ca], [0, 0, 0, 1]])
    t = t.applyfunc(sympy.trigsimp)
    naive = time.perf_counter() - start
    print(f"anthropomorphic FK derivation: kinegen {ours * 1000:.1f} ms, "
          f"SymPy product + trigsimp {naive * 1000:.0f} ms (ratio {naive / ours:.0f}x, same run)")


def chain_table(sizes) -> None:
    """Generation time against joint count: a serial chain with alternating
    +-pi/2 twists, link lengths and offsets (every joint's axis skew to the next)."""
    print(f"{'joints':>6} {'total ms':>9}  stages (ms)")
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            rows = [f"  - {{type: revolute, alpha: {'pi/2' if k % 2 else '-pi/2' if k else 0}, "
                    f"a: {0.1 + 0.01 * k}, d: {0.05 * k}}}" for k in range(n)]
            path = Path(tmp) / f"chain{n}.yaml"
            path.write_text(f"name: chain{n}\nconvention: modified\njoints:\n" + "\n".join(rows) + "\n")
            robot = spec.load(str(path))
            start = time.perf_counter()
            result = pipeline.run(robot)
            total = time.perf_counter() - start
            stages = ", ".join(f"{k} {v * 1000:.0f}" for k, v in result.timings.items())
            print(f"{n:>6} {total * 1000:9.0f}  {stages}")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--with-trigsimp", action="store_true")
    parser.add_argument("--chains", type=int, nargs=2, metavar=("MIN", "MAX"),
                        help="also time generic chains of MIN..MAX joints")
    args = parser.parse_args()
    stage_table(args.repeat)
    process_time()
    if args.with_trigsimp:
        trigsimp_baseline()
    if args.chains:
        chain_table(range(args.chains[0], args.chains[1] + 1))


if __name__ == "__main__":
    main()
