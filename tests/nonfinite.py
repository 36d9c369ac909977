"""The non-finite policy (docs/nonfinite.md) held for every function of a robot's
compiled C library, found by parsing its header (so a new function is covered, or
fails here until its arguments are known).

For each input entry of each function, set to NaN, +inf and -inf in turn:
- a function returning int (a status) returns <ROBOT>_NONFINITE and every real
  output is NaN;
- any other function leaves no output finite unless that output does not depend on
  the entry: it must then equal the output with the entry set to two different finite
  values (so no clamp or comparison can turn NaN into a plausible number).
"""

from __future__ import annotations

import ctypes
import math
import re
from dataclasses import dataclass

import numpy as np

from clib import CLibrary

BAD = (math.nan, math.inf, -math.inf)
# libm's stand-ins keep C99's values at +-inf (atan2(inf, x) = pi/2): NaN only
LIBM_LIKE = {"fast_atan2"}
STATE_BYTES = 4096          # room for any <robot>_sigma_state
INT_INPUTS = {"inverse": (0, 1, 2), "orient_error": (0, 1, 2, 3), "rows": (0x3F,),
              "rows1": (0x07,), "rows2": (0x38,)}


@dataclass
class Param:
    name: str
    role: str           # in, out, scalar_in, scalar_out, int_in, int_out, null, state
    size: int = 1


@dataclass
class Function:
    name: str
    returns: str        # void, int, real
    params: list

    @property
    def inputs(self):
        return [p for p in self.params if p.role in ("in", "scalar_in")]


def parse(header: str, prefix: str, ndof: int) -> list[Function]:
    """Every function the header declares, its parameters classified by their C type
    (the optional inputs W, 6x6, and q0 as given)."""
    optional = {"W": 36, "q0": ndof}
    real = rf"{prefix}_real"
    kinds = [
        (rf"const {real} (\w+)\[(\d+)\]", "in"), (rf"{real} (\w+)\[(\d+)\]", "out"),
        (rf"const {real} \*(\w+)", "null"), (rf"{real} \*(\w+)", "scalar_out"),
        (rf"{real} (\w+)", "scalar_in"), (r"(?:int|unsigned) (\w+)", "int_in"),
        (r"int (\w+)\[(\d+)\]", "int_out"), (rf"const {prefix}_ik_options \*(\w+)", "null"),
        (rf"{prefix}_sigma_state \*(\w+)", "state"), (rf"{prefix}_ik_options \*(\w+)", "state"),
    ]
    functions = []
    for returns, name, args in re.findall(rf"^(void|int|{real}) {prefix}_(\w+)\((.*)\);$", header, re.M):
        params = []
        for arg in (a.strip() for a in args.split(",")):
            for pattern, role in kinds:
                m = re.fullmatch(pattern, arg)
                if m and role == "null" and m.group(1) in optional:
                    params.append(Param(m.group(1), "in", optional[m.group(1)]))
                    break
                if m:
                    params.append(Param(m.group(1), role, int(m.group(2)) if m.lastindex == 2 else 1))
                    break
            else:
                raise AssertionError(f"{prefix}_{name}: argument {arg!r} not known to tests/nonfinite.py")
        functions.append(Function(name, "real" if returns == real else returns, params))
    return functions


def nonfinite_status(header: str, prefix: str) -> int:
    m = re.search(rf"^#define {prefix.upper()}_NONFINITE \((-\d+)\)", header, re.M)
    assert m, f"{prefix.upper()}_NONFINITE not defined"
    return int(m.group(1))


def _rotation(rng):
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return q * np.sign(np.linalg.det(q))


