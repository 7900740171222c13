"""Foot damping (controller.foot_damping): the ankle admittance on the measured CoP of each stance foot.

Unit level on a hand-made state: a CoP at the sole's edge turns the sole so as to lift that edge (the ankle lets go
of the torque that loads it, the CoP moves back); the offset is bounded and leaks back to zero without load. Walk
level: with the option off (whatever its gains) the position loop is main's, with it on the ankles are regulated.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
import pytest
from short_walk import short_steps

from wpgen.architecture import BodyReferences
from wpgen.control.foot_damping import FootDamping, FootDampingGains, ankle_map, desired_zmp
from wpgen.robot import load_robot

RIGHT = np.array([0.0, -0.07, 0.0, 0.0])
"""The right sole's pose (x, y, z, yaw) [m, rad] of the hand-made states; the left one mirrors it."""


@dataclass
class Contact:
    fz: float
    loaded: bool
    cop: np.ndarray


@dataclass
class State:
    contacts: dict
    lfoot: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.07, 0.0, 0.0]))
    rfoot: np.ndarray = field(default_factory=lambda: RIGHT.copy())
    com: np.ndarray = field(default_factory=lambda: np.array([0.02, -0.06, 0.52]))
    com_vel: np.ndarray = field(default_factory=lambda: np.zeros(3))


def refs(left_contact: bool = False, right_contact: bool = True) -> BodyReferences:
    """Right single support (default), the MPC's CoM (and so its ZMP) 2 cm ahead of the right sole's origin."""
    return BodyReferences(k=0, t=0.0, com=np.array([0.02, -0.06, 0.52]), com_vel=np.zeros(3), com_acc=np.zeros(3),
                          lfoot=np.array([0.0, 0.07, 0.0, 0.0]), rfoot=RIGHT.copy(), lfoot_contact=left_contact,
                          rfoot_contact=right_contact, left_load=0.0)


def stance(cop_xy: tuple[float, float], fz: float = 320.0) -> State:
    """The right foot carrying fz [N] with its CoP at cop_xy [m] (world), the left foot in the air."""
    return State({"left": Contact(0.0, False, np.array([math.nan, math.nan])),
                  "right": Contact(fz, True, np.array(cop_xy, float))})


@pytest.fixture(scope="module")
def robot():
    return load_robot("icub")


def sole_rotation(robot, foot: str, joints: np.ndarray) -> np.ndarray:
    """(3, 3) the sole's rotation in the world for the joints (base at the origin, identity)."""
    model, data = robot.model, robot.model.createData()
    pin.framesForwardKinematics(model, data, robot.q_from_joints(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), joints))
    name = robot.frames.left_sole if foot == "left" else robot.frames.right_sole
    return np.array(data.oMf[model.getFrameId(name)].rotation)


def sole_turn(robot, foot: str, damping: FootDamping) -> np.ndarray:
    """(3,) rotation vector of the sole, in its own frame, that the damping's offsets add to the nominal posture [rad]."""
    before = sole_rotation(robot, foot, robot.nominal_posture)
    after = sole_rotation(robot, foot, damping.apply(robot.nominal_posture))
    return pin.log3(before.T @ after)


def test_the_ankle_map_turns_the_sole_about_its_own_x_and_y(robot) -> None:
    for foot, frame in (("left", robot.frames.left_sole), ("right", robot.frames.right_sole)):
        indices, M = ankle_map(robot, frame)
        assert [robot.joints[i] for i in indices] == [f"{foot[0]}_ankle_pitch", f"{foot[0]}_ankle_roll"]
        damping = FootDamping(robot, FootDampingGains(), 0.01)
        damping.theta[foot] = np.array([0.01, -0.02])  # roll, pitch [rad]
        np.testing.assert_allclose(sole_turn(robot, foot, damping), [0.01, -0.02, 0.0], atol=2e-4)


def test_a_cop_at_the_toe_lifts_the_toe(robot) -> None:
    """The CoP at the sole's front edge, ahead of the desired (the MPC's ZMP): the sole pitches toes up (negative
    about its y)."""
    damping = FootDamping(robot, FootDampingGains(), 0.01)
    sole = robot.soles["right"]
    damping.update(refs(), stance((RIGHT[0] + sole.x_max, -0.06)))
    roll, pitch = damping.theta["right"]
    assert pitch < 0.0 and abs(roll) < 1e-12 and np.all(damping.theta["left"] == 0.0)
    expected = damping.gains.gain * 0.01 * 320.0 * (sole.x_max - 0.02)  # K dt fz e_x [rad]
    assert pitch == pytest.approx(-expected)
    turn = sole_turn(robot, "right", damping)
    assert turn[1] < 0.0 and abs(turn[0]) < 1e-5


