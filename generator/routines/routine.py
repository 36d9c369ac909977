"""Language-neutral routines: what each emitted function computes and says."""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy


@dataclass(frozen=True)
class Argument:
    name: str
    shape: tuple[int, ...]
    doc: str

    @property
    def size(self) -> int:
        size = 1
        for extent in self.shape:
            size *= extent
        return size


@dataclass(frozen=True)
class Routine:
    """One function: inputs, one output array and its entries (row-major)."""
    name: str                       # without the robot prefix, e.g. "fk"
    summary: str
    details: tuple[str, ...]        # layout, frame, reference point, equation
    inputs: tuple[Argument, ...]
    output: Argument
    entries: tuple[sympy.Expr, ...]
    returns: str = "array"          # array: fills `output`; scalar: returns entries[0];
                                    # sqrt_det: fills a local matrix, returns sqrt(det);
                                    # det: fills a local 6x6 matrix, returns its det (LU)
    more: tuple[Argument, ...] = () # further outputs (arrays, or () for one value), filled
                                    # from the entries after `output`'s, in order
    computed: tuple[str, ...] = ()  # outputs not filled from entries: the numeric det of
                                    # the 6x6 output J (det J past the symbolic budget)

    @property
    def outputs(self) -> tuple[Argument, ...]:
        return (self.output,) + self.more

    @property
    def filled(self) -> tuple[Argument, ...]:
        """The outputs filled from `entries`, in order."""
        return tuple(a for a in self.outputs if a.name not in self.computed)


@dataclass(frozen=True)
class Assignment:
    symbol: sympy.Symbol
    value: sympy.Expr


@dataclass(frozen=True)
class OpCount:
    mul: int = 0
    add: int = 0
    neg: int = 0
    div: int = 0
    trig: int = 0
    call: int = 0

    @property
    def arithmetic(self) -> int:
        return self.mul + self.add + self.neg + self.div

    def as_dict(self) -> dict:
        return {"mul": self.mul, "add": self.add, "neg": self.neg, "div": self.div,
                "trig": self.trig, "call": self.call, "arithmetic": self.arithmetic}


@dataclass(frozen=True)
class OptimizedRoutine:
    routine: Routine
    parameters: tuple                  # spec.Parameter, those the body uses
    constant_parameters: tuple         # those only the constants use
    constants: tuple[Assignment, ...]  # k0 = cos(alpha2), ...: functions of parameters
    trig: tuple[Assignment, ...]       # c1 = cos(q1), c23 = c2*c3 - s2*s3, ...
    temporaries: tuple[Assignment, ...]
    outputs: tuple[sympy.Expr, ...]
    ops: OpCount = field(default_factory=OpCount)
    delegate: str | None = None        # same entries as this earlier routine: call it