def base_inputs(function: Function, robot, rng) -> dict:
    """Finite inputs a caller would pass: q within the limits, poses of the robot,
    proper rotations, unit quaternions and axes, positive gains and damping."""
    q = robot.random_q(rng, 1)[0]
    T = robot.fk(robot.random_q(rng, 1)[0])
    values = {}
    for p in function.inputs:
        if p.role == "scalar_in":
            values[p.name] = {"damping": 0.1, "damping_max": 0.2, "eps": 0.05, "sigma": 0.02,
                              "w_min": 0.1, "dt": 0.01, "theta": 0.7, "x": 0.3, "y": -0.4,
                              "q_free": 0.25}.get(p.name, 1.0)
        elif p.name == "W":
            values[p.name] = (np.eye(6) + 0.1 * np.diag(rng.uniform(size=6))).ravel()
        elif p.name in ("q", "q_ref", "q0", "qdot", "qdot0"):
            values[p.name] = q if p.name.startswith("q") and "dot" not in p.name else rng.normal(size=p.size)
        elif p.name in ("T", "Td"):
            values[p.name] = T.ravel()
        elif p.name in ("R", "Rd", "Re"):
            values[p.name] = _rotation(rng).ravel()
        elif p.name in ("quat", "axis"):
            v = rng.normal(size=p.size)
            values[p.name] = v / np.linalg.norm(v)
        elif p.name in ("phi", "rpy"):
            values[p.name] = rng.uniform(-1.2, 1.2, p.size)
        else:
            values[p.name] = rng.normal(size=p.size)
    return values


class Caller:
    """Calls one library's functions with numpy inputs; outputs as float64 arrays."""

    def __init__(self, library, prefix: str, real):
        self.lib = CLibrary(str(library))
        self.prefix, self.real = prefix, real
        self.ctype = ctypes.c_float if real == np.float32 else ctypes.c_double

    def has(self, function: Function) -> bool:
        return hasattr(self.lib, f"{self.prefix}_{function.name}")

    def __call__(self, function: Function, values: dict, ints: dict, state=None):
        ptr = lambda a: a.ctypes.data_as(ctypes.POINTER(self.ctype))  # noqa: E731
        args, outputs = [], {}
        for p in function.params:
            if p.role == "in":
                a = np.ascontiguousarray(values[p.name], dtype=self.real)
                outputs.setdefault("_keep", []).append(a)
                args.append(ptr(a))
            elif p.role == "scalar_in":
                args.append(self.ctype(values[p.name]))
            elif p.role in ("out", "scalar_out"):
                outputs[p.name] = np.full(p.size, 12345.0, dtype=self.real)   # not NaN before
                args.append(ptr(outputs[p.name]))
            elif p.role == "int_in":
                args.append(ctypes.c_int(ints[p.name]))
            elif p.role == "int_out":
                outputs.setdefault("_keep", []).append(np.zeros(p.size, dtype=np.intc))
                args.append(outputs["_keep"][-1].ctypes.data_as(ctypes.POINTER(ctypes.c_int)))
            elif p.role == "null":
                args.append(None)
            elif p.role == "state":
                args.append(state)
        fn = getattr(self.lib, f"{self.prefix}_{function.name}")
        fn.restype = {"real": self.ctype, "int": ctypes.c_int, "void": None}[function.returns]
        returned = fn(*args)
        outputs.pop("_keep", None)
        result = {k: v.astype(np.float64) for k, v in outputs.items()}
        if function.returns == "real":
            result["return"] = np.array([float(returned)])
        return returned, result


def _int_choices(function: Function):
    names = [p.name for p in function.params if p.role == "int_in"]
    combos = [{}]
    for name in names:
        combos = [dict(c, **{name: v}) for c in combos for v in INT_INPUTS[name]]
    return combos


def _cases(function: Function, robot, rng, bads=BAD):
    """(ints, base inputs, input, entry, bad value) of every case of one function."""
    for ints in _int_choices(function):
        base = base_inputs(function, robot, rng)
        for p in function.inputs:
            for k in range(p.size):
                for bad in bads:
                    yield ints, base, p, k, bad


def _others(base: dict, name: str, k: int) -> tuple:
    """Two finite values of the entry, to see whether an output depends on it."""
    x = np.ravel(base[name])[k]
    return x + 0.37, x - 0.61


