"""Writing a robot's output directory atomically, and comparing it."""

from __future__ import annotations

import ctypes
import difflib
import errno
import os
import shutil
import sys
import tempfile
from pathlib import Path


def _exchange(a: Path, b: Path) -> bool:
    """Swap two directories in one atomic step (Linux renameat2 RENAME_EXCHANGE);
    False where the system or file system cannot."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    return renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0


def _clean_leftovers(target: Path) -> None:
    """Remove what a run killed half-way left beside `target` (never `target` itself)."""
    for pattern in (f".{target.name}.new-*", f".{target.name}.old-*"):
        for leftover in target.parent.glob(pattern):
            shutil.rmtree(leftover, ignore_errors=True)


def write_directory(target: Path, files: dict[str, str]) -> None:
    """Replace `target` by exactly `files`; a failure or a kill leaves the old one intact.

    The new tree is written beside the old one (hidden) and swapped in with one
    atomic exchange of the two directories, so `target` is always either the
    complete old tree or the complete new one. Where the exchange is not
    available, two renames are used, with a window in which `target` is
    missing. Leftovers of a killed run are removed by the next one.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    _clean_leftovers(target)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.new-", dir=target.parent))
    try:
        os.chmod(staging, 0o777 & ~_umask())     # a plain mkdir's mode, not mkdtemp's 0700
        for name, text in sorted(files.items()):
            with open(staging / name, "w", encoding="utf-8", newline="\n") as handle:
                handle.write(text)
                handle.flush()
                os.fsync(handle.fileno())
        if target.exists() and _exchange(staging, target):
            shutil.rmtree(staging)       # now the old tree
            return
        retired = None
        if target.exists():
            retired = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
            os.rmdir(retired)
            os.rename(target, retired)
        os.rename(staging, target)
        if retired is not None:
            shutil.rmtree(retired)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise


def stale(target: Path, files: dict[str, str]) -> list[str]:
    """Unified diffs between what is on disk in `target` and `files` (files on
    disk that kinegen does not write are `orphans.find`'s business)."""
    target = Path(target)
    diffs = []
    for name in sorted(files):
        path = target / name
        on_disk = path.is_file()
        raw = path.read_bytes() if on_disk else b""
        if raw != files[name].encode("utf-8"):
            old = raw.decode("utf-8", errors="replace")    # a corrupt file is stale, shown
            diffs.append("".join(difflib.unified_diff(
                old.splitlines(keepends=True), files[name].splitlines(keepends=True),
                fromfile=f"{path} (committed)" if on_disk else "/dev/null",
                tofile=f"{path} (generated)")))
    return diffs


def write_file(target: Path, text: str | bytes) -> None:
    """Replace one file atomically (written beside it, then renamed over it).
    An OSError names `target`, never the temporary file."""
    target = Path(target)
    if target.is_dir():
        raise IsADirectoryError(errno.EISDIR, "is a directory, not a file", str(target))
    for folder in target.parents:
        if folder.exists():
            if not folder.is_dir():
                raise NotADirectoryError(errno.ENOTDIR, "is a file, not a directory",
                                         str(folder))
            break
    mode = {"mode": "wb"} if isinstance(text, bytes) else {"mode": "w", "encoding": "utf-8",
                                                             "newline": "\n"}
    handle = None
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        handle = tempfile.NamedTemporaryFile(**mode, delete=False, dir=target.parent,
                                             prefix=f".{target.name}.new-")
        with handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
            os.chmod(handle.name, _mode_for(target))   # not the temporary file's 0600
        os.replace(handle.name, target)
    except BaseException as exc:
        if handle is not None:
            Path(handle.name).unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise type(exc)(exc.errno, exc.strerror, str(target)) from None
        raise


def _umask() -> int:
    """The process's umask (read by setting and restoring it: kinegen is single-threaded)."""
    umask = os.umask(0o022)
    os.umask(umask)
    return umask


def _mode_for(target: Path) -> int:
    """The mode a plain `open(target, "w")` would give: the existing file's, else
    0666 less the umask."""
    try:
        return target.stat().st_mode & 0o7777
    except FileNotFoundError:
        return 0o666 & ~_umask()
