"""Identifiers the emitted code cannot use for a robot's own names."""

from __future__ import annotations

import keyword
import re
import sys

IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
ROBOT_NAME = re.compile(r"[a-z][a-z0-9_]*\Z")

C_KEYWORDS = set("""
auto break case char const continue default do double else enum extern float
for goto if inline int long register restrict return short signed sizeof static
struct switch typedef union unsigned void volatile while _Alignas _Alignof
_Atomic _Bool _Complex _Generic _Imaginary _Noreturn _Static_assert
_Thread_local bool true false NULL main
""".split())

CXX_KEYWORDS = set("""
alignas alignof and and_eq asm bitand bitor catch char8_t char16_t char32_t
class compl concept consteval constexpr constinit const_cast co_await
co_return co_yield decltype delete dynamic_cast explicit export friend mutable
namespace new noexcept not not_eq nullptr operator or or_eq private protected
public reinterpret_cast requires static_assert static_cast template this
thread_local throw try typeid typename using virtual wchar_t xor xor_eq std
""".split())

PYTHON_RESERVED = set(keyword.kwlist) | set(keyword.softkwlist) | {
    "math", "np", "numpy", "self", "cls", "print", "len", "range", "abs", "float",
    "int", "list", "tuple", "dict", "object", "type", "min", "max", "sum", "map",
}

_MATH_BASE = """
acos asin atan atan2 cos sin tan acosh asinh atanh cosh sinh tanh exp exp2
expm1 log log10 log1p log2 logb ilogb pow sqrt cbrt hypot ceil floor fabs fmod
frexp ldexp modf scalbn scalbln erf erfc gamma lgamma tgamma j0 j1 jn y0 y1 yn
round lround llround trunc rint lrint llrint nearbyint remainder remquo fma
fmin fmax fdim nan nextafter nexttoward copysign signbit isnan isinf isfinite
isnormal fpclassify isgreater isless sincos exp10 significand drem
""".split()
MATH_H = set(_MATH_BASE) | {n + "f" for n in _MATH_BASE} | {n + "l" for n in _MATH_BASE} | {
    "M_PI", "HUGE_VAL", "HUGE_VALF", "INFINITY", "NAN", "errno", "abs", "div",
    "exit", "index", "time", "signal",
}

# Macros of <math.h> and the headers the C++ header includes (libstdc++, Eigen)
# that are not all capitals (those are refused by rule, see clash), nor start
# with an underscore; tests/test_names.py holds this against gcc's and g++'s own
# list of macros. linux and unix are predefined in GNU C modes.
MACROS = set("""
errno math_errhandling fpclassify signbit isfinite isinf isnan isnormal isgreater
isgreaterequal isless islessequal islessgreater isunordered iscanonical iseqsig
issignaling issubnormal iszero linux unix assert assert_perror offsetof alloca stdin
stdout stderr strdupa strndupa sched_priority L_ctermid L_cuserid L_tmpnam P_tmpdir
be16toh be32toh be64toh htobe16 htobe32 htobe64 htole16 htole32 htole64 le16toh
le32toh le64toh pthread_cleanup_pop pthread_cleanup_pop_restore_np
pthread_cleanup_push pthread_cleanup_push_defer_np eigen_assert eigen_internal_assert
eigen_plain_assert ei_declare_aligned_stack_constructed_variable
ei_declare_local_nested_eval vec2d_duplane vec2d_swizzle1 vec2d_swizzle2 vec4f_duplane
vec4f_swizzle1 vec4f_swizzle2 vec4i_swizzle1 vec4i_swizzle2
""".split())
# <math.h>'s constants with a lower-case suffix (M_PIf, M_El, HUGE_VAL_F32, ...).
MACRO_FAMILIES = re.compile(r"(M_|FP_|HUGE_VAL|SNAN|MATH_ERR|EIGEN_)[A-Za-z0-9_]*\Z")
# All capitals with at least three letters (NAN, EOF, FP_NAN, PATH_MAX): C macro style.
ALL_CAPITALS = re.compile(r"(?=(?:[0-9_]*[A-Z]){3})[A-Z0-9_]+\Z")
# Modules the emitted Python imports, and kinegen's own: a robot module of that
# name would shadow them. Standard-library names come from the running Python.
PYTHON_MODULES = {"numpy", "casadi", "sympy", "jinja2", "yaml", "generator", "kinegen",
                  "matplotlib", "typing", "math"}

# Names the generator itself emits: joint variables, trig shorthands,
# common-subexpression temporaries, arguments and the expression grammar.
GENERATED = re.compile(r"(q\d*|[cs][0-9_]+|[tk]\d+|T|J|p|params)\Z")
GRAMMAR = {"pi", "sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "atan2"}
# Locals and types of the emitted bodies, beside which parameters are declared:
# the C++ template's scalar and result structs, the NumPy batch blocks' arrays.
BODY_LOCALS = {"Scalar", "Joints", "Params", "Eigen", "Rotation", "result", "gram_det",
               "out", "N", "C", "S", "Q", "QT", "G", "f", "det", "copy", "index"}


def clash(name: str, robot: str | None = None) -> str | None:
    """Why `name` cannot be used as an identifier of robot `robot`, or None if it can."""
    if not name.isascii() or not IDENTIFIER.match(name):
        return "must be an ASCII identifier ([A-Za-z_][A-Za-z0-9_]*)"
    if name.startswith("_"):
        return ("names starting with '_' are reserved (C reserves them at file scope; "
                "Python's NamedTuple of parameters refuses them)")
    if robot is not None and (name.lower() == robot or name.lower().startswith(robot + "_")):
        return (f"is in the namespace of the emitted API of robot '{robot}' "
                f"({robot}_real, {robot.upper()}_NDOF, {robot}_fk, ...)")
    if name in C_KEYWORDS:
        return "is a C keyword"
    if name in CXX_KEYWORDS:
        return "is a C++ keyword"
    if name in PYTHON_RESERVED:
        return "is a Python keyword or built-in"
    if name in MATH_H:
        return "clashes with a name from <math.h>"
    if name in MACROS or MACRO_FAMILIES.match(name):
        return "is a macro of <math.h>, the C library or the C++ headers the code includes"
    if ALL_CAPITALS.match(name):
        return ("is written like a C macro (all capitals): the C and C++ headers define "
                "many such names (NAN, EOF, FP_NAN, PATH_MAX); use lower case")
    if name in GRAMMAR:
        return "is a function or constant of the expression grammar"
    if GENERATED.match(name) or name in BODY_LOCALS:
        return "is reserved for names the generator emits (q1, c1, s23, t0, Scalar, result, ...)"
    return None


def module_clash(name: str) -> str | None:
    """Why a robot cannot be named `name` (its Python module would be `name`.py)."""
    if name in sys.stdlib_module_names or name in PYTHON_MODULES:
        return (f"is the name of a Python module ({name}): the emitted {name}.py would "
                f"shadow it and could not be imported beside it")
    return None
