"""Files in an output directory that no robot being checked would write.

Two kinds: a file or folder inside a checked robot's directory that kinegen
does not emit (regenerating would delete it), and an entry of the output root
that no checked robot owns. A root entry that is another robot's kinegen output
is left alone when that robot's file (named in its `.json`) lies beside one of
the files checked, so `kinegen check robots/panda.yaml` does not accuse the
other shipped robots; it is orphaned when that file is gone or renamed. A
directory that holds only robots' output directories is another output root
(generated/catalog/) and is left to a `check` of its own.
"""

from __future__ import annotations

import re
from pathlib import Path

from ..output import plain_name, read_meta

_LEFTOVER = re.compile(r"^\..+\.(new|old)-")      # output.write_directory's staging names


def _recorded_source(directory: Path) -> str | None:
    """The robot file name a kinegen output directory says it came from: a plain file
    name (a '../../etc/passwd' there would hide the directory from this check)."""
    source = (read_meta(directory) or {}).get("source")
    return source if plain_name(source) else None


def _is_output_root(directory: Path) -> bool:
    """Only kinegen robot output directories (and dot-files) inside."""
    entries = [e for e in directory.iterdir() if not e.name.startswith(".")]
    return bool(entries) and all(e.is_dir() and _recorded_source(e) is not None for e in entries)


def find(out_root: Path, emitted: dict[str, set[str]], robots: list[tuple[Path, str]]) -> list[str]:
    """One line per orphan. `emitted` maps each checked robot's directory name to
    the file names kinegen writes there; `robots` are the (file, robot name) checked."""
    out_root = Path(out_root)
    if not out_root.is_dir():
        return []
    checked = {Path(path).resolve(): name for path, name in robots}
    beside = sorted({path.parent for path in checked})
    lines = []
    for entry in sorted(out_root.iterdir()):
        if entry.is_symlink():
            lines.append(f"orphaned: {entry} (a symbolic link: kinegen writes none and never "
                         f"follows one)")
            continue
        if entry.name in emitted and entry.is_dir():
            for inner in sorted(entry.iterdir()):
                if inner.is_symlink():
                    lines.append(f"orphaned: {inner} (a symbolic link: kinegen writes none "
                                 f"and never follows one)")
                elif inner.name not in emitted[entry.name]:
                    lines.append(f"orphaned: {inner}{'/' if inner.is_dir() else ''} "
                                 f"(kinegen does not write it; generate keeps it and refuses to "
                                 f"replace the directory, unless --force)")
            continue
        if entry.name.startswith("."):
            if _LEFTOVER.match(entry.name):
                lines.append(f"orphaned: {entry} (left by an interrupted run; the next "
                             f"`generate` of that robot removes it)")
            continue                     # .gitattributes and the like are not ours to judge
        if not entry.is_dir():
            lines.append(f"orphaned: {entry} (not a robot's output directory)")
            continue
        source = _recorded_source(entry)
        if source is None:
            if not _is_output_root(entry):
                lines.append(f"orphaned: {entry}/ (not kinegen output)")
            continue
        files = [folder / source for folder in beside if (folder / source).is_file()]
        renamed = [checked[f.resolve()] for f in files
                   if checked.get(f.resolve()) not in (None, entry.name)]
        if not files:
            lines.append(f"orphaned: {entry}/ (generated from {source}, which is not beside "
                         f"the robot files checked: removed or renamed?)")
        elif renamed and len(renamed) == len(files):   # every candidate source moved on
            lines.append(f"orphaned: {entry}/ (generated from {source}, whose robot is now "
                         f"named '{renamed[0]}')")
    return lines
