"""Closed-loop walking in MuJoCo under the torque QP (issue 9): planner, MPC and QP in the loop, the planner
correcting the feet from their measured poses."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from wpgen.control.state import pinocchio_state
from wpgen.control.torque_qp import TORQUE_LIMIT_TOLERANCE, TorqueQp
from wpgen.control.torque_types import FootReference, TorqueReference
from wpgen.loop.closed_loop import simulate
from wpgen.params import ControllerParams, build_params
from wpgen.robot import load_robot
from wpgen.scenario import parse_scenario
from wpgen.sim.measure import Sensors
from wpgen.sim.mujoco_model import load_scene, mujoco_index, standing_state, use_actuators
from wpgen.timing import CONTROLLER_MODULES

WALK = """
name: torque_walk
robot: icub
plant: {sensors: ideal}   # the ideal world: the deterministic loop's figures (tests/test_loop.py: the icub world)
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
    # flat loaded feet, the CoP well inside the soles and on the planned ZMP (today: 0.5 mrad, 0.2 %, 4 mm, 22 mm)
    assert metrics["foot_tilt_max"] < 0.002 and metrics["cop_edge_fraction"] < 0.03
    assert metrics["cop_zmp_rms"] < 0.01 and metrics["cop_zmp_max"] < 0.05
    counts = info["controller"]["qp"]["counts"]
    assert counts.get("held", 0) == 0


def test_the_qp_solution_itself_keeps_within_the_torque_limits(walk) -> None:
    """The QP's own solution, before it is clipped to the limits (MuJoCo would clamp ``qfrc_actuator`` anyway)."""
    taus = walk.frame[[c for c in walk.frame.columns if c.startswith("tau_")]].to_numpy()
    assert np.isfinite(taus).all()
    metrics = walk.info["metrics"]
    assert metrics["torque_clipped_ticks"] == 0 and metrics["torque_excess_max"] <= TORQUE_LIMIT_TOLERANCE
    assert walk.info["controller"]["qp"]["limits"]["clipped_solves"] == 0


def test_a_qp_without_its_torque_limits_is_counted_as_clipped(monkeypatch: pytest.MonkeyPatch) -> None:
    """The counters can fail: with 5 N m limits a standing robot needs more; with the limits the QP keeps
    within them, without them (a QP built to break it) its solution exceeds them, counted, and is clipped."""
    robot = load_robot("icub")
    model = load_scene(robot)
    use_actuators(model, "torque")
    params = dataclasses.replace(build_params(ControllerParams, robot.defaults["controller"]), torque_max=5.0)
    qp = TorqueQp(robot, params)
    data = mujoco.MjData(model)
    data.qpos[:] = standing_state(robot, model)
    q, v = pinocchio_state(Sensors(model, data, mujoco_index(robot, model)).read())
    terms = qp.dynamics.compute(q, v)
    depth = np.array([0.0, 0.0, qp.dynamics.depth])
    feet = {}
    for foot in ("left", "right"):
        frame = terms.feet[foot]
        feet[foot] = FootReference(pose=np.array([*(frame.position - depth),
                                                  np.arctan2(frame.rotation[1, 0], frame.rotation[0, 0])]))
    ref = TorqueReference(com=terms.com, com_vel=np.zeros(3), com_acc=np.zeros(3), left=feet["left"],
                          right=feet["right"], left_load=0.5, posture=q[7:].copy())
    loaded = {"left": 160.0, "right": 160.0}
    held = qp.solve(q, v, ref, loaded)
    assert held.torque_excess <= TORQUE_LIMIT_TOLERANCE and qp.clipped_solves == 0

    def without_torque_limits(feet_in_contact, margin=None):  # eq. 27 only: the torque bounds at +-inf
        A, b, lower, upper = TorqueQp._inequalities(qp, feet_in_contact, margin)
        return A, b, np.full_like(lower, -np.inf), np.full_like(upper, np.inf)

    monkeypatch.setattr(qp, "_inequalities", without_torque_limits)
    qp._solvers.clear()
    broken = qp.solve(q, v, ref, loaded)
    assert broken.torque_excess > 1.0 and qp.clipped_solves == 1 and qp.excess_max == broken.torque_excess
    assert np.abs(broken.tau).max() <= 5.0 + 1e-9  # what is applied is still clipped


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
    # each module is timed where it runs: the second QP of each tick is "qp" (and "qp_model"), not "physics"
    timings = result.info["timings"]
    ticks = timings["tick"]["count"]
    assert ticks == 900
    assert timings["qp"]["count"] == timings["qp_model"]["count"] == 2 * ticks
    assert timings["physics"]["count"] == 2 * ticks  # one per QP period: the MuJoCo steps alone
    assert timings["ik_posture"]["count"] == timings["mpc"]["count"] == ticks and "ik" not in timings
    inside = sum(timings[m]["total"] for m in (*CONTROLLER_MODULES, "physics") if m in timings)
    assert inside <= timings["tick"]["total"] + 1e-6  # disjoint parts of the tick
    with pytest.raises(InputError, match="torque_qp_period"):
        simulate(parse_scenario(WALK.replace("duration: 9.0", "duration: 9.0\ncontroller: {torque_qp_period: 0.003}"),
                                "<walk>"), "torque")
