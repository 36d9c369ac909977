"""Reading `<robot>.formulas` back (for `kinegen diff`), without eval.

Every right-hand side goes through `values.parse`, our own grammar, so a
formula file from anywhere (an old checkout, a pull request) is data only.
Joint variables become positional symbols (`@q1` ...), so two files whose
joints are named differently still compare joint by joint.
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass, field

import sympy

from ..spec import values
from ..algebra import poly
from ..errors import SpecError

MAX_LINE = 200_000
MAX_DEPTH = 200
MAX_NESTING = 200          # shorthands defined through shorthands (c123 from c12 ...)
MAX_MULTIPLE = 16          # cos(k q) in a shorthand, |k| at most this
EXPANSION_BUDGET = 50_000  # products to expand one entry or shorthand (Panda: at most 387)
_ENTRY = re.compile(r"^(\w+\.\w+(?:\[\d+\])*) = (.+)$")
_JOINT = re.compile(r"^joint (\w+) (revolute|prismatic)(?:  # \w+)?$")
_PARAM = re.compile(r"^param (\w+) = (\S+  # .+)$")
_TRIG = re.compile(r"^trig (\w+) = (.+)$")
NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def joint_symbol(k: int) -> sympy.Symbol:
    return sympy.Symbol(f"@q{k}", real=True)


def trig_symbols(k: int) -> tuple[sympy.Symbol, sympy.Symbol]:
    return sympy.Symbol(f"@c{k}", real=True), sympy.Symbol(f"@s{k}", real=True)


def joint_trig_symbols(ndof: int) -> dict:
    """{cos(@qk): @ck, sin(@qk): @sk}: a joint's cosine is its c_k however written."""
    table = {}
    for k in range(1, ndof + 1):
        table[sympy.cos(joint_symbol(k))], table[sympy.sin(joint_symbol(k))] = trig_symbols(k)
    return table


@dataclass
class FormulaFile:
    """One robot's formula file: definitions by name, entries by label, lines kept."""
    path: str
    joints: list[tuple[str, str]] = field(default_factory=list)        # (name, type)
    params: dict[str, tuple[str, int]] = field(default_factory=dict)   # exact text, line
    trig: dict[str, tuple[str, int]] = field(default_factory=dict)
    entries: dict[str, tuple[str, int]] = field(default_factory=dict)

    def error(self, message: str, line: int | None, name: str | None = None) -> SpecError:
        return SpecError(message, file=self.path, line=line, field=name)

    # -- definitions ---------------------------------------------------------------
    def joint_index(self, name: str) -> int | None:
        for k, (joint, _) in enumerate(self.joints, start=1):
            if joint == name:
                return k
        return None

    def definition(self, name: str) -> str:
        """What a name in an entry stands for, followed through the shorthands it uses,
        as a digest comparable between two files (memoised: linear in the file)."""
        memo = self.__dict__.setdefault("_definitions", {})
        if name in memo:
            return memo[name]
        k = self.joint_index(name)
        if k is not None:
            text = f"joint {k} {self.joints[k - 1][1]}"
        elif name in self.params:
            text = f"param {self.params[name][0]}"
        elif name in self.trig:
            memo[name] = "cycle"        # trig_exprs has already refused cycles
            body = self.trig[name][0]
            text = "trig " + body + " " + " ".join(
                self.definition(n) for n in sorted(set(NAME.findall(body))))
        else:
            text = f"function {name}"   # cos, sqrt, pi: fixed by the grammar
        memo[name] = hashlib.sha256(text.encode()).hexdigest()
        return memo[name]

    # -- parsing ---------------------------------------------------------------------
    def _parse(self, text: str, line: int, names: dict, label: str) -> sympy.Expr:
        try:
            return values.parse(text, names, max_length=MAX_LINE, max_depth=MAX_DEPTH, powers=True,
                                unknown_hint="not a joint, param or trig line of this file")
        except values.ExprError as exc:
            raise self.error(str(exc), line, label) from None

    def _names(self, with_trig: bool) -> dict:
        names = {name: joint_symbol(k) for k, (name, _) in enumerate(self.joints, start=1)}
        names.update({p: sympy.Symbol(p, real=True) for p in self.params})
        if with_trig:
            names.update({t: sympy.Symbol(t, real=True) for t in self.trig})
        return names

    def param_values(self) -> dict:
        """Each parameter's exact value (after `#`); its number must agree with it, or
        the file was edited by hand and it is unclear which one was meant."""
        if not hasattr(self, "_param_values"):
            self._param_values = {}
            for p, (text, line) in self.params.items():
                number, exact = text.split("  # ", 1)
                value = self._parse(exact, line, {}, f"param {p}")
                try:
                    exact_value = float(value)
                    agrees = abs(float(number) - exact_value) <= 1e-12 * max(1.0, abs(exact_value))
                except ValueError:
                    agrees = False
                if not agrees:
                    raise self.error(f"param {p}: the number {number} is not its exact value "
                                     f"{exact}", line, p)
                self._param_values[sympy.Symbol(p, real=True)] = value
        return self._param_values

    def entry(self, label: str) -> sympy.Expr:
        return self._parsed[label]

    def parse_all(self) -> None:
        """Every line parsed once, so that a bad line anywhere is reported."""
        names = self._names(True)
        self._parsed = {label: self._parse(text, line, names, label)
                        for label, (text, line) in self.entries.items()}
        self.trig_exprs()

    def trig_exprs(self) -> dict:
        """Each shorthand as a polynomial in @c_k, @s_k (and @q_k), parameters exact."""
        if hasattr(self, "_trig_exprs"):
            return self._trig_exprs
        joint_trig = joint_trig_symbols(len(self.joints))
        names, values, done, levels = self._names(False), self.param_values(), {}, {}

        def resolve(name: str, chain: tuple = ()) -> sympy.Expr:
            if name in done:
                return done[name]
            text, line = self.trig[name]
            if name in chain:
                raise self.error(f"trig shorthand '{name}' is defined through itself", line, name)
            if len(chain) >= MAX_NESTING:   # before recursing further: no RecursionError
                raise self.error(f"trig shorthands nest deeper than {MAX_NESTING}", line, name)
            local, level = dict(names), 1
            for other in sorted(set(NAME.findall(text)) & set(self.trig)):
                local[other] = resolve(other, chain + (name,))
                level = max(level, levels[other] + 1)
            if level > MAX_NESTING:     # definition() follows these recursively
                raise self.error(f"trig shorthands nest deeper than {MAX_NESTING}", line, name)
            levels[name] = level
            value = self._parse(text, line, local, f"trig {name}").xreplace(values)
            self._check_multiples(value, line, name)
            value = sympy.expand_trig(value).xreplace(joint_trig)
            try:
                done[name] = poly.to_expr(poly.terms(value, budget=poly.Budget(EXPANSION_BUDGET)))
            except poly.NotPolynomial:
                done[name] = value   # too large, or not a polynomial: compared by sampling
            return done[name]

        for name in self.trig:
            resolve(name)
        self._trig_exprs = {sympy.Symbol(n, real=True): v for n, v in done.items()}
        return self._trig_exprs

    def _check_multiples(self, value: sympy.Expr, line: int, name: str) -> None:
        """cos(2000 q1) would take SymPy's expand_trig minutes: no shorthand needs it."""
        joints = {joint_symbol(k) for k in range(1, len(self.joints) + 1)}
        for call in value.atoms(sympy.sin, sympy.cos, sympy.tan):
            for atom, coeff in call.args[0].as_coefficients_dict().items():
                if atom in joints and not (coeff.is_Integer and abs(coeff) <= MAX_MULTIPLE):
                    raise self.error(f"{call} is not cos/sin of an integer multiple (at most "
                                     f"{MAX_MULTIPLE}) of joint variables", line, name)


