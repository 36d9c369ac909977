"""Numerical IK (a benchmark, not a test): kinegen's emitted <robot>_ik_numeric against
roboticstoolbox-python's ik_LM (its C++ Levenberg-Marquardt) in the same run.

    python bench/ik_numeric.py [--count 10000] [--rtb-count 2000] [--robots puma560 ur5 panda]

For each robot, `count` configurations q are drawn uniformly within the joint limits
(fixed seed) and `count` starts likewise; the pose to solve is fk(q), the start q0.
The C (gcc -O2, double and float) solves every pose from its start with the default
options (for a robot with closed-form IK: seeded by ik_nearest, and again with
closed_form = 0, damped Newton alone); each solve is timed alone (clock_gettime), so
the mean and the 99th percentile are per solve. The same program then times one
FK + J (<robot>_kinematics) over the starts: the mean is also given in those calls
(the issue's budget is 100 of them: 10 us at 0.1 us each), which this noisy machine's
speed from day to day does not move. roboticstoolbox solves the first `rtb-count` poses of its
own model of the robot (DH Puma 560, DH UR5, the Panda URDF: their poses differ from
kinegen's, the joint configurations and starts are the same), from the same starts,
at its default tolerance (E = e^T e / 2 < 1e-6, an error up to 1.4e-3) and at 1e-20
(an error of 1.4e-10, near kinegen's 1e-12); its times include the Python call.
Every success is checked: the pose of the returned q against the target.
"""

from __future__ import annotations

import argparse
import importlib.util
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

