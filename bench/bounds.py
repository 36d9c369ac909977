"""Wall time and peak memory of one `kinegen generate` process on the robots that
test the work bounds (a benchmark, not a test; issue 14).

    python bench/bounds.py [--only g7 r16 ...] [--old PATH]

Each robot is generated in a fresh process (imports included), as a user runs
it; peak memory is that process's maximum resident set. `--old PATH` runs a
checkout of another version (a `git worktree` of it) on the same robots in the
same run, capped at 4 GB and 300 s, so that the two can be compared side by side.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

TWISTS = [0.3, 0.7, 1.1, 0.5, 0.9, 1.3, 0.2, 0.6, 1.0, 0.4, 0.8, 1.2, 0.35, 0.75, 1.15, 0.55]


def _chain(name: str, rows: list[str], header: str = "") -> str:
    return f"name: {name}\nconvention: modified\n{header}joints:\n" + "\n".join(rows) + "\n"


def robots() -> dict[str, tuple[str, list[str]]]:
    """name -> (robot file text, extra options)."""
    out = {}
    for name in ("anthropomorphic", "panda"):
        out[name] = ((ROOT / "robots" / f"{name}.yaml").read_text(), [])
    out["generic6"] = (_chain("generic6", [
        "  - {type: revolute, alpha: 0, a: 0, d: 0.33}",
        "  - {type: revolute, alpha: 0.3, a: 0.05, d: 0.02}",
        "  - {type: revolute, alpha: 0.7, a: 0.44, d: 0.03}",
        "  - {type: revolute, alpha: 1.1, a: 0.04, d: 0.42}",
        "  - {type: revolute, alpha: 1.3, a: 0.01, d: 0.02}",
        "  - {type: revolute, alpha: 0.9, a: 0.02, d: 0.08}"]), [])
    alpha, a, d = [0, -90, 0, -90, 90, -90], [0, 0, 0.4318, 0.0203, 0, 0], [0, 0, 0.15005, 0.4318, 0, 0]
    params = "".join(f"  alpha{k + 1}: {alpha[k]}\n  a{k + 1}: {a[k]}\n  d{k + 1}: {d[k]}\n"
                     f"  o{k + 1}: 0\n" for k in range(6))
    out["puma560_calibrated"] = (_chain("puma560_calibrated", [
        f"  - {{type: revolute, alpha: alpha{k}, a: a{k}, d: d{k}, offset: o{k}}}"
        for k in range(1, 7)], f"angle_unit: deg\nparameters:\n{params}"), ["--params", "struct"])
    for n in (7, 8, 9, 16):
        out[f"generic{n}"] = (_chain(f"generic{n}", [
            f"  - {{type: revolute, alpha: {TWISTS[k]}, a: 0.1, d: 0.05}}" for k in range(n)]), [])
    quarter = ["pi/2", "-pi/2", "0", "pi/2"]
    for n in (10, 16):
        out[f"quarter{n}"] = (_chain(f"quarter{n}", [
            f"  - {{type: revolute, alpha: {quarter[k % 4]}, a: 0.1, d: 0.05}}"
            for k in range(n)]), [])
    out["mixed16"] = (_chain("mixed16", [       # 3 generic twists, then quarter turns
        f"  - {{type: revolute, alpha: {t}, a: 0.1, d: 0.05}}"
        for t in TWISTS[:3] + quarter * 3 + ["0"]]), [])
    out["prismatic16"] = (_chain("prismatic16", [
        f"  - {{type: prismatic, alpha: {quarter[k % 4]}, a: 0.1, theta: {quarter[(k + 1) % 4]}}}"
        for k in range(16)]), [])
    return out


# Runs one command and prints its wall time, peak RSS (KB) and exit status as JSON.
_MEASURE = """
import json, resource, subprocess, sys, time
start = time.perf_counter()
try:
    code = subprocess.run(sys.argv[2:], capture_output=True, timeout=float(sys.argv[1])).returncode
except subprocess.TimeoutExpired:
    code = "timeout"
print(json.dumps(dict(wall=time.perf_counter() - start, code=code,
                      rss=resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)))
"""


def measure(checkout: Path, robot: Path, out: Path, options: list[str], timeout: float,
            cap_kb: int | None) -> dict:
    command = [sys.executable, "-m", "generator", "generate", str(robot), "--out", str(out),
               *options]       # stderr is a pipe: no progress lines, in any version
    if cap_kb:
        command = ["sh", "-c", f'ulimit -v {cap_kb}; exec "$@"', "sh", *command]
    env_path = f"PYTHONPATH={checkout}"
    run = subprocess.run(["env", env_path, sys.executable, "-c", _MEASURE, str(timeout), *command],
                         capture_output=True, text=True, cwd=checkout, check=True)
    result = json.loads(run.stdout)
    meta = out / robot.stem / f"{robot.stem}.json"
    if result["code"] == 0 and meta.exists():
        result["det"] = json.loads(meta.read_text()).get("determinant")     # 6 joints only
    return result


def _cell(r: dict) -> str:
    status = "ok" if r["code"] == 0 else f"exit {r['code']}"
    det = f", det {r['det']}" if r.get("det") else ""
    return f"{r['wall']:7.1f} s {r['rss'] / 1024:7.0f} MB  {status}{det}"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--only", nargs="+", help="robots of the table to run")
    parser.add_argument("--old", type=Path, help="another checkout to run beside this one")
    args = parser.parse_args()
    table = robots()
    names = args.only or list(table)
    print(f"{'robot':20} {'this checkout':40}" + (f" {'--old':40}" if args.old else ""))
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            text, options = table[name]
            robot = Path(tmp) / f"{name}.yaml"
            robot.write_text(text)
            row = [measure(ROOT, robot, Path(tmp) / "new", options, 3600, None)]
            if args.old:
                row.append(measure(args.old, robot, Path(tmp) / "old", options, 300, 4_500_000))
            print(f"{name:20} " + " ".join(f"{_cell(r):40}" for r in row), flush=True)


if __name__ == "__main__":
    main()
