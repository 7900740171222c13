"""Signals end `wpgen plan` cleanly: exit 130 (SIGINT) or 143 (SIGTERM), one line, nothing half-written."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from wpgen.io import RunFiles, write_run

LONG = """
name: long_walk
robot: icub
duration: 600.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 1.0, x: 1.0, y: 0.0}
"""
ROOT = Path(__file__).resolve().parent.parent


def _catches(pid: int, sig: int) -> bool:
    """Whether process `pid` has a handler for `sig` (the SigCgt mask of /proc/PID/status)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigCgt:"):
            return bool(int(line.split()[1], 16) >> (sig - 1) & 1)
    return False


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs /proc to see when the handler is installed")
@pytest.mark.parametrize(("sig", "code", "message", "delay"), [
    (signal.SIGTERM, 143, "terminated (SIGTERM); nothing half-written was left", 0.5),
    # a signal that lands while modules are still being imported made the shutdown die of SIGINT (-2)
    # in one run out of three before the CLI exited directly: three landing times
    (signal.SIGINT, 130, "interrupted (SIGINT); nothing half-written was left", 0.3),
    (signal.SIGINT, 130, "interrupted (SIGINT); nothing half-written was left", 0.5),
    (signal.SIGINT, 130, "interrupted (SIGINT); nothing half-written was left", 0.7),
])
def test_signal_exit_code_and_previous_run_kept(tmp_path: Path, sig: int, code: int, message: str, delay: float) -> None:
    scenario = tmp_path / "long_walk.yaml"
    scenario.write_text(LONG)
    run = tmp_path / "run"
    write_run(run, RunFiles(pd.DataFrame({"x": [1.0]}), pd.DataFrame({"t": [0.0]}), {"scenario": "long_walk", "v": 1}))
    before = {p.name: p.read_bytes() for p in run.iterdir()}
    child = subprocess.Popen(
        [sys.executable, "-m", "wpgen", "plan", str(scenario), "--out", str(run)],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    try:
        deadline = time.monotonic() + 60
        while not _catches(child.pid, signal.SIGTERM):  # the CLI's handler is in place: the command has started
            assert child.poll() is None and time.monotonic() < deadline, child.communicate()
            time.sleep(0.05)
        time.sleep(delay)
        child.send_signal(sig)
        stdout, stderr = child.communicate(timeout=60)
    finally:
        child.kill()
    assert child.returncode == code, stderr
    assert stderr.strip().splitlines() == [message]
    assert stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["long_walk.yaml", "run"]
    assert {p.name: p.read_bytes() for p in run.iterdir()} == before
    assert json.loads((run / "meta.json").read_text())["v"] == 1
