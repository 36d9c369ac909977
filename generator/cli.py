"""`kinegen generate | check | validate`: the only writer of files.

Exit status: 0 success, 1 stale output (check) or a change in meaning (diff),
2 bad input, usage or an unwritable path, 3 an internal error.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import sys
import time
import traceback
from pathlib import Path

from . import __version__, pipeline, spec, stack
from .derive import geometry, kinematics, model
from .formulas import compare
from .commands import diff, draw, orphans
from .errors import SpecError
from .output import check_replaceable, lock, stale, write_directory, write_file


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="kinegen", description="DH tables to simplified, verified kinematics code.")
    parser.add_argument("--version", action="version", version=f"kinegen {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for name, help_text in (("generate", "derive and write code for each robot"),
                            ("check", "exit 1 with a diff when the output is stale or holds orphaned files"),
                            ("report", "write only DIR/<name>/<name>.md, the formulas "
                                       "in the chapter's notation")):
        cmd = sub.add_parser(name, help=help_text)
        cmd.add_argument("robots", nargs="+", metavar="ROBOT.yaml|ROBOT.urdf")
        cmd.add_argument("--out", default="generated", metavar="DIR",
                         help="output root; each robot gets DIR/<name>/ (default: generated)")
        cmd.add_argument("--params", choices=pipeline.PARAM_MODES, default="const",
                         help="const: parameters as constants in the code (default); "
                              "struct: a const parameter struct argument, for calibration")
        cmd.add_argument("--renaud", metavar="I,H", type=_pair,
                         help="frames (i, h) of Renaud's factor iJ_{n,h} (default: robot file, "
                              "else i = n/2, h = i + 1)")
        cmd.add_argument("--jacobian-frames", metavar="K,...", type=_indices,
                         help="link frames to emit the end-effector Jacobian in "
                              "(default: robot file, else Renaud's frame i)")
        cmd.add_argument("--ik-free", metavar="K", type=int,
                         help="a 7-joint arm's closed-form IK: the joint given as q_free "
                              "(1-based; default: chosen by the analysis)")
        cmd.add_argument("--quiet", action="store_true",
                         help="no progress lines on stderr (printed when stderr is a terminal "
                              "and the run takes more than 2 s)")
        _import_options(cmd, recorded=name == "check")
        if name != "report":
            cmd.add_argument("--stack", action="store_true",
                             help="state each C function's stack in the header, measured with "
                                  "arm-none-eabi-gcc -Os for a Cortex-M4F (float) and a Cortex-M7 "
                                  "(double)" + ("; default: as the output's .json records"
                                                if name == "check" else ""))
        if name == "generate":
            cmd.add_argument("--timings", action="store_true", help="print time per stage")
            cmd.add_argument("--force", action="store_true",
                             help="replace DIR/<name>/ even where it holds files kinegen did "
                                  "not write (they are deleted)")
    cmd = sub.add_parser("validate", help="check robot files without generating")
    cmd.add_argument("robots", nargs="+", metavar="ROBOT.yaml|ROBOT.urdf")
    _import_options(cmd)
    cmd = sub.add_parser(
        "diff", help="compare two versions' formulas entry by entry; exit 1 if any changed",
        description="OLD and NEW are each a robot file, a .formulas file, a robot's output "
                    "directory or an output root. Exit 0: nothing changed in meaning; "
                    "1: some entry changed, was added or removed; 2: bad input.")
    cmd.add_argument("old", metavar="OLD")
    cmd.add_argument("new", metavar="NEW")
    cmd.add_argument("--format", choices=("text", "markdown"), default="text")
    cmd.add_argument("--all", action="store_true", help="list identical entries too")
    cmd.add_argument("--only", metavar="FUNCTION,...", type=_names,
                     help="compare only these functions' entries (e.g. fk,jacobian)")
    cmd.add_argument("-o", "--output", metavar="FILE", help="write the report here, not stdout")
    cmd.add_argument("--renaud", metavar="I,H", type=_pair,
                     help="for a robot-file side (default: as the other side's .json records, "
                          "else as `generate`)")
    cmd.add_argument("--jacobian-frames", metavar="K,...", type=_indices,
                     help="for a robot-file side (default: as --renaud)")
    cmd = sub.add_parser(
        "convert", help="the same robot in the other DH convention (bTe(q) unchanged)",
        description="Writes ROBOT.yaml in the other convention: the rows' alpha and a move to "
                    "the neighbouring row, base and tool take up the rest, so bTe(q) is "
                    "identical; link frames, fk_0n and Jacobians in link frames change meaning.")
    cmd.add_argument("robot", metavar="ROBOT.yaml")
    cmd.add_argument("--to", required=True, choices=("standard", "modified"))
    cmd.add_argument("-o", "--output", metavar="OUT.yaml", help="default: stdout")
    cmd = sub.add_parser(
        "import", help="a URDF serial chain as a DH robot file",
        description="Writes the chain from --base to --tip of ROBOT.urdf as a kinegen robot "
                    "file: one DH row per revolute, continuous or prismatic joint, fixed joints "
                    "folded in, names and limits carried over; snaps listed on stderr.")
    cmd.add_argument("urdf", metavar="ROBOT.urdf")
    _import_options(cmd)
    cmd.add_argument("-o", "--output", metavar="OUT.yaml", help="default: stdout")
    cmd = sub.add_parser("draw", help="a PNG of the links and every DH frame at q")
    cmd.add_argument("robot", metavar="ROBOT.yaml")
    cmd.add_argument("--q", type=_numbers, metavar="Q1,Q2,...",
                     help="joint values, rad or m (default: all zero); a leading minus "
                          "needs --q=-0.5,...")
    cmd.add_argument("--deg", action="store_true", help="revolute values of --q in degrees")
    cmd.add_argument("-o", "--output", metavar="FILE", help="default: <name>_frames.png")
    return parser


def _import_options(cmd, recorded: bool = False) -> None:
    """--base, --tip, ... (None when not given: the defaults, or for `check` what the
    output's .json recorded)."""
    from .spec.urdf_import import SNAP_ANGLE, SNAP_LENGTH
    group = cmd.add_argument_group(
        "URDF input" + (" (default: as the output's .json records)" if recorded else ""))
    group.add_argument("--base", metavar="LINK", help="the chain's first link (default: the root)")
    group.add_argument("--tip", metavar="LINK",
                       help="the chain's last link (default: the single leaf below the base)")
    group.add_argument("--convention", choices=("modified", "standard"),
                       help="DH convention of the table (default: modified)")
    group.add_argument("--name", metavar="NAME",
                       help="robot name (default: the URDF's <robot name>, made valid)")
    group.add_argument("--snap-angle", metavar="RAD", type=_tolerance,
                       help=f"origin angles this close to a quarter turn become exact "
                            f"(default {SNAP_ANGLE:g}; 0: none)")
    group.add_argument("--snap-length", metavar="M", type=_tolerance,
                       help=f"lengths this close to 0 become 0 (default {SNAP_LENGTH:g}; 0: none)")


def _tolerance(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}")
    if not 0 <= value < 0.1:
        raise argparse.ArgumentTypeError(f"a tolerance in [0, 0.1), got {text!r}")
    return value


_IMPORT_KEYS = ("base", "tip", "convention", "name", "snap_angle", "snap_length")


def _import_options_of(args, recorded: dict | None = None):
    """The import options of the command line, else `recorded`, else the defaults."""
    from .spec.urdf_import import ImportOptions
    given = {k: getattr(args, k) for k in _IMPORT_KEYS if getattr(args, k, None) is not None}
    if not given and recorded:
        given = {k: v for k, v in recorded.items() if k in _IMPORT_KEYS}
    return ImportOptions(**given)


def _load_urdf(path: str, options) -> spec.RobotSpec:
    """A URDF as a robot spec, through the robot file `kinegen import` would write."""
    from .spec import urdf_import
    imported = urdf_import.import_urdf(path, options)
    for line in imported.notes:
        print(f"kinegen: note: {path}: {line}", file=sys.stderr)
    # Warnings name the lines of the robot file that `kinegen import` writes.
    return spec.load(path, imported.text.encode(), imported.sha256, shown=_imported_label(path))


def _imported_label(path: str) -> str:
    return f"{path} (as `kinegen import` writes it)"


def _urdf_options(path: str, args):
    """A URDF's import options: the command line's, for `check` else what the output's
    .json recorded, else the defaults."""
    recorded = None
    if args is not None and args.command == "check":
        recorded = _recorded_import(Path(args.out), path)
    return _import_options_of(args, recorded)


def _recorded_import(out: Path, urdf: str) -> dict | None:
    """The import options a URDF's output in `out` was generated with (its .json)."""
    import hashlib
    import json
    try:
        digest = hashlib.sha256(Path(urdf).read_bytes()).hexdigest()
    except OSError:
        return None
    for meta_path in sorted(out.glob("*/*.json")) if out.is_dir() else ():
        try:
            meta = json.loads(meta_path.read_text(encoding="utf-8"))
            if meta.get("source") == Path(urdf).name and meta.get("sha256") == digest:
                return dict(meta["overrides"].get("urdf") or {})
        except (OSError, ValueError, KeyError, TypeError, AttributeError):
            continue
    return None


def _recorded_stack(out: Path, name: str) -> bool:
    """Whether the robot's output in `out` states stack figures (its .json records it)."""
    import json
    try:
        meta = json.loads((out / name / f"{name}.json").read_text(encoding="utf-8"))
        return bool(meta["overrides"].get("stack"))
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return False


def _import(args) -> int:
    from .spec import urdf_import
    imported = urdf_import.import_urdf(args.urdf, _import_options_of(args))
    for line in imported.snaps:
        print(f"kinegen: snapped: {line}", file=sys.stderr)
    for line in imported.notes:
        print(f"kinegen: note: {line}", file=sys.stderr)
    return _write_text(imported.text, args.output)


def _numbers(text: str) -> tuple[float, ...]:
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}")
    if not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"joint values must be finite, got {text!r}")
    return values


