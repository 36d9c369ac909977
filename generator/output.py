"""Writing a robot's output directory atomically and only over kinegen's own files,
one writer at a time, and comparing it."""

from __future__ import annotations

import contextlib
import ctypes
import difflib
import errno
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

from .errors import SpecError
from .files import read_input

try:
    import fcntl
except ImportError:         # not POSIX: no locking (and no atomic exchange either)
    fcntl = None

_MAX_JSON = 1 << 20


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


_held: set[str] = set()     # output roots whose lock this process holds


@contextlib.contextmanager
def lock(root: Path):
    """Hold the output root's lock: fcntl.flock on the directory itself, so no lock file
    is left in the user's folder. Concurrent runs on one root write one after the
    other, so none removes another's staging directory. Creates the root; re-entrant
    within a process."""
    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    key = str(root.resolve())
    if key in _held or fcntl is None:
        yield
        return
    fd = os.open(root, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        _held.add(key)
        yield
    finally:
        _held.discard(key)
        os.close(fd)            # releases the lock


def plain_name(name) -> bool:
    """A file name in one directory: no path, not '.' or '..'."""
    return (isinstance(name, str) and name not in ("", ".", "..")
            and not any(c in name for c in "/\\\x00"))


def read_meta(directory: Path) -> dict | None:
    """The `.json` of kinegen output in `directory` (a regular file, links not
    followed, at most 1 MiB), or None where there is none that kinegen wrote."""
    if directory.is_symlink():
        return None
    try:
        data = json.loads(read_regular(directory / f"{directory.name}.json", _MAX_JSON))
    except (ValueError, RecursionError):
        return None
    if not isinstance(data, dict) or not str(data.get("generator", "")).startswith("kinegen"):
        return None
    return data


def recorded_files(target: Path) -> set[str]:
    """The file names the `.json` of kinegen output in `target` says it wrote (a later
    version may write more files than this one knows); empty if there is none."""
    names = (read_meta(target) or {}).get("files")
    if not isinstance(names, list):
        return set()
    return {n for n in names if plain_name(n) and not n.startswith(".")}   # never .git


def _refuse(path: Path, message: str) -> SpecError:
    return SpecError(message, file=str(path))


def check_replaceable(target: Path, files: dict, protect=(), force: bool = False) -> None:
    """Raise (exit 2, nothing written) unless `target` may be replaced by `files`: it is
    absent, or a directory whose every entry is a regular file kinegen writes for this
    robot (now, or as its `.json` recorded), and writable. `force` also replaces other
    entries; never a symbolic link, a file, or a directory holding a `protect` path
    (the robot files being read)."""
    target = Path(target)
    if target.is_symlink():
        raise _refuse(target, "is a symbolic link: kinegen replaces only a directory of its "
                              "own output (remove the link or choose another --out)")
    parent = target.parent
    if not target.exists():
        if parent.exists() and not os.access(parent, os.W_OK | os.X_OK):
            raise _refuse(parent, "is not writable")
        return
    if not target.is_dir():
        raise _refuse(target, "is a file, not a robot's output directory: kinegen does not "
                              "replace it (move it or choose another --out)")
    resolved = target.resolve()
    for path in protect:
        inside = Path(path).resolve()
        if inside == resolved or resolved in inside.parents:
            raise _refuse(target, f"holds {path}, a robot file being read: kinegen would "
                                  f"delete it (choose another --out)")
    ours = set(files) | recorded_files(target)
    foreign = sorted(e.name + ("/" if e.is_dir() and not e.is_symlink() else "")
                     for e in target.iterdir()
                     if e.name not in ours or e.is_symlink() or not e.is_file())
    if foreign and not force:
        shown = ", ".join(foreign[:8]) + (f" and {len(foreign) - 8} more" if len(foreign) > 8 else "")
        raise _refuse(target, f"holds {len(foreign)} entr{'y' if len(foreign) == 1 else 'ies'} "
                              f"kinegen did not write, which replacing it would delete: {shown} "
                              f"(move them, choose another --out, or give --force)")
    for folder in [target, parent] + ([Path(d) for d, _, _ in os.walk(target)] if force else []):
        if not os.access(folder, os.W_OK | os.X_OK):
            raise _refuse(folder, "is not writable: kinegen could not replace "
                                  f"{target} (nothing was changed)")


def write_directory(target: Path, files: dict[str, str], protect=(), force: bool = False) -> None:
    """Replace `target` by exactly `files`; a failure or a kill leaves the old one intact.

    Only over kinegen's own files (check_replaceable), under the output root's
    lock. The new tree is written beside the old one (hidden) and swapped in
    with one atomic exchange of the two directories, so `target` is always
    either the complete old tree or the complete new one. Where the exchange
    is not available, two renames are used, with a window in which `target` is
    missing. The swap is the commit: removing the old tree afterwards cannot
    fail the run, and what a kill leaves beside `target` the next run removes.
    """
    target = Path(target)
    with lock(target.parent):
        check_replaceable(target, files, protect, force)
        _clean_leftovers(target)
        _replace(target, files)


def _replace(target: Path, files: dict[str, str]) -> None:
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.new-", dir=target.parent))
    try:
        os.chmod(staging, 0o777 & ~_umask())     # a plain mkdir's mode, not mkdtemp's 0700
        for name, text in sorted(files.items()):
            with open(staging / name, "w", encoding="utf-8", newline="\n") as handle:
                handle.write(text)
                handle.flush()
                os.fsync(handle.fileno())
        if target.exists() and _exchange(staging, target):
            shutil.rmtree(staging, ignore_errors=True)       # now the old tree
            return
        retired = None
        if target.exists():
            retired = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
            os.rmdir(retired)
            os.rename(target, retired)
        os.rename(staging, target)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    if retired is not None:
        shutil.rmtree(retired, ignore_errors=True)


def stale(target: Path, files: dict[str, str]) -> list[str]:
    """Unified diffs between what is on disk in `target` and `files` (files on
    disk that kinegen does not write are `orphans.find`'s business)."""
    target = Path(target)
    diffs = []
    for name in sorted(files):
        path = target / name
        if path.is_symlink() or target.is_symlink():
            # Never followed: a committed link to /proc/self/environ would print it.
            diffs.append(f"{path}: a symbolic link, not kinegen's output (not read)\n")
            continue
        on_disk = path.is_file()
        raw = read_regular(path) if on_disk else b""
        if raw != files[name].encode("utf-8"):
            old = raw.decode("utf-8", errors="replace")    # a corrupt file is stale, shown
            diffs.append("".join(difflib.unified_diff(
                old.splitlines(keepends=True), files[name].splitlines(keepends=True),
                fromfile=f"{path} (committed)" if on_disk else "/dev/null",
                tofile=f"{path} (generated)")))
    return diffs


MAX_OUTPUT_FILE = 64 << 20       # far above any emitted file


def read_regular(path: Path, limit: int = MAX_OUTPUT_FILE) -> bytes:
    """A regular file's bytes, opened without following links or blocking (a FIFO),
    and bounded in size; anything else reads as b"" and so compares as stale."""
    try:
        return read_input(path, limit, follow=False)
    except SpecError:
        return b""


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