def _legacy_joints(result: FormulaFile) -> None:
    """Formula files written before `joint` lines existed (kinegen 0.1.0 of
    2026-12-12): joint k is the argument of its `trig ck = cos(...)` line, or a
    name `qk`; revolute where it has a cosine, prismatic otherwise."""
    found: dict[int, list[str]] = {}
    for name, (text, _) in result.trig.items():
        match = re.fullmatch(r"[cs](\d+) = (?:cos|sin)\((\w+)\)", f"{name} = {text}")
        if match:
            found[int(match[1])] = [match[2], "revolute"]
    lines = [text for text, _ in result.trig.values()] + [t for t, _ in result.entries.values()]
    taken = {joint for joint, _ in found.values()}
    for name in sorted(set(NAME.findall(" ".join(lines)))):
        match = re.fullmatch(r"q(\d+)", name)
        if match and name not in taken and int(match[1]) not in found:
            found[int(match[1])] = [name, "prismatic"]
    if found:
        last = max(found)
        for k in range(1, last + 1):
            result.joints.append(tuple(found.get(k, (f"q{k}", "revolute"))))


def read(text: str, path: str) -> FormulaFile:
    result = FormulaFile(path=path)
    text = text[1:] if text.startswith("\ufeff") else text      # a byte-order mark
    for number, line in enumerate(text.splitlines(), start=1):
        if not line or line.startswith("#"):
            continue
        if len(line) > MAX_LINE:
            raise result.error(f"line is longer than {MAX_LINE} characters", number)
        for pattern, kind in ((_JOINT, "joint"), (_PARAM, "param"), (_TRIG, "trig"),
                              (_ENTRY, "entry")):
            match = pattern.match(line)
            if match:
                break
        else:
            raise result.error("not a formula line (joint, param, trig or "
                               "'function.output[i] = ...')", number)
        name, value = match.groups()
        table = {"joint": None, "param": result.params, "trig": result.trig,
                 "entry": result.entries}[kind]
        if kind == "joint":
            if result.joint_index(name) is not None:
                raise result.error(f"joint '{name}' is listed twice", number, name)
            result.joints.append((name, value))
            continue
        if name in table:
            raise result.error(f"'{name}' is defined twice", number, name)
        table[name] = (value, number)
    if not result.entries:
        raise result.error("no formula entries in the file", None)
    if not result.joints:
        _legacy_joints(result)
    result.parse_all()
    return result
