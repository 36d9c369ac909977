"""Identifiers the emitted code cannot use for a robot's own names."""

from __future__ import annotations

import keyword
import re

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

# Names the generator itself emits: joint variables, trig shorthands,
# common-subexpression temporaries, arguments and the expression grammar.
GENERATED = re.compile(r"(q\d*|[cs][0-9_]+|[tk]\d+|T|J|p|params)\Z")
GRAMMAR = {"pi", "sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "atan2"}
# Locals and types of the emitted bodies, beside which parameters are declared:
# the C++ template's scalar and result structs, the NumPy batch blocks' arrays.
BODY_LOCALS = {"Scalar", "Joints", "Params", "Eigen", "Rotation", "result", "gram_det",
               "out", "N", "C", "S", "Q", "QT", "G", "f", "det"}


def clash(name: str) -> str | None:
    """Why `name` cannot be used as an identifier, or None if it can."""
    if not name.isascii() or not IDENTIFIER.match(name):
        return "must be an ASCII identifier ([A-Za-z_][A-Za-z0-9_]*)"
    if name.startswith("__") or (name.startswith("_") and name[1:2].isupper()):
        return "names starting with '__' or '_' and a capital are reserved in C"
    if name in C_KEYWORDS:
        return "is a C keyword"
    if name in CXX_KEYWORDS:
        return "is a C++ keyword"
    if name in PYTHON_RESERVED:
        return "is a Python keyword or built-in"
    if name in MATH_H:
        return "clashes with a name from <math.h>"
    if name in GRAMMAR:
        return "is a function or constant of the expression grammar"
    if GENERATED.match(name) or name in BODY_LOCALS:
        return "is reserved for names the generator emits (q1, c1, s23, t0, Scalar, result, ...)"
    return None
