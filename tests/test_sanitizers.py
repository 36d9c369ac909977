"""The emitted C under AddressSanitizer and UndefinedBehaviorSanitizer, as C and as C++.

A harness written from the header calls every function that takes q, and
the orientation conversions on each FK rotation and the closed-form IK on
each FK pose (where the robot has one), over 10,000 configurations:
random ones, quarter-turn combinations (the wrist and elbow singularities of
the shipped arms lie there), configurations bisected onto each factor of
det J (shoulder, elbow, wrist) and very large angles. Any sanitizer report
stops the run (-fno-sanitize-recover=all), and every output must be finite.
"""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess

import numpy as np
import pytest

from conftest import SHIPPED, load_module, robot_id
from dh_reference import Robot
from helpers import declarations
from test_jacobian import PythonFactors, _singular_configuration

SANITIZE = ["-fsanitize=address,undefined,float-divide-by-zero", "-fno-sanitize-recover=all",
            "-fno-omit-frame-pointer", "-g", "-O1"]
CONFIGURATIONS = 10_000


def configurations(path, generated) -> np.ndarray:
    robot = Robot(path)
    n = robot.ndof
    rng = np.random.default_rng(6)
    singular = []
    meta = json.loads((generated / path.stem / f"{path.stem}.json").read_text())
    if "singularities" in meta:
        robot.singular_joints = [f["joints"] for f in meta["singularities"]]
        module = PythonFactors(load_module(generated / path.stem / f"{path.stem}.py"))
        for index in range(len(meta["singularities"])):
            singular += [_singular_configuration(robot, module, index, len(meta["singularities"]), rng)
                         for _ in range(20)]
    quarter = rng.choice([-math.pi, -math.pi / 2, 0.0, math.pi / 2, math.pi], size=(2000, n))
    large = rng.uniform(-1e4, 1e4, size=(100, n))
    zeros = np.zeros((1, n))
    fixed = np.vstack([np.array(singular).reshape(-1, n), quarter, large, zeros])
    random = rng.uniform(-math.pi, math.pi, size=(CONFIGURATIONS - len(fixed), n))
    return np.vstack([fixed, random])


