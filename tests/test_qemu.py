"""Proof on target (issue 19): every shipped robot's C cross-compiled (-Os) and run on
QEMU's Cortex-M boards, mps2-an386 (Cortex-M4F, in float) and mps2-an500 (Cortex-M7,
in double), bare metal (tests/qemu/: a vector table, semihosting for output). A driver
calls fk, jacobian, jacobian_det, ik, ik_nearest, dls, clik_step and ik_numeric on
joint vectors drawn within the limits and prints the results' bits; they are held
against the host in double: the NumPy DH product and its geometric Jacobian, numpy's
det and solve, the emitted Python module's clik_step (itself checked against these),
and for the IK the pose its solutions reach. `.ci/run` installs qemu-system-arm."""

from __future__ import annotations

import json
import os
import re
import shutil
import struct
import subprocess

import numpy as np
import pytest

from conftest import ARM_CC, ROOT, SHIPPED, robot_id
from dh_reference import Robot
from verify import FLOAT_EPS, FLOAT_IK_BOUND, ik_misses, reported, scale

QEMU = shutil.which("qemu-system-arm")
if ARM_CC is None or QEMU is None:
    if os.environ.get("KINEGEN_REQUIRE_CROSS"):
        raise RuntimeError("arm-none-eabi-gcc and qemu-system-arm are required (KINEGEN_REQUIRE_CROSS)")
    pytestmark = pytest.mark.skip(reason="no arm-none-eabi-gcc or qemu-system-arm (apt-get install "
                                         "gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm)")

BOARDS = {"m4f-float": ("mps2-an386", ["-mcpu=cortex-m4", "-mfpu=fpv4-sp-d16", "-DKINEGEN_USE_FLOAT"]),
          "m7-double": ("mps2-an500", ["-mcpu=cortex-m7", "-mfpu=fpv5-d16"])}
CASES = 6
DAMPING = 0.1


def _declared(header: str, robot: str) -> dict[str, str]:
    """Function -> its declaration's parameter list."""
    return {m.group(1): m.group(2) for m in re.finditer(rf"^[a-z0-9_ ]+?\b{robot}_(\w+)\(([^)]*)\);", header, re.M)}


def _size(parameters: str, name: str) -> int:
    return int(re.search(rf"\b{name}\[(\d+)\]", parameters).group(1))


def _literal(values) -> str:
    return ", ".join(f"(R){float(v)!r}" for v in np.ravel(values))


def _driver(robot: str, n: int, functions: dict, q, poses, free) -> str:
    """main(): for each case k one line per call, `tag word...`, the words hex."""
    jac = _size(functions["jacobian"], "J")
    lines = [f'#include "{robot}.h"', "#include <string.h>", f"typedef {robot}_real R;",
             "void put(const char *text);",
             "static char line[16384];", "static int used;",
             "static void word(unsigned long v)", "{", "    int i;",
             "    for (i = 0; i < 8; ++i) line[used++] = \"0123456789abcdef\"[(v >> (28 - 4 * i)) & 15UL];",
             "    line[used++] = ' ';", "}",
             "static void text(const char *s) { while (*s) line[used++] = *s++; line[used++] = ' '; }",
             "static void end(void) { line[used++] = '\\n'; line[used] = 0; put(line); used = 0; }",
             "static void reals(const R *x, int count)", "{", "    int i;", "    for (i = 0; i < count; ++i) {",
             "        if (sizeof(R) == 4) { unsigned long u; memcpy(&u, &x[i], 4); word(u); }",
             "        else { unsigned long long u; memcpy(&u, &x[i], 8); word((unsigned long)(u >> 32)); word((unsigned long)u); }",
             "    }", "}",
             "static void ints(const int *x, int count) { int i; for (i = 0; i < count; ++i) word((unsigned long)x[i]); }",
             f"static const R Q[{CASES}][{n}] = {{ {_literal(q)} }};",
             f"static const R P[{CASES}][16] = {{ {_literal(poses)} }};",
             f"static const R V[6] = {{ {_literal([0.1, -0.2, 0.15, 0.3, -0.1, 0.2])} }};",
             "int main(void)", "{", "    int k, j, s, count;",
             f"    R T[16], J[{jac}], out[{max(8 * n, 16)}], q0[{n}], det;", "    int flags[8];",
             "    static const R zero[6] = { 0 };",
             f"    for (k = 0; k < {CASES}; ++k) {{",
             f"        {robot}_fk(Q[k], T); text(\"fk\"); reals(T, 16); end();",
             f"        {robot}_jacobian(Q[k], J); text(\"jacobian\"); reals(J, {jac}); end();"]
    if "jacobian_det" in functions:
        lines.append(f"        det = {robot}_jacobian_det(Q[k]); text(\"det\"); reals(&det, 1); end();")
    if "ik" in functions:
        given = f"Q[k][{free}], " if free is not None else ""
        lines += [f"        count = {robot}_ik(P[k], {given}out, flags); text(\"ik\"); ints(&count, 1);",
                  f"        reals(out, count > 0 ? count * {n} : 0); ints(flags, count > 0 ? count : 0); end();",
                  f"        s = {robot}_ik_nearest(P[k], Q[k], out); text(\"nearest\"); ints(&s, 1); reals(out, {n}); end();"]
    if "dls" in functions:
        lines.append(f"        s = {robot}_dls(Q[k], V, (R){DAMPING}, out); text(\"dls\"); ints(&s, 1); reals(out, {n}); end();")
    if "clik_step" in functions:
        lines.append(f"        s = {robot}_clik_step(Q[k], P[(k + 1) % {CASES}], zero, (R)1.0, (R)1.0, (R)0.01, "
                     f"{robot.upper()}_INVERSE_TRANSPOSE, (R)0.0, {robot.upper()}_ORIENT_QUAT, {robot.upper()}_ROWS_ALL, out); "
                     f"text(\"clik\"); ints(&s, 1); reals(out, {n}); end();")
    if "ik_numeric" in functions:
        lines += [f"        for (j = 0; j < {n}; ++j) q0[j] = Q[k][j] + (R)0.05;",
                  f"        s = {robot}_ik_numeric(P[k], q0, 0, out); text(\"numeric\"); ints(&s, 1); reals(out, {n}); end();"]
    lines += ["    }", "    (void)det; (void)zero; (void)q0; (void)flags; (void)count; (void)s; (void)j;",
              "    text(\"done\"); end();", "    return 0;", "}"]
    return "\n".join(lines) + "\n"


