"""The emitted CMakeLists.txt (issue 19, build integration): every shipped robot
added to one project with add_subdirectory, built with CMake in double, in float
(<ROBOT>_USE_FLOAT=ON) and with the fast sine and atan2, and its fk run against the
NumPy DH product; the library alone cross-built for a Cortex-M4F in float."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

from conftest import ARM_CC, SHIPPED, require_cross
from dh_reference import Robot
from verify import FLOAT_EPS, scale

CMAKE = shutil.which("cmake")
pytestmark = pytest.mark.skipif(CMAKE is None, reason="no cmake (apt-get install cmake)")
OPTIONS = {"double": [], "float": ["USE_FLOAT"], "fast": ["FAST_SINCOS", "FAST_ATAN2"]}


def _q(n: int) -> list[float]:
    return [0.3 - 0.17 * j for j in range(n)]       # prismatic joints: metres, within reach


def _project(generated, root, robots) -> None:
    """A project whose one program prints each robot's fk at _q, 16 numbers a line."""
    lines = ["cmake_minimum_required(VERSION 3.10)", "project(app C)"]
    lines += [f"add_subdirectory({generated / r.name} {r.name})" for r in robots]
    lines += ["add_executable(app main.c)", f"target_link_libraries(app PRIVATE {' '.join(r.name for r in robots)})"]
    (root / "CMakeLists.txt").write_text("\n".join(lines) + "\n")
    body = ["#include <stdio.h>", *[f'#include "{r.name}.h"' for r in robots], "int main(void)", "{", "    int k;"]
    for r in robots:
        q = ", ".join(repr(v) for v in _q(r.ndof))
        body += ["    {", f"        const {r.name}_real q[{r.ndof}] = {{ {q} }};", f"        {r.name}_real T[16];",
                 f"        {r.name}_fk(q, T);", f'        printf("{r.name}");',
                 '        for (k = 0; k < 16; ++k) printf(" %.17g", (double)T[k]);', '        printf("\\n");', "    }"]
    (root / "main.c").write_text("\n".join(body + ["    return 0;", "}"]) + "\n")


def _cmake(*args, cwd) -> None:
    run = subprocess.run([CMAKE, *map(str, args)], cwd=cwd, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr


@pytest.mark.parametrize("option", list(OPTIONS))
def test_add_subdirectory_builds_every_robot_and_fk_is_right(option, generated, tmp_path):
    robots = [Robot(path) for path in SHIPPED]
    _project(generated, tmp_path, robots)
    defines = [f"-D{r.name.upper()}_{o}=ON" for r in robots for o in OPTIONS[option]]
    _cmake("-S", tmp_path, "-B", tmp_path / "build", "-DCMAKE_BUILD_TYPE=Release", *defines, cwd=tmp_path)
    _cmake("--build", tmp_path / "build", "-j", "2", cwd=tmp_path)
    out = subprocess.run([str(tmp_path / "build" / "app")], capture_output=True, text=True, check=True).stdout
    printed = {line.split()[0]: np.array(line.split()[1:], dtype=float).reshape(4, 4) for line in out.splitlines()}
    assert sorted(printed) == sorted(r.name for r in robots)
    for robot in robots:
        unit = 32 * robot.ndof * FLOAT_EPS if option == "float" else 1e-12
        error = np.abs(printed[robot.name] - robot.fk(np.array(_q(robot.ndof)))).max()
        assert error <= unit * max(1.0, scale(robot)), (robot.name, error)


def test_the_library_cross_builds_for_a_cortex_m4f_in_float(generated, tmp_path):
    """A toolchain file's settings on the command line (a bare-metal target: no test
    program is linked), the PUMA's library in float; the archive holds the _f32
    names and no double-precision helper."""
    require_cross()
    robot = "puma560"
    (tmp_path / "CMakeLists.txt").write_text(
        f"cmake_minimum_required(VERSION 3.10)\nproject(firmware C)\nadd_subdirectory({generated / robot} {robot})\n")
    flags = "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16"
    _cmake("-S", tmp_path, "-B", tmp_path / "build", "-DCMAKE_SYSTEM_NAME=Generic", f"-DCMAKE_C_COMPILER={ARM_CC}",
           "-DCMAKE_TRY_COMPILE_TARGET_TYPE=STATIC_LIBRARY", f"-DCMAKE_C_FLAGS={flags}", "-DCMAKE_BUILD_TYPE=MinSizeRel",
           f"-D{robot.upper()}_USE_FLOAT=ON", cwd=tmp_path)
    _cmake("--build", tmp_path / "build", cwd=tmp_path)
    archive = tmp_path / "build" / robot / f"lib{robot}.a"
    symbols = subprocess.run([shutil.which("arm-none-eabi-nm"), str(archive)], capture_output=True, text=True,
                             check=True).stdout
    assert f" T {robot}_fk_f32" in symbols and f" T {robot}_ik_f32" in symbols
    assert "__aeabi_d" not in symbols and f" T {robot}_fk\n" not in symbols
