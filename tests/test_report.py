"""The report `<robot>.md`: its LaTeX read back and checked against independent numbers.

A small reader for the LaTeX the report uses (sums, juxtaposed products,
\\frac, \\sqrt, \\left( \\right), powers, \\cos, \\sin) turns every matrix cell
back into a number. Link transforms and the FK are compared with the NumPy DH
product of `dh_reference`, the base-frame Jacobian with finite differences of
it, Renaud's factor with the same Jacobian moved to its point and frame, and
det J with NumPy's determinant. The report is never compared with itself or
with the generator's own numbers.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import ROOT, run_cli
from dh_reference import Robot

ROBOTS = ["anthropomorphic", "stanford", "kr6", "panda", "scara", "ur5"]
COMMANDS = {r"\frac", r"\sqrt", r"\left", r"\right", r"\cos", r"\sin", r"\pi", r"\ell",
            r"\begin", r"\end", r"\mathbf", r"\mathrm", r"\det", r"\quad", r"\alpha",
            r"\vartheta", r"\boldsymbol", r"\dot", r"\omega", r"\pm", r"\arccos",
            r"\arcsin", r"\arctan", r"\lambda", r"\cdot", r"\cdots", r"\varphi", r"\prod",
            r"\sum", r"\sigma"}
_TOKEN = re.compile(r"\s*(\\left\(|\\right\)|\\frac|\\sqrt|\\arc(?:cos|sin|tan)|\\cos|\\sin|\\pi|"
                    r"\\?[A-Za-z]+(?:_\{[0-9A-Za-z,]+\})?|\d+(?:\.\d+)?|[-+{}^])")


_CALLS = {r"\cos": np.cos, r"\sin": np.sin, r"\arccos": np.arccos, r"\arcsin": np.arcsin,
          r"\arctan": np.arctan}


class _Reader:
    """Recursive descent over one cell; names map to numbers in `env`."""

    def __init__(self, text: str, env: dict):
        self.tokens, pos = [], 0
        text = text.strip()
        while pos < len(text):
            match = _TOKEN.match(text, pos)
            assert match, f"unreadable LaTeX at {text[pos:pos + 30]!r} in {text!r}"
            self.tokens.append(match.group(1))
            pos = match.end()
        self.pos, self.env = 0, env

    def peek(self):
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def take(self, expected=None):
        token = self.peek()
        assert token is not None and (expected is None or token == expected), (token, expected)
        self.pos += 1
        return token

    def value(self) -> float:
        result = self.expr()
        assert self.peek() is None, f"trailing {self.tokens[self.pos:]}"
        return result

    def expr(self) -> float:
        sign = -1.0 if self.peek() == "-" and self.take() else 1.0
        total = sign * self.term()
        while self.peek() in ("+", "-"):
            sign = 1.0 if self.take() == "+" else -1.0
            total += sign * self.term()
        return total

    def term(self) -> float:
        product = self.factor()
        while self.peek() not in (None, "+", "-", "}", r"\right)"):
            product *= self.factor()
        return product

    def factor(self) -> float:
        base = self.primary()
        if self.peek() == "^":
            self.take()
            base **= self.group()
        return base

    def group(self) -> float:
        self.take("{")
        inner = self.expr()
        self.take("}")
        return inner

    def primary(self) -> float:
        token = self.take()
        if token == r"\frac":
            return self.group() / self.group()
        if token == r"\sqrt":
            return float(np.sqrt(self.group()))
        if token in _CALLS:
            self.take(r"\left(")
            inner = self.expr()
            self.take(r"\right)")
            return float(_CALLS[token](inner))
        if token == r"\left(":
            inner = self.expr()
            self.take(r"\right)")
            return inner
        if token == r"\pi":
            return float(np.pi)
        if re.fullmatch(r"\d+(?:\.\d+)?", token):
            return float(token)
        name = token.replace(r"\ell", "l").replace("_{", "").replace("}", "")
        assert name in self.env, f"unknown symbol {token!r}"
        return self.env[name]


def _cells(block: str) -> list[list[str]]:
    inner = re.search(r"\\begin\{bmatrix\}(.*)\\end\{bmatrix\}", block, re.S).group(1)
    return [[c.strip() for c in row.split("&")] for row in inner.split(r"\\")]


def _matrix(block: str, env: dict) -> np.ndarray:
    return np.array([[_Reader(c, env).value() for c in row] for row in _cells(block)])


def _blocks(text: str) -> list[str]:
    return re.findall(r"```math\n(.*?)\n```", text, re.S)


def _named(text: str, head: str) -> str:
    found = [b for b in _blocks(text) if b.startswith(head)]
    assert len(found) == 1, (head, len(found))
    return found[0]


def _env(text: str, robot: Robot, q) -> dict:
    env = {f"q{k + 1}": float(v) for k, v in enumerate(q)}
    env.update({k: float(v) for k, v in robot.names.items()})
    shorthands = _named(text, r"\begin{gathered}")
    for line in shorthands[len(r"\begin{gathered}"):-len(r"\end{gathered}")].split(r"\\"):
        for definition in line.split(r", \quad"):
            name, value = definition.split(" = ")
            env[name.strip().replace("_{", "").replace("}", "")] = _Reader(value, env).value()
    return env


@pytest.fixture(scope="module")
def reports(generated):
    return {r: (generated / r / f"{r}.md").read_text() for r in ROBOTS}


def _frames(robot: Robot, q) -> list[np.ndarray]:
    """bT0, bT1, ..., bTn by the DH product."""
    frames = [robot.base]
    for i, qi in enumerate(q):
        frames.append(frames[-1] @ robot.link(i, qi))
    return frames


def _jacobian_fd(robot: Robot, q, h=1e-6) -> np.ndarray:
    """bJe by central differences of the DH product: dp/dq and vee(dR/dq R^T)."""
    t = robot.fk(q)
    columns = []
    for k in range(len(q)):
        dq = np.zeros(len(q))
        dq[k] = h
        plus, minus = robot.fk(q + dq), robot.fk(q - dq)
        dt = (plus - minus) / (2 * h)
        w = dt[:3, :3] @ t[:3, :3].T
        columns.append(np.concatenate([dt[:3, 3], [w[2, 1], w[0, 2], w[1, 0]]]))
    return np.array(columns).T


@pytest.mark.parametrize("name", ROBOTS)
def test_report_formulas_equal_the_dh_product(name, reports):
    text = reports[name]
    robot = Robot(ROOT / "robots" / f"{name}.yaml")
    n = robot.ndof
    rng = np.random.default_rng(3)
    for q in rng.uniform(-np.pi, np.pi, (6, n)):
        for i, j in enumerate(robot.joints):
            if not j["revolute"]:
                low, high = j["limits"] or (-1.0, 1.0)
                q[i] = rng.uniform(low, high)
        env = _env(text, robot, q)
        for i in range(n):
            got = _matrix(_named(text, f"{{}}^{{{i}}}T_{{{i + 1}}} ="), env)
            assert np.allclose(got, robot.link(i, q[i]), atol=1e-12), (name, i)
        fk = robot.fk(q)
        for k, column in enumerate("nsap"):
            got = _matrix(_named(text, rf"{{}}^b\mathbf{{{column}}}_e ="), env)[:, 0]
            assert np.allclose(got, fk[:3, k], atol=1e-12), (name, column)
        jacobian = np.column_stack([_matrix(_named(text, rf"\mathbf{{j}}_{{{k + 1}}} ="), env)[:, 0]
                                    for k in range(n)])
        assert np.allclose(jacobian, _jacobian_fd(robot, q), atol=1e-7), name
        _check_renaud(text, robot, q, env, jacobian)


def _check_renaud(text, robot, q, env, jacobian):
    match = re.search(r"## Renaud's form \$\{\}\^\{(\d+)\}J_\{(\d+),(\w+)\}\$", text)
    i, n, h = int(match.group(1)), int(match.group(2)), match.group(3)
    frames = _frames(robot, q)
    point = robot.fk(q)[:3, 3] if h == "e" else frames[int(h)][:3, 3]
    v = jacobian[:3] + np.cross(jacobian[3:].T, point - robot.fk(q)[:3, 3]).T   # v_h = v_e + w x r
    rotation = frames[i][:3, :3].T
    expected = np.vstack([rotation @ v, rotation @ jacobian[3:]])
    got = _matrix(_named(text, f"{{}}^{{{i}}}J_{{{n},{h}}} ="), env)
    assert np.allclose(got, expected, atol=1e-7)


@pytest.mark.parametrize("name", [r for r in ROBOTS if Robot(ROOT / "robots" / f"{r}.yaml").ndof == 6])
def test_determinant_is_a_constant_times_its_factors(name, reports):
    text = reports[name]
    robot = Robot(ROOT / "robots" / f"{name}.yaml")
    factors = re.findall(r"^\| \$(.*) = 0\$ \| (\w+) \| [\d, ]+ \| (\d+) \|$", text, re.M)
    assert factors and {kind for _, kind, _ in factors} <= {"shoulder", "elbow", "wrist", "mixed"}
    ratios = []
    for q in np.random.default_rng(5).uniform(-np.pi, np.pi, (8, 6)):
        q[2] = 0.7 if not robot.joints[2]["revolute"] else q[2]
        env = _env(text, robot, q)
        det = _Reader(_named(text, r"\det J").split(" = ")[-1], env).value()
        assert abs(det - np.linalg.det(_jacobian_fd(robot, q))) < 1e-7
        ratios.append(det / np.prod([_Reader(f, env).value() ** int(m) for f, _, m in factors]))
    assert np.ptp(ratios) < 1e-9 * max(1.0, abs(ratios[0])), ratios


@pytest.mark.parametrize("name", ROBOTS)
def test_dh_table_states_the_robot_file(name, reports):
    text = reports[name]
    robot = Robot(ROOT / "robots" / f"{name}.yaml")
    rows = re.findall(r"^\| (\d+) \| `(\w+)` \| (\w+) \| \$(.*?)\$ \| \$(.*?)\$ \| "
                      r"\$(.*?)\$ \| \$(.*?)\$ \|", text, re.M)
    assert [int(r[0]) for r in rows] == list(range(1, robot.ndof + 1))
    env = {k: float(v) for k, v in robot.names.items()}
    env.update({f"q{k + 1}": 0.0 for k in range(robot.ndof)})
    for row, joint in zip(rows, robot.joints):
        assert (row[2] == "revolute") == joint["revolute"]
        alpha, a, theta, d = (_Reader(cell, env).value() for cell in row[3:])
        assert np.isclose(alpha, joint["alpha"]) and np.isclose(a, joint["a"])
        assert np.isclose(theta, joint["offset"] if joint["revolute"] else joint["theta"])
        assert np.isclose(d, joint["d"] if joint["revolute"] else joint["offset"])


@pytest.mark.parametrize("name", ROBOTS)
def test_latex_is_well_formed(name, reports):
    """Balanced groups and environments, and only commands GitHub's MathJax knows."""
    text = reports[name]
    fenced = re.findall(r"\$`([^`\n]+)`\$", text)      # GitHub's $`...`$: taken verbatim
    bare = re.findall(r"\$([^$`\n]+)\$", re.sub(r"\$`[^`\n]+`\$", "", text))
    maths = _blocks(text) + fenced + bare
    assert len(maths) > 20
    for math in bare:
        # GitHub applies Markdown's backslash escapes inside $...$ (\, becomes ",",
        # \\ becomes "\"): such math must be a ```math block or $`...`$.
        assert not re.search(r"\\[!-/:-@\[-`{-~]", math), math
    for math in maths:
        assert math.count("{") == math.count("}"), math
        assert math.count(r"\left(") == math.count(r"\right)"), math
        assert math.count(r"\begin{") == math.count(r"\end{"), math
        assert set(re.findall(r"\\[A-Za-z]+", math)) <= COMMANDS, math
    sections = re.findall(r"^## (.*)$", text, re.M)
    for expected in ("Denavit-Hartenberg", "Link transforms", "Direct kinematics",
                     "Geometric Jacobian", "Renaud's form", "Determinant", "Inverse kinematics",
                     "Inverse differential kinematics", "Operation counts"):
        assert any(s.startswith(expected) for s in sections), expected