def harness(robot: str, ndof: int, decls, with_ik: bool, free: int | None = None) -> str:
    real = f"{robot}_real"
    lines = ['#include <math.h>', '#include <stdio.h>', f'#include "{robot}.h"', "",
             "static int bad = 0;",
             f"static void check(const char *name, const {real} *v, int n, long k)",
             "{", "    int i;", "    for (i = 0; i < n; ++i) {",
             "        if (!isfinite(v[i])) {",
             '            fprintf(stderr, "%s: non-finite output %d at configuration %ld\\n", name, i, k);',
             "            bad = 1;", "        }", "    }", "}", "",
             "int main(int argc, char **argv)", "{",
             f"    double buffer[{ndof}];", "    long k = 0;",
             '    FILE *file = argc > 1 ? fopen(argv[1], "rb") : NULL;',
             "    if (file == NULL) {", "        return 2;", "    }",
             f"    while (fread(buffer, sizeof buffer[0], {ndof}, file) == {ndof}) {{",
             f"        {real} q[{ndof}], T[16], R[9], quat[4], phi[3], alt[3], axis[3], back[9], theta;",
             "        int i;",
             f"        for (i = 0; i < {ndof}; ++i) {{", f"            q[i] = ({real})buffer[i];", "        }"]
    for kind, name, outputs in decls:
        args = ", ".join(["q"] + [o if size > 1 else f"&{o}_" for o, size in outputs])
        block = [f"        {{  /* {name} */"]
        block += [f"            {real} {o}[{size}];" if size > 1 else f"            {real} {o}_;"
                  for o, size in outputs]
        call = f"{robot}_{name}({args})"
        if kind == "real":
            block += [f"            const {real} value = {call};",
                      f'            check("{name}", &value, 1, k);']
        else:
            block.append(f"            (void){call};" if kind == "int" else f"            {call};")
        block += [f'            check("{name}", {o}, {size}, k);' if size > 1 else
                  f'            check("{name}", &{o}_, 1, k);' for o, size in outputs]
        block.append("        }")
        lines += block
    lines += [f"        {robot}_fk(q, T);",
              "        for (i = 0; i < 9; ++i) {", "            R[i] = T[4 * (i / 3) + i % 3];", "        }",
              f"        {robot}_rot_to_quat(R, quat);", f"        {robot}_quat_to_rot(quat, back);",
              '        check("rot_to_quat", quat, 4, k);', '        check("quat_to_rot", back, 9, k);',
              f"        (void){robot}_rot_to_euler(R, phi, alt);", f"        {robot}_euler_to_rot(alt, back);",
              '        check("rot_to_euler", phi, 3, k);', '        check("euler_to_rot", back, 9, k);',
              f"        (void){robot}_rot_to_rpy(R, phi, alt);", f"        {robot}_rpy_to_rot(alt, back);",
              '        check("rot_to_rpy", phi, 3, k);', '        check("rpy_to_rot", back, 9, k);',
              f"        (void){robot}_rot_to_axis_angle(R, axis, &theta);",
              f"        {robot}_axis_angle_to_rot(axis, theta, back);",
              '        check("rot_to_axis_angle", axis, 3, k);', '        check("axis_angle_to_rot", back, 9, k);',
              "        {",      # damped least squares on the twist (1, ..., 1)
              f"            const {real} v[6] = {{1, 1, 1, 1, 1, 1}};",
              f"            {real} qdot[{ndof}];",
              f"            if ({robot}_dls(q, v, ({real})0.05, qdot) < 0) {{",
              '                fprintf(stderr, "dls: failed at configuration %ld\\n", k);',
              "                bad = 1;",
              "            }",
              '            check("dls", qdot, ' + str(ndof) + ', k);',
              "        }",
              *(["        {",
                 f"            {real} sols[{8 * ndof}];",
                 "            int flags[8];",
                 f"            const int count = {robot}_ik(T, {'' if free is None else f'q[{free}], '}sols, flags);",
                 '            check("ik", sols, count * ' + str(ndof) + ', k);',
                 f"            (void){robot}_ik_nearest(T, q, sols);",
                 "        }"] if with_ik else []),
              "        ++k;", "    }", "    fclose(file);", '    printf("%ld\\n", k);', "    return bad;", "}"]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("language", ["c", "c++"])
@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_sanitized_run(path, language, generated, tmp_path):
    compiler = shutil.which("gcc" if language == "c" else "g++")
    if compiler is None:
        pytest.skip(f"no {language} compiler")
    robot = path.stem
    robot_dir = generated / robot
    header = (robot_dir / f"{robot}.h").read_text()
    decls = declarations(header, robot)
    ndof = Robot(path).ndof
    source = tmp_path / "harness.c"
    free = re.search(rf"#define {robot.upper()}_IK_FREE_JOINT (\d+)", header)
    source.write_text(harness(robot, ndof, decls, f"int {robot}_ik(" in header,
                              int(free.group(1)) - 1 if free else None))
    std = ["-std=c99", "-pedantic-errors"] if language == "c" else ["-x", "c++", "-std=c++11", "-pedantic"]
    exe = tmp_path / "harness"
    cmd = [compiler, *std, "-Wall", "-Wextra", "-Werror", *SANITIZE, f"-I{robot_dir}",
           str(source), str(robot_dir / f"{robot}.c"), "-o", str(exe), "-lm"]
    built = subprocess.run(cmd, capture_output=True, text=True)
    assert built.returncode == 0, built.stderr[-4000:]
    data = tmp_path / "q.bin"
    configurations(path, generated).astype(np.float64).tofile(data)
    run = subprocess.run([str(exe), str(data)], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-4000:]
    assert run.stdout.strip() == str(CONFIGURATIONS)
