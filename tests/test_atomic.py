"""Output is replaced atomically: killed at any moment (SIGKILL), a run leaves each
robot's directory complete, old or new, never partial or missing."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from conftest import ROOT

if not hasattr(signal, "SIGKILL"):
    pytest.skip("needs SIGKILL", allow_module_level=True)

LOOP = r"""
import sys
sys.path.insert(0, sys.argv[1])
from generator.output import write_directory
versions = [{f"f{k}.txt": (v * 200_000) for k in range(6)} for v in ("A", "B")]
print("ready", flush=True)
i = 0
while True:
    write_directory(sys.argv[2], versions[i % 2])
    i += 1
"""


def _state(directory) -> str:
    files = sorted(p.name for p in directory.iterdir())
    assert files == [f"f{k}.txt" for k in range(6)], files
    texts = {(directory / name).read_text() for name in files}
    assert len(texts) == 1, "a mix of two versions"
    text = texts.pop()
    assert text in ("A" * 200_000, "B" * 200_000), "a partial file"
    return text[0]


def test_killed_writer_leaves_a_complete_directory(tmp_path):
    target = tmp_path / "robot"
    rng = np.random.default_rng(9)
    seen = set()
    for _ in range(25):
        proc = subprocess.Popen([sys.executable, "-c", LOOP, str(ROOT), str(target)],
                                stdout=subprocess.PIPE, text=True)
        assert proc.stdout.readline().strip() == "ready"
        time.sleep(rng.uniform(0.02, 0.3))
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        if target.exists():
            seen.add(_state(target))
        else:
            assert not seen, "the directory disappeared after it had been written"
    assert seen == {"A", "B"}, seen     # the kills landed in both phases


def test_killed_generation_leaves_the_previous_output(tmp_path):
    out = tmp_path / "out"
    robots = sorted(str(p) for p in (ROOT / "robots").glob("*.yaml"))
    subprocess.run([sys.executable, "-m", "generator", "generate", *robots, "--out", str(out)],
                   cwd=ROOT, check=True, capture_output=True)
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    rng = np.random.default_rng(10)
    for _ in range(4):
        proc = subprocess.Popen([sys.executable, "-m", "generator", "generate", *robots,
                                 "--out", str(out)], cwd=ROOT, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.5, 3.0))
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*")
                 if p.is_file() and not p.parts[len(out.parts)].startswith(".")}
        assert after == before     # same generator, same input: same bytes, all present
    # The next complete run removes what the killed ones left beside the directories.
    subprocess.run([sys.executable, "-m", "generator", "generate", *robots, "--out", str(out)],
                   cwd=ROOT, check=True, capture_output=True)
    assert sorted(p.name for p in out.iterdir()) == sorted(p.stem for p in (ROOT / "robots").glob("*.yaml"))
