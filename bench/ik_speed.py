"""Closed-form IK speed (a benchmark, not a test): ns per <robot>_ik call.

    python bench/ik_speed.py [--calls 200]

For each shipped robot with a closed-form IK, one executable (gcc -O3
-march=native) computes FK poses of 1024 random configurations, then times
<robot>_ik over them (all solutions, up to 8; a 7R arm at each pose's own value of
its free joint) and <robot>_ik_nearest; median of 9 rounds. The same again built
with -D<ROBOT>_FAST_ATAN2 (the emitted rational atan2 instead of libm's), run right
after, so the two columns are side by side. IKFast's documentation claims about
4 us per call.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

HARNESS = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "ROBOT.h"
#define M 1024
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1e9 + t.tv_nsec; }
static int cmp(const void *a, const void *b) { double x = *(const double *)a, y = *(const double *)b; return (x > y) - (x < y); }
static double T[M][16], Q[M][NDOF];
volatile double sink;
int main(int argc, char **argv) {
    int R = argc > 1 ? atoi(argv[1]) : 200, m, r, rep, total = 0;
    unsigned long s = 12345u;
    double times[9], near[9], q[NDOF], sols[8 * NDOF];
    int flags[8];
    for (m = 0; m < M; ++m) { int k; for (k = 0; k < NDOF; ++k) {
        s = s * 6364136223846793005ul + 1442695040888963407ul;
        q[k] = ((double)(s >> 11) / 9007199254740992.0 - 0.5) * 6.0; }
#if PRISMATIC >= 0
        q[PRISMATIC] = 0.3 + 0.5 * (q[PRISMATIC] / 6.0 + 0.5);   /* inside the stroke */
#endif
        for (k = 0; k < NDOF; ++k) Q[m][k] = q[k];
        ROBOT_fk(q, T[m]); }
    for (rep = 0; rep < 9; ++rep) {
        double t0 = now();
        for (r = 0; r < R; ++r) for (m = 0; m < M; ++m) { total += ROBOT_ik(T[m], FREE_ARG sols, flags); sink = sols[0]; }
        times[rep] = (now() - t0) / ((double)R * M);
        t0 = now();
        for (r = 0; r < R; ++r) for (m = 0; m < M; ++m) { ROBOT_ik_nearest(T[m], q, sols); sink = sols[0]; }
        near[rep] = (now() - t0) / ((double)R * M);
    }
    qsort(times, 9, sizeof times[0], cmp); qsort(near, 9, sizeof near[0], cmp);
    printf("%.1f %.1f %.2f\n", times[4], near[4], (double)total / (9.0 * R * M));
    return 0;
}
"""


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--calls", type=int, default=200)
    args = parser.parse_args()
    print(f"{'robot':16} {'ik ns':>8} {'ik_nearest ns':>14} {'FAST_ATAN2 ik':>14} "
          f"{'ik_nearest':>11} {'solutions/call':>15}")
    for path in sorted((ROOT / "robots").glob("*.yaml")):
        robot = path.stem
        meta = json.loads((ROOT / "generated" / robot / f"{robot}.json").read_text())
        if not meta["ik"]["closed_form"]:
            continue
        header = (ROOT / "generated" / robot / f"{robot}.h").read_text()
        ndof = meta["ndof"]
        # a 7R arm's q_free: the pose's own value of its free joint (the last q drawn
        # is not that pose's: use joint K of the pose's configuration, kept per pose)
        joint = meta["ik"].get("free_joint")
        free_arg = "" if joint is None else f"Q[m][{joint - 1}], "
        prismatic = -1
        for line in header.splitlines():
            if "prismatic" in line and line.strip().startswith("*   q["):
                prismatic = int(line.split("q[")[1].split("]")[0])
        with tempfile.TemporaryDirectory() as tmp:
            src = Path(tmp) / "ik.c"
            src.write_text(HARNESS.replace("ROBOT_", f"{robot}_").replace("ROBOT.h", f"{robot}.h")
                           .replace("NDOF", str(ndof)).replace("PRISMATIC", str(prismatic))
                           .replace("FREE_ARG ", free_arg))
            figures = []
            for defines in ([], [f"-D{robot.upper()}_FAST_ATAN2"]):
                exe = Path(tmp) / "ik"
                subprocess.run([shutil.which("gcc"), "-O3", "-march=native", "-std=gnu99", *defines,
                                f"-I{ROOT / 'generated' / robot}", str(src),
                                str(ROOT / "generated" / robot / f"{robot}.c"), "-o", str(exe), "-lm"],
                               check=True)
                figures.append(subprocess.run([str(exe), str(args.calls)], check=True,
                                              capture_output=True, text=True).stdout.split())
        (ik_ns, near_ns, count), (fast_ns, fast_near_ns, _) = figures
        print(f"{robot:16} {float(ik_ns):8.0f} {float(near_ns):14.0f} {float(fast_ns):14.0f} "
              f"{float(fast_near_ns):11.0f} {float(count):15.2f}")


if __name__ == "__main__":
    main()
