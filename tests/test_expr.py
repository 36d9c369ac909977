"""The allow-listed expression parser."""

from __future__ import annotations

import pytest
import sympy

from generator.spec import values

L = sympy.Symbol("l3", real=True)
NAMES = {"l3": L}


@pytest.mark.parametrize("text,value", [
    ("pi/2", sympy.pi / 2),
    ("-pi/2", -sympy.pi / 2),
    ("- -1", sympy.Integer(1)),
    ("l3 + 0.05", L + sympy.Rational(1, 20)),
    ("2*(l3 - 1)/4", (L - 1) / 2),
    ("1 - 2 - 3", sympy.Integer(-4)),
    ("8/2/2", sympy.Integer(2)),
    ("0.1", sympy.Rational(1, 10)),
    ("1.5e-3", sympy.Rational(3, 2000)),
    ("sqrt(2)/2", sympy.sqrt(2) / 2),
    ("atan2(1, 1)", sympy.pi / 4),
    ("cos(pi)", sympy.Integer(-1)),
])
def test_values(text, value):
    assert sympy.simplify(values.parse(text, NAMES) - value) == 0


def test_decimals_are_exact():
    # 90.0 degrees must become exactly pi/2, not a float near it.
    assert values.parse("90.0", {}) * sympy.pi / 180 == sympy.pi / 2


@pytest.mark.parametrize("text,fragment", [
    ("__import__('os').system('x')", "unexpected character"),
    ("l3.real", "unexpected character"),
    ("lambda: 1", "unexpected character"),
    ("'abc'", "unexpected character"),
    ("2**3", "'**' is not allowed"),
    ("exec(1)", "unknown name 'exec'"),
    ("l3 +", "expected a value"),
    ("(l3", "expected ')'"),
    ("l3 l3", "unexpected 'l3'"),
    ("sqrt(1, 2)", "takes 1 argument"),
    ("1e999", "out of range"),
    ("017", "leading zero"),
    ("1:30", "unexpected character ':'"),
    ("", "empty expression"),
    ("-" * 100 + "1", "nested too deeply"),
    ("(" * 30 + "1" + ")" * 30, "nested too deeply"),
    ("1+" * 150 + "1", "longer than"),
])
def test_rejections(text, fragment):
    with pytest.raises(values.ExprError) as info:
        values.parse(text, NAMES)
    assert fragment in str(info.value)
