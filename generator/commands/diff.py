"""`kinegen diff OLD NEW`: finding the formula files on each side and showing verdicts.

A side is a robot file (generated in memory, nothing written), a
`.formulas` file, a robot's output directory (`generated/puma560`) or an
output root holding one directory per robot (`generated`). Robots are paired
by name; two single robots are paired whatever their names.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path

from ..formulas import compare, reader, writer
from .. import pipeline, spec
from ..errors import SpecError
from ..files import read_input

MAX_FILE = 64 * 1024 * 1024


@dataclass
class Side:
    """One side of a diff: its robots' formula files by robot name."""
    files: dict[str, reader.FormulaFile]
    root: bool          # an output root: robots pair by name only
    options: dict[str, pipeline.Options]   # what each robot's .json says it was generated with


def side(path_text: str, options: pipeline.Options | None = None,
         recorded: dict[str, pipeline.Options] | None = None) -> Side:
    """Read one side. A robot file is generated with `options` when given, else with
    the options `recorded` for a robot of its name (the other side's .json), else
    the defaults."""
    path = Path(path_text)
    if path.is_dir():
        top = sorted(path.glob("*.formulas"))
        files = top or sorted(path.glob("*/*.formulas"))
        if not files:
            raise SpecError("no <robot>.formulas here, nor in its subdirectories "
                            "(run `kinegen generate` first)", file=path_text)
        seen: dict[str, Path] = {}
        for f in files:
            if f.stem in seen:
                raise SpecError(f"two formula files for robot '{f.stem}': {seen[f.stem]} and "
                                f"{f}", file=path_text)
            seen[f.stem] = f
        return Side({f.stem: _read(f) for f in files}, root=not top,
                    options={f.stem: _recorded_options(f) for f in files})
    if path.suffix == ".formulas":
        return Side({path.stem: _read(path)}, root=False,
                    options={path.stem: _recorded_options(path)})
    if path.suffix.lower() == ".urdf":
        return _urdf_side(path_text, options, recorded)
    if path.suffix in (".yaml", ".yml"):
        robot = spec.load(path_text)
        chosen = options or (recorded or {}).get(robot.name) or pipeline.Options()
        pipeline.check_options(robot, chosen, "--renaud, --jacobian-frames or the other "
                                                    "side's .json")
        content = pipeline.run(robot, chosen, formulas_only=True).formulas
        return Side({robot.name: writer.formula_file(content, path_text)}, root=False,
                    options={})
    if not path.exists():
        raise SpecError("no such file or directory", file=path_text)
    raise SpecError("expected a robot file (.yaml), a .formulas file or a directory",
                    file=path_text)


def _urdf_side(path_text: str, options, recorded) -> Side:
    """A URDF, imported as the other side's .json records (the first recorded import
    whose robot has that side's name), else with the defaults."""
    from ..spec import urdf_import
    tries = [dict(o.urdf) for o in (recorded or {}).values() if o is not None and o.urdf]
    robot = chosen = None
    for given in tries + [{}]:
        imported = urdf_import.import_urdf(path_text, urdf_import.ImportOptions(**given))
        robot = spec.load(path_text, imported.text.encode(), imported.sha256)
        chosen = (recorded or {}).get(robot.name)
        if chosen is not None or not given:
            break
    chosen = dataclasses.replace(options or chosen or pipeline.Options(),
                                 urdf=tuple(sorted(given.items())))
    content = pipeline.run(robot, chosen, formulas_only=True).formulas
    return Side({robot.name: writer.formula_file(content, path_text)}, root=False, options={})


def _recorded_options(formulas: Path) -> pipeline.Options | None:
    """The command-line options a robot's output was generated with (its .json's
    "overrides"), so that a robot file diffed against it is generated the same way;
    the robot file's own `jacobian:` settings then still apply."""
    try:
        meta = json.loads(read_input(formulas.with_suffix(".json"), MAX_FILE).decode("utf-8"))
        renaud, frames = meta["overrides"]["renaud"], meta["overrides"]["jacobian_frames"]
        return pipeline.Options(
            params=str(meta.get("params", "const")),
            renaud=(int(renaud[0]), int(renaud[1])) if renaud is not None else None,
            jacobian_frames=tuple(int(f) for f in frames) if frames is not None else None,
            ik_free=int(meta["overrides"]["ik_free"]) if meta["overrides"].get("ik_free") else None,
            urdf=_urdf_options(meta["overrides"].get("urdf")))
    except (SpecError, ValueError, KeyError, TypeError, IndexError, RecursionError):
        return None           # no .json, or one older than "overrides": the defaults


_URDF_TYPES = {"base": str, "tip": str, "convention": str, "name": str, "snap_angle": float,
               "snap_length": float}


def _urdf_options(recorded) -> tuple:
    """A .json's recorded import options, only the known keys with their types."""
    if not isinstance(recorded, dict):
        return ()
    return tuple(sorted((k, _URDF_TYPES[k](v)) for k, v in recorded.items()
                        if k in _URDF_TYPES and isinstance(v, (str, int, float))
                        and not isinstance(v, bool)))


