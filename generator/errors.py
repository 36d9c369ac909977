"""The one error type the tool raises for bad input, with its location."""

from __future__ import annotations


class SpecError(Exception):
    """A robot file that cannot be turned into code.

    Every message names the file and, where they are known, the line, the
    joint and the field, so that a user can go straight to the mistake.
    """

    def __init__(self, message: str, *, file: str | None = None,
                 line: int | None = None, joint: str | None = None,
                 field: str | None = None):
        self.message = message
        self.file = file
        self.line = line
        self.joint = joint
        self.field = field
        super().__init__(str(self))

    def __str__(self) -> str:
        where = self.file or "<input>"
        if self.line is not None:
            where += f":{self.line}"
        context = []
        if self.joint is not None:
            context.append(f"joint {self.joint}")
        if self.field is not None:
            context.append(f"field '{self.field}'")
        prefix = f"{where}: " + (", ".join(context) + ": " if context else "")
        return prefix + self.message