def _names(text: str) -> frozenset[str]:
    names = frozenset(n.strip() for n in text.split(",") if n.strip())
    if not names:
        raise argparse.ArgumentTypeError("expected comma-separated function names")
    return names


def _indices(text: str) -> tuple[int, ...]:
    try:
        values = tuple(sorted({int(v) for v in text.split(",") if v.strip()}))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated frame indices, got {text!r}")
    if any(v < 0 for v in values):
        raise argparse.ArgumentTypeError("frame indices are 0..n")
    return values


def _pair(text: str) -> tuple[int, int]:
    values = tuple(int(v) for v in text.split(",")) if text.replace(",", "").isdigit() else ()
    if len(values) != 2:
        raise argparse.ArgumentTypeError(f"expected I,H (two frame indices), got {text!r}")
    return values


def _is_urdf(path: str) -> bool:
    return Path(path).suffix.lower() == ".urdf"


def _load_all(paths, args=None) -> list[spec.RobotSpec]:
    specs = []
    for path in paths:
        if not _is_urdf(path):
            specs.append(spec.load(path))
            continue
        specs.append(_load_urdf(path, _urdf_options(path, args)))
    for path, robot in zip(paths, specs):
        shown = _imported_label(path) if _is_urdf(path) else path
        for warning in robot.warnings + tuple(geometry.geometry_warnings(robot, shown)):
            print(f"kinegen: warning: {warning}", file=sys.stderr)
    seen = {}
    for path, robot in zip(paths, specs):
        if robot.name in seen:
            raise SpecError(f"robot name '{robot.name}' is also used by {seen[robot.name]}",
                            file=path, field="name")
        seen[robot.name] = path
    return specs


