"""Helpers shared by the test modules: C++ compilation, the C and C++ IK through
ctypes, the emitted C header's declarations. Fixtures are in conftest.py."""

from __future__ import annotations

import ctypes
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

CXX = shutil.which("g++") or shutil.which("c++")
CXX_STRICT = ["-std=c++17", "-Wall", "-Wextra", "-Werror", "-pedantic"]


def eigen_include() -> Path:
    """Eigen's headers: PyPI's cmeel-eigen (the test extra), or the system's."""
    candidates = [Path(p) / "cmeel.prefix" / "include" / "eigen3" for p in sys.path if p]
    candidates += [Path("/usr/include/eigen3"), Path("/usr/local/include/eigen3")]
    for path in candidates:
        if (path / "Eigen" / "Core").is_file():
            return path
    pytest.fail("Eigen headers not found: pip install cmeel-eigen (in the test extra)")


def compile_cpp_header(header: Path, work: Path, scalar: str = "double") -> None:
    """The header alone, instantiated for `scalar`, under the strict flags."""
    source = work / f"{header.stem}_{scalar}.cpp"
    robot = header.stem
    source.write_text(f'#include "{header.name}"\n'
                      f"int main() {{\n"
                      f"    const {robot}::Joints<{scalar}> q = {robot}::Joints<{scalar}>::Zero();\n"
                      f"    return int({robot}::kinematics<{scalar}>(q).T(0, 0));\n}}\n")
    cmd = [CXX, *CXX_STRICT, f"-I{header.parent}", "-isystem", str(eigen_include()),
           "-fsyntax-only", str(source)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-4000:]


def declarations(header: str, prefix: str) -> list[tuple[str, str, list[tuple[str, int]]]]:
    """(return type, name, outputs) of every C function of q alone: q, then outputs
    only (arrays or pointers). Functions with further inputs (dls) are left out."""
    out = []
    pattern = re.compile(rf"^(void|int|{prefix}_real) {prefix}_(\w+)\(const {prefix}_real q\[\d+\](.*)\);$",
                         re.M)
    for kind, name, rest in pattern.findall(header):
        outputs = []
        for arg in filter(None, (a.strip() for a in rest.split(","))):
            m = re.fullmatch(rf"{prefix}_real (\*?)(\w+)(?:\[(\d+)\])?", arg)
            if m is None or not (m.group(1) or m.group(3)):
                break       # an input: not a function of q alone
            outputs.append((m.group(2), int(m.group(3) or 1)))
        else:
            out.append(("real" if kind.endswith("_real") else kind, name, outputs))
    return out


class CIK:
    def __init__(self, library, robot, ndof):
        self.lib, self.robot, self.n = ctypes.CDLL(str(library)), robot, ndof
        self.dp = ctypes.POINTER(ctypes.c_double)

    def ik(self, T):
        T = np.ascontiguousarray(T, dtype=float).ravel()
        q = np.full(8 * self.n, np.nan)
        flags = (ctypes.c_int * 8)()
        count = getattr(self.lib, f"{self.robot}_ik")(T.ctypes.data_as(self.dp), q.ctypes.data_as(self.dp), flags)
        return [(q[self.n * s:self.n * (s + 1)].copy(), flags[s]) for s in range(count)]

    def nearest(self, T, q_ref):
        T = np.ascontiguousarray(T, dtype=float).ravel()
        q_ref = np.ascontiguousarray(q_ref, dtype=float)
        q = np.zeros(self.n)
        status = getattr(self.lib, f"{self.robot}_ik_nearest")(
            T.ctypes.data_as(self.dp), q_ref.ctypes.data_as(self.dp), q.ctypes.data_as(self.dp))
        return status, q


CPP_IK_SHIM = """
#include "{robot}.hpp"
extern "C" int cpp_{robot}_ik(const double* T, double* q, int* flags) {{
    Eigen::Matrix<SCALAR, 4, 4> m;
    for (int k = 0; k < 16; ++k) m(k / 4, k % 4) = SCALAR(T[k]);
    const {robot}::IkSolutions<SCALAR> sols = {robot}::ik<SCALAR>(m);
    for (int s = 0; s < sols.count; ++s) {{
        flags[s] = sols.flags[std::size_t(s)];
        for (int j = 0; j < {robot}::ndof; ++j) q[{robot}::ndof * s + j] = double(sols.q[std::size_t(s)](j));
    }}
    return sols.count;
}}
extern "C" int cpp_{robot}_ik_nearest(const double* T, const double* q_ref, double* q) {{
    Eigen::Matrix<SCALAR, 4, 4> m;
    for (int k = 0; k < 16; ++k) m(k / 4, k % 4) = SCALAR(T[k]);
    {robot}::Joints<SCALAR> ref, out = {robot}::Joints<SCALAR>::Zero();
    for (int j = 0; j < {robot}::ndof; ++j) ref(j) = SCALAR(q_ref[j]);
    const int status = {robot}::ik_nearest<SCALAR>(m, ref, out);
    for (int j = 0; j < {robot}::ndof; ++j) q[j] = double(out(j));
    return status;
}}
"""


def cpp_ik_library(robot_dirs, out, scalar="double"):
    """One shared library with the C++ headers' ik and ik_nearest of every robot in
    `robot_dirs` (each in its own namespace) behind extern "C" shims."""
    if CXX is None:
        pytest.skip("no C++ compiler")
    source = out.with_suffix(".cpp")
    source.write_text("".join(CPP_IK_SHIM.format(robot=d.name) for d in robot_dirs))
    cmd = [CXX, *CXX_STRICT, "-O1", "-fPIC", "-shared", f"-DSCALAR={scalar}",
           *[f"-I{d}" for d in robot_dirs], "-isystem", str(eigen_include()), str(source), "-o", str(out)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    assert result.returncode == 0, f"{' '.join(cmd)}\n{result.stderr[-4000:]}"
    return out


class CppIK(CIK):
    """The C++ header's ik and ik_nearest through the shims: the same calls as CIK."""

    def __init__(self, library, robot, ndof):
        super().__init__(library, f"cpp_{robot}", ndof)
