"""The planner's building blocks: unicycle (eq. 1-6), references, candidate footholds (eq. 14-17), interpolation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_planner_checks import icub_params, joystick

from wpgen.planner.footsteps import best_candidate, candidate_poses, feasible, is_tiny, left_in_right_y, step_cost
from wpgen.planner.interpolation import interpolate, swing_height, transfer_profile
from wpgen.planner.references import joystick_axes, waypoint_path
from wpgen.planner.timeline import SolePose, Step, Timeline, Transfer
from wpgen.planner.unicycle import (
    UnicycleState,
    UnicycleTrajectory,
    feedback_gains,
    integrate_carrot,
    integrate_tracking,
    state_from_sole,
    velocity_limits,
)
from wpgen.scenario import Waypoint, WaypointsReference

DT = 0.01
PARAMS = icub_params()


def test_speed_limits_follow_the_step_constraints() -> None:
    v_max, omega_max = velocity_limits(PARAMS)
    assert v_max == pytest.approx(0.9 * math.sqrt(0.175**2 - 0.14**2) / 1.3)
    assert omega_max == pytest.approx(0.7 * 0.17453 / 1.3)
    k, k_lateral = feedback_gains(PARAMS)
    assert k_lateral == pytest.approx(k * PARAMS.reference_offset * omega_max / v_max)


@pytest.mark.parametrize("axis", [0, 1])
def test_joystick_speed_grows_linearly_up_to_a_full_press(axis: int) -> None:
    """A full press reaches the saturation exactly (derived joystick_reach), every press a proportional speed (eq. 5)."""
    v_max, omega_max = velocity_limits(PARAMS)
    rates = []
    for press in (0.25, 0.5, 1.0):
        axes = (press, 0.0) if axis == 0 else (0.0, press)
        u = integrate_carrot(UnicycleState(0.0, 0.0, 0.0), 0, 201, axes, PARAMS, DT)
        assert not u.saturated.any()
        rates.append(u.position[-1, 0] / 2.0 if axis == 0 else u.theta[-1] / 2.0)
    limit = v_max if axis == 0 else omega_max
    assert rates[2] == pytest.approx(limit, rel=1e-9)
    assert rates[0] == pytest.approx(rates[2] / 4) and rates[1] == pytest.approx(rates[2] / 2)


def test_backward_press_walks_backwards() -> None:
    u = integrate_carrot(UnicycleState(0.0, 0.0, 0.0), 0, 101, (-1.0, 0.0), PARAMS, DT)
    assert u.position[-1, 0] < -0.07 and abs(u.position[-1, 1]) < 1e-12


def test_error_decays_as_eq_6_when_unsaturated() -> None:
    """x~' = -K x~ (eq. 6): a 2 cm forward offset of F* decays as exp(-k t)."""
    start = UnicycleState(0.0, 0.0, 0.0)
    n = 201
    target = np.tile([PARAMS.reference_offset + 0.02, 0.0], (n, 1))
    u = integrate_tracking(start, 0, target, np.zeros((n, 2)), PARAMS, DT)
    error = np.linalg.norm(u.control_point(PARAMS) - target, axis=1)
    k, _ = feedback_gains(PARAMS)
    assert not u.saturated.any()
    assert error[-1] == pytest.approx(0.02 * (1 - k * DT) ** (n - 1), rel=1e-6)


def test_feed_forward_tracks_a_moving_point() -> None:
    """With F(0) = F*(0), the feed-forward x_F*' of eq. 5 keeps F on a feasible moving F*."""
    n = 1001
    t = np.arange(n) * DT
    point = np.column_stack((PARAMS.reference_offset + 0.03 * t, np.zeros(n)))
    u = integrate_tracking(UnicycleState(0.0, 0.0, 0.0), 0, point, np.tile([0.03, 0.0], (n, 1)), PARAMS, DT)
    assert np.linalg.norm(u.control_point(PARAMS) - point, axis=1).max() < 1e-9


def test_far_reference_saturates_and_lags() -> None:
    n = 301
    point = np.tile([5.0, 0.0], (n, 1))
    u = integrate_tracking(UnicycleState(0.0, 0.0, 0.0), 0, point, np.zeros((n, 2)), PARAMS, DT)
    v_max, _ = velocity_limits(PARAMS)
    assert u.saturated.all()
    assert u.position[-1, 0] == pytest.approx(v_max * 3.0, rel=1e-6)


@pytest.mark.parametrize("foot", ["left", "right"])
def test_sole_to_unicycle_inverts_eq_14(foot: str) -> None:
    rng = np.random.default_rng(1)
    states = rng.uniform(-2, 2, (20, 3))
    u = UnicycleTrajectory(0, states[:, :2], states[:, 2], np.zeros(20, dtype=bool))
    for (x, y, yaw), (ux, uy, th) in zip(candidate_poses(u, foot, PARAMS), states):  # type: ignore[arg-type]
        back = state_from_sole(x, y, yaw, foot, PARAMS)
        assert (back.x, back.y, back.theta) == pytest.approx((ux, uy, th))


def test_feet_of_a_turned_unicycle_are_nominal_width_apart() -> None:
    u = UnicycleTrajectory(0, np.array([[1.0, 2.0]]), np.array([2.0]), np.zeros(1, dtype=bool))
    left, right = candidate_poses(u, "left", PARAMS), candidate_poses(u, "right", PARAMS)
    assert left_in_right_y(left, right)[0] == pytest.approx(PARAMS.nominal_width)
    assert left[0, 2] == right[0, 2] == 2.0


