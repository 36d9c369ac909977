"""The C++17/Eigen backend: one header-only file per robot, templated on the scalar."""

from __future__ import annotations

import re

from . import ik_code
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
        multi = len(routine.outputs) > 1
        if routine.returns in ("scalar", "sqrt_det", "det"):
            result = "Scalar"
        elif multi:
            result = f"{struct_name(routine.name)}<Scalar>"
        else:
            result = matrix_type(routine.output.shape)
        lines = []
        if opt.delegate:
            call_args = ", ".join(self.call_arguments(opt, False))
            lines = [f"return {opt.delegate}<Scalar>({call_args});"]
        elif routine.returns == "scalar":
            lines = [f"return {self.text(opt.outputs[0])};"]
        elif routine.returns == "sqrt_det":
            g = routine.output
            lines = [f"{matrix_type(g.shape)} {g.name};"]
            lines += self.assign(g.name, g.shape, [self.text(v) for v in opt.outputs])
            lines += [f"const Scalar gram_det = {g.name}.determinant();",
                      "return gram_det > Scalar(0) ? sqrt(gram_det) : Scalar(0);"]
        elif routine.returns == "det":
            g = routine.output
            lines = [f"{matrix_type(g.shape)} {g.name};"]
            lines += self.assign(g.name, g.shape, [self.text(v) for v in opt.outputs])
            lines += [f"return {g.name}.determinant();    // LU: past kinegen's symbolic budget"]
        elif multi:
            lines = [f"{result} result;"]
            for argument, values in self.groups(opt):
                lines += self.assign(f"result.{argument.name}", argument.shape, values)
            if "det" in routine.computed:
                lines.append("result.det = result.J.determinant();    // LU, as jacobian_det")
            lines.append("return result;")
        else:
            (argument, values), = self.groups(opt)
            lines = [f"{result} {argument.name};"]
            lines += self.assign(argument.name, argument.shape, values)
            lines.append(f"return {argument.name};")
        unread = self.unread(opt)
        if "q" in unread:
            lines.insert(0, "(void)q;  // constant for this robot")
        if "params" in unread:
            lines.insert(0, "(void)params;")
        members = [(a.name, matrix_type(a.shape), a.doc) for a in routine.outputs] if multi else []
        # cos, sin, sqrt always; the others (an atan in an offset) where the body calls them.
        text = "\n".join(out["body"] + lines)
        usings = ["cos", "sin", "sqrt"] + [f for f in ("tan", "asin", "acos", "atan", "atan2", "pow")
                                           if re.search(rf"\b{f}\(", text)]
        return dict(out, result=result, args=args, outputs=lines, usings=usings,
                    struct=struct_name(routine.name) if multi else None, members=members)

    def files(self, optimized) -> dict[str, str]:
        ik = None
        if self.context.has_ik:
            ik = ik_code.context(self.context.kmodel, self.context.ik_plan,
                                 text=self.printer.doprint, literal=self.printer.literal)
        text = render("cpp/robot.hpp.j2", ctx=self.context, upper=self.context.robot.upper(), ik=ik,
                      functions=[self.function(opt) for opt in optimized],
                      parameter_literals=[float_text(p.number) for p in self.context.parameters])
        return {f"{self.context.robot}.hpp": text}
