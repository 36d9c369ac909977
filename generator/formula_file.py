"""Reading `<robot>.formulas` back (for `kinegen diff`), without eval.

Every right-hand side goes through `expr.parse`, our own grammar, so a
formula file from anywhere (an old checkout, a pull request) is data only.
Joint variables become positional symbols (`@q1` ...), so two files whose
joints are named differently still compare joint by joint.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import sympy

from . import expr, poly
from .errors import SpecError

MAX_LINE = 200_000
MAX_DEPTH = 200
_ENTRY = re.compile(r"^(\w+\.\w+(?:\[\d+\])*) = (.+)$")
_JOINT = re.compile(r"^joint (\w+) (revolute|prismatic)(?:  # \w+)?$")
_PARAM = re.compile(r"^param (\w+) = \S+  # (.+)$")
_TRIG = re.compile(r"^trig (\w+) = (.+)$")
NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def joint_symbol(k: int) -> sympy.Symbol:
    return sympy.Symbol(f"@q{k}", real=True)


def trig_symbols(k: int) -> tuple[sympy.Symbol, sympy.Symbol]:
    return sympy.Symbol(f"@c{k}", real=True), sympy.Symbol(f"@s{k}", real=True)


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

    def definition(self, name: str, seen: frozenset = frozenset()):
        """What a name in an entry stands for, comparable between two files."""
        k = self.joint_index(name)
        if k is not None:
            return ("joint", k, self.joints[k - 1][1])
        if name in self.params:
            return ("param", self.params[name][0])
        if name in self.trig and name not in seen:
            text = self.trig[name][0]
            return ("trig", text, tuple(self.definition(n, seen | {name})
                                        for n in sorted(set(NAME.findall(text)))))
        return ("function", name)   # cos, sqrt, pi: fixed by the grammar

    # -- parsing ---------------------------------------------------------------------
    def _parse(self, text: str, line: int, names: dict, label: str) -> sympy.Expr:
        try:
            return expr.parse(text, names, max_length=MAX_LINE, max_depth=MAX_DEPTH, powers=True,
                              unknown_hint="not a joint, param or trig line of this file")
        except expr.ExprError as exc:
            raise self.error(str(exc), line, label) from None

    def _names(self, with_trig: bool) -> dict:
        names = {name: joint_symbol(k) for k, (name, _) in enumerate(self.joints, start=1)}
        names.update({p: sympy.Symbol(p, real=True) for p in self.params})
        if with_trig:
            names.update({t: sympy.Symbol(t, real=True) for t in self.trig})
        return names

    def param_values(self) -> dict:
        if not hasattr(self, "_param_values"):
            self._param_values = {
                sympy.Symbol(p, real=True): self._parse(text, line, {}, f"param {p}")
                for p, (text, line) in self.params.items()}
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
        joint_trig = {}
        for k in range(1, len(self.joints) + 1):
            c, s = trig_symbols(k)
            joint_trig[sympy.cos(joint_symbol(k))] = c
            joint_trig[sympy.sin(joint_symbol(k))] = s
        names, values, done = self._names(False), self.param_values(), {}

        def resolve(name: str, depth: int = 0) -> sympy.Expr:
            if name in done:
                return done[name]
            text, line = self.trig[name]
            if depth > len(self.trig):
                raise self.error(f"trig shorthand '{name}' is defined through itself", line, name)
            local = dict(names)
            for other in set(NAME.findall(text)) & set(self.trig):
                local[other] = resolve(other, depth + 1)
            value = self._parse(text, line, local, f"trig {name}").xreplace(values)
            value = sympy.expand_trig(value).xreplace(joint_trig)
            done[name] = poly.expand(value)
            return done[name]

        for name in self.trig:
            resolve(name)
        self._trig_exprs = {sympy.Symbol(n, real=True): v for n, v in done.items()}
        return self._trig_exprs


def read(text: str, path: str) -> FormulaFile:
    result = FormulaFile(path=path)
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
    result.parse_all()
    return result