def test_report_command_writes_the_same_file_alone(tmp_path, generated):
    robot = ROOT / "robots" / "puma560.yaml"
    assert run_cli("report", robot, "--out", tmp_path) == 0
    assert [p.name for p in (tmp_path / "puma560").iterdir()] == ["puma560.md"]
    assert (tmp_path / "puma560" / "puma560.md").read_text() == \
        (generated / "puma560" / "puma560.md").read_text()
    assert run_cli("report", ROOT / "tests" / "corpus" / "power-operator.yaml",
                   "--out", tmp_path) == 2
    assert [p.name for p in tmp_path.iterdir()] == ["puma560"]


def test_ik_section_says_when_there_is_no_closed_form(reports, tmp_path):
    """Every shipped robot has a closed form now: a robot file without one (the xArm 6's
    wrist axes do not meet) gets the reason, the others their class's method."""
    from generator import pipeline
    from generator.spec import load

    xarm6 = load(str(ROOT / "robots" / "catalog" / "ufactory_xarm6.yaml"))
    text = pipeline.run(xarm6, pipeline.Options()).files["ufactory_xarm6.md"]
    assert "No closed form: no spherical wrist: axes 4, 5, 6 do not meet" in text
    assert "Decoupled, spherical wrist" in reports["anthropomorphic"]
    assert "A 7R arm with joint 7 given" in reports["panda"]


