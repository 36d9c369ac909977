"""`kinegen diff OLD NEW`: finding the formula files on each side and showing verdicts.

A side is a robot file (generated in memory, nothing written), a
`.formulas` file, a robot's output directory (`generated/puma560`) or an
output root holding one directory per robot (`generated`). Robots are paired
by name; two single robots are paired whatever their names.
"""

from __future__ import annotations

from pathlib import Path

from . import diff, formula_file, pipeline, spec
from .errors import SpecError

MAX_FILE = 64 * 1024 * 1024


def side(path_text: str, options: pipeline.Options) -> dict[str, formula_file.FormulaFile]:
    path = Path(path_text)
    if path.is_dir():
        files = sorted(path.glob("*.formulas")) or sorted(path.glob("*/*.formulas"))
        if not files:
            raise SpecError("no <robot>.formulas here, nor in its subdirectories "
                            "(run `kinegen generate` first)", file=path_text)
        return {f.stem: _read(f) for f in files}
    if path.suffix == ".formulas":
        return {path.stem: _read(path)}
    if path.suffix in (".yaml", ".yml"):
        robot = spec.load(path_text)
        files = pipeline.run(robot, options).files
        name = f"{robot.name}.formulas"
        return {robot.name: formula_file.read(files[name], path_text)}
    if not path.exists():
        raise SpecError("no such file or directory", file=path_text)
    raise SpecError("expected a robot file (.yaml), a .formulas file or a directory",
                    file=path_text)


def _read(path: Path) -> formula_file.FormulaFile:
    if path.stat().st_size > MAX_FILE:
        raise SpecError(f"file is larger than {MAX_FILE} bytes", file=str(path))
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(f"cannot read: {exc}", file=str(path)) from None
    return formula_file.read(text, str(path))


def check_functions(only, sides) -> None:
    """`--only` names must be functions of at least one side's files."""
    known = {label.split(".")[0] for files in sides for f in files.values() for label in f.entries}
    unknown = sorted(set(only or ()) - known)
    if unknown:
        raise SpecError(f"no function {', '.join(unknown)} in these formula files; "
                        f"they have {', '.join(sorted(known))}", file="(command line)", field="--only")


def pairs(old: dict, new: dict) -> tuple[list, list[str], list[str]]:
    """(paired (old, new) files, robots only in old, robots only in new)."""
    if len(old) == 1 and len(new) == 1:
        return [(next(iter(old.values())), next(iter(new.values())))], [], []
    both = [(old[n], new[n]) for n in sorted(old) if n in new]
    return both, sorted(set(old) - set(new)), sorted(set(new) - set(old))


def _where(v: diff.Verdict) -> str:
    q = ", ".join(f"{x:.3f}" for x in v.where)
    return f"at q = ({q})"


def _detail(v: diff.Verdict) -> str:
    if v.status == diff.EQUIVALENT:
        if v.how == "symbolic":
            return "proved symbolically"
        return (f"numerically: max |deviation| {v.deviation:.1e} over {diff.SAMPLES} "
                f"random configurations (no symbolic proof)")
    if v.status == diff.CHANGED:
        proof = "exact normal forms differ; " if v.how == "symbolic" else ""
        return f"{proof}max |deviation| {v.deviation:.3e} {_where(v)}"
    return ""


def _summary(d: diff.RobotDiff) -> str:
    return (f"{len(d.verdicts)} entries: {d.count(diff.IDENTICAL)} identical, "
            f"{d.count(diff.EQUIVALENT)} equivalent ({d.count(diff.EQUIVALENT, 'symbolic')} "
            f"symbolically, {d.count(diff.EQUIVALENT, 'numeric')} numerically), "
            f"{d.count(diff.CHANGED)} changed, {d.count(diff.ADDED)} added, "
            f"{d.count(diff.REMOVED)} removed")


def _shown(d: diff.RobotDiff, show_all: bool):
    order = (diff.CHANGED, diff.REMOVED, diff.ADDED, diff.EQUIVALENT, diff.IDENTICAL)
    chosen = [v for v in d.verdicts if show_all or v.status != diff.IDENTICAL]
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
