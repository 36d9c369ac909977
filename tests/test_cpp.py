"""The C++17/Eigen header: strict compile in float and double, same numbers as the C.

Each shipped robot's header is compiled into a shared library together with
extern "C" shims (written here from the C header's declarations), and every
function that takes q is compared with the C library's at random q.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from clib import CLibrary
from conftest import SHIPPED, robot_id
from helpers import assert_cpp_matches_c, compile_cpp, cpp_function_library, declarations


@pytest.fixture(scope="module")
def shims(generated, tmp_path_factory):
    """scalar -> the C++ shims of every shipped robot, one library each."""
    robots = {generated / p.stem: declarations((generated / p.stem / f"{p.stem}.h").read_text(), p.stem)
              for p in SHIPPED}
    work = tmp_path_factory.mktemp("cpp")
    return {scalar: CLibrary(str(cpp_function_library(robots, scalar, work / f"shims_{scalar}.so")))
            for scalar in ("double", "float")}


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
    c = CLibrary(str(c_library(robot, defines)))
    real = np.float32 if scalar == "float" else np.float64
    ndof = int(re.search(r"#define \w+_NDOF (\d+)", (robot_dir / f"{robot}.h").read_text()).group(1))
    qs = np.random.default_rng(4).uniform(-np.pi, np.pi, size=(100, ndof))
    tol = 1e-12 if scalar == "double" else 2e-5
    assert_cpp_matches_c(c, cpp, robot, decls, qs, real, tol)


@pytest.mark.parametrize("scalar", ["double", "float"])
def test_struct_parameters_compile_and_match_defaults(scalar, tmp_path):
    """--params struct: Params<Scalar> holds the nominal values, so calls with a
    default Params equal the constant-parameter header's."""
    from conftest import ROOT, run_cli
    robot = "ur5"
    assert run_cli("generate", ROOT / "robots" / f"{robot}.yaml", "--out", tmp_path / "s",
                   "--params", "struct") == 0
    text = f"""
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
"""
    exe = compile_cpp(tmp_path / "main.cpp", text, [tmp_path / "s" / robot], tmp_path / "main", shared=False)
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
        given = f", q({robot}::IK_FREE_JOINT - 1)" if "IK_FREE_JOINT" in header else ""   # 7R: q_free
        ik_calls = (f"    const auto T = {robot}::fk<double>(q);\n"
                    f"    (void){robot}::ik<double>(T{given});\n"
                    f"    {robot}::Joints<double> near;\n"
                    f"    (void){robot}::ik_nearest<double>(T, q, near);\n")
    return f"""
static void run_{robot}() {{
    {robot}::Joints<double> q = {robot}::Joints<double>::Constant(0.3);
{calls}
    bool singular = false;
    (void){robot}::jacobian_analytical<double>(q, &singular);
    (void){robot}::rot_to_euler<double>({robot}::Rotation<double>::Identity());
    (void){robot}::rot_to_rpy<double>({robot}::rpy_to_rot<double>(Eigen::Matrix<double, 3, 1>(0.1, 0.2, 0.3)));
    (void){robot}::rot_to_axis_angle<double>({robot}::Rotation<double>::Identity());
    (void){robot}::dls<double>(q, Eigen::Matrix<double, 6, 1>::Ones(), 0.1);
{ik_calls}}}
"""


@pytest.fixture(scope="module")
def heap_free_program(generated, tmp_path_factory):
    """One program calling every shipped robot's functions with heap allocation
    forbidden; its argument picks the robot."""
    work = tmp_path_factory.mktemp("nomalloc")
    dirs = [generated / p.stem for p in SHIPPED]
    text = ("#define EIGEN_RUNTIME_NO_MALLOC\n#include <cstdio>\n#include <cstring>\n" +
            "".join(f'#include "{d.name}.hpp"\n' for d in dirs) +
            "".join(_heap_free_calls(d.name, d) for d in dirs) +
            "int main(int argc, char** argv) {\n"
            "    Eigen::internal::set_is_malloc_allowed(false);\n" +
            "".join(f'    if (argc > 1 && std::strcmp(argv[1], "{d.name}") == 0) '
                    f'{{ run_{d.name}(); std::puts("ok"); return 0; }}\n' for d in dirs) +
            "    return 2;\n}\n")
    return compile_cpp(work / "nomalloc.cpp", text, dirs, work / "nomalloc", shared=False)


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_no_heap_allocation(path, heap_free_program):
    """Every function of the header under EIGEN_RUNTIME_NO_MALLOC with allocation
    forbidden: Eigen asserts (and the program aborts) on any heap allocation."""
    run = subprocess.run([str(heap_free_program), path.stem], capture_output=True, text=True)
    assert run.returncode == 0 and run.stdout.strip() == "ok", run.stderr