def test_latex_printer_reads_back_on_random_expressions():
    """Negated sums, fractions, roots and powers: the printed text means the expression."""
    import random

    import sympy
    from generator.emit.latex import LatexPrinter

    symbols = sympy.symbols("c1 s1 c23 s23 l3 d4", real=True)
    names = {s: f"{s.name[0]}_{{{s.name[1:]}}}" for s in symbols}
    names[symbols[4]] = r"\ell_{3}"
    atoms = list(symbols) + [sympy.Rational(1, 2), sympy.Rational(-3, 7), sympy.Integer(2),
                             sympy.sqrt(3), sympy.pi]
    rng = random.Random(11)

    def build(depth):
        if depth == 0 or rng.random() < 0.25:
            return rng.choice(atoms)
        kind = rng.choice(["add", "sub", "mul", "neg", "pow", "div", "sqrt"])
        a, b = build(depth - 1), build(depth - 1)
        return {"add": lambda: a + b, "sub": lambda: a - b, "mul": lambda: a * b,
                "neg": lambda: -(a + b), "pow": lambda: (a + b) ** 2,
                "div": lambda: a / (2 + b ** 2), "sqrt": lambda: sympy.sqrt(1 + a ** 2)}[kind]()

    printer = LatexPrinter(names)
    values = {s: rng.uniform(-1, 1) for s in symbols}
    env = {s.name: v for s, v in values.items()}
    for _ in range(400):
        expr = build(4)
        expected = float(expr.xreplace(values))
        got = _Reader(printer(expr), env).value()
        assert abs(got - expected) <= 1e-9 * (1 + abs(expected)), (expr, printer(expr))


def test_greek_names_and_user_prose(tmp_path):
    """A parameter named beta2 prints as the letter; the description is text, not Markdown."""
    text = (ROOT / "robots" / "planar3r.yaml").read_text()
    text = text.replace("l2", "beta2").replace(
        "description: Planar 3R arm", "description: 'Arm *v2* costs $5 <b>_x_</b>'")
    robot = tmp_path / "planar3r.yaml"
    robot.write_text(text)
    assert run_cli("report", robot, "--out", tmp_path) == 0
    report = (tmp_path / "planar3r" / "planar3r.md").read_text()
    assert r"\beta_{2}" in report and " beta_{2}" not in report
    assert r"Arm \*v2\* costs \$5 \<b\>\_x\_\</b\>." in report
