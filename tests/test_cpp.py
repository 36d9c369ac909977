"""The C++17/Eigen header: strict compile in float and double, same numbers as the C.

Each shipped robot's header is compiled into a shared library together with
extern "C" shims (written here from the C header's declarations), and every
function that takes q is compared with the C library's at random q.
"""

from __future__ import annotations

import ctypes
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from conftest import SHIPPED, robot_id
from helpers import CXX, CXX_STRICT, declarations, eigen_include

SHIM_HEAD = """
#include <array>
#include <cstddef>
using S = SCALAR;
template <typename M> static void put(const M& m, double* out) {
    for (int r = 0; r < m.rows(); ++r) for (int c = 0; c < m.cols(); ++c) *out++ = double(m(r, c)); }
template <typename M, std::size_t K> static void put(const std::array<M, K>& a, double* out) {
    for (const M& m : a) { put(m, out); out += m.size(); } }
[[maybe_unused]] static void put(S x, double* out) { *out = double(x); }
"""

SHIM_ROBOT = """
#include "{robot}.hpp"
namespace shim_{robot} {{
static {robot}::Joints<S> joints(const double* q) {{
    {robot}::Joints<S> v; for (int i = 0; i < {robot}::ndof; ++i) v(i) = S(q[i]); return v; }}
"""


def shim(robot: str, decls) -> str:
    """extern "C" cpp_<robot>_<name>(q, outputs...) for each C function of the robot."""
    lines = [SHIM_ROBOT.format(robot=robot)]
    for kind, name, outputs in decls:
        params = ", ".join(["const double* q"] + [f"double* {o}" for o, _ in outputs])
        call = f"{robot}::{name}<S>(joints(q))"
        if name == "jacobian_analytical":
            body = [f"bool singular = false; put({robot}::{name}<S>(joints(q), &singular), Ja);",
                    "return singular ? 1 : 0;"]
        elif name == "fk_euler":
            body = [f"const auto r = {call};", "put(r.p, p); put(r.phi, phi);",
                    "return r.degenerate ? 1 : 0;"]
        elif kind == "real":
            body = [f"return double({call});"]
        elif len(outputs) == 1:
            body = [f"put({call}, {outputs[0][0]});"]
        else:
            body = [f"const auto r = {call};"] + [f"put(r.{o}, {o});" for o, _ in outputs]
        result = {"real": "double", "int": "int", "void": "void"}[kind]
        lines.append(f'extern "C" {result} cpp_{robot}_{name}({params}) {{ {" ".join(body)} }}')
    return "\n".join(lines) + "\n}\n"