HARNESS = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "ROBOT.h"
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1e9 + t.tv_nsec; }
int main(int argc, char **argv) {
    int N = atoi(argv[1]), k, j;
    ROBOT_ik_options options;
    double *T = malloc(sizeof(double) * 16 * (size_t)N), *Q0 = malloc(sizeof(double) * NDOF * (size_t)N);
    double *out = malloc(sizeof(double) * (NDOF + 2) * (size_t)N);
    ROBOT_real t[16], q0[NDOF], q[NDOF], det = 0;
    FILE *f = fopen(argv[2], "rb");
    if (!f || fread(T, sizeof(double), 16 * (size_t)N, f) != 16 * (size_t)N) return 2;
    fclose(f);
    f = fopen(argv[3], "rb");
    if (!f || fread(Q0, sizeof(double), NDOF * (size_t)N, f) != NDOF * (size_t)N) return 2;
    fclose(f);
    ROBOT_ik_options_default(&options);
    options.closed_form = atoi(argv[5]);
    for (k = 0; k < N; ++k) {
        double t0;
        int status;
        for (j = 0; j < 16; ++j) t[j] = (ROBOT_real)T[16 * k + j];
        for (j = 0; j < NDOF; ++j) q0[j] = (ROBOT_real)Q0[NDOF * k + j];
        t0 = now();
        status = ROBOT_ik_numeric(t, q0, &options, q);
        out[(NDOF + 2) * k] = now() - t0;
        out[(NDOF + 2) * k + 1] = status;
        for (j = 0; j < NDOF; ++j) out[(NDOF + 2) * k + 2 + j] = q[j];
    }
    f = fopen(argv[4], "wb");
    fwrite(out, sizeof(double), (NDOF + 2) * (size_t)N, f);
    fclose(f);
    {   /* the unit of the budget: one FK + J (ROBOT_kinematics) at the same q, same build */
        ROBOT_real Tk[16], J[6 * NDOF], sum = 0;
        double t0 = now();
        for (k = 0; k < N; ++k) {
            for (j = 0; j < NDOF; ++j) q0[j] = (ROBOT_real)Q0[NDOF * k + j];
            ROBOT_kinematics(q0, Tk, J KDET);
            sum += Tk[3] + J[0];
        }
        (void)det;
        printf("%.6f %g\n", (now() - t0) / N, (double)sum);
    }
    return 0;
}
"""


def _module(robot: str):
    spec = importlib.util.spec_from_file_location(robot, ROOT / "generated" / robot / f"{robot}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _limits(robot: str) -> tuple[np.ndarray, np.ndarray]:
    import sys
    sys.path.insert(0, str(ROOT / "tests"))
    from dh_reference import Robot
    joints = Robot(ROOT / "robots" / f"{robot}.yaml").joints
    low = np.array([j["limits"][0] if j["limits"] else -np.pi for j in joints])
    high = np.array([j["limits"][1] if j["limits"] else np.pi for j in joints])
    return low, high


def _row(name, solved, times_us, errors, unit_us=None):
    """unit_us: one FK + J of the same build, so the mean is also given in FK + J calls
    (the issue's budget: 10 us at 0.1 us per FK + J, 100 calls)."""
    rate = solved.mean()
    t = np.asarray(times_us)
    calls = f"{t.mean() / unit_us:10.0f}" if unit_us else f"{'':>10}"
    print(f"  {name:<38} {rate * 100:8.2f}% {t.mean():9.1f} {np.percentile(t, 99):9.1f} {calls} "
          f"{(np.max(errors) if len(errors) else float('nan')):10.1e}")


def kinegen_c(robot, module, poses, starts, work: Path, precision: str, closed_form: int):
    """(solved, times in us, errors, one kinematics() call in us) of the C, timed in one run."""
    cc = shutil.which("gcc") or shutil.which("cc")
    exe = work / f"{robot}_{precision}"
    src = work / f"{robot}_harness.c"
    n = starts.shape[1]
    src.write_text(HARNESS.replace("ROBOT_", f"{robot}_").replace("ROBOT", robot)
                   .replace("NDOF", f"{robot.upper()}_NDOF")
                   .replace(" KDET", ", &det" if n == 6 else ""))
    defines = ["-DKINEGEN_USE_FLOAT"] if precision == "float" else []
    subprocess.run([cc, "-O2", *defines, f"-I{ROOT / 'generated' / robot}", str(src),
                    str(ROOT / "generated" / robot / f"{robot}.c"), "-o", str(exe), "-lm"], check=True)
    poses.astype(np.float64).tofile(work / "T.bin")
    starts.astype(np.float64).tofile(work / "Q0.bin")
    run = subprocess.run([str(exe), str(len(poses)), str(work / "T.bin"), str(work / "Q0.bin"),
                          str(work / "out.bin"), str(closed_form)], check=True, capture_output=True, text=True)
    out = np.fromfile(work / "out.bin").reshape(len(poses), n + 2)
    solved = out[:, 1] >= 0
    errors = [np.abs(module.fk(q) - T).max() for q, T in zip(out[solved, 2:], poses[solved])]
    return solved, out[:, 0] / 1e3, errors, float(run.stdout.split()[0]) / 1e3


RTB_MODELS = {"puma560": ("DH", "Puma560"), "ur5": ("DH", "UR5"), "panda": (None, "Panda")}


def rtb_model(robot: str):
    import roboticstoolbox as rtb
    family, name = RTB_MODELS[robot]
    return getattr(rtb.models.DH if family else rtb.models, name)()


def rtb_runs(robot, qs, starts, tol):
    model = rtb_model(robot)
    solved, times, errors = [], [], []
    low, high = model.qlim      # its own limits, where they are narrower than kinegen's
    for q, q0 in zip(np.clip(qs, low, high), np.clip(starts, low, high)):
        T = model.fkine(q).A
        t0 = time.perf_counter()
        sol = model.ik_LM(T, q0=q0, tol=tol)
        times.append((time.perf_counter() - t0) * 1e6)
        solved.append(bool(sol.success))
        if sol.success:
            errors.append(np.abs(model.fkine(sol.q).A - T).max())
    return np.array(solved), times, errors


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--count", type=int, default=10_000)
    parser.add_argument("--rtb-count", type=int, default=2000)
    parser.add_argument("--robots", nargs="*", default=["puma560", "ur5", "panda"])
    args = parser.parse_args()
    have_rtb = importlib.util.find_spec("roboticstoolbox") is not None
    if not have_rtb:
        print("roboticstoolbox-python not installed (pip install -e .[bench]): kinegen only")
    print(f"  {'solver':<38} {'success':>9} {'mean us':>9} {'p99 us':>9} {'mean/FK+J':>10} {'max |dT|':>10}")
    for robot in args.robots:
        module = _module(robot)
        low, high = _limits(robot)
        rng = np.random.default_rng(16)
        qs = rng.uniform(low, high, size=(args.count, len(low)))
        starts = rng.uniform(low, high, size=(args.count, len(low)))
        poses = np.array([module.fk(q) for q in qs])
        print(f"{robot} ({args.count} poses; roboticstoolbox {args.rtb_count})")
        closed_form = hasattr(module, "ik_nearest")     # seeded by the closed form by default
        with tempfile.TemporaryDirectory() as tmp:
            for precision in ("double", "float"):
                for seeded in ([1, 0] if closed_form else [0]):
                    solved, times, errors, unit = kinegen_c(robot, module, poses, starts, Path(tmp), precision, seeded)
                    label = ", closed-form seed" if seeded else (", Newton alone" if closed_form else "")
                    _row(f"kinegen C {precision}{label}", solved, times, errors, unit)
                print(f"  {'':<38} one FK + J ({robot}_kinematics, {precision}): {unit * 1e3:.0f} ns")
        if have_rtb and args.rtb_count > 0 and robot in RTB_MODELS:
            m = args.rtb_count
            for tol in (1e-6, 1e-20):
                solved, times, errors = rtb_runs(robot, qs[:m], starts[:m], tol)
                _row(f"roboticstoolbox ik_LM tol {tol:g}", solved, times, errors)


if __name__ == "__main__":
    main()