class _Progress:
    """Stage lines on stderr once a run has taken more than a moment, so a long one
    shows which robot and stage it is in; only where stderr is a terminal."""

    def __init__(self, quiet: bool):
        self.start = time.monotonic()
        self.after = float(os.environ.get("KINEGEN_PROGRESS_AFTER", "2"))
        self.on = not quiet and sys.stderr.isatty()

    def __call__(self, robot: str, stage: str) -> None:
        if self.on and time.monotonic() - self.start >= self.after:
            print(f"kinegen: {robot}: {stage}...", file=sys.stderr, flush=True)


def _diff(args) -> int:
    given = None
    if args.renaud or args.jacobian_frames:
        given = pipeline.Options(renaud=args.renaud, jacobian_frames=args.jacobian_frames)
    # A robot file is generated the way the other side's output was (its .json):
    # read the side that is not a robot file first.
    if Path(args.old).suffix.lower() in (".yaml", ".yml", ".urdf"):
        new = diff.side(args.new, given)
        old = diff.side(args.old, given, new.options)
    else:
        old = diff.side(args.old, given)
        new = diff.side(args.new, given, old.options)
    diff.check_functions(args.only, (old, new))
    paired, only_old, only_new = diff.pairs(old, new)
    results = [compare.compare(a, b, args.only) for a, b in paired]
    render = diff.markdown if args.format == "markdown" else diff.text
    report = render(results, only_old, only_new, args.all)
    status = 1 if diff.meaningful(results, only_old, only_new) else 0
    _PIPE_STATUS[0] = status
    if args.output:
        write_file(Path(args.output), report)
    else:
        sys.stdout.write(report)
    return status


