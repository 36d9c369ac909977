"""Run-time benchmark: kinegen's C against CasADi's C, Pinocchio and the sincos floor.

    pip install '.[bench]'
    python bench/runtime.py [--robots anthropomorphic panda] [--out bench/out]

Everything is built and timed in one run, side by side, with the same
compiler flags (gcc -O3 -march=native): the emitted C in generated/; C that
CasADi generates from the same DH table (tests/casadi_reference.py); a C++
harness over Pinocchio's headers (header-only, no prebuilt library); and a
loop of n sin/cos calls, the floor for any closed form. Each figure is the
median of 9 repetitions of 1024 configurations x R calls. It prints a table,
and writes bench/out/runtime.md and bench/out/runtime.png.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import sysconfig
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT))

from dh_reference import Robot  # noqa: E402

FLAGS = ["-O3", "-march=native", "-DNDEBUG"]
REPS = 9

TIMING = r"""
#include <math.h>  /* sincos: the GNU extension every compiled call reduces to */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#define M 1024
static double now_ns() { timespec t; clock_gettime(CLOCK_MONOTONIC, &t);
                         return double(t.tv_sec) * 1e9 + double(t.tv_nsec); }
static double Q[M][NDOF];
static void fill() { unsigned long s = 12345u;
  for (int m = 0; m < M; ++m) for (int k = 0; k < NDOF; ++k) {
    s = s * 6364136223846793005ul + 1442695040888963407ul;
    Q[m][k] = (double(s >> 11) / 9007199254740992.0 - 0.5) * 6.283185307179586; } }
volatile double sink;
static double det_lu(double *a, int n) { double d = 1;
  for (int k = 0; k < n; ++k) { int p = k; for (int i = k + 1; i < n; ++i) if (std::fabs(a[i*n+k]) > std::fabs(a[p*n+k])) p = i;
    if (a[p*n+k] == 0) return 0; if (p != k) { for (int j = 0; j < n; ++j) std::swap(a[k*n+j], a[p*n+j]); d = -d; }
    d *= a[k*n+k]; for (int i = k + 1; i < n; ++i) { double f = a[i*n+k] / a[k*n+k]; for (int j = k + 1; j < n; ++j) a[i*n+j] -= f * a[k*n+j]; } }
  return d; }
/* One timing: ns per call over M configurations x R calls. */
#define TIME_ONCE(R, body) [&]() { double t0 = now_ns(); \
    for (int r = 0; r < (R); ++r) for (int m = 0; m < M; ++m) { const double *q = Q[m]; body; } \
    return (now_ns() - t0) / (double(R) * M); }()
"""


def _cc(sources, out, cxx=False, extra=(), compile_only=False):
    compiler = shutil.which("g++" if cxx else "gcc")
    std = ["-std=c++17"] if cxx else ["-std=c99"]
    cmd = [compiler, *std, *FLAGS, *extra, *(["-c"] if compile_only else []),
           *map(str, sources), "-o", str(out)] + ([] if compile_only else ["-lm"])
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode:
        raise RuntimeError(f"{' '.join(cmd)}\n{result.stderr[-3000:]}")
    return out


def _casadi_sources(path, robot, work):
    import casadi
    import casadi_reference
    prefix = f"cas_{robot.name}_"
    fk, fk_jac = casadi_reference.functions(path, prefix)
    generator = casadi.CodeGenerator(f"{prefix}gen.c", {"casadi_int": "long long int"})
    generator.add(fk)
    generator.add(fk_jac)
    generator.generate(str(work) + os.sep)
    decl = "\n".join(f"int {f.name()}(const double** arg, double** res, long long int* iw, "
                      f"double* w, int mem);" for f in (fk, fk_jac))
    return work / f"{prefix}gen.c", decl, prefix, max(fk.sz_w(), fk_jac.sz_w()) + 16, \
        max(fk.sz_iw(), fk_jac.sz_iw()) + 1


def _pinocchio_prefix() -> Path | None:
    prefix = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix"
    return prefix if (prefix / "include" / "pinocchio").is_dir() and \
        (prefix / "include" / "eigen3").is_dir() else None


def _pinocchio_model(robot) -> str:
    """C++ statements building the robot as a Pinocchio model (joint placements from DH)."""
    import numpy as np
    from dh_reference import dh

    def se3(t):
        rot = ", ".join(repr(float(v)) for v in t[:3, :3].ravel())
        pos = ", ".join(repr(float(v)) for v in t[:3, 3])
        return f"SE3((Eigen::Matrix3d() << {rot}).finished(), Eigen::Vector3d({pos}))"

    lines, before = [], robot.base.copy()   # fixed transform before joint i's motion
    for i, j in enumerate(robot.joints):
        if robot.convention == "modified":
            angle, shift = (j["offset"], j["d"]) if j["revolute"] else (j["theta"], j["offset"])
            place, after = before @ dh("modified", j["alpha"], j["a"], angle, shift), np.eye(4)
        else:
            angle, shift = (j["offset"], 0.0) if j["revolute"] else (j["theta"], j["offset"])
            place = before @ dh("standard", 0.0, 0.0, angle, shift)
            after = dh("standard", j["alpha"], j["a"], 0.0, j["d"] if j["revolute"] else 0.0)
        kind = "JointModelRZ" if j["revolute"] else "JointModelPZ"
        lines.append(f'  parent = model.addJoint(parent, {kind}(), {se3(place)}, "j{i}");')
        before = after
    lines.append(f'  const FrameIndex f = model.addFrame(Frame("ee", parent, 0, {se3(before @ robot.tool)}, OP_FRAME));')
    return "\n".join(lines)


def bench_robot(path, robot, work, R) -> dict:
    """All implementations in one executable, timed in turn, REPS rounds; medians."""
    name, n = robot.name, robot.ndof
    gen = ROOT / "generated" / name
    cas_src, cas_decl, cas, sz_w, sz_iw = _casadi_sources(path, robot, work)
    pin = _pinocchio_prefix()
    det = "double det = 0;" if n == 6 else "double det = 0; (void)det;"
    det_arg = ", &det" if n == 6 else ""
    transpose = "for (int i = 0; i < 36; ++i) A[i] = J[(i % 6) * 6 + i / 6]; sink += det_lu(A, 6);" \
        if n == 6 else ""
    pin_head = ""
    pin_body = ""
    if pin:
        pin_head = """#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <Eigen/LU>