def _parse(out: str) -> dict[str, list]:
    """tag -> one entry a case: (ints, reals) read back from the words."""
    read: dict[str, list] = {}
    for line in out.splitlines():
        tag, *words = line.split()
        read.setdefault(tag, []).append(words)
    assert "done" in read, out[-2000:]
    return read


def _reals(words, double: bool) -> np.ndarray:
    if double:
        pairs = [int(words[i], 16) << 32 | int(words[i + 1], 16) for i in range(0, len(words), 2)]
        return np.array([struct.unpack("<d", struct.pack("<Q", p))[0] for p in pairs])
    return np.array([struct.unpack("<f", struct.pack("<I", int(w, 16)))[0] for w in words])


def _int(word: str) -> int:
    value = int(word, 16)
    return value - (1 << 32) if value >= 1 << 31 else value


@pytest.fixture(scope="module")
def runs(generated, tmp_path_factory):
    """(robot, target) -> (Robot, what the board printed, the cases), each built and run once."""
    cache = {}

    def run(path, target):
        if (path, target) in cache:
            return cache[path, target]
        robot, name = Robot(path), path.stem
        header = (generated / name / f"{name}.h").read_text()
        functions = _declared(header, name)
        meta = json.loads((generated / name / f"{name}.json").read_text())
        free = meta["ik"].get("free_joint")
        free = free - 1 if free else None
        rng = np.random.default_rng(sum(map(ord, name)))
        double = target == "m7-double"
        real = np.float64 if double else np.float32
        q = robot.random_q(rng, CASES).astype(real).astype(float)        # what the board reads
        poses = np.array([robot.fk(v) for v in q]).astype(real).astype(float)
        work = tmp_path_factory.mktemp(f"{name}-{target}")
        (work / "main.c").write_text(_driver(name, robot.ndof, functions, q, poses, free))
        board, flags = BOARDS[target]
        elf = work / "app.elf"
        build = subprocess.run([ARM_CC, "-std=c99", "-Os", "-mthumb", "-mfloat-abi=hard", *flags, "-nostartfiles",
                                "-T", str(ROOT / "tests" / "qemu" / "board.ld"), "--specs=nosys.specs",
                                f"-I{generated / name}", str(ROOT / "tests" / "qemu" / "start.c"),
                                str(work / "main.c"), str(generated / name / f"{name}.c"), "-lm", "-o", str(elf)],
                               capture_output=True, text=True)
        assert build.returncode == 0, build.stderr
        printed = work / "semihosting.txt"      # the board's output (a file: QEMU's stdio is a terminal's)
        board_run = subprocess.run([QEMU, "-M", board, "-display", "none", "-monitor", "none", "-serial", "none",
                                    "-chardev", f"file,id=out,path={printed}",
                                    "-semihosting-config", "enable=on,target=native,chardev=out", "-kernel", str(elf)],
                                   capture_output=True, text=True, timeout=600)
        out = printed.read_text() if printed.exists() else ""
        assert board_run.returncode == 0, (board_run.returncode, out[-2000:], board_run.stderr)
        cache[path, target] = (robot, _parse(out), q, poses, free, double)
        return cache[path, target]
    return run


