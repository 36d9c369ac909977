"""The canonical formula file: every line, evaluated, equals what the emitted
Python computes (SymPy parses the generated text here, in the tests only)."""

from __future__ import annotations

import re
from unittest import mock

import numpy as np
import pytest
import sympy
from hypothesis import given, note
from sympy.parsing.sympy_parser import parse_expr

from conftest import ROOT, robot_id
from generator.formulas import writer
from robotgen import generate
from strategies import budget, robot_files

ROBOTS = [ROOT / "robots" / f"{r}.yaml" for r in ("anthropomorphic", "panda", "stanford", "scara")]
LINE = re.compile(r"^(\w+)\.(\w+)((?:\[\d+\])*) = (.*)$")


@pytest.mark.parametrize("path", ROBOTS, ids=robot_id)
def test_every_formula_equals_the_emitted_function(path, generated, python_module):
    robot = path.stem
    lines = (generated / robot / f"{robot}.formulas").read_text().splitlines()
    assert lines == (ROOT / "generated" / robot / f"{robot}.formulas").read_text().splitlines()
    module = python_module(robot)
    params = {m.group(1): float(m.group(2)) for m in
              (re.match(r"^param (\w+) = (\S+)", l) for l in lines) if m}
    trig = [(m.group(1), parse_expr(m.group(2))) for m in
            (re.match(r"^trig (\w+) = (.*)$", l) for l in lines) if m]
    entries = [LINE.match(l).groups() for l in lines if LINE.match(l)]
    assert len(entries) > 100
    parsed = [(fn, out, [int(i) for i in re.findall(r"\d+", idx)], parse_expr(rhs))
              for fn, out, idx, rhs in entries]
    rng = np.random.default_rng(14)
    for q in rng.uniform(-np.pi, np.pi, (20, module.NDOF)):
        values = {sympy.Symbol(k): sympy.Float(v) for k, v in params.items()}
        values.update({sympy.Symbol(f"q{i + 1}"): sympy.Float(float(v)) for i, v in enumerate(q)})
        for name, expr in trig:
            values[sympy.Symbol(name)] = sympy.Float(float(expr.xreplace(values).evalf()))
        results, gram = {}, {}
        for fn, out, index, expr in parsed:
            if fn == "manipulability":     # the entries are J J^T (or J^T J); it returns sqrt(det)
                gram[tuple(index)] = float(expr.xreplace(values).evalf())
                continue
            if fn not in results:
                value = getattr(module, fn)(q)
                results[fn] = value
            value = results[fn]
            if isinstance(value, tuple):       # several outputs, in declaration order
                names = [o for f, o, _, _ in parsed if f == fn]
                value = value[list(dict.fromkeys(names)).index(out)]
            expected = np.asarray(value)[tuple(index)] if index else float(value)
            got = float(expr.xreplace(values).evalf())
            assert abs(got - expected) <= 1e-9 * (1 + abs(expected)), (fn, out, index)
        if gram:
            size = int(round(len(gram) ** 0.5))
            matrix = np.array([[gram[(r, c)] for c in range(size)] for r in range(size)])
            assert abs(np.sqrt(max(np.linalg.det(matrix), 0.0)) - module.manipulability(q)) < 1e-9


@budget(12)
@given(drawn=robot_files(max_joints=8))
def test_shared_printer_writes_what_sympy_sstr_writes(drawn, tmp_path_factory):
    """The formula file prints each distinct subexpression once (for speed); its
    text must be byte for byte SymPy's own `sstr` of every entry."""
    text, _ = drawn
    note(text)
    seen = []
    original = writer.lines
    with mock.patch.object(writer, "lines", lambda ctx, opt: seen.append((ctx, opt)) or original(ctx, opt)):
        built = generate(tmp_path_factory.mktemp("shared"), text)
    (context, optimized), = seen
    with mock.patch.object(writer.SharedStrPrinter, "doprint", lambda self, expr: sympy.sstr(expr)):
        assert writer.text(context, optimized) == built.files[f"{built.name}.formulas"]
