"""The Python backend: one module per robot, `math` for scalars, NumPy arrays out."""

from __future__ import annotations

from .backend import Backend
from .env import render
from .printers import PyPrinter, float_text


class PythonBackend(Backend):
    name = "python"
    declaration = "{name} = {value}"
    struct_read = "params.{name}"

    def make_printer(self):
        return PyPrinter()

    def layout(self, argument) -> str:
        if len(argument.shape) == 1:
            return f"sequence of {argument.shape[0]} floats"
        return f"numpy array of shape {argument.shape}, {argument.name}[{', '.join('krc'[-len(argument.shape):])}]"

    def function(self, opt) -> dict:
        args = [a.name for a in opt.routine.inputs]
        if self.context.params_mode == "struct":
            args.append("params=DEFAULT_PARAMS")
        if opt.delegate:
            call = ", ".join(a.name for a in opt.routine.inputs) + \
                (", params" if self.context.params_mode == "struct" else "")
            return dict(routine=opt.routine, args=", ".join(args), body=[],
                        layouts={a.name: self.layout(a) for a in opt.routine.inputs + (opt.routine.output,)},
                        entries=[], shape=opt.routine.output.shape, ops=opt.ops,
                        delegate=f"{opt.delegate}({call})")
        values = [self.text(v) for v in opt.outputs]
        return dict(routine=opt.routine, args=", ".join(args), body=self.body(opt),
                    layouts={a.name: self.layout(a) for a in opt.routine.inputs + (opt.routine.output,)},
                    entries=values, shape=opt.routine.output.shape, ops=opt.ops, delegate=None)

    def files(self, optimized) -> dict[str, str]:
        functions = [self.function(opt) for opt in optimized]
        text = render("python/robot.py.j2", ctx=self.context, functions=functions,
                      parameter_literals=[float_text(p.number) for p in self.context.parameters])
        return {f"{self.context.robot}.py": text}
