"""Helpers shared by the test modules: C++ compilation, the C and C++ IK through
ctypes, the emitted C header's declarations. Fixtures are in conftest.py."""

from __future__ import annotations

import ctypes
import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from clib import CLibrary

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


def compile_cpp(source: Path, text: str, include_dirs, out: Path, scalar: str | None = None,
                shared: bool = True) -> Path:
    """`text` written to `source` and compiled under the strict flags against Eigen and
    the headers in `include_dirs`: a shared library (or, `shared` False, a program) at
    `out`. `scalar` defines SCALAR for the shims that are templates on it."""
    if CXX is None:
        pytest.skip("no C++ compiler")
    source.write_text(text)
    cmd = [CXX, *CXX_STRICT, "-O1", *(["-fPIC", "-shared"] if shared else []),
           *([f"-DSCALAR={scalar}"] if scalar else []), *[f"-I{d}" for d in include_dirs],
           "-isystem", str(eigen_include()), str(source), "-o", str(out)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    assert result.returncode == 0, f"{' '.join(cmd)}\n{result.stderr[-4000:]}"
    return out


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


def free_joint(meta: dict) -> int | None:
    """The joint a 7R arm's ik takes as q_free (0-based), from the JSON; else None."""
    joint = meta["ik"].get("free_joint")
    return None if joint is None else joint - 1


def free_argument(module) -> int | None:
    """The same from a generated Python module (IK_FREE_JOINT)."""
    joint = getattr(module, "IK_FREE_JOINT", None)
    return None if joint is None else joint - 1


class CIK:
    """The C ik and ik_nearest of a compiled robot; `real` np.float32 for a float build
    (the results are returned as doubles); `free`: a 7R arm's given joint (0-based),
    then ik(T, q_free)."""

    def __init__(self, library, robot, ndof, real=np.float64, free=None):
        self.lib, self.robot, self.n, self.real = CLibrary(str(library)), robot, ndof, real
        self.dp = ctypes.POINTER(ctypes.c_float if real == np.float32 else ctypes.c_double)
        self.free = free
        self.scalar = ctypes.c_float if real == np.float32 else ctypes.c_double

    def ik(self, T, q_free=None):
        T = np.ascontiguousarray(T, dtype=self.real).ravel()
        q = np.full(8 * self.n, np.nan, dtype=self.real)
        flags = (ctypes.c_int * 8)()
        given = () if self.free is None else (self.scalar(q_free),)
        count = getattr(self.lib, f"{self.robot}_ik")(T.ctypes.data_as(self.dp), *given,
                                                      q.ctypes.data_as(self.dp), flags)
        return [(q[self.n * s:self.n * (s + 1)].astype(float), flags[s]) for s in range(count)]

    def nearest(self, T, q_ref, in_place=False):
        """(status, q); in_place: q written over q_ref (one array passed as both)."""
        T = np.ascontiguousarray(T, dtype=self.real).ravel()
        q_ref = np.array(q_ref, dtype=self.real)
        q = q_ref if in_place else np.zeros(self.n, dtype=self.real)
        status = getattr(self.lib, f"{self.robot}_ik_nearest")(
            T.ctypes.data_as(self.dp), q_ref.ctypes.data_as(self.dp), q.ctypes.data_as(self.dp))
        return status, q.astype(float)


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


def _shim(robot_dir) -> str:
    """A robot's C++ ik shim; for a 7R arm with a free joint ik takes q_free too."""
    meta = json.loads((robot_dir / f"{robot_dir.name}.json").read_text())
    text = CPP_IK_SHIM.format(robot=robot_dir.name)
    if free_joint(meta) is None:
        return text
    return (text.replace("(const double* T, double* q, int* flags)",
                         "(const double* T, double q_free, double* q, int* flags)")
            .replace("ik<SCALAR>(m);", "ik<SCALAR>(m, SCALAR(q_free));"))


def cpp_ik_library(robot_dirs, out, scalar="double"):
    """One shared library with the C++ headers' ik and ik_nearest of every robot in
    `robot_dirs` (each in its own namespace) behind extern "C" shims."""
    return compile_cpp(out.with_suffix(".cpp"), "".join(_shim(d) for d in robot_dirs),
                       robot_dirs, out, scalar)


def ik_arms(tmp_path_factory, variants: dict, kind: str) -> dict:
    """name -> (Robot, Python module, C, C++) of each robot file text in `variants` (or
    (text, pipeline.Options)), generated and compiled once, its closed form of class
    `kind` (the JSON's)."""
    from dh_reference import Robot
    from robotgen import generate

    built = {name: generate(tmp_path_factory.mktemp(name), *((v,) if isinstance(v, str) else v))
             for name, v in variants.items()}
    cpp = cpp_ik_library([b.out for b in built.values()], tmp_path_factory.mktemp("cpp") / "ik.so")
    out = {}
    for name, b in built.items():
        assert b.meta["ik"]["closed_form"] and b.meta["ik"]["class"] == kind, b.meta["ik"]
        robot = Robot(b.path)
        free = free_joint(b.meta)
        out[name] = (robot, b.module(), CIK(b.library(), b.name, robot.ndof, free=free),
                     CppIK(cpp, b.name, robot.ndof, free=free))
    return out


def check_ik_languages_agree(robot, module, c, cpp, qs) -> None:
    """At fk(q): Python, C and C++ ik return the same flags and solutions (to 1e-9), and
    each language's ik_nearest(fk(q), q) returns q (to 1e-8)."""
    free = free_argument(module)
    for q in qs:
        T = robot.fk(q)
        given = () if free is None else (q[free],)
        py, cc, cx = module.ik(T, *given), c.ik(T, *given), cpp.ik(T, *given)
        assert [f for _, f in py] == [f for _, f in cc] == [f for _, f in cx]
        for (a, _), (b, _), (h, _) in zip(py, cc, cx):
            assert np.abs(a - b).max() < 1e-9 and np.abs(b - h).max() < 1e-9
        near, _ = module.ik_nearest(T, q)
        assert np.abs(near - q).max() < 1e-8
        for nearest in (c.nearest, cpp.nearest):
            status, nq = nearest(T, q)
            assert status >= 0 and np.abs(nq - q).max() < 1e-8


CPP_STRUCT_SHIM = """
#include "{robot}.hpp"
static {robot}::Params<double> params_of(const double* p) {{
    {robot}::Params<double> params;
{assign}
    return params;
}}
extern "C" int cpp_{robot}_ik(const double* T, const double* p, double* q, int* flags) {{
    Eigen::Matrix<double, 4, 4> m;
    for (int k = 0; k < 16; ++k) m(k / 4, k % 4) = T[k];
    const {robot}::IkSolutions<double> sols = {robot}::ik<double>(m, params_of(p));
    for (int s = 0; s < sols.count; ++s) {{
        flags[s] = sols.flags[std::size_t(s)];
        for (int j = 0; j < {robot}::ndof; ++j) q[{robot}::ndof * s + j] = sols.q[std::size_t(s)](j);
    }}
    return sols.count;
}}
"""


class StructIK:
    """A robot generated with --params struct (tests/robotgen.py's Generated), its C
    and C++ compiled: ik with the parameters given at run time, in every language."""

    def __init__(self, built):
        from dh_reference import Robot

        assert built.meta["ik"]["closed_form"], built.meta["ik"]
        self.built = built
        self.nominal = Robot(built.path)
        self.names = list(self.nominal.data["parameters"])
        assign = "\n".join(f"    params.{n} = p[{k}];" for k, n in enumerate(self.names))
        shim = CPP_STRUCT_SHIM.format(robot=built.name, assign=assign)
        self.free = free_joint(built.meta)          # a 7R arm: ik(T, q_free, params)
        if self.free is not None:
            shim = (shim.replace("(const double* T, const double* p,", "(const double* T, double q_free, const double* p,")
                    .replace("ik<double>(m, params_of(p))", "ik<double>(m, q_free, params_of(p))"))
        cpp = compile_cpp(built.out / "shim.cpp", shim, [built.out], built.out / "shim.so")
        self.c, self.cpp = CLibrary(str(built.library())), CLibrary(str(cpp))
        self.params_type = type("Params", (ctypes.Structure,),
                                {"_fields_": [(k, ctypes.c_double) for k in self.names]})

    def check(self, rng, misses, trials=4, poses=200) -> None:
        """With every parameter moved by up to 10 % (the oracle built with the moved
        values): Python, C and C++ return the same flags and solutions, each reaching
        the pose (`misses`: verify.ik_misses), q among them; C's ik_nearest(T, q,
        params) is q; ik_numeric from near q takes the closed form's seed."""
        from dh_reference import Robot

        name, module, n = self.built.name, self.built.module(), self.nominal.ndof
        dp = ctypes.POINTER(ctypes.c_double)
        for _ in range(trials):
            values = {k: self.nominal.names[k] * (1 + 0.1 * rng.uniform(-1, 1)) for k in self.names}
            robot = Robot(self.built.path, overrides=values)
            params, py_params = self.params_type(**values), module.Params(**values)
            packed = np.array([values[k] for k in self.names])
            for q in robot.random_q(rng, poses):
                T = robot.fk(q)
                given = () if self.free is None else (q[self.free],)
                want = module.ik(T, *given, py_params)
                assert want and misses(robot, [s for s, _ in want], T).max() < 1e-10, (q, want)
                reported = [v if not j["revolute"] else math.remainder(v, 2 * math.pi)
                            for v, j in zip(q, robot.joints)]
                assert min(np.abs(np.angle(np.exp(1j * (s - reported)))).max() for s, _ in want) < 1e-8
                flat = np.ascontiguousarray(T).ravel()
                for call, extra in ((getattr(self.c, f"{name}_ik"), ctypes.byref(params)),
                                    (getattr(self.cpp, f"cpp_{name}_ik"), packed.ctypes.data_as(dp))):
                    got, flags = np.full(8 * n, np.nan), (ctypes.c_int * 8)()
                    count = call(flat.ctypes.data_as(dp), *map(ctypes.c_double, given), extra,
                                 got.ctypes.data_as(dp), flags)
                    assert list(flags[:count]) == [f for _, f in want]
                    for k, (s, _) in enumerate(want):
                        assert np.abs(got[n * k:n * (k + 1)] - s).max() < 1e-9
                near = np.zeros(n)
                status = getattr(self.c, f"{name}_ik_nearest")(
                    flat.ctypes.data_as(dp), np.ascontiguousarray(q).ctypes.data_as(dp), ctypes.byref(params),
                    near.ctypes.data_as(dp))
                assert status >= 0 and np.abs(near - q).max() < 1e-8
            q = robot.random_q(rng, 1)[0]
            start = q + 0.05
            if self.free is not None:   # its closed-form seed is ik at q_free = start's: T is
                start[self.free] = q[self.free]     # reachable at q's own, maybe not 0.05 off
            solution, info = module.ik_numeric(robot.fk(q), start, params=py_params)
            assert solution is not None and info["iterations"] <= 3, info
            assert misses(robot, [solution], robot.fk(q)).max() < 1e-10


class CppIK(CIK):
    """The C++ header's ik and ik_nearest through the shims: the same calls as CIK."""

    def __init__(self, library, robot, ndof, free=None):
        super().__init__(library, f"cpp_{robot}", ndof, free=free)


# The C++ header's functions behind extern "C" shims of the C functions' signatures.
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


SHIM_DLS = """extern "C" int cpp_{robot}_dls(const double* q, const double* v, double damping, double* qdot) {{
    Eigen::Matrix<S, 6, 1> twist;
    for (int k = 0; k < 6; ++k) twist(k) = S(v[k]);
    bool ok = false;
    put({robot}::dls<S>(joints(q), twist, S(damping), &ok), qdot);
    return ok ? 0 : -1; }}
"""


def shim(robot: str, decls) -> str:
    """extern "C" cpp_<robot>_<name>(q, outputs...) for each C function of the robot
    (`decls`), and cpp_<robot>_dls(q, v, damping, qdot) -> 0 or -1."""
    lines = [SHIM_ROBOT.format(robot=robot), SHIM_DLS.format(robot=robot)]
    for kind, name, outputs in decls:
        params = ", ".join(["const double* q"] + [f"double* {o}" for o, _ in outputs])
        call = f"{robot}::{name}<S>(joints(q))"
        if name == "jacobian_analytical":
            body = [f"bool singular = false; put({robot}::{name}<S>(joints(q), &singular), Ja);",
                    "return singular ? 1 : 0;"]
        elif name == "manipulability_gradient":
            body = [f"bool ok = false; put({robot}::{name}<S>(joints(q), &ok), g);", "return ok ? 0 : -1;"]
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


def cpp_function_library(robots: dict, scalar: str, out: Path) -> Path:
    """One library of the shims of every robot in `robots` (directory -> declarations)."""
    text = SHIM_HEAD + "".join(shim(d.name, decls) for d, decls in robots.items())
    return compile_cpp(out.with_suffix(".cpp"), text, robots, out, scalar)


def call(lib, prefix: str, kind: str, name: str, outputs, q, real):
    ctype = ctypes.c_float if real == np.float32 else ctypes.c_double
    fn = getattr(lib, f"{prefix}{name}")
    arrays = [np.zeros(size, dtype=real) for _, size in outputs]
    qa = np.ascontiguousarray(q, dtype=real)
    fn.restype = {"real": ctype, "int": ctypes.c_int, "void": None}[kind]
    value = fn(qa.ctypes.data_as(ctypes.POINTER(ctype)),
               *[a.ctypes.data_as(ctypes.POINTER(ctype)) for a in arrays])
    return [float(value)] if kind != "void" else [], [a.astype(float) for a in arrays]


def _c_dls(lib, name, q, v, damping, real):
    ctype = ctypes.c_float if real == np.float32 else ctypes.c_double
    fn = getattr(lib, name)
    fn.argtypes = [ctypes.POINTER(ctype), ctypes.POINTER(ctype), ctype, ctypes.POINTER(ctype)]
    q, v = np.ascontiguousarray(q, dtype=real), np.ascontiguousarray(v, dtype=real)
    out = np.zeros(len(q), dtype=real)
    status = fn(*[a.ctypes.data_as(ctypes.POINTER(ctype)) for a in (q, v)], damping,
                out.ctypes.data_as(ctypes.POINTER(ctype)))
    return status, out.astype(float)


def assert_cpp_matches_c(c, cpp, robot: str, decls, qs, real, tol: float) -> None:
    """Every function of q and dls (damping 0.1) of the C library `c` (in `real`)
    equal those of the C++ shims `cpp` (built for the same scalar) at each q, to tol of
    the value's size."""
    rng = np.random.default_rng(len(qs))
    for q in qs:
        q = np.asarray(q, dtype=real).astype(float)
        for kind, name, outputs in decls:
            value_c, arrays_c = call(c, f"{robot}_", kind, name, outputs, q, real)
            value_cpp, arrays_cpp = call(cpp, f"cpp_{robot}_", kind, name, outputs, q, np.float64)
            scale = 1 + max([abs(v) for v in value_c] + [np.abs(a).max() for a in arrays_c])
            if name in ("manipulability", "sigma_min"):
                # sqrt(det) (or of an eigenvalue) turns a rounding difference d of the
                # determinant into sqrt(d) near a singularity: compare the squares.
                value_c, value_cpp = [v * v for v in value_c], [v * v for v in value_cpp]
            bound = tol * scale
            if name == "manipulability_gradient":
                # two Cholesky codes solving with J J^T (or J^T J): rounding times its
                # condition squared; where that reaches 1% the two are not comparable
                _, (J,) = call(c, f"{robot}_", "void", "jacobian", [("J", 6 * len(q))], q, real)
                sv = np.linalg.svd(J.reshape(6, -1), compute_uv=False)
                condition = sv[0] / max(sv[min(len(q), 6) - 1], 1e-300)
                if condition > math.sqrt(1e-2 / np.finfo(real).eps):     # condition^2 eps > 1%
                    continue
                bound *= condition ** 2
            assert value_c == value_cpp or abs(value_c[0] - value_cpp[0]) <= tol * scale, name
            for a, b in zip(arrays_c, arrays_cpp):
                assert np.abs(a - b).max() <= bound, (name, np.abs(a - b).max())
        v = rng.normal(size=6).astype(real).astype(float)
        status_c, qdot_c = _c_dls(c, f"{robot}_dls", q, v, 0.1, real)
        status_cpp, qdot_cpp = _c_dls(cpp, f"cpp_{robot}_dls", q, v, 0.1, np.float64)
        assert status_c in (0, 1) and status_cpp == 0   # C: 1 where scaled to the speed limits
        # the damped system's condition number, up to (|J|^2 + 0.01) / 0.01, on top
        assert np.abs(qdot_c - qdot_cpp).max() <= 1e3 * tol * (1 + np.abs(qdot_c).max()), "dls"