using namespace pinocchio;"""
        pin_body = f"""
  Model model; JointIndex parent = 0;
{_pinocchio_model(robot)}
  Data data(model); Data::Matrix6x PJ(6, NDOF); PJ.setZero(); Eigen::VectorXd v(NDOF);
  /* The harness's model is the robot: same pose as kinegen's FK at one q. */
  {{ double T[16]; for (int k = 0; k < NDOF; ++k) v[k] = Q[7][k]; {name}_fk(Q[7], T);
    forwardKinematics(model, data, v); updateFramePlacement(model, data, f);
    double err = 0; for (int r = 0; r < 3; ++r) {{ err = std::max(err, std::fabs(T[4*r+3] - data.oMf[f].translation()[r]));
      for (int c = 0; c < 3; ++c) err = std::max(err, std::fabs(T[4*r+c] - data.oMf[f].rotation()(r, c))); }}
    std::printf("pinocchio_fk_error %.3g\\n", err); }}
  impls.push_back({{"pinocchio fk", [&]() {{ return TIME_ONCE(R, for (int k = 0; k < NDOF; ++k) v[k] = q[k];
       forwardKinematics(model, data, v); updateFramePlacement(model, data, f);
       sink += data.oMf[f].translation()[0]); }}}});
  impls.push_back({{"pinocchio fk_j", [&]() {{ return TIME_ONCE(R, for (int k = 0; k < NDOF; ++k) v[k] = q[k];
       computeJointJacobians(model, data, v); updateFramePlacement(model, data, f);
       getFrameJacobian(model, data, f, LOCAL_WORLD_ALIGNED, PJ); sink += PJ(0, 0)); }}}});
  impls.push_back({{"pinocchio fk_j_det", [&]() {{ return TIME_ONCE(R, for (int k = 0; k < NDOF; ++k) v[k] = q[k];
       computeJointJacobians(model, data, v); updateFramePlacement(model, data, f);
       getFrameJacobian(model, data, f, LOCAL_WORLD_ALIGNED, PJ);
       sink += PJ(0, 0) + (NDOF == 6 ? PJ.leftCols<NDOF == 6 ? 6 : 1>().determinant() : 0.0)); }}}});"""
    main = work / f"bench_{name}.cpp"
    main.write_text(f"""#define NDOF {n}
