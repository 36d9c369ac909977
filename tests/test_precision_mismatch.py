"""A library and a caller compiled in different precisions fail to link (issue 19,
item 6): a float build's functions are named <name>_f32 by the header's macros."""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest

from conftest import CC, SHIPPED, STRICT, robot_id

LINKED = ["puma560", "ur5", "panda", "scara"]     # one robot of each closed-form IK class
NM = shutil.which("nm")

CALLER = """#include <stdio.h>
#include "{robot}.h"
int main(void)
{{
    {robot}_real q[{upper}_NDOF] = {{0}}, T[16];
    {robot}_fk(q, T);
    printf("%d %.6f\\n", (int)sizeof({robot}_real), (double)T[15]);
    return 0;
}}
"""


def _compile(args, cwd):
    return subprocess.run([CC, *args], capture_output=True, text=True, cwd=cwd)


def _objects(generated, robot, work, float_library: bool, float_caller: bool):
    (work / "main.c").write_text(CALLER.format(robot=robot, upper=robot.upper()))
    flag = ["-DKINEGEN_USE_FLOAT"]
    for source, out, is_float in ((generated / robot / f"{robot}.c", "lib.o", float_library),
                                  (work / "main.c", "main.o", float_caller)):
        result = _compile([*STRICT, "-c", f"-I{generated / robot}", *(flag if is_float else []),
                           str(source), "-o", out], work)
        assert result.returncode == 0, result.stderr
    return _compile(["lib.o", "main.o", "-o", "main", "-lm"], work)


@pytest.mark.parametrize("robot", LINKED)
@pytest.mark.parametrize("library, caller", [("float", "double"), ("double", "float")])
def test_a_precision_mismatch_does_not_link(robot, library, caller, generated, tmp_path):
    if CC is None:
        pytest.skip("no C compiler")
    result = _objects(generated, robot, tmp_path, library == "float", caller == "float")
    missing = f"{robot}_fk_f32" if caller == "float" else f"{robot}_fk"
    assert result.returncode != 0 and re.search(rf"undefined reference to .{missing}.", result.stderr), \
        result.stderr


@pytest.mark.parametrize("robot", LINKED)
@pytest.mark.parametrize("precision", ["float", "double"])
def test_matching_precisions_link_and_run(robot, precision, generated, tmp_path):
    if CC is None:
        pytest.skip("no C compiler")
    single = precision == "float"
    result = _objects(generated, robot, tmp_path, single, single)
    assert result.returncode == 0, result.stderr
    out = subprocess.run([str(tmp_path / "main")], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["4" if single else "8", "1.000000"]


def test_both_precisions_of_a_robot_link_into_one_image(generated, tmp_path):
    """Their names differ, so a firmware can hold a float and a double build."""
    if CC is None:
        pytest.skip("no C compiler")
    robot = "puma560"
    sources = {"f.o": ["-DKINEGEN_USE_FLOAT"], "d.o": []}
    for out, flags in sources.items():
        result = _compile([*STRICT, "-c", *flags, str(generated / robot / f"{robot}.c"), "-o", out], tmp_path)
        assert result.returncode == 0, result.stderr
    (tmp_path / "main.c").write_text("int main(void) { return 0; }\n")
    result = _compile(["main.c", "f.o", "d.o", "-o", "main", "-lm"], tmp_path)
    assert result.returncode == 0, result.stderr


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_every_float_symbol_is_tagged(path, generated, c_library):
    """Every function the header declares has its _f32 macro, and the float library
    exports no function under a double name (nor the double one a tagged name)."""
    if NM is None:
        pytest.skip("no nm")
    robot = path.stem
    header = (generated / robot / f"{robot}.h").read_text()
    declared = set(re.findall(rf"^[a-z0-9_ ]+?\b({robot}_\w+)\(", header, re.M))
    tagged = set(re.findall(rf"^#define ({robot}_\w+) \1_f32$", header, re.M))
    assert declared and declared == tagged
    for defines, tag in ((["KINEGEN_USE_FLOAT"], True), ([], False)):
        nm = subprocess.run([NM, "-D", "--defined-only", str(c_library(robot, defines))],
                            capture_output=True, text=True, check=True).stdout
        names = {line.split()[-1] for line in nm.splitlines() if f" {robot}_" in line}
        assert names and all(name.endswith("_f32") == tag for name in names), sorted(names)[:5]
