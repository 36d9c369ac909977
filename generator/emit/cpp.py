"""The C++17/Eigen backend: one header-only file per robot, templated on the scalar."""

from __future__ import annotations

import re

from . import ik_code, numeric_ik
from ..routines.routine import Filled, NumericDet, Returned, ReturnedDet, ReturnedSqrtDet
from .backend import Backend
from .env import render
from .printers import CppPrinter, float_text


def matrix_type(shape: tuple[int, ...]) -> str:
    """The fixed-size Eigen (or std::array of Eigen) type holding an output of `shape`."""
    if not shape:
        return "Scalar"
    if len(shape) == 1:
        return f"Eigen::Matrix<Scalar, {shape[0]}, 1>"
    if len(shape) == 2:
        return f"Eigen::Matrix<Scalar, {shape[0]}, {shape[1]}>"
    return f"std::array<Eigen::Matrix<Scalar, {shape[1]}, {shape[2]}>, {shape[0]}>"


def struct_name(routine_name: str) -> str:
    return "".join(part.capitalize() for part in routine_name.split("_")) + "Result"


class CppBackend(Backend):
    declaration = "const Scalar {name} = {value};"
    struct_read = "params.{name}"
    comment = "  // {}"

    def make_printer(self):
        return CppPrinter(self.context.robot)

    def layout(self, argument) -> str:
        shape = argument.shape
        if not shape:
            return "Scalar"
        if len(shape) == 1:
            return f"{shape[0]}-vector, {argument.name}(i)"
        if len(shape) == 2:
            return f"{shape[0]}x{shape[1]} matrix, {argument.name}(r, c)"
        return f"{shape[0]} {shape[1]}x{shape[2]} matrices, {argument.name}[k](r, c)"

    def assign(self, name: str, shape: tuple[int, ...], values: list[str]) -> list[str]:
        """Statements filling the local `name` of `shape` from row-major values."""
        if not shape:
            return [f"{name} = {values[0]};"]
        if len(shape) == 1:
            return [f"{name} << {', '.join(values)};"]
        if len(shape) == 2:
            return self._rows(name, shape[1], values)
        block = shape[1] * shape[2]
        return [line for k in range(shape[0])
                for line in self._rows(f"{name}[{k}]", shape[2], values[k * block:(k + 1) * block])]

    @staticmethod
    def _rows(name: str, columns: int, values: list[str]) -> list[str]:
        """A comma initializer laid out one matrix row per line."""
        rows = [", ".join(values[i:i + columns]) for i in range(0, len(values), columns)]
        lead = f"{name} << "
        lines = [lead + rows[0]] + [" " * len(lead) + row for row in rows[1:]]
        return [line + ("," if k < len(lines) - 1 else ";") for k, line in enumerate(lines)]

    def function(self, opt) -> dict:
        out = super().function(opt)
        routine = opt.routine
        params = ", const Params<Scalar>& params" if self.context.params_mode == "struct" else ""
        args = ", ".join(f"const Joints<Scalar>& {a.name}" for a in routine.inputs) + params
        multi = len(routine.results) > 1
        if routine.returned is not None:
            result = "Scalar"
        elif multi:
            result = f"{struct_name(routine.name)}<Scalar>"
        else:
            result = matrix_type(routine.results[0].argument.shape)
        if opt.delegate:
            call_args = ", ".join(self.call_arguments(opt, False))
            lines = [f"return {opt.delegate}<Scalar>({call_args});"]
        else:
            values = dict(self.groups(opt))
            target = "result." if multi else ""
            lines = [f"{result} result;"] if multi else []
            for r in routine.results:
                lines += self.RESULTS[type(r)](self, r, values.get(r.argument), target)
            if multi:
                lines.append("return result;")
        unread = self.unread(opt)
        if "q" in unread:
            lines.insert(0, "(void)q;  // constant for this robot")
        if "params" in unread:
            lines.insert(0, "(void)params;")
        members = [(r.argument.name, matrix_type(r.argument.shape), r.argument.doc)
                   for r in routine.results] if multi else []
        # cos, sin, sqrt always; the others (an atan in an offset) where the body calls them.
        text = "\n".join(out["body"] + lines)
        usings = ["cos", "sin", "sqrt"] + [f for f in ("tan", "asin", "acos", "atan", "atan2", "pow")
                                           if re.search(rf"\b{f}\(", text)]
        return dict(out, result=result, args=args, outputs=lines, usings=usings,
                    struct=struct_name(routine.name) if multi else None, members=members,
                    returned_doc=self.returned_doc(routine.returned))

    @staticmethod
    def returned_doc(r) -> str | None:
        if r is None:
            return None
        return f"{r.argument.name}: {r.argument.doc}" if isinstance(r, Returned) else r.doc

    # Statements for each kind of result; `target` is "result." inside a struct.
    def _filled(self, r, values, target) -> list[str]:
        a = r.argument
        if target:
            return self.assign(f"{target}{a.name}", a.shape, values)
        return [f"{matrix_type(a.shape)} {a.name};"] + self.assign(a.name, a.shape, values) + [
            f"return {a.name};"]

    def _numeric_det(self, r, values, target) -> list[str]:
        return [f"{target}{r.argument.name} = {target}{r.of}.determinant();    // LU, as jacobian_det"]

    def _returned(self, r, values, target) -> list[str]:
        return [f"return {values[0]};"]

    def _local(self, r, values) -> list[str]:
        g = r.argument
        return [f"{matrix_type(g.shape)} {g.name};"] + self.assign(g.name, g.shape, values)

    def _returned_sqrt_det(self, r, values, target) -> list[str]:
        return self._local(r, values) + [f"const Scalar gram_det = {r.argument.name}.determinant();",
                                         "return gram_det < Scalar(0) ? Scalar(0) : sqrt(gram_det);   // NaN stays NaN"]

    def _returned_det(self, r, values, target) -> list[str]:
        return self._local(r, values) + [
            f"return {r.argument.name}.determinant();    // LU: past kinegen's symbolic budget"]

    RESULTS = {Filled: _filled, NumericDet: _numeric_det, Returned: _returned,
               ReturnedSqrtDet: _returned_sqrt_det, ReturnedDet: _returned_det}

    def files(self, optimized) -> dict[str, str]:
        ik = None
        if self.context.ik_mode:
            ik = ik_code.context(self.context.derived,
                                 text=self.printer.doprint,
                                 literal=self.printer.literal, **self.ik_options())
        text = render("cpp/robot.hpp.j2", ctx=self.context, upper=self.context.robot.upper(), ik=ik,
                      orient=self.orientation(),
                      numeric=numeric_ik.context(self.context.derived, self.printer.literal),
                      functions=[self.function(opt) for opt in optimized],
                      parameter_literals=[float_text(p.number) for p in self.context.parameters])
        return {f"{self.context.robot}.hpp": text}