def check_library(library, header: str, prefix: str, robot, real, seed: int = 0, names=None) -> int:
    """The policy for every function of the library (or those in `names`); returns how
    many calls it made."""
    calls = 0
    status = nonfinite_status(header, prefix)
    caller = Caller(library, prefix, real)
    tol = 1e-4 if real == np.float32 else 1e-9
    rng = np.random.default_rng(seed)
    for function in parse(header, prefix, robot.ndof):
        if not caller.has(function) or not function.inputs or (names and function.name not in names):
            continue        # behind an undefined option (FAST_*), or no real input
        state = _state(caller, function)
        for ints, base, p, k, bad in _cases(function, robot, rng, BAD[:1] if function.name in LIBM_LIKE else BAD):
            returned, got = caller(function, _with(base, p.name, k, bad), ints, _fresh(caller, state))
            calls += 1
            where = f"{prefix}_{function.name}({p.name}[{k}] = {bad}, {ints})"
            if function.returns == "int":
                assert returned == status, f"{where} returned {returned}, not {status}"
                for name, out in got.items():
                    assert np.isnan(out).all(), f"{where}: {name} = {out}, not NaN"
                continue
            finite = {name: np.isfinite(out) for name, out in got.items()}
            if not any(f.any() for f in finite.values()):
                continue
            for other in _others(base, p.name, k):
                _, ref = caller(function, _with(base, p.name, k, other), ints, _fresh(caller, state))
                calls += 1
                for name, out in got.items():
                    f = finite[name]
                    miss = np.abs(out[f] - ref[name][f]) > tol * (1 + np.abs(ref[name][f]))
                    assert not miss.any(), (
                        f"{where}: {name}{np.flatnonzero(f)[miss].tolist()} = {out[f][miss]}"
                        f" is finite but depends on {p.name}[{k}] ({ref[name][f][miss]}"
                        f" at {p.name}[{k}] = {other})")
        if state is not None:
            _check_state_kept(caller, function, robot, rng, state)
    return calls


def _with(base: dict, name: str, k: int, value: float) -> dict:
    values = {n: np.array(v, dtype=float, copy=True).ravel() if not np.isscalar(v) else v
              for n, v in base.items()}
    if np.isscalar(values[name]):
        values[name] = value
    else:
        values[name][k] = value
    return values


def _state(caller: Caller, function: Function):
    if not any(p.role == "state" for p in function.params):
        return None
    init = getattr(caller.lib, f"{caller.prefix}_sigma_state_init")
    buffer = ctypes.create_string_buffer(STATE_BYTES)
    init(buffer)
    return buffer


def _fresh(caller: Caller, state):
    if state is None:
        return None
    copy = ctypes.create_string_buffer(STATE_BYTES)
    ctypes.memmove(copy, state, STATE_BYTES)
    return copy


def _check_state_kept(caller: Caller, function: Function, robot, rng, state) -> None:
    """A non-finite input leaves a stateful estimator's state as it was: one bad sample
    must not poison every later estimate."""
    base = base_inputs(function, robot, rng)
    warm = _fresh(caller, state)
    caller(function, base, {}, warm)
    kept = _fresh(caller, warm)
    p = function.inputs[0]
    caller(function, _with(base, p.name, 0, math.nan), {}, kept)
    assert kept.raw == warm.raw, f"{caller.prefix}_{function.name}: a NaN {p.name} changed the state"


# ---- The emitted Python: the same functions, found through the C header. ----

PYTHON_ONLY_C = {"fast_sincos", "fast_atan2"}      # C's libm stand-ins: no Python twin


