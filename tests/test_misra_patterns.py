"""MISRA-relevant patterns of the emitted C (issue 19, item 8), over every shipped robot:
no comma operator in a macro (rule 12.3; the SINCOS macros were the 116 hits of one
file), no integer division or remainder in the closed-form IK (a library call on a
Cortex-M0+), no chained assignment (13.4), no switch clause without break (16.3), no
`else if` chain without a final `else` (15.7) and no `for` with only some clauses
empty (14.2). The full rule-by-rule figures (cppcheck's MISRA addon) are
bench/misra.py's, the deviations docs/misra.md's."""

from __future__ import annotations

import re

import pytest

from conftest import SHIPPED, robot_id

DEFINE = re.compile(r"^#define\s+\w+\(([^)]*)\)\s+(.*)$", re.M)


def comma_operators(body: str) -> int:
    """Commas of `body` (C expression text) that are the comma operator: at the top level
    or inside parentheses that group rather than call (not after an identifier or ')')."""
    count, stack, previous = 0, [], ""
    for char in body:
        if char == "(":
            stack.append(bool(re.match(r"[\w)\]]", previous)))    # a call's argument list
        elif char == ")":
            stack.pop()
        elif char == "," and not (stack and stack[-1]):
            count += 1
        if not char.isspace():
            previous = char
    return count


def test_the_scanner_tells_the_comma_operator_from_argument_lists():
    assert comma_operators("(*(s) = sin(x), *(c) = cos(x))") == 1
    assert comma_operators("f((x), (s), (c))") == 0
    assert comma_operators("a = b, c") == 1
    assert comma_operators("g(h(a, b), (c, d))") == 1


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_no_comma_operator_in_a_macro(path, generated):
    for suffix in (".c", ".h"):
        text = (generated / path.stem / f"{path.stem}{suffix}").read_text()
        for match in DEFINE.finditer(text):
            assert comma_operators(match.group(2)) == 0, match.group(0)


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_no_integer_division_in_the_closed_form_ik(path, generated):
    text = (generated / path.stem / f"{path.stem}.c").read_text()
    start = text.find("---- Closed-form inverse kinematics")
    if start < 0:
        pytest.skip("no closed form")
    end = text.find("\n/* ----", start + 1)
    ik = re.sub(r"/\*.*?\*/", "", text[start:end if end > 0 else len(text)], flags=re.S)
    assert not re.search(r"[\w)\]]\s*%\s*[\w(]", ik), "a remainder in the IK"
    # indices are the IK's only integer arithmetic: none divides
    assert not re.search(r"\[[^\]]*/[^\]]*\]", ik), "an integer division in an index of the IK"


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_no_chained_assignment_and_no_switch_clause_without_break(path, generated):
    """Rules 13.4 (an assignment's value used: `a = b = 0`) and 16.3 (a switch clause
    that falls out of the switch without break or return)."""
    text = re.sub(r"/\*.*?\*/", "", (generated / path.stem / f"{path.stem}.c").read_text(), flags=re.S)
    assert not re.search(r"^\s*[\w\[\]*]+ = [\w\[\]*]+ = ", text, re.M), "a chained assignment"
    for clause in re.finditer(r"\bdefault:\n((?:\s+[^\n]*\n)*?)\s*\}", text):
        assert re.search(r"\b(break|return)\b[^\n]*;\s*$", clause.group(1).rstrip() + "\n"), clause.group(0)


def else_if_chains_without_else(text: str) -> list[int]:
    """Lines (1-based) of `} else if (...) {` whose chain ends without an `else`: the
    block each opens is closed, and what follows its closing brace is not `else`."""
    found = []
    for match in re.finditer(r"\}\s*else\s+if\b", text):
        start = text.index("{", text.index("(", match.end()))   # the block after the condition
        depth, i = 0, start
        while True:
            depth += {"{": 1, "}": -1}.get(text[i], 0)
            if depth == 0:
                break
            i += 1
        if not re.match(r"\s*else\b", text[i + 1:]):
            found.append(text.count("\n", 0, match.start()) + 1)
    return found


def test_the_else_if_scanner_finds_a_chain_left_open():
    assert else_if_chains_without_else("if (a) {\n x();\n} else if (b) {\n y();\n}\nz();\n") == [3]
    assert else_if_chains_without_else("if (a) {\n} else if (b) {\n if (c) { }\n} else {\n}\n") == []
    assert else_if_chains_without_else("if (a) {\n} else if (b) {\n} else if (c) {\n} else {\n}\n") == []


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_every_else_if_chain_ends_in_else_and_every_for_is_well_formed(path, generated):
    """Rules 15.7 (`if ... else if` ends in `else`) and 14.2 (a for loop's clauses: all
    three, or `for (;;)`); cppcheck reported 96 and 28 over the shipped robots."""
    text = re.sub(r"/\*.*?\*/", "", (generated / path.stem / f"{path.stem}.c").read_text(), flags=re.S)
    assert else_if_chains_without_else(text) == []
    for header in re.finditer(r"\bfor \(([^;]*);([^;]*);([^)]*)\)", text):
        clauses = [c.strip() for c in header.groups()]
        assert all(clauses) or not any(clauses), header.group(0)
