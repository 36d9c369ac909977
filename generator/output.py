"""Writing a robot's output directory atomically, and comparing it."""

from __future__ import annotations

import difflib
import os
import shutil
import tempfile
from pathlib import Path


def write_directory(target: Path, files: dict[str, str]) -> None:
    """Replace `target` by exactly `files`; a failure leaves the old one intact.

    The new tree is written beside the old one and swapped in with renames,
    so a reader never sees a half-written directory.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.new-", dir=target.parent))
    try:
        for name, text in sorted(files.items()):
            with open(staging / name, "w", encoding="utf-8", newline="\n") as handle:
                handle.write(text)
                handle.flush()
                os.fsync(handle.fileno())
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
    """Unified diffs between what is on disk in `target` and `files`."""
    target = Path(target)
    diffs = []
    on_disk = {p.name for p in target.iterdir() if p.is_file()} if target.is_dir() else set()
    for name in sorted(set(files) | on_disk):
        path = target / name
        old = path.read_text(encoding="utf-8") if path.is_file() else ""
        new = files.get(name, "")
        if old != new:
            diffs.append("".join(difflib.unified_diff(
                old.splitlines(keepends=True), new.splitlines(keepends=True),
                fromfile=f"{path} (committed)" if name in on_disk else "/dev/null",
                tofile=f"{path} (generated)" if name in files else "/dev/null")))
    return diffs
