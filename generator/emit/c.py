"""The C99 backend: a header and a source file per robot."""

from __future__ import annotations

import re

import sympy

from . import ik_code, numeric_ik
from .backend import Backend
from .env import render
from ..routines.routine import Filled, NumericDet, Returned, ReturnedDet, ReturnedSqrtDet
from .printers import CPrinter, float_text

LU_RESULTS = (NumericDet, ReturnedDet, ReturnedSqrtDet)     # need <robot>_lu_det


class CBackend(Backend):
    output = "{array}[{index}] = {value};"
    struct_read = "params->{name}"
    comment = " /* {} */"

    def __init__(self, context):
        super().__init__(context)
        self.prefix = context.robot
        self.upper = context.robot.upper()
        self.real = f"{context.robot}_real"
        self.declaration = "const " + self.real + " {name} = {value};"

    def make_printer(self):
        return CPrinter(self.context.robot)

    def trig_lines(self, trig) -> list[str]:
        """A joint's cosine and sine from one <ROBOT>_SINCOS: libm's pair, or with
        <ROBOT>_FAST_SINCOS the emitted polynomial routine."""
        lines, k = [], 0
        while k < len(trig):
            a = trig[k]
            b = trig[k + 1] if k + 1 < len(trig) else None
            if isinstance(a.value, sympy.cos) and b is not None and \
                    isinstance(b.value, sympy.sin) and a.value.args == b.value.args:
                lines.append(f"{self.real} {a.symbol.name}, {b.symbol.name};")
                lines.append(f"{self.upper}_SINCOS({self.text(a.value.args[0])}, "
                             f"&{b.symbol.name}, &{a.symbol.name});")
                k += 2
                continue
            if isinstance(a.value, (sympy.sin, sympy.cos)):
                # A lone sine or cosine of a joint: by the fast polynomial too under
                # <ROBOT>_FAST_SINCOS, so the FK/Jacobian/det path needs no libm.
                kind = "SIN" if isinstance(a.value, sympy.sin) else "COS"
                self.lone.add(kind)
                lines.append(self.declaration.format(
                    name=a.symbol.name,
                    value=f"{self.upper}_JOINT_{kind}({self.text(a.value.args[0])})"))
            else:           # c23 = c2 c3 - s2 s3: products of the table's entries
                lines += super().trig_lines([a])
            k += 1
        return lines

    def layout(self, argument) -> str:
        name, shape = argument.name, argument.shape
        if not shape:
            return f"one value, *{name}"
        if len(shape) == 1:
            return f"{name}[i], i = 0..{shape[0] - 1}"
        if len(shape) == 2:
            return f"{shape[0]}x{shape[1]} row-major, {name}[{shape[1]}*r + c]"
        block = shape[1] * shape[2]
        return (f"{shape[0]} row-major {shape[1]}x{shape[2]} blocks, "
                f"{name}[{block}*k + {shape[2]}*r + c] for block k = 0..{shape[0] - 1}")

    def outputs(self, opt) -> list[str]:
        """Each result's statements, by the result's type."""
        values = dict(self.groups(opt))
        lines = []
        for result in opt.routine.results:
            lines += self.RESULTS[type(result)](self, opt, result, values.get(result.argument))
        return lines

    def _fill(self, name: str, shape, values) -> list[str]:
        if shape:
            return [f"{name}[{i}] = {v};" for i, v in enumerate(values)]
        return [f"*{name} = {values[0]};"]

    def _filled(self, opt, result, values) -> list[str]:
        return self._fill(result.argument.name, result.argument.shape, values)

    def _numeric_det(self, opt, result, values) -> list[str]:
        """The determinant of output `of`, by LU on a copy of it."""
        of = next(a for a in opt.routine.outputs if a.name == result.of)
        return [f"{{   /* det {of.name} by LU, on a copy of {of.name} */",
                f"    {self.real} copy[{of.size}];",
                "    int index;",
                f"    for (index = 0; index < {of.size}; ++index) {{",
                f"        copy[index] = {of.name}[index];",
                "    }",
                f"    *{result.argument.name} = {self.prefix}_lu_det(copy, {of.shape[0]});",
                "}"]

    def _returned(self, opt, result, values) -> list[str]:
        return [f"return {values[0]};"]

    def _local(self, result, values) -> list[str]:
        g = result.argument
        return [f"{self.real} {g.name}[{g.size}];"] + self._fill(g.name, g.shape, values)

    def _returned_sqrt_det(self, opt, result, values) -> list[str]:
        g = result.argument
        return self._local(result, values) + [
            f"const {self.real} det = {self.prefix}_lu_det({g.name}, {g.shape[0]});",
            f"return det < 0 ? 0 : {self.upper}_SQRT(det);     /* rounding near 0; NaN stays NaN */"]

    def _returned_det(self, opt, result, values) -> list[str]:
        g = result.argument
        return self._local(result, values) + [f"return {self.prefix}_lu_det({g.name}, {g.shape[0]});"]

    RESULTS = {Filled: _filled, NumericDet: _numeric_det, Returned: _returned,
               ReturnedSqrtDet: _returned_sqrt_det, ReturnedDet: _returned_det}

    def signature(self, opt) -> str:
        args = [f"const {self.real} {a.name}[{a.size}]" for a in opt.routine.inputs]
        if self.context.params_mode == "struct":
            args.append(f"const {self.prefix}_params *params")
        if opt.routine.returned is None:
            for out in opt.routine.outputs:
                args.append(f"{self.real} {out.name}[{out.size}]" if out.shape
                            else f"{self.real} *{out.name}")
            return f"void {self.prefix}_{opt.routine.name}({', '.join(args)})"
        return f"{self.real} {self.prefix}_{opt.routine.name}({', '.join(args)})"

    def function(self, opt) -> dict:
        out = super().function(opt)
        if opt.delegate:
            out["body"] = [f"{self.prefix}_{opt.delegate}"
                           f"({', '.join(self.call_arguments(opt, True))});"]
        else:
            unread = self.unread(opt)
            if "params" in unread:
                out["body"].insert(0, "(void)params;")
            if "q" in unread:
                out["body"].insert(0, "(void)q;  /* constant for this robot */")
        return dict(out, signature=self.signature(opt))

    def files(self, optimized) -> dict[str, str]:
        self.lone = set()
        functions = [self.function(opt) for opt in optimized]
        ik = None
        if self.context.ik_mode:
            ik = ik_code.context(self.context.derived,
                                 text=lambda e: self.printer.doprint(e),
                                 literal=self.printer.literal, **self.ik_options())
        context = dict(ctx=self.context, upper=self.upper, prefix=self.prefix, real=self.real, ik=ik,
                       orient=self.orientation(), dls_size=min(self.context.ndof, 6),
                       numeric=numeric_ik.context(self.context.derived, self.printer.literal),
                       needs_lu_det=any(isinstance(r, LU_RESULTS) for o in optimized
                                        for r in o.routine.results),
                       uses_sincos=any(o.trig for o in optimized), lone_trig=sorted(self.lone),
                       functions=functions,
                       parameter_literals=[self.printer.literal.format(float_text(p.number))
                                           for p in self.context.parameters])
        robot = self.context.robot
        # The float build's names (<robot>_fk_f32) are the header's own prototypes.
        context["float_names"] = _exported(render("c/robot.h.j2", **context, float_names=()), self.prefix)
        return {f"{robot}.h": render("c/robot.h.j2", **context),
                f"{robot}.c": _unused_math_dropped(render("c/robot.c.j2", **context), self.upper),
                "CMakeLists.txt": render("c/CMakeLists.txt.j2", **context)}


def _exported(header: str, prefix: str) -> list[str]:
    """Every function the header declares, in its order."""
    return re.findall(rf"^[a-z0-9_ ]+?\b({prefix}_\w+)\(", header, re.M)


# The libm table at the top of the .c names every function the templates may call;
# a robot's code calls some. The others are dropped, as a macro defined and never
# used fails -Wunused-macros.
_MATH_DEFINE = re.compile(r"#ifndef (?P<name>[A-Z0-9_]+_(?:TAN|ATAN|ASIN|ACOS|POW|COPYSIGN|FLOOR|CEIL"
                          r"|ATAN2|SQRT|FABS|COS|SIN))\n#define (?P=name) [a-z0-9]+\n#endif\n")


def _unused_math_dropped(text: str, upper: str) -> str:
    def keep(match: re.Match) -> str:
        name = match.group("name")
        if not name.startswith(upper + "_"):
            return match.group(0)
        return match.group(0) if re.search(rf"\b{name}\(", text) else ""
    return _MATH_DEFINE.sub(keep, text)