def _unit(robot: Robot, double: bool) -> float:
    """The C's accuracy against the host as tests/verify.check_c states it: 1e-12 in
    double, 32 n float epsilons in float, of the robot's scale (its cube for det J)."""
    return 1e-12 if double else 32 * robot.ndof * FLOAT_EPS


@pytest.mark.parametrize("target", list(BOARDS))
@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_fk_jacobian_det_on_the_board_match_the_host(path, target, runs):
    robot, read, q, _, _, double = runs(path, target)
    unit, size = _unit(robot, double), scale(robot)
    for k in range(CASES):
        T = _reals(read["fk"][k], double).reshape(4, 4)
        assert np.abs(T - robot.fk(q[k])).max() <= unit * size, (k, T)
        J = _reals(read["jacobian"][k], double).reshape(6, -1)
        assert np.abs(J - robot.jacobian(q[k])).max() <= unit * size, k
        if "det" in read:
            det = _reals(read["det"][k], double)[0]
            assert abs(det - np.linalg.det(robot.jacobian(q[k]))) <= unit * size ** 3, k


@pytest.mark.parametrize("target", list(BOARDS))
@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_ik_on_the_board_reaches_the_pose(path, target, runs):
    """Every solution ik returns reaches the pose (1e-10 in double, the float IK bound
    of tests/verify.py in float), q is among them in double, ik_nearest(T, q) reaches
    it, and ik_numeric from q + 0.05 converges onto it."""
    robot, read, q, poses, free, double = runs(path, target)
    if "ik" not in read:
        pytest.skip("no closed-form IK")
    bound = 1e-10 if double else FLOAT_IK_BOUND
    n = robot.ndof
    for k in range(CASES):
        words = read["ik"][k]
        count = _int(words[0])
        assert 1 <= count <= 8, (k, count)
        sols = _reals(words[1:len(words) - count], double).reshape(count, n)
        T = poses[k].reshape(4, 4)
        assert ik_misses(robot, sols, T).max() <= bound, (k, sols)
        if double:
            want = reported(robot, q[k])
            assert min(np.abs(np.angle(np.exp(1j * (s - want)))).max() for s in sols) < 1e-8, k
        status, near = _int(read["nearest"][k][0]), _reals(read["nearest"][k][1:], double)
        assert status >= 0 and ik_misses(robot, [near], T).max() <= bound, (k, status, near)
        status, found = _int(read["numeric"][k][0]), _reals(read["numeric"][k][1:], double)
        assert status >= 0 and ik_misses(robot, [found], T).max() <= bound, (k, status, found)


@pytest.mark.parametrize("target", list(BOARDS))
@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_dls_and_clik_step_on_the_board_match_the_host(path, target, runs, python_module):
    """dls against numpy's solve of (J^T J + lambda^2 I) qdot = J^T v, its error allowed
    to grow with that matrix's condition number; clik_step (the transpose, quaternion
    error) against the Python module's, whose inputs the board's rounding moves by
    one unit of the robot's scale."""
    robot, read, q, poses, _, double = runs(path, target)
    module = python_module(path.stem)
    unit, size, n = _unit(robot, double), scale(robot), robot.ndof
    v = np.array([0.1, -0.2, 0.15, 0.3, -0.1, 0.2])
    for k in range(CASES):
        J = robot.jacobian(q[k])
        A = J.T @ J + DAMPING ** 2 * np.eye(n)
        want = np.linalg.solve(A, J.T @ v)
        status, got = _int(read["dls"][k][0]), _reals(read["dls"][k][1:], double)
        assert status == 0
        assert np.abs(got - want).max() <= unit * size ** 2 * np.linalg.cond(A) * max(1.0, np.abs(want).max()), k
        status, got = _int(read["clik"][k][0]), _reals(read["clik"][k][1:], double)
        want = module.clik_step(q[k], poses[(k + 1) % CASES].reshape(4, 4), np.zeros(6), 1.0, 1.0, 0.01,
                                inverse="transpose", orient_error="quat")
        assert status == 0 and np.abs(got - want).max() <= unit * size ** 2 * (1 + np.abs(q[k]).max()), k