#include <functional>
#include <string>
#include <utility>
#include <vector>
{pin_head}
extern "C" {{
#include "{name}.h"
{cas_decl}
void fast_{name}_fk(const double q[NDOF], double T[16]);
void fast_{name}_kinematics(const double q[NDOF], double T[16], double J[{6 * n}]{', double *det' if n == 6 else ''});
}}
{TIMING}
int main() {{
  const int R = {R};
  fill();
  std::vector<std::pair<std::string, std::function<double()>>> impls;
  double T[16], J[{6 * n}], A[36], w[{sz_w}], s[NDOF], c[NDOF]; {det}
  long long int iw[{sz_iw}]; const double *arg[1]; double *res[2] = {{T, J}};
  /* The floor: n libm sincos calls, as many as any closed form needs. */
  impls.push_back({{"floor sincos", [&]() {{ return TIME_ONCE(R,
       for (int k = 0; k < NDOF; ++k) sincos(q[k], &s[k], &c[k]);
       double acc = 0; for (int k = 0; k < NDOF; ++k) acc += s[k] * c[k]; sink += acc); }}}});
  impls.push_back({{"kinegen fk", [&]() {{ return TIME_ONCE(R, {name}_fk(q, T); sink += T[3]); }}}});
  impls.push_back({{"kinegen fk_j", [&]() {{ return TIME_ONCE(R, {name}_kinematics(q, T, J{det_arg}); sink += J[0]); }}}});
  impls.push_back({{"kinegen fk_j_det", [&]() {{ return TIME_ONCE(R, {name}_kinematics(q, T, J{det_arg}); sink += J[0] + det); }}}});
  impls.push_back({{"kinegen_fast fk", [&]() {{ return TIME_ONCE(R, fast_{name}_fk(q, T); sink += T[3]); }}}});
  impls.push_back({{"kinegen_fast fk_j", [&]() {{ return TIME_ONCE(R, fast_{name}_kinematics(q, T, J{det_arg}); sink += J[0]); }}}});
  impls.push_back({{"kinegen_fast fk_j_det", [&]() {{ return TIME_ONCE(R, fast_{name}_kinematics(q, T, J{det_arg}); sink += J[0] + det); }}}});
  impls.push_back({{"casadi fk", [&]() {{ return TIME_ONCE(R, arg[0] = q; {cas}fk(arg, res, iw, w, 0); sink += T[3]); }}}});
  impls.push_back({{"casadi fk_j", [&]() {{ return TIME_ONCE(R, arg[0] = q; {cas}fk_jac(arg, res, iw, w, 0); sink += J[0]); }}}});
  impls.push_back({{"casadi fk_j_det", [&]() {{ return TIME_ONCE(R, arg[0] = q; {cas}fk_jac(arg, res, iw, w, 0); {transpose} sink += J[0]); }}}});
{pin_body}
  std::vector<std::vector<double>> t(impls.size());
  for (int rep = 0; rep < {REPS}; ++rep)
    for (size_t i = 0; i < impls.size(); ++i) t[i].push_back(impls[i].second());
  for (size_t i = 0; i < impls.size(); ++i) {{
    std::sort(t[i].begin(), t[i].end());
    std::printf("%s %.2f\\n", impls[i].first.c_str(), t[i][{REPS // 2}]); }}
  return 0;
}}
""")
    objects = [_cc([gen / f"{name}.c"], work / f"{name}.o", compile_only=True),
               _cc([cas_src], work / f"{cas}gen.o", compile_only=True, extra=["-std=gnu11"])]
    # The same emitted C with <ROBOT>_FAST_SINCOS, its functions renamed fast_*.
    fast = _cc([gen / f"{name}.c"], work / f"{name}_fast.o", compile_only=True,
               extra=[f"-D{name.upper()}_FAST_SINCOS"])
    exported = subprocess.run(["nm", "--defined-only", "-g", str(fast)], check=True,
                              capture_output=True, text=True).stdout.split()[2::3]
    renames = [f"--redefine-sym={sym}=fast_{sym}" for sym in exported if sym.startswith(name)]
    subprocess.run(["objcopy", *renames, str(fast)], check=True)
    objects.append(fast)
    extra = [f"-I{gen}"]
    if pin:
        extra += ["-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
                  "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30", f"-I{pin / 'include'}",
                  f"-I{pin / 'include' / 'eigen3'}"]
    exe = _cc([main, *objects], work / f"bench_{name}", cxx=True, extra=extra)
    text = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    values = {line.rsplit(" ", 1)[0]: float(line.rsplit(" ", 1)[1]) for line in text.splitlines()}
    result = {"floor": values["floor sincos"], "pinocchio": None,
              "pinocchio_fk_error": values.get("pinocchio_fk_error")}
    for impl in ("kinegen", "kinegen_fast", "casadi", "pinocchio"):
        if f"{impl} fk" in values:
            result[impl] = {k: values[f"{impl} {k}"] for k in ("fk", "fk_j", "fk_j_det")}
    return result


def generation_times(robots) -> dict:
    """Median of 3 cold generations (a fresh process each), as bench/generation.py."""
    sys.path.insert(0, str(ROOT / "bench"))
    from generation import cold_run
    return {path.stem: statistics.median(sum(cold_run(path).values()) for _ in range(3))
            for path in robots}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--robots", nargs="+", default=["anthropomorphic", "panda"])
    parser.add_argument("--out", default=str(ROOT / "bench" / "out"))
    parser.add_argument("--calls", type=int, default=200, help="R: repetitions of the 1024 configurations")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    work = out / "build"
    work.mkdir(exist_ok=True)
    os.chdir(work)
    import casadi_reference
    rows = []
    for name in args.robots:
        path = ROOT / "robots" / f"{name}.yaml"
        robot = Robot(path)
        result = dict(robot=name, n=robot.ndof, **bench_robot(path, robot, work, args.calls))
        meta = json.loads((ROOT / "generated" / name / f"{name}.json").read_text())
        fk, fk_jac = casadi_reference.functions(path)
        result["ops"] = {"kinegen_fk": meta["functions"]["fk"]["arithmetic"],
                         "kinegen_fk_j_det": meta["functions"]["kinematics"]["arithmetic"],
                         "casadi_fk": casadi_reference.op_counts(fk)["arithmetic"],
                         "casadi_fk_j": casadi_reference.op_counts(fk_jac)["arithmetic"]}
        rows.append(result)
    gen = generation_times([ROOT / "robots" / f"{r}.yaml" for r in args.robots])
    report = render(rows, gen)
    print(report)
    (out / "runtime.md").write_text(report + "\n")
    (out / "runtime.json").write_text(json.dumps({"rows": rows, "generation_s": gen}, indent=2))
    plot(rows, out / "runtime.png")


def render(rows, gen) -> str:
    lines = ["| robot | measure | sincos floor | kinegen | kinegen, fast sincos | CasADi C | Pinocchio | "
             "kinegen / floor | CasADi / kinegen | CasADi / fast | Pinocchio / kinegen | "
             "Pinocchio / fast |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        for key, label in (("fk", "FK"), ("fk_j", "FK + J"), ("fk_j_det", "FK + J + det")):
            kg, fast, cas = r["kinegen"][key], r["kinegen_fast"][key], r["casadi"][key]
            pin = r["pinocchio"][key] if r["pinocchio"] else float("nan")
            lines.append(f"| {r['robot']} ({r['n']}) | {label} | {r['floor']:.0f} ns | {kg:.0f} ns | "
                         f"{fast:.0f} ns | {cas:.0f} ns | {pin:.0f} ns | {kg / r['floor']:.2f} | "
                         f"{cas / kg:.2f} | {cas / fast:.2f} | {pin / kg:.2f} | {pin / fast:.2f} |")
    lines += ["", "| robot | kinegen FK ops | CasADi FK ops | kinegen FK+J+det ops | CasADi FK+J ops | "
              "generation (s, whole pipeline, cold) |", "|---|---|---|---|---|---|"]
    for r in rows:
        o = r["ops"]
        lines.append(f"| {r['robot']} | {o['kinegen_fk']} | {o['casadi_fk']} | {o['kinegen_fk_j_det']} | "
                     f"{o['casadi_fk_j']} | {gen[r['robot']]:.2f} |")
    return "\n".join(lines)


def plot(rows, path) -> None:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed: no plot")
        return
    fig, axes = plt.subplots(1, len(rows), figsize=(5 * len(rows), 4), squeeze=False)
    for ax, r in zip(axes[0], rows):
        keys = ["fk", "fk_j", "fk_j_det"]
        width = 0.18
        for k, (label, data) in enumerate((("kinegen", r["kinegen"]),
                                           ("kinegen, fast sincos", r["kinegen_fast"]),
                                           ("CasADi C", r["casadi"]), ("Pinocchio", r["pinocchio"]))):
            if data:
                ax.bar([x + k * width for x in range(3)], [data[key] for key in keys], width, label=label)
        ax.axhline(r["floor"], color="k", linestyle="--", label="sincos floor")
        ax.set_xticks([x + width for x in range(3)], ["FK", "FK + J", "FK + J + det"])
        ax.set_ylabel("ns per call")
        ax.set_title(f"{r['robot']} ({r['n']} joints)")
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)


if __name__ == "__main__":
    main()
