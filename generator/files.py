"""Reading a file the user names: a regular file only, without blocking, bounded."""

from __future__ import annotations

import os
import stat

from .errors import SpecError


def read_input(path, limit: int, follow: bool = True) -> bytes:
    """The bytes of `path`, at most `limit`. A FIFO, device or directory is refused
    before anything is read (a FIFO would block forever), as is a larger file, and,
    unless `follow`, a symbolic link."""
    flags = os.O_RDONLY | os.O_NONBLOCK | (0 if follow else getattr(os, "O_NOFOLLOW", 0))
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        raise SpecError(f"cannot read file: {exc.strerror}", file=str(path)) from None
    with os.fdopen(fd, "rb") as handle:
        info = os.fstat(handle.fileno())
        if not stat.S_ISREG(info.st_mode):
            raise SpecError("is not a regular file (a FIFO, a device or a directory): "
                            "kinegen reads only files", file=str(path))
        if info.st_size > limit:
            raise SpecError(f"file is larger than {limit} bytes", file=str(path))
        try:
            data = handle.read(limit + 1)
        except OSError as exc:
            raise SpecError(f"cannot read file: {exc.strerror}", file=str(path)) from None
    if len(data) > limit:
        raise SpecError(f"file is larger than {limit} bytes", file=str(path))
    return data