def test_a_cop_at_the_outer_edge_lifts_that_edge(robot) -> None:
    """The right foot's CoP at its outer (right, -y) edge: the sole rolls that edge up (negative about its x)."""
    damping = FootDamping(robot, FootDampingGains(), 0.01)
    damping.update(refs(), stance((RIGHT[0] + 0.02, RIGHT[1] + robot.soles["right"].y_min)))
    assert damping.theta["right"][0] < 0.0 and abs(damping.theta["right"][1]) < 1e-12
    assert sole_turn(robot, "right", damping)[0] < 0.0  # through r_ankle_roll, whose axis is the sole's -x


def test_at_the_desired_cop_nothing_moves(robot) -> None:
    damping = FootDamping(robot, FootDampingGains(), 0.01)
    damping.update(refs(), stance((0.02, -0.06)))  # the MPC's ZMP, inside the sole
    np.testing.assert_allclose(damping.theta["right"], 0.0, atol=1e-15)
    np.testing.assert_array_equal(damping.apply(robot.nominal_posture), robot.nominal_posture)


def test_the_offset_is_bounded_and_leaks_back_without_load(robot) -> None:
    gains = FootDampingGains()
    damping = FootDamping(robot, gains, 0.01)
    corner = (RIGHT[0] + robot.soles["right"].x_max, RIGHT[1] + robot.soles["right"].y_min)
    for _ in range(500):  # 5 s on the corner under 1000 N
        damping.update(refs(), stance(corner, fz=1000.0))
    assert np.all(np.abs(damping.theta["right"]) <= gains.max_angle + 1e-15)
    assert np.abs(damping.theta["right"]).max() == pytest.approx(gains.max_angle)
    unloaded = State({"left": Contact(0.0, False, np.array([math.nan, math.nan])),
                      "right": Contact(0.0, False, np.array([math.nan, math.nan]))})
    for _ in range(50):  # 0.5 s lifted: ten swing_leak time constants
        damping.update(refs(), unloaded)
    assert np.abs(damping.theta["right"]).max() < gains.max_angle * 1e-4


def test_double_support_is_not_regulated_unless_asked(robot) -> None:
    toe = (RIGHT[0] + robot.soles["right"].x_max, -0.06)
    both = refs(left_contact=True)
    off = FootDamping(robot, FootDampingGains(), 0.01)
    off.theta["right"] = np.array([0.0, 0.01])
    off.update(both, stance(toe))
    assert off.theta["right"][1] == pytest.approx(0.01 * math.exp(-0.01 / off.gains.leak))  # leaks, no integration
    on = FootDamping(robot, FootDampingGains(double_support=True), 0.01)
    on.update(both, stance(toe))
    assert on.theta["right"][1] < 0.0


def test_the_dcm_term_moves_the_desired_zmp_towards_the_dcm_error() -> None:
    ahead = State({}, com=np.array([0.03, -0.06, 0.52]))  # 1 cm ahead of the MPC's CoM, at rest
    gains = FootDampingGains(dcm_gain=1.5)
    np.testing.assert_allclose(desired_zmp(refs(), gains, ahead), [0.02 + 0.015, -0.06])
    np.testing.assert_allclose(desired_zmp(refs(), dataclasses.replace(gains, dcm_gain=0.0), ahead), [0.02, -0.06])


WALK = short_steps("short_steps")

MAIN_BEFORE_ISSUE_17 = {"com_rms": 0.00045938947550538777, "com_max": 0.0010698582681704968,
                        "foot_landing_error_max": 0.001577023580608421, "cop_zmp_rms": 0.011525399600159162}
"""This walk's metrics by main's loop (tests/test_sim_position.py): the loop without foot damping."""


def test_off_whatever_its_gains_the_walk_is_mains_and_on_it_regulates() -> None:
    from wpgen.loop.closed_loop import simulate
    from wpgen.scenario import parse_scenario

    off = simulate(parse_scenario(WALK + "controller: {foot_damping: false, foot_damping_gain: 0.5, "
                                  "foot_damping_dcm_gain: 3.0}\n", "<off>"), "position")
    for key, value in MAIN_BEFORE_ISSUE_17.items():
        assert off.info["metrics"][key] == pytest.approx(value, rel=1e-9, abs=1e-12), key
    assert "foot_damping" not in off.info["controller"]
    on = simulate(parse_scenario(WALK + "controller: {foot_damping: true}\n", "<on>"), "position")
    assert on.info["completed"] and not on.info["fell"]
    ticks = on.info["controller"]["foot_damping"]["regulated_ticks"]
    assert ticks["left"] > 0 and ticks["right"] > 0
    assert on.info["metrics"]["com_rms"] < 2e-3 and on.info["metrics"]["foot_tilt_max"] < 0.006
    # the same plan, and the ankle set-points moved by the offsets (a few mrad: the servos are 10000 N m/rad)
    shift = (on.frame["q_ref_r_ankle_pitch"] - off.frame["q_ref_r_ankle_pitch"]).abs().max()
    assert 1e-4 < shift < 0.02
