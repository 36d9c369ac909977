"""The Python backend: one module per robot, `math` for scalars, NumPy arrays out."""

from __future__ import annotations

import re

from .backend import Backend
from .env import render
from . import ik_code, numeric_ik
from ..routines.routine import NumericDet, Returned, ReturnedDet, ReturnedSqrtDet
from .printers import PyBatchPrinter, PyPrinter, float_text

BATCHED = ("fk", "kinematics")   # also emitted as NumPy functions over many configurations


class PythonBackend(Backend):
    output = "{value},"
    struct_read = "params.{name}"

    def make_printer(self):
        return PyPrinter()

    def layout(self, argument) -> str:
        if not argument.shape:
            return "float"
        if len(argument.shape) == 1:
            return f"sequence of {argument.shape[0]} floats"
        index = ", ".join("krc"[-len(argument.shape):])
        return f"numpy array of shape {argument.shape}, {argument.name}[{index}]"

    def function(self, opt) -> dict:
        out = super().function(opt)
        routine = opt.routine
        params = ["params=DEFAULT_PARAMS"] if self.context.params_mode == "struct" else []
        args = [a.name for a in routine.inputs] + params
        call = f"{opt.delegate}({', '.join(self.call_arguments(opt, False))})" if opt.delegate else None
        returned_lines = []
        if routine.returned is not None and not opt.delegate:
            (argument, values), = self.groups(opt)
            returned_lines = RETURNED[type(routine.returned)](argument, values)
        groups = [] if opt.delegate or returned_lines else [
            dict(name=a.name, shape=a.shape, entries=values if a.shape else [_float(values[0])])
            for a, values in self.groups(opt)]
        numeric = [r for r in routine.results if isinstance(r, NumericDet)]
        names = [a.name for a in routine.outputs]      # the returned tuple, in order
        return dict(out, args=", ".join(args), call=call, shape=routine.results[0].argument.shape,
                    returned=routine.returned is not None, returned_lines=returned_lines,
                    groups=groups, names=names,
                    numeric_det=[f"{r.argument.name} = float(np.linalg.det({r.of}))    "
                                 f"# LU: the symbolic det is past kinegen's budget" for r in numeric])

    def batch(self, opt) -> dict:
        """`opt` over a batch Q of shape (N, n): the same body on NumPy columns."""
        scalar_printer = self.printer
        self.printer = PyBatchPrinter()
        try:
            body = self.body(opt)
            groups, entries, offset = [], [], 0
            for a, values in self.groups(opt):
                shape = "(N, " + ", ".join(map(str, a.shape)) + ")" if a.shape else "(N,)"
                groups.append(dict(name=a.name, shape=shape, offset=offset, size=len(values)))
                entries += values
                offset += len(values)
        finally:
            self.printer = scalar_printer
        params = ", params=DEFAULT_PARAMS" if self.context.params_mode == "struct" else ""
        return dict(name=f"{opt.routine.name}_batch", scalar=opt.routine.name, args="Q" + params,
                    body=body, groups=groups, entries=entries, total=len(entries), ops=opt.ops,
                    numeric_det=any(isinstance(r, NumericDet) for r in opt.routine.results))

    def files(self, optimized) -> dict[str, str]:
        batches = [self.batch(opt) for opt in optimized
                   if opt.routine.name in BATCHED and not opt.delegate]
        ik = None
        if self.context.ik_mode:
            ik = ik_code.context(self.context.derived,
                                 text=lambda e: PyPrinter().doprint(e),
                                 literal="{}", **self.ik_options())
        text = render("python/robot.py.j2", ctx=self.context, batches=batches, ik=ik,
                      orient=self.orientation(),
                      numeric=numeric_ik.context(self.context.derived, "{}"),
                      functions=[self.function(opt) for opt in optimized],
                      parameter_literals=[float_text(p.number) for p in self.context.parameters])
        return {f"{self.context.robot}.py": text}


def _float(text: str) -> str:
    """A returned scalar is a float also where it is a constant (det J = 0)."""
    return f"{text}.0" if re.fullmatch(r"-?\d+", text) else text


# The statements of a function whose value is its result, by the result's type.
def _return_value(argument, values) -> list[str]:
    return [f"return {_float(values[0])}"]


def _local(argument, values) -> list[str]:
    return [f"{argument.name} = np.array(["] + [f"    {v}," for v in values] + [
        f"], dtype=float).reshape({argument.shape})"]


def _return_sqrt_det(argument, values) -> list[str]:
    return _local(argument, values) + [f"det = np.linalg.det({argument.name})",
                                       "return 0.0 if det < 0 else sqrt(det)    # rounding near 0; NaN stays NaN"]


def _return_det(argument, values) -> list[str]:
    return _local(argument, values) + [f"return float(np.linalg.det({argument.name}))"]


RETURNED = {Returned: _return_value, ReturnedSqrtDet: _return_sqrt_det, ReturnedDet: _return_det}