def test_each_constraint_of_eq_17_rejects_its_violation() -> None:
    stance = SolePose(0.0, -0.07, 0.0)  # right foot
    ok = [0.1, 0.07, 0.05]
    too_far = [0.2, 0.07, 0.0]  # 17c
    too_turned = [0.0, 0.07, 0.2]  # 17d
    crossed = [0.05, -0.06, 0.0]  # 17e: left foot right of the right one
    mask = feasible(np.array([ok, too_far, too_turned, crossed]), "left", stance, PARAMS)
    assert mask.tolist() == [True, False, False, False]
    right_crossing = feasible(np.array([[0.05, 0.07, 0.0]]), "right", SolePose(0.0, 0.0, 0.0), PARAMS)
    assert not right_crossing[0]


def test_tiny_steps_are_short_and_straight() -> None:
    current = SolePose(0.0, 0.07, 0.0)
    candidates = np.array([[0.04, 0.07, 0.0], [0.06, 0.07, 0.0], [0.0, 0.07, 0.1]])
    assert is_tiny(candidates, current, PARAMS).tolist() == [True, False, False]


def test_cost_prefers_slow_and_short_steps_and_ties_go_to_the_latest() -> None:
    stance = SolePose(0.0, -0.07, 0.0)
    candidates = np.array([[0.1, 0.07, 0.0], [0.1, 0.07, 0.0], [0.05, 0.07, 0.0]])
    cost = step_cost(np.array([1.5, 3.0, 3.0]), candidates, stance, PARAMS)  # eq. 15
    assert cost[0] > cost[1] > cost[2]
    assert best_candidate(np.array([1.0, 1.0, 2.0]), np.array([True, True, True])) == 1
    assert best_candidate(cost, np.zeros(3, dtype=bool)) is None


def test_joystick_is_linear_between_keyframes_and_held() -> None:
    ref = joystick((1.0, 0.0, 0.0), (3.0, 1.0, -0.5))
    assert joystick_axes(ref, 0.0) == (0.0, 0.0)
    assert joystick_axes(ref, 2.0) == pytest.approx((0.5, -0.25))
    assert joystick_axes(ref, 10.0) == (1.0, -0.5)


def test_waypoint_path_and_its_rate() -> None:
    ref = WaypointsReference(kind="waypoints", points=[Waypoint(t=1.0, x=0.0, y=0.0), Waypoint(t=3.0, x=1.0, y=-2.0)])
    point, rate = waypoint_path(ref, np.array([0.0, 1.0, 2.0, 3.0, 4.0]), DT)
    assert point.tolist() == [[0, 0], [0, 0], [0.5, -1], [1, -2], [1, -2]]
    assert rate == pytest.approx(np.array([[0, 0], [0.5, -1], [0.5, -1], [0, 0], [0, 0]]))
    jump = WaypointsReference(kind="waypoints", points=[Waypoint(t=0.0, x=0.0, y=0.0), Waypoint(t=1e-300, x=1.0, y=0.0)])
    _, rate = waypoint_path(jump, np.array([0.0, 1.0]), DT)
    assert rate.tolist() == [[1.0 / DT, 0.0], [0.0, 0.0]]


def test_switch_profile_continues_the_rate_of_a_merge_and_stays_in_range() -> None:
    k = np.arange(0, 101)
    load, rate = transfer_profile(Transfer(0, 100, 0.5, 1.0, rate_start=0.8), k, DT)
    assert load[0] == 0.5 and load[-1] == pytest.approx(1.0)
    assert rate[0] == pytest.approx(0.8) and rate[-1] == pytest.approx(0.0, abs=1e-12)
    assert np.all(np.diff(load) >= 0)
    steep, _ = transfer_profile(Transfer(0, 100, 0.5, 1.0, rate_start=50.0), k, DT)  # clipped: no overshoot
    away, _ = transfer_profile(Transfer(0, 100, 0.5, 1.0, rate_start=-5.0), k, DT)
    assert steep.max() <= 1.0 + 1e-12 and away.min() >= 0.5 - 1e-12


def test_swing_height_rises_to_the_apex_and_lands_softly() -> None:
    s = np.linspace(0.0, 1.0, 1001)
    z = swing_height(s, 0.02, 0.5)
    assert z[0] == 0.0 and z[-1] == 0.0 and z.max() == pytest.approx(0.02) and s[np.argmax(z)] == 0.5
    assert abs(z[1] - z[0]) < 1e-6 and abs(z[-1] - z[-2]) < 1e-6  # zero vertical velocity at lift-off and landing
    assert (z >= 0).all()


def test_interpolated_step_lands_on_its_foothold_with_the_zmp_on_the_stance_foot() -> None:
    left, right = SolePose(0.0, 0.07, 0.0), SolePose(0.0, -0.07, 0.0)
    target = SolePose(0.1, 0.07, 0.05)
    timeline = Timeline(
        start=0,
        end=200,
        feet={"left": left, "right": right},
        impacts={"left": 0, "right": 0},
        initial_load=0.5,
        steps=(Step("left", left, target, 50, 150),),
        transfers=(Transfer(0, 50, 0.5, 0.0), Transfer(150, 200, 0.0, 1.0)),
        merges=(),
    )
    s = interpolate(timeline, PARAMS, DT)
    assert s.lfoot_contact.tolist() == [k <= 50 or k >= 150 for k in range(201)]
    assert (s.lfoot[s.lfoot_contact, 2] == 0).all() and s.lfoot[100, 2] == pytest.approx(PARAMS.step_height)
    assert s.lfoot[150].tolist() == [0.1, 0.07, 0.0, 0.05] and s.lfoot[49].tolist() == [0.0, 0.07, 0.0, 0.0]
    swing = ~s.lfoot_contact
    assert np.allclose(s.zmp_ref[swing], [PARAMS.zmp_offset_x, -0.07]) and (s.left_load[swing] == 0).all()
    assert s.zmp_ref[0] == pytest.approx([PARAMS.zmp_offset_x, 0.0])