def _python_args(function: Function, values: dict, ints: dict, module) -> list:
    args = []
    for p in function.params:
        if p.role in ("in", "scalar_in"):
            v = values[p.name]
            if not np.isscalar(v):
                v = np.asarray(v, dtype=float)
                shape = {"T": (4, 4), "Td": (4, 4), "R": (3, 3), "Rd": (3, 3), "Re": (3, 3), "W": (6, 6)}
                v = v.reshape(shape[p.name]) if p.name in shape else v
            args.append(v)
        elif p.role == "int_in":     # Python names the C's inverse and orient_error numbers
            names = {"inverse": "INVERSES", "orient_error": "ORIENT_ERRORS"}
            args.append(getattr(module, names[p.name])[ints[p.name]] if p.name in names else ints[p.name])
        elif p.role == "state":
            args.append(module.SigmaState())
    return args


def _flat(value) -> np.ndarray:
    parts = value if isinstance(value, tuple) else (value,)
    return np.concatenate([np.asarray(v, dtype=float).ravel() for v in parts
                           if v is not None and not isinstance(v, (bool, dict))] or [np.zeros(0)])


def check_python(module, header: str, prefix: str, robot, seed: int = 0, names=None) -> int:
    """The policy in the emitted Python: where the C returns a status, a non-finite
    entry raises module.NonFiniteInput (ik_numeric: status -2 in its info, q None);
    elsewhere the independence rule of check_library. Returns the calls made."""
    calls = 0
    rng = np.random.default_rng(seed)
    for function in parse(header, prefix, robot.ndof):
        if function.name in PYTHON_ONLY_C or not function.inputs or (names and function.name not in names):
            continue
        fn = getattr(module, function.name)
        for ints, base, p, k, bad in _cases(function, robot, rng):
            where = f"python {function.name}({p.name}[{k}] = {bad}, {ints})"
            args = _python_args(function, _with(base, p.name, k, bad), ints, module)
            calls += 1
            if function.name == "ik_numeric":
                q, info = fn(*args)
                assert q is None and info["status"] == -2, f"{where}: {info}"
                continue
            if function.returns == "int":
                try:
                    fn(*args)
                except module.NonFiniteInput:
                    continue
                raise AssertionError(f"{where} raised no NonFiniteInput")
            try:
                with np.errstate(all="ignore"):
                    got = _flat(fn(*args))
            except ValueError:
                if math.isnan(bad):
                    raise
                continue    # math.sin(+-inf): "math domain error", loud enough
            finite = np.isfinite(got)
            if not finite.any():
                continue
            for other in _others(base, p.name, k):
                with np.errstate(all="ignore"):
                    ref = _flat(fn(*_python_args(function, _with(base, p.name, k, other), ints, module)))
                calls += 1
                miss = np.abs(got[finite] - ref[finite]) > 1e-9 * (1 + np.abs(ref[finite]))
                assert not miss.any(), (f"{where}: entries {np.flatnonzero(finite)[miss].tolist()}"
                                        f" = {got[finite][miss]} are finite but depend on it")
    return calls


# ---- The C++ header: extern "C" shims of the C signatures (double), then the same check.
# Where the C returns a status, a shim returns the C++'s: ik's count, ik_nearest's and
# ik_numeric's status, clik_step's *status as they are; -2 where the C++ reports a
# failure by its flag (*ok false, *singular true), else 0.

CPP_HEAD = """
template <int R, int C> static Eigen::Matrix<S, R, C> mat(const double* a) {
    Eigen::Matrix<S, R, C> m;
    for (int r = 0; r < R; ++r) for (int c = 0; c < C; ++c) m(r, c) = a[C * r + c];
    return m; }
static int failed(bool ok) { return ok ? 0 : -2; }
"""