def _draw(args) -> int:
    robot = _load_all([args.robot], args)[0]
    q = args.q if args.q is not None else (0.0,) * robot.ndof
    if len(q) != robot.ndof:
        raise SpecError(f"--q has {len(q)} values; '{robot.name}' has {robot.ndof} joints",
                        file="(command line)", field="--q")
    if args.deg:
        q = tuple(math.radians(v) if j.revolute else v for v, j in zip(q, robot.joints))
    for value, joint in zip(q, robot.joints):
        if joint.limits and not joint.limits[0] <= value <= joint.limits[1]:
            print(f"kinegen: warning: joint {joint.index} '{joint.name}' at {value:.6g} is "
                  f"outside its limits [{joint.limits[0]:.6g}, {joint.limits[1]:.6g}] "
                  f"({'rad' if joint.revolute else 'm'})", file=sys.stderr)
    target = Path(args.output or f"{robot.name}_frames.png")
    if target.suffix.lower() != ".png":
        raise SpecError("the picture is a PNG: name the file *.png", file="(command line)",
                        field="-o")
    write_file(target, draw.png(robot, q))
    print(f"wrote {target}")
    return 0


def _write_text(text: str, output: str | None) -> int:
    if output:
        target = Path(output)
        if not target.parent.is_dir():
            raise SpecError(f"directory {target.parent} does not exist", file=output, field="-o")
        write_file(target, text)
        print(f"wrote {target}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0


def _convert(args) -> int:
    from .spec import convert
    text = convert.convert(args.robot, args.to)
    return _write_text(text, args.output)


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        return _run(args)
    except SpecError as exc:
        print(f"kinegen: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        raise
    except OSError as exc:        # an output path that cannot be written, a file gone
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"kinegen: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except Exception:             # never exit 1, which means "stale" or "changed"
        try:
            traceback.print_exc()
            print("kinegen: internal error (a bug in kinegen; please report it with the input)",
                  file=sys.stderr)
        except BaseException:     # out of memory again while reporting it: still exit 3
            pass
        return 3


def _run(args) -> int:
    if args.command in ("diff", "draw", "convert", "import"):
        return {"diff": _diff, "draw": _draw, "convert": _convert,
                "import": _import}[args.command](args)
    specs = _load_all(args.robots, args)
    if args.command == "validate":
        for robot in specs:
            pipeline.check_size(robot, kinematics.derive(model.build(robot)))
            print(f"ok: {robot.source_name}: '{robot.name}', {robot.ndof} joints, "
                  f"{robot.convention} DH")
        return 0
    options = pipeline.Options(params=args.params, renaud=args.renaud,
                               jacobian_frames=args.jacobian_frames, ik_free=args.ik_free)
    for robot in specs:
        pipeline.check_options(robot, options, "the command line")
    per_robot = [options] * len(specs)
    for k, robot in enumerate(specs):
        recorded = args.command == "check" and _recorded_stack(Path(args.out), robot.name)
        if getattr(args, "stack", False) or recorded:
            per_robot[k] = dataclasses.replace(options, stack=True)
            # missing: exit 2 before any work
            stack.compiler_version(*(("the stack figures it records (--stack)", str(Path(args.out) / robot.name / f"{robot.name}.json"))
                                     if recorded and not args.stack else ("--stack", robot.source_name)))
    for k, path in enumerate(args.robots):
        if _is_urdf(path):      # recorded in the .json, for check and diff
            chosen = _urdf_options(path, args).recorded()
            per_robot[k] = dataclasses.replace(per_robot[k], urdf=tuple(sorted(chosen.items())))
    start = time.perf_counter()
    progress = _Progress(args.quiet)
    results = [pipeline.run(robot, o, progress) for robot, o in zip(specs, per_robot)]
    elapsed = time.perf_counter() - start
    out = Path(args.out)
    if args.command == "report":
        for robot in specs:
            target = out / robot.name
            if target.is_symlink() or (target.exists() and not target.is_dir()):
                raise SpecError("is not a robot's output directory (a symbolic link or a "
                                "file): kinegen does not write into it", file=str(target))
        with lock(out):
            for robot, result in zip(specs, results):
                name = f"{robot.name}.md"
                write_file(out / robot.name / name, result.files[name])
                print(f"wrote {out / robot.name / name}")
        return 0
    if args.command == "check":
        lines, any_stale = [], False
        for robot, result in zip(specs, results):
            diffs = stale(out / robot.name, result.files)
            any_stale = any_stale or bool(diffs)
            if diffs:
                lines += [f"stale: {out / robot.name} differs from {robot.source_name}:\n", *diffs]
            else:
                lines.append(f"up to date: {out / robot.name}\n")
        found = orphans.find(out, {r.name: set(res.files) for r, res in zip(specs, results)},
                             [(Path(p), r.name) for p, r in zip(args.robots, specs)])
        lines += [f"{line}\n" for line in found]
        status = 1 if found or any_stale else 0
        _PIPE_STATUS[0] = status          # known before printing: `| head` cannot hide it
        sys.stdout.writelines(lines)
        return status
    protect = [Path(p) for p in args.robots]
    # Every robot checked before anything is written or created (exit 2 changes
    # nothing), and again under the lock as each is written.
    for robot, result in zip(specs, results):
        check_replaceable(out / robot.name, result.files, protect, args.force)
    with lock(out):
        for robot, result in zip(specs, results):
            write_directory(out / robot.name, result.files, protect, args.force)
            print(f"wrote {out / robot.name}/ ({', '.join(sorted(result.files))})")
            if args.timings:
                stages = ", ".join(f"{k} {v * 1000:.1f} ms" for k, v in result.timings.items())
                print(f"  {stages}")
    if args.timings:
        print(f"total generation {elapsed * 1000:.1f} ms for {len(specs)} robot(s)")
    return 0


# What a closed pipe exits with: 0, or the verdict of check / diff once it is known.
_PIPE_STATUS = [0]


def entry() -> int:
    """The console script: a closed pipe (`kinegen validate ... | head`) is not an error,
    but `kinegen check ... | head` still exits 1 for stale output."""
    try:
        return main()
    except BrokenPipeError:
        sys.stderr.close()
        return _PIPE_STATUS[0]
    except KeyboardInterrupt:
        return 130
    except SystemExit:
        raise                     # argparse's usage errors: exit 2
    except BaseException:         # whatever escaped main's handlers: never 1 ("stale")
        return 3


if __name__ == "__main__":
    sys.exit(entry())