def build(robots: dict, scalar: str, out: Path) -> Path:
    """One library of the shims of every robot in `robots` (directory -> declarations)."""
    if CXX is None:
        pytest.skip("no C++ compiler")
    source = out.with_suffix(".cpp")
    source.write_text(SHIM_HEAD + "".join(shim(d.name, decls) for d, decls in robots.items()))
    cmd = [CXX, *CXX_STRICT, "-O1", "-fPIC", "-shared", f"-DSCALAR={scalar}",
           *[f"-I{d}" for d in robots], "-isystem", str(eigen_include()), str(source), "-o", str(out)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    assert result.returncode == 0, f"{' '.join(cmd)}\n{result.stderr[-4000:]}"
    return out


@pytest.fixture(scope="module")
def shims(generated, tmp_path_factory):
    """scalar -> the C++ shims of every shipped robot, one library each."""
    robots = {generated / p.stem: declarations((generated / p.stem / f"{p.stem}.h").read_text(), p.stem)
              for p in SHIPPED}
    work = tmp_path_factory.mktemp("cpp")
    return {scalar: ctypes.CDLL(str(build(robots, scalar, work / f"shims_{scalar}.so")))
            for scalar in ("double", "float")}


def call(lib, prefix: str, kind: str, name: str, outputs, q, real):
    ctype = ctypes.c_float if real == np.float32 else ctypes.c_double
    fn = getattr(lib, f"{prefix}{name}")
    arrays = [np.zeros(size, dtype=real) for _, size in outputs]
    qa = np.ascontiguousarray(q, dtype=real)
    fn.restype = {"real": ctype, "int": ctypes.c_int, "void": None}[kind]
    value = fn(qa.ctypes.data_as(ctypes.POINTER(ctype)),
               *[a.ctypes.data_as(ctypes.POINTER(ctype)) for a in arrays])
    return [float(value)] if kind != "void" else [], [a.astype(float) for a in arrays]


@pytest.mark.parametrize("scalar", ["double", "float"])
@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_cpp_matches_c(path, scalar, generated, shims, c_library):
    robot = path.stem
    robot_dir = generated / robot
    decls = declarations((robot_dir / f"{robot}.h").read_text(), robot)
    names = {name for _, name, _ in decls}
    assert {"fk", "jacobian", "kinematics", "fk_quat", "fk_euler", "jacobian_analytical"} <= names
    cpp = shims[scalar]
    defines = ["KINEGEN_USE_FLOAT"] if scalar == "float" else []
    c = ctypes.CDLL(str(c_library(robot, defines)))
    real = np.float32 if scalar == "float" else np.float64
    tol = 1e-12 if scalar == "double" else 2e-5
    rng = np.random.default_rng(4)
    ndof = int(re.search(r"#define \w+_NDOF (\d+)", (robot_dir / f"{robot}.h").read_text()).group(1))
    for q in rng.uniform(-np.pi, np.pi, size=(100, ndof)):
        q = q.astype(real).astype(float)
        for kind, name, outputs in decls:
            value_c, arrays_c = call(c, f"{robot}_", kind, name, outputs, q, real)
            value_cpp, arrays_cpp = call(cpp, f"cpp_{robot}_", kind, name, outputs, np.asarray(q, float),
                                         np.float64)
            scale = 1 + max([abs(v) for v in value_c] + [np.abs(a).max() for a in arrays_c])
            if name == "manipulability":
                # sqrt(det) turns a rounding difference d of the determinant into
                # sqrt(d) near a singularity: compare the determinants themselves.
                value_c, value_cpp = [v * v for v in value_c], [v * v for v in value_cpp]
            assert value_c == value_cpp or abs(value_c[0] - value_cpp[0]) <= tol * scale, name
            for a, b in zip(arrays_c, arrays_cpp):
                assert np.abs(a - b).max() <= tol * scale, (name, np.abs(a - b).max())


@pytest.mark.parametrize("scalar", ["double", "float"])
def test_struct_parameters_compile_and_match_defaults(scalar, tmp_path):
    """--params struct: Params<Scalar> holds the nominal values, so calls with a
    default Params equal the constant-parameter header's."""
    from conftest import ROOT, run_cli
    robot = "ur5"
    assert run_cli("generate", ROOT / "robots" / f"{robot}.yaml", "--out", tmp_path / "s",
                   "--params", "struct") == 0
    source = tmp_path / "main.cpp"
    source.write_text(f"""
#include <cstdio>
#include "{robot}.hpp"
int main() {{
    {robot}::Params<{scalar}> params;
    {robot}::Joints<{scalar}> q;
    q << {scalar}(0.1), {scalar}(-0.4), {scalar}(0.7), {scalar}(0.2), {scalar}(1.1), {scalar}(-0.3);
    const auto k = {robot}::kinematics<{scalar}>(q, params);
    const auto e = {robot}::fk_euler<{scalar}>(q, params);
    std::printf("%.17g %.17g %.17g\\n", double(k.T(0, 3)), double(k.det), double(e.phi(0)));
    return 0;
}}
""")
    exe = tmp_path / "main"
    cmd = [CXX, *CXX_STRICT, f"-I{tmp_path / 's' / robot}", "-isystem", str(eigen_include()),
           str(source), "-o", str(exe)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-4000:]
    values = [float(v) for v in subprocess.run([str(exe)], capture_output=True, text=True,
                                                check=True).stdout.split()]
    from conftest import load_module
    module = load_module(ROOT / "generated" / robot / f"{robot}.py")
    q = [0.1, -0.4, 0.7, 0.2, 1.1, -0.3]
    T, _, det = module.kinematics(q)
    expected = [T[0, 3], det, module.fk_euler(q)[1][0]]
    tol = 1e-12 if scalar == "double" else 1e-5
    assert np.abs(np.array(values) - expected).max() < tol


def _heap_free_calls(robot: str, robot_dir: Path) -> str:
    """A function calling every function of the robot's header at one q."""
    header = (robot_dir / f"{robot}.h").read_text()
    calls = "\n".join(f"    (void){robot}::{name}<double>(q);" for kind, name, _ in
                      declarations(header, robot) if name != "jacobian_analytical")
    ik_calls = ""
    if "ik(" in header:
        ik_calls = (f"    const auto T = {robot}::fk<double>(q);\n"
                    f"    (void){robot}::ik<double>(T);\n"
                    f"    {robot}::Joints<double> near;\n"
                    f"    (void){robot}::ik_nearest<double>(T, q, near);\n")
    return f"""
static void run_{robot}() {{
    {robot}::Joints<double> q = {robot}::Joints<double>::Constant(0.3);
{calls}
    bool singular = false;
    (void){robot}::jacobian_analytical<double>(q, &singular);
    (void){robot}::rot_to_euler<double>({robot}::Rotation<double>::Identity());
    (void){robot}::rot_to_axis_angle<double>({robot}::Rotation<double>::Identity());
    (void){robot}::dls<double>(q, Eigen::Matrix<double, 6, 1>::Ones(), 0.1);
{ik_calls}}}
"""


@pytest.fixture(scope="module")
def heap_free_program(generated, tmp_path_factory):
    """One program calling every shipped robot's functions with heap allocation
    forbidden; its argument picks the robot."""
    if CXX is None:
        pytest.skip("no C++ compiler")
    work = tmp_path_factory.mktemp("nomalloc")
    dirs = [generated / p.stem for p in SHIPPED]
    source = work / "nomalloc.cpp"
    source.write_text("#define EIGEN_RUNTIME_NO_MALLOC\n#include <cstdio>\n#include <cstring>\n" +
                      "".join(f'#include "{d.name}.hpp"\n' for d in dirs) +
                      "".join(_heap_free_calls(d.name, d) for d in dirs) +
                      "int main(int argc, char** argv) {\n"
                      "    Eigen::internal::set_is_malloc_allowed(false);\n" +
                      "".join(f'    if (argc > 1 && std::strcmp(argv[1], "{d.name}") == 0) '
                              f'{{ run_{d.name}(); std::puts("ok"); return 0; }}\n' for d in dirs) +
                      "    return 2;\n}\n")
    exe = work / "nomalloc"
    cmd = [CXX, *CXX_STRICT, "-O1", *[f"-I{d}" for d in dirs], "-isystem", str(eigen_include()),
           str(source), "-o", str(exe)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-4000:]
    return exe


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_no_heap_allocation(path, heap_free_program):
    """Every function of the header under EIGEN_RUNTIME_NO_MALLOC with allocation
    forbidden: Eigen asserts (and the program aborts) on any heap allocation."""
    run = subprocess.run([str(heap_free_program), path.stem], capture_output=True, text=True)
    assert run.returncode == 0 and run.stdout.strip() == "ok", run.stderr