CPP_BODIES = {
    "jacobian_analytical": "bool singular = false; put({r}::jacobian_analytical<S>(joints(q), &singular), Ja); "
                           "return singular ? -2 : 0;",
    "fk_euler": "bool ok = false; const auto x = {r}::fk_euler<S>(joints(q), &ok); put(x.p, p); put(x.phi, phi); "
                "return failed(ok);",
    "manipulability_gradient": "bool ok = false; put({r}::manipulability_gradient<S>(joints(q), &ok), g); "
                               "return failed(ok);",
    "rot_to_quat": "bool ok = false; put({r}::rot_to_quat<S>(mat<3, 3>(R), &ok), quat); return failed(ok);",
    "quat_to_rot": "bool ok = false; put({r}::quat_to_rot<S>(mat<4, 1>(quat), &ok), R); return failed(ok);",
    "rot_to_euler": "bool ok = false; const auto x = {r}::rot_to_euler<S>(mat<3, 3>(R), &ok); put(x.phi, phi); "
                    "put(x.phi_alt, phi_alt); return failed(ok);",
    "rot_to_rpy": "bool ok = false; const auto x = {r}::rot_to_rpy<S>(mat<3, 3>(R), &ok); put(x.phi, rpy); "
                  "put(x.phi_alt, rpy_alt); return failed(ok);",
    "euler_to_rot": "bool ok = false; put({r}::euler_to_rot<S>(mat<3, 1>(phi), &ok), R); return failed(ok);",
    "rpy_to_rot": "bool ok = false; put({r}::rpy_to_rot<S>(mat<3, 1>(rpy), &ok), R); return failed(ok);",
    "rot_to_axis_angle": "bool ok = false; const auto x = {r}::rot_to_axis_angle<S>(mat<3, 3>(R), &ok); "
                         "put(x.axis, axis); *theta = x.theta; return failed(ok);",
    "axis_angle_to_rot": "bool ok = false; put({r}::axis_angle_to_rot<S>(mat<3, 1>(axis), theta, &ok), R); "
                         "return failed(ok);",
    "fk_quat": "const auto x = {r}::fk_quat<S>(joints(q)); put(x.p, p); put(x.quat, quat);",
    "dls": "bool ok = false; put({r}::dls<S>(joints(q), mat<6, 1>(v), damping, &ok), qdot); return failed(ok);",
    "dls_task": "bool ok = false; const Eigen::Matrix<S, 6, 6> w = W ? mat<6, 6>(W) : Eigen::Matrix<S, 6, 6>::Identity(); "
                "put({r}::dls_task<S>(joints(q), mat<6, 1>(v), rows, W ? &w : nullptr, damping, &ok), qdot); "
                "return failed(ok);",
    "dls_priority": "bool ok = false; put({r}::dls_priority<S>(joints(q), mat<6, 1>(v), rows1, rows2, damping, &ok), "
                    "qdot); return failed(ok);",
    "dls_variable": "bool ok = false; S d = 0; put({r}::dls_variable<S>(joints(q), mat<6, 1>(v), eps, damping_max, &d, &ok), "
                    "qdot); if (damping) *damping = d; return failed(ok);",
    "dls_nullspace": "bool ok = false; put({r}::dls_nullspace<S>(joints(q), mat<6, 1>(v), damping, joints(qdot0), &ok), "
                     "qdot); return failed(ok);",
    "wrist_weight": "S w = 0; put({r}::wrist_weight<S>(joints(q), sigma, eps, w_min, &w), W); return w;",
    "sigma_state_init": "new (state) {r}::SigmaState<S>();",
    "sigma_min_estimate": "return {r}::sigma_min_estimate<S>(joints(q), damping, *static_cast<{r}::SigmaState<S>*>(state));",
    "orientation_error_euler": "bool ok = false; put({r}::orientation_error_euler<S>(mat<3, 3>(Rd), mat<3, 3>(Re), &ok).e, e); "
                               "return failed(ok);",
    "orientation_error_euler_alt": "bool ok = false; put({r}::orientation_error_euler_alt<S>(mat<3, 3>(Rd), mat<3, 3>(Re), "
                                   "&ok).e, e); return failed(ok);",
    "orientation_error_axis_angle": "const auto x = {r}::orientation_error_axis_angle<S>(mat<3, 3>(Rd), mat<3, 3>(Re)); "
                                    "put(x.e, e); put(x.L, L);",
    "orientation_error_quat": "put({r}::orientation_error_quat<S>(mat<3, 3>(Rd), mat<3, 3>(Re)), e);",
    "clik_step": "int status = 0; put({r}::clik_step<S>(joints(q), mat<4, 4>(Td), mat<6, 1>(vd), Kp, Ko, dt, "
                 "{r}::Inverse(inverse), damping, {r}::OrientError(orient_error), rows, &status), q_next); return status;",
    "jacobian_dot_qdot": "put({r}::jacobian_dot_qdot<S>(joints(q), joints(qdot)), a);",
    "ik_numeric": "(void)options; const {r}::Joints<S> start = q0 ? joints(q0) : {r}::Joints<S>::Zero(); "
                  "const auto x = {r}::ik_numeric<S>(mat<4, 4>(T), q0 ? &start : nullptr); put(x.q, q); return x.status;",
    "ik": "const auto x = {r}::ik<S>(mat<4, 4>(T){free}); put(x.q, q); for (int s = 0; s < {r}::IK_MAX; ++s) "
          "flags[s] = x.flags[std::size_t(s)]; return x.count;",
    "ik_nearest": "{r}::Joints<S> out; const int status = {r}::ik_nearest<S>(mat<4, 4>(T), joints(q_ref), out); "
                  "put(out, q); return status;",
}


