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


# What a routine gives back, one type per kind (as SymPy codegen's OutputArgument and
# Result): each backend dispatches on the type with a table of its own.

@dataclass(frozen=True)
class Filled:
    """An output the caller receives (an array, or one value), filled from the entries."""
    argument: Argument


@dataclass(frozen=True)
class NumericDet:
    """An output the caller receives that no entry fills: the determinant of the
    square output named `of`, by LU (det J past the symbolic budget)."""
    argument: Argument
    of: str


@dataclass(frozen=True)
class Returned:
    """The function's value: its one entry."""
    argument: Argument


@dataclass(frozen=True)
class ReturnedSqrtDet:
    """The function's value: sqrt(det M), 0 where rounding makes det M negative; the
    matrix M (`argument`, a local) is filled from the entries."""
    argument: Argument
    doc: str                        # what the value is


@dataclass(frozen=True)
class ReturnedDet:
    """The function's value: det M by LU; the matrix M (`argument`, a local) is
    filled from the entries."""
    argument: Argument
    doc: str


RETURNED = (Returned, ReturnedSqrtDet, ReturnedDet)
FROM_ENTRIES = (Filled,) + RETURNED


@dataclass(frozen=True)
class Routine:
    """One function: inputs, what it gives back, and the entries (row-major) that
    fill its results in order."""
    name: str                       # without the robot prefix, e.g. "fk"
    summary: str
    details: tuple[str, ...]        # layout, frame, reference point, equation
    inputs: tuple[Argument, ...]
    results: tuple                  # Filled | NumericDet | Returned | ReturnedSqrtDet | ReturnedDet
    entries: tuple[sympy.Expr, ...]

    def __post_init__(self):
        returned = [r for r in self.results if isinstance(r, RETURNED)]
        if returned and len(self.results) != 1:
            raise ValueError(f"{self.name}: a returned value is the routine's only result")
        if sum(r.argument.size for r in self.results if isinstance(r, FROM_ENTRIES)) != len(self.entries):
            raise ValueError(f"{self.name}: the entries do not match the results' sizes")

    @property
    def returned(self):
        """The result that is the function's value, or None: it fills output arguments."""
        return self.results[0] if isinstance(self.results[0], RETURNED) else None

    @property
    def outputs(self) -> tuple[Argument, ...]:
        """The output arguments the caller receives, in order (none with a returned value)."""
        return tuple(r.argument for r in self.results if isinstance(r, (Filled, NumericDet)))

    @property
    def filled(self) -> tuple[Argument, ...]:
        """The arguments (outputs or a local matrix) filled from `entries`, in order."""
        return tuple(r.argument for r in self.results if isinstance(r, FROM_ENTRIES))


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
