#!/usr/bin/env python3
"""`kinegen import`, run on purpose: each vendored URDF chain (tests/data/urdf/) imported
in both conventions, its DH table's FK against Pinocchio on the raw file and on a copy
with the snaps written in, and against the tests' NumPy URDF product, at 1,000 q;
the worse convention is printed, with the bound the listed snaps allow and the time
of one import (self-check included).

    .venv/bin/python bench/urdf_import.py      (needs the test extra: pin)
"""

from __future__ import annotations

import pathlib
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "tests"), str(ROOT)]

import urdf_reference  # noqa: E402
from dh_reference import Robot  # noqa: E402
from test_urdf_import import DATA, REAL, _pin_fk, _qs  # noqa: E402
from generator.spec import urdf_import  # noqa: E402


def main() -> None:
    work = pathlib.Path(tempfile.mkdtemp())
    print(f"{'URDF':16s} {'n':>2s} {'snaps':>5s} {'pin, snapped':>12s} {'NumPy, snapped':>14s} "
          f"{'pin, raw':>9s} {'snap bound':>10s} {'import ms':>9s}")
    for name, base, tip, n in REAL:
        path = DATA / f"{name}.urdf"
        raw = urdf_reference.Chain(path, base, tip)
        snapped = urdf_reference.Chain(path, base, tip, snapped=True)
        copy = work / f"{name}_snapped.urdf"
        urdf_reference.snapped_copy(path, copy)
        qs = _qs(raw)
        want = {"pin, snapped": _pin_fk(copy, snapped, qs),
                "NumPy, snapped": np.array([snapped.fk(q) for q in qs]),
                "pin, raw": _pin_fk(path, raw, qs)}
        worst = dict.fromkeys(want, 0.0)
        for convention in ("modified", "standard"):
            start = time.perf_counter()
            imported = urdf_import.import_urdf(str(path), urdf_import.ImportOptions(
                base=base, tip=tip, convention=convention))
            elapsed = (time.perf_counter() - start) * 1000
            written = work / f"{name}_{convention}.yaml"
            written.write_text(imported.text)
            got = Robot(written).fk_batch(qs)
            for key, value in want.items():
                worst[key] = max(worst[key], float(np.abs(got - value).max()))
        print(f"{name:16s} {n:2d} {len(imported.snaps):5d} {worst['pin, snapped']:12.1e} "
              f"{worst['NumPy, snapped']:14.1e} {worst['pin, raw']:9.1e} {raw.snap_bound():10.1e} "
              f"{elapsed:9.0f}")


if __name__ == "__main__":
    main()