def cpp_shims(robots: dict) -> str:
    """One C++ source: for each robot (name -> (C header, ndof)), extern "C"
    cpp_<robot>_<name> with the C signature (double) of every function its C header
    declares, each calling the C++ header's function."""
    from helpers import SHIM_HEAD
    return "\n".join(["#include <new>\nusing S = double;", SHIM_HEAD.replace("using S = SCALAR;\n", "")] +
                     [_cpp_robot_shims(header, robot, ndof) for robot, (header, ndof) in robots.items()])


def _cpp_robot_shims(header: str, robot: str, ndof: int) -> str:
    from helpers import SHIM_ROBOT
    lines = [SHIM_ROBOT.format(robot=robot), CPP_HEAD]
    for function in parse(header, robot, ndof):
        if function.name in PYTHON_ONLY_C or function.name == "ik_options_default":
            continue
        params = []
        for p in function.params:
            params.append({"in": f"const double* {p.name}", "out": f"double* {p.name}",
                           "scalar_in": f"double {p.name}", "scalar_out": f"double* {p.name}",
                           "int_in": f"int {p.name}" if p.name in ("inverse", "orient_error") else f"unsigned {p.name}",
                           "int_out": f"int* {p.name}", "null": f"const void* {p.name}",
                           "state": f"void* {p.name}"}[p.role])
        if function.name in CPP_BODIES:
            free = ", q_free" if any(p.name == "q_free" for p in function.params) else ""
            body = CPP_BODIES[function.name].replace("{r}", robot).replace("{free}", free)
        else:       # a function of q alone with array outputs
            outputs = [p.name for p in function.params if p.role in ("out", "scalar_out")]
            call = f"{robot}::{function.name}<S>(joints(q))"
            if function.returns == "real":
                body = f"return double({call});"
            elif len(outputs) == 1:
                body = f"put({call}, {outputs[0]});"
            else:
                body = f"const auto r = {call}; " + " ".join(
                    f"put(r.{o}, {o});" if o != "det" else "*det = double(r.det);" for o in outputs)
        result = {"real": "double", "int": "int", "void": "void"}[function.returns]
        lines.append(f'extern "C" {result} cpp_{robot}_{function.name}({", ".join(params)}) {{ {body} }}')
    return "\n".join(lines) + "\n}\n"


def cpp_header_text(header: str, robot: str) -> str:
    """The C header as the shims' declarations: cpp_<robot>_ names, double."""
    return header.replace(f"{robot}_", f"cpp_{robot}_").replace(f"{robot.upper()}_", f"CPP_{robot.upper()}_")
