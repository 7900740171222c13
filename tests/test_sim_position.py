"""Closed-loop walking in MuJoCo under position control (issue 8): it walks, it tracks, it falls when pushed hard,
and an interrupted run still writes what it simulated."""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pinocchio as pin
import pytest
from typer.testing import CliRunner

from wpgen.cli import app
from wpgen.errors import InputError
from wpgen.robot import load_robot
from wpgen.scenario import parse_scenario
from wpgen.sim.runner import simulate

ROOT = Path(__file__).resolve().parent.parent

WALK = """
name: short_steps
robot: icub
duration: 7.0
reference:
  kind: steps
  count: 2
  length: 0.08
  duration: 1.3
  double_support: 0.4
  turn: 0.0
"""

STAND = """
name: pushed_over
robot: icub
duration: 3.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
pushes:
  - {t: 0.5, body: chest, force: [0, 600, 0], duration: 0.3}
"""


@pytest.fixture(scope="module")
def walk():
    return simulate(parse_scenario(WALK, "<walk>"), "position")


def test_short_walk_closed_loop_tracks_the_plan(walk) -> None:
    info, frame = walk.info, walk.frame
    assert info["completed"] and not info["fell"] and info["t_fall"] is None
    assert len(frame) == 701 and np.allclose(np.diff(frame["t"]), 0.01)
    metrics = info["metrics"]
    assert metrics["com_rms"] < 2e-3  # goal 1 mm, acceptance 5 mm
    assert metrics["landings"] >= 2 and metrics["foot_landing_error_max"] < 0.01
    assert metrics["zmp_margin_min"] > -1e-3  # the measured CoP stays on the measured feet
    assert info["controller"]["ik_held_last_command"] == 0
    assert abs(frame[["lfoot_fz", "rfoot_fz"]].sum(axis=1).mean() - 33.06 * 9.81) < 15.0


def test_measured_columns_are_one_physical_state(walk) -> None:
    """Forward kinematics (Pinocchio) of the measured base pose and joints gives the measured CoM and soles."""
    robot = load_robot("icub")
    model, data = robot.model, robot.model.createData()
    for k in (0, 150, 300, 450, 700):
        row = walk.frame.iloc[k]
        quat = np.array([row.base_qx, row.base_qy, row.base_qz, row.base_qw])
        q = robot.q_from_joints(np.array([row.base_x, row.base_y, row.base_z]), quat, row[[f"q_{j}" for j in robot.joints]].to_numpy(float))
        com = pin.centerOfMass(model, data, q)
        pin.updateFramePlacements(model, data)
        assert np.linalg.norm(com - row[["com_x", "com_y", "com_z"]].to_numpy(float)) < 1e-6
        sole = data.oMf[model.getFrameId("l_sole")]
        assert np.linalg.norm(sole.translation - row[["lfoot_x", "lfoot_y", "lfoot_z"]].to_numpy(float)) < 1e-6
        assert abs(math.atan2(sole.rotation[1, 0], sole.rotation[0, 0]) - row.lfoot_yaw) < 1e-6


def test_open_loop_tracks_worse_than_the_ik_correction(walk) -> None:
    open_loop = simulate(parse_scenario(WALK, "<walk>"), "position", feedback="none")
    assert open_loop.info["completed"]
    assert open_loop.info["metrics"]["com_rms"] > 2.0 * walk.info["metrics"]["com_rms"]


def test_a_hard_push_is_detected_as_a_fall() -> None:
    result = simulate(parse_scenario(STAND, "<stand>"), "position")
    info = result.info
    assert info["fell"] and not info["completed"]
    assert 0.5 < info["t_fall"] < 3.0 and info["fall_reason"]
    assert len(result.frame) == round(info["t_fall"] / 0.01) + 1  # everything up to the fall is kept


def test_stop_request_ends_early_with_completed_false() -> None:
    ticks = iter(range(10_000))
    result = simulate(parse_scenario(WALK, "<walk>"), "position", should_stop=lambda: next(ticks) >= 50)
    assert result.info["interrupted"] and not result.info["completed"] and not result.info["fell"]
    assert len(result.frame) == 51


def test_unknown_push_body_is_bad_input() -> None:
    text = STAND.replace("body: chest", "body: tail")
    with pytest.raises(InputError, match="no body 'tail'.*valid: .*chest"):
        simulate(parse_scenario(text, "<stand>"), "position")


def test_cli_simulate_writes_the_contract_files(tmp_path: Path) -> None:
    scenario = tmp_path / "short_steps.yaml"
    scenario.write_text(WALK)
    run = tmp_path / "run"
    result = CliRunner().invoke(app, ["simulate", str(scenario), "--mode", "position", "--out", str(run), "--quiet"])
    assert result.exit_code == 0, result.output
    info = json.loads((run / "sim_position.json").read_text())
    for key in ("mode", "completed", "fell", "t_fall", "real_time_factor", "metrics", "timings"):
        assert key in info
    frame = pd.read_parquet(run / "sim_position.parquet")
    for column in ("t", "com_x", "com_ref_x", "lfoot_yaw", "rfoot_ref_yaw", "lfoot_fz", "rfoot_fz", "cop_x", "cop_y",
                   "base_qw", "q_l_knee", "tau_l_knee"):
        assert column in frame.columns
    # the run folder is reused when it is up to date, and simulated in place when given
    again = CliRunner().invoke(app, ["simulate", str(run), "--mode", "position", "--quiet", "--feedback", "none"])
    assert again.exit_code == 0, again.output
    assert json.loads((run / "sim_position.json").read_text())["feedback"] == "none"


def test_view_without_display_says_so(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    run = tmp_path / "run"
    run.mkdir()
    (run / "sim_position.parquet").write_bytes(b"")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    result = CliRunner().invoke(app, ["view", str(run)])
    assert result.exit_code == 1
    assert "needs a display" in result.output


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="waits on /proc to see the simulation start")
def test_sigterm_writes_a_valid_partial_output(tmp_path: Path) -> None:
    scenario = tmp_path / "long.yaml"
    scenario.write_text(WALK.replace("duration: 7.0", "duration: 60.0").replace("count: 2", "count: 30"))
    run = tmp_path / "run"
    child = subprocess.Popen([sys.executable, "-m", "wpgen", "simulate", str(scenario), "--out", str(run), "--quiet"],
                             cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while not (run / "meta.json").exists():  # planned: the simulation starts next
            assert child.poll() is None and time.monotonic() < deadline, child.communicate()
            time.sleep(0.05)
        time.sleep(5.0)
        child.send_signal(signal.SIGTERM)
        _, stderr = child.communicate(timeout=120)
    finally:
        child.kill()
    assert child.returncode == 143, stderr
    assert not (run / "sim_position.json").exists()  # an interrupted run is written beside a complete one, never over it
    info = json.loads((run / "sim_position.partial.json").read_text())
    assert info["completed"] is False and info["interrupted"] is True
    frame = pd.read_parquet(run / "sim_position.partial.parquet")
    assert 1 <= len(frame) < 6001 and math.isclose(frame["t"].iloc[-1], info["simulated_time"])


def test_cli_push_bisects_the_force(tmp_path: Path) -> None:
    scenario = tmp_path / "short_steps.yaml"
    scenario.write_text(WALK)
    result = CliRunner().invoke(app, ["push", str(scenario), "--phase", "single", "--high", "400", "--tolerance", "100"])
    assert result.exit_code == 0, result.output
    assert "position (ik), single support" in result.output and "survives 0.0 N, falls at 100.0 N; 3 simulations" in result.output
