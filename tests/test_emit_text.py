"""Emitted text: each language printed by a printer of its own (none rewrites
another's text), and every emitted file laid out cleanly."""

from __future__ import annotations

import re

import pytest
import sympy

from conftest import ROOT, TEST_ROBOTS, robot_id
from generator import pipeline, spec
from generator.emit import backend, c, cpp, printers, python

ROBOTS = TEST_ROBOTS + [ROOT / "robots" / "scara.yaml", ROOT / "robots" / "panda.yaml"]
q1, q12, t1 = sympy.symbols("q1 q12 t1", real=True)
EXPR = sympy.Float(0.5) * sympy.cos(q1) + sympy.sin(t1) - 2 * q12 / 3 + sympy.atan2(t1, q1) ** 3


@pytest.mark.parametrize("params", ["const", "struct"])
@pytest.mark.parametrize("path", ROBOTS, ids=robot_id)
def test_each_backend_prints_with_its_own_printer(path, params, monkeypatch):
    """Every expression a backend writes is printed by that language's printer."""
    used = {}
    original = backend.Backend.text

    def text(self, value):
        used.setdefault(type(self), set()).add(type(self.printer))
        return original(self, value)

    monkeypatch.setattr(backend.Backend, "text", text)
    pipeline.run(spec.load(str(path)), pipeline.Options(params=params))
    assert used[c.CBackend] == {printers.CPrinter}
    assert used[cpp.CppBackend] == {printers.CppPrinter}
    assert used[python.PythonBackend] <= {printers.PyPrinter, printers.PyBatchPrinter}


def test_the_cpp_printer_writes_cpp_tokens_only():
    text = printers.CppPrinter("puma560").doprint(printers.numeric(EXPR))
    assert "PUMA560" not in text and "q[" not in text
    assert re.search(r"\bcos\(q\(0\)\)", text) and "q(11)" in text
    assert re.search(r"\bsin\(t1\)", text) and re.search(r"\batan2\(t1, q\(0\)\)", text)
    assert all(re.fullmatch(r"Scalar\([-0-9.e]+\)", m) for m in re.findall(r"Scalar\([^()]*\)", text))
    assert not re.search(r"\d\.\d", re.sub(r"Scalar\([^()]*\)", "", text))   # every literal typed


def test_the_c_and_python_printers_write_their_own_tokens():
    c_text = printers.CPrinter("puma560").doprint(printers.numeric(EXPR))
    assert "PUMA560_COS(q[0])" in c_text and "PUMA560_SIN(t1)" in c_text and "q[11]" in c_text
    py_text = printers.PyPrinter().doprint(printers.numeric(EXPR))
    assert "cos(q[0])" in py_text and "sin(t1)" in py_text and "PUMA560" not in py_text
    assert not hasattr(printers, "c_to_cpp") and not hasattr(printers, "c_to_python")


def _layout_faults(path) -> list[str]:
    text = path.read_text()
    most = 2 if path.suffix == ".py" else 1       # PEP 8: two between definitions
    faults = []
    if not text.endswith("\n") or text.endswith("\n\n"):
        faults.append("does not end with exactly one newline")
    if "\n" * (most + 2) in text:
        line = text[:text.index("\n" * (most + 2))].count("\n") + 2
        faults.append(f"more than {most} blank line(s) at line {line}")
    return faults


def test_every_emitted_text_file_is_laid_out_cleanly(generated):
    files = [p for p in sorted(generated.rglob("*.*")) + sorted((ROOT / "generated").rglob("*.*"))
             if p.suffix in (".c", ".h", ".hpp", ".py", ".md", ".formulas", ".json")]
    assert len(files) > 100
    faults = {str(p): f for p in files if (f := _layout_faults(p))}
    assert not faults
