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
from short_walk import short_steps
from typer.testing import CliRunner

from wpgen.cli import app
from wpgen.errors import InputError
from wpgen.loop.closed_loop import simulate
from wpgen.robot import load_robot
from wpgen.scenario import parse_scenario

ROOT = Path(__file__).resolve().parent.parent

WALK = short_steps("short_steps")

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


@pytest.fixture(scope="module")
def soft_walk():
    """The same walk on soft position servos (kp 1000 instead of 10000): the stance joints sag under load."""
    return simulate(parse_scenario(WALK + "controller: {position_kp: 1000}\n", "<soft walk>"), "position")


FOOT_BOUNDS = {"foot_tilt_max": 0.006, "cop_edge_fraction": 0.15, "cop_zmp_rms": 0.015, "cop_zmp_max": 0.13}
"""Bounds [rad, -, m, m] on the measured feet and CoP of the short walk (today: 2.6 mrad, 11 %, 12 mm, 117 mm)."""


MAIN_BEFORE_ISSUE_17 = {"com_rms": 0.00045938947550538777, "com_max": 0.0010698582681704968,
                        "foot_landing_error_max": 0.001577023580608421, "cop_zmp_rms": 0.011525399600159162}
"""The walk's metrics computed by main's loop before the observation boundary (``wpgen/sim/runner.py`` at 7dd8493)."""


def test_ideal_sensing_on_the_ground_truth_is_the_loop_before_the_boundary(walk) -> None:
    """The ideal world (``plant.sensors: ideal``, whose ``controller.state_estimation: auto`` is ground_truth and
    whose delay is 0) reproduces the loop as it was (the estimator is not run: its est_ columns are NaN)."""
    info = walk.info
    assert (info["sensors"]["preset"], info["state_estimation"], info["delay"], info["seed"]) == ("ideal", "ground_truth", 0.0, 0)
    # issue 18: the ideal plant is the MJCF as built (plant_model.py), passed through its drives unchanged
    assert (info["plant"]["preset"], info["metrics"]["self_collisions"]) == ("ideal", 0)
    for key, value in MAIN_BEFORE_ISSUE_17.items():
        assert info["metrics"][key] == pytest.approx(value, rel=1e-9, abs=1e-12), key


def test_short_walk_closed_loop_tracks_the_plan(walk) -> None:
    info, frame = walk.info, walk.frame
    assert info["completed"] and not info["fell"] and info["t_fall"] is None
    assert len(frame) == 701 and np.allclose(np.diff(frame["t"]), 0.01)
    metrics = info["metrics"]
    assert metrics["com_rms"] < 2e-3  # goal 1 mm, acceptance 5 mm
    assert metrics["landings"] >= 2 and metrics["foot_landing_error_max"] < 0.01
    for name, bound in FOOT_BOUNDS.items():  # flat loaded feet, CoP off the edges and on the planned ZMP
        assert metrics[name] < bound, name
    assert info["controller"]["ik_held_last_command"] == 0
    assert abs(frame[["lfoot_fz", "rfoot_fz"]].sum(axis=1).mean() - 33.06 * 9.81) < 15.0


def test_soft_servos_break_the_feet_and_cop_bounds(soft_walk) -> None:
    """Every bound of FOOT_BOUNDS can fail: on sagging servos the loaded feet tilt (21 mrad), the CoP rides the
    sole edges (20 %) and leaves the planned ZMP (19 mm RMS, 143 mm at worst), while the robot still walks."""
    assert soft_walk.info["completed"]
    metrics = soft_walk.info["metrics"]
    for name, bound in FOOT_BOUNDS.items():
        assert metrics[name] > bound, name


def test_sole_tilt_is_the_sole_frame_roll_and_pitch(walk) -> None:
    """``lfoot_roll|pitch`` are the ZYX Euler angles of the sole frame (Pinocchio's l_sole at the measured state)."""
    robot = load_robot("icub")
    model, data = robot.model, robot.model.createData()
    frame = walk.frame
    assert (frame[["lfoot_roll", "lfoot_pitch", "rfoot_roll", "rfoot_pitch"]].abs().to_numpy() < 0.05).all()
    for k in (0, 150, 300):
        row = frame.iloc[k]
        quat = np.array([row.base_qx, row.base_qy, row.base_qz, row.base_qw])
        q = robot.q_from_joints(np.array([row.base_x, row.base_y, row.base_z]), quat,
                                row[[f"q_{j}" for j in robot.joints]].to_numpy(float))
        pin.framesForwardKinematics(model, data, q)
        R = data.oMf[model.getFrameId("r_sole")].rotation
        assert abs(math.atan2(R[2, 1], R[2, 2]) - row.rfoot_roll) < 1e-6
        assert abs(math.asin(-R[2, 0]) - row.rfoot_pitch) < 1e-6


def test_a_contact_between_two_measurements_is_a_fall(monkeypatch: pytest.MonkeyPatch) -> None:
    """The fall rule is checked after every physics step: a non-foot floor contact on one intermediate substep of
    a 10 ms period, gone at its end, still ends the run (reading the last substep once per tick missed it)."""
    from wpgen.params import ControllerParams, build_params
    from wpgen.sim.mujoco_index import standing_state
    from wpgen.sim.plant import MujocoPlant

    robot = load_robot("icub")
    plant = MujocoPlant(robot, "position", build_params(ControllerParams, robot.defaults["controller"]))
    qpos, b = standing_state(robot, plant.model), plant.index.base_qpos
    plant.start(qpos[b : b + 3], qpos[b + 3 : b + 7], qpos[plant.index.qpos], 0.0)
    assert plant.fall() is None
    chest = plant.body_id("chest")
    calls = iter(range(100))
    monkeypatch.setattr(plant.sensors, "floor_touched", lambda: next(calls) == 3)  # the 4th of 10 substeps
    monkeypatch.setattr(plant.sensors, "floor_touchers", lambda: np.array([chest]))
    plant.step_position(robot.nominal_posture, robot.nominal_posture)
    assert not plant.sensors.floor_touched()  # no such contact at the end of the period
    reason = plant.fall()
    assert reason is not None and "chest touched the floor" in reason and "0.004 s" in reason


def test_the_torque_bench_uses_the_simulation_fall_rule_and_landing_delay() -> None:
    import inspect

    from wpgen.bench import torque as bench
    from wpgen.loop.metrics import LANDING_DELAY

    assert inspect.signature(bench.landing_errors).parameters["settle"].default == LANDING_DELAY
    assert not hasattr(bench, "FALL_HEIGHT") and bench.FallMonitor is not None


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
    assert "position (ik), step adjustment off, single support" in result.output
    assert "survives 0.0 N (0.00 N s), falls at 100.0 N; 3 simulations" in result.output
