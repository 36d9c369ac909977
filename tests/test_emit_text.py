"""The Python and C++ backends rewrite the C printer's text (printers.c_to_python,
c_to_cpp) instead of printing every expression again. For Python, the rewrite
must give exactly what SymPy's Python printer (PyPrinter) prints."""

from __future__ import annotations

import pytest

from conftest import ROOT, TEST_ROBOTS, robot_id
from generator import pipeline, spec
from generator.emit import printers, python

ROBOTS = TEST_ROBOTS + [ROOT / "robots" / "scara.yaml", ROOT / "robots" / "panda.yaml"]


@pytest.mark.parametrize("params", ["const", "struct"])
@pytest.mark.parametrize("path", ROBOTS, ids=robot_id)
def test_python_text_equals_python_printer(path, params, monkeypatch):
    seen = []
    original = python.PythonBackend.text

    def text(self, value):
        out = original(self, value)
        if type(self.printer) is printers.CPrinter:
            seen.append((out, printers.PyPrinter().doprint(printers.numeric(value))))
        return out

    monkeypatch.setattr(python.PythonBackend, "text", text)
    pipeline.run(spec.load(str(path)), pipeline.Options(params=params))
    assert seen
    assert [ours for ours, _ in seen] == [theirs for _, theirs in seen]


def test_cpp_rewrite_touches_only_the_three_tokens():
    text = "PUMA560_R(0.5)*PUMA560_COS(q[0]) + PUMA560_SQRT(t1) - PUMA560_R(-2.0)*q[11]"
    assert printers.c_to_cpp(text, "puma560") == "Scalar(0.5)*cos(q(0)) + sqrt(t1) - Scalar(-2.0)*q(11)"
    assert printers.c_to_python("t2 + PUMA560_R(-0.02)", "puma560") == "t2 - 0.02"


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