def _read(path: Path) -> reader.FormulaFile:
    try:
        text = read_input(path, MAX_FILE).decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SpecError(f"not UTF-8 text (byte {exc.start})", file=str(path)) from None
    return reader.read(text, str(path))


def check_functions(only, sides) -> None:
    """`--only` names must be functions of at least one side's files."""
    known = {label.split(".")[0] for one in sides for f in one.files.values()
             for label in f.entries}
    unknown = sorted(set(only or ()) - known)
    if unknown:
        raise SpecError(f"no function {', '.join(unknown)} in these formula files; "
                        f"they have {', '.join(sorted(known))}", file="(command line)", field="--only")


def pairs(old_side: Side, new_side: Side) -> tuple[list, list[str], list[str]]:
    """(paired (old, new) files, robots only in old, robots only in new). Two single
    robots pair whatever their names (a robot renamed); output roots pair by name."""
    old, new = old_side.files, new_side.files
    if len(old) == 1 and len(new) == 1 and not (old_side.root or new_side.root):
        return [(next(iter(old.values())), next(iter(new.values())))], [], []
    both = [(old[n], new[n]) for n in sorted(old) if n in new]
    return both, sorted(set(old) - set(new)), sorted(set(new) - set(old))


def _where(v: compare.Verdict) -> str:
    q = ", ".join(f"{x:.3f}" for x in v.where)
    return f"at q = ({q})"


def _detail(v: compare.Verdict) -> str:
    note = f" ({v.note})" if v.note else ""
    if v.status == compare.EQUIVALENT:
        if v.how == "symbolic":
            return "proved symbolically"
        return (f"numerically: largest abs deviation {v.deviation:.1e} over {compare.SAMPLES} "
                f"random configurations (no symbolic proof){note}")
    if v.status == compare.CHANGED:
        proof = "exact normal forms differ; " if v.how == "symbolic" else ""
        if v.deviation is None:
            return f"{proof}{v.note}"
        return f"{proof}largest abs deviation {v.deviation:.3e} {_where(v)}{note}"
    return ""


def _summary(d: compare.RobotDiff) -> str:
    return (f"{len(d.verdicts)} entries: {d.count(compare.IDENTICAL)} identical, "
            f"{d.count(compare.EQUIVALENT)} equivalent ({d.count(compare.EQUIVALENT, 'symbolic')} "
            f"symbolically, {d.count(compare.EQUIVALENT, 'numeric')} numerically), "
            f"{d.count(compare.CHANGED)} changed, {d.count(compare.ADDED)} added, "
            f"{d.count(compare.REMOVED)} removed")


def _shown(d: compare.RobotDiff, show_all: bool):
    order = (compare.CHANGED, compare.REMOVED, compare.ADDED, compare.EQUIVALENT, compare.IDENTICAL)
    chosen = [v for v in d.verdicts if show_all or v.status != compare.IDENTICAL]
    return sorted(chosen, key=lambda v: order.index(v.status))   # stable: file order within


def text(diffs, only_old, only_new, show_all: bool) -> str:
    out = []
    for d in diffs:
        out.append(f"{d.old_name} -> {d.new_name}")
        out.append(f"  {_summary(d)}")
        out += [f"  definition {line}" for line in d.definitions]
        rows = _shown(d, show_all)
        width = max((len(v.label) for v in rows), default=0)
        out += [f"  {v.status:<10}  {v.label:<{width}}  {_detail(v)}".rstrip() for v in rows]
    out += [f"robot only in OLD: {name}" for name in only_old]
    out += [f"robot only in NEW: {name}" for name in only_new]
    out.append(_verdict_line(diffs, only_old, only_new))
    return "\n".join(out) + "\n"


def markdown(diffs, only_old, only_new, show_all: bool) -> str:
    out = ["# kinegen diff", ""]
    for d in diffs:
        out += [f"## `{d.old_name}` → `{d.new_name}`", "", _summary(d) + ".", ""]
        if d.definitions:
            out += ["Definitions that differ:", ""]
            out += [f"- `{line}`" for line in d.definitions] + [""]
        rows = _shown(d, show_all)
        if rows:
            out += ["| entry | verdict | evidence |", "|---|---|---|"]
            out += [f"| `{v.label}` | {v.status} | {_detail(v)} |" for v in rows]
            out.append("")
    out += [f"- robot only in OLD: `{name}`" for name in only_old]
    out += [f"- robot only in NEW: `{name}`" for name in only_new]
    out += ["", f"**{_verdict_line(diffs, only_old, only_new)}**"]
    return "\n".join(out) + "\n"


def meaningful(diffs, only_old, only_new) -> bool:
    return bool(only_old or only_new) or any(d.meaningful for d in diffs)


def _verdict_line(diffs, only_old, only_new) -> str:
    if meaningful(diffs, only_old, only_new):
        return "result: the formulas changed in meaning"
    return "result: no change in meaning"
