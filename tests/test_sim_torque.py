"""Closed-loop walking in MuJoCo under the torque QP (issue 9): planner, MPC and QP in the loop, the planner
correcting the feet from their measured poses."""

from __future__ import annotations

import numpy as np
import pytest

from wpgen.scenario import parse_scenario
from wpgen.sim.runner import simulate

WALK = """
name: torque_walk
robot: icub
duration: 9.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 0.5, x: 1.0, y: -0.3}
    - {t: 4.0, x: 0.0, y: 0.0}
"""


@pytest.fixture(scope="module")
def walk():
    return simulate(parse_scenario(WALK, "<walk>"), "torque")


def test_torque_walk_tracks_the_plan(walk) -> None:
    info = walk.info
    assert info["mode"] == "torque" and info["completed"] and not info["fell"]
    metrics = info["metrics"]
    assert metrics["landings"] >= 2
    assert metrics["com_rms"] < 1e-3  # goal 0.5 mm, acceptance 5 mm
    assert metrics["foot_landing_error_max"] < 5e-3 and metrics["foot_landing_yaw_error_max"] < 0.01
    assert metrics["zmp_margin_min"] > 0.0
    counts = info["controller"]["qp"]["counts"]
    assert counts.get("held", 0) == 0


def test_torques_are_finite_and_within_the_effort_limits(walk) -> None:
    taus = walk.frame[[c for c in walk.frame.columns if c.startswith("tau_")]].to_numpy()
    assert np.isfinite(taus).all()
    legs = walk.frame[[c for c in walk.frame.columns if c.startswith("tau_") and ("hip" in c or "knee" in c or "ankle" in c)]]
    assert np.abs(legs.to_numpy()).max() <= 55.5 + 1e-6


def test_the_planner_replans_from_the_measured_feet(walk) -> None:
    corrections = walk.info["feet_corrections"]
    assert len(corrections) >= 2
    for c in corrections:  # the desired footholds moved to where the feet really are (sub-millimetre here)
        for foot in ("left", "right"):
            planned, measured = np.array(c["planned"][foot]), np.array(c["measured"][foot])
            assert np.linalg.norm(planned[:2] - measured[:2]) < 5e-3
    assert any(np.linalg.norm(np.array(c["planned"]["left"][:2]) - np.array(c["measured"]["left"][:2])) > 1e-6
               for c in corrections)


def test_ik_feedback_is_refused_in_torque_mode() -> None:
    from wpgen.errors import InputError

    with pytest.raises(InputError, match="torque mode takes none .* or mpc-blend"):
        simulate(parse_scenario(WALK, "<walk>"), "torque", feedback="ik")


def test_a_faster_qp_walks_and_a_period_off_the_physics_grid_is_refused() -> None:
    from wpgen.errors import InputError

    text = WALK.replace("duration: 9.0", "duration: 9.0\ncontroller: {torque_qp_period: 0.005}")
    result = simulate(parse_scenario(text, "<walk>"), "torque")
    assert result.info["completed"] and result.info["metrics"]["com_rms"] < 1e-3
    assert result.info["controller"]["qp"]["counts"]["solved"] >= 2 * 900  # two QPs per 10 ms tick
    with pytest.raises(InputError, match="torque_qp_period"):
        simulate(parse_scenario(WALK.replace("duration: 9.0", "duration: 9.0\ncontroller: {torque_qp_period: 0.003}"),
                                "<walk>"), "torque")
