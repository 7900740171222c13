"""Talos and the G1 walk closed loop in both modes (issue 20): a short forward walk of each robot, under joint
position control and under the torque QP, against the goals of the issue (0 falls, CoM RMS <= 2 mm position /
<= 1 mm torque, landing <= 5 mm). The long walks (scenarios/robots/) are in CI's regression (tests/baselines/)."""

from __future__ import annotations

import pytest

from wpgen.loop.closed_loop import simulate
from wpgen.scenario import parse_scenario

WALK = """
name: {robot}_short_walk
robot: {robot}
duration: {duration}
reference:
  kind: joystick
  keyframes:
    - {{t: 0.0, x: 0.0, y: 0.0}}
    - {{t: 0.5, x: 1.0, y: 0.0}}
    - {{t: {release}, x: 0.0, y: 0.0}}
"""

WALKS = {"talos": (7.0, 2.5), "g1": (6.0, 2.0)}
"""(duration [s], joystick release [s]) per robot: two or three steps at the robot's own pace (Talos' t_min 1.7 s,
the G1's 1.5 s) and the closing step, then standing."""

GOALS = {"position": 2e-3, "torque": 1e-3}
"""CoM RMS goal [m] per mode (issue 20)."""


@pytest.mark.parametrize("mode", ["position", "torque"])
@pytest.mark.parametrize("robot", ["talos", "g1"])
def test_robot_walks_closed_loop(robot: str, mode: str) -> None:
    duration, release = WALKS[robot]
    scenario = parse_scenario(WALK.format(robot=robot, duration=duration, release=release), f"<{robot} walk>")
    result = simulate(scenario, mode)
    info = result.info
    assert info["completed"] and not info["fell"], info.get("fall_reason")
    metrics = info["metrics"]
    assert metrics["landings"] >= 2
    assert metrics["com_rms"] <= GOALS[mode]
    assert metrics["foot_landing_error_max"] <= 5e-3
