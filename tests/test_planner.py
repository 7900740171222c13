"""The receding-horizon unicycle planner on whole walks (issue 3): eq. 17 always, and the behaviour of the paper."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from test_planner_checks import icub_params, joystick, plan_problems, step_violations, zmp_still

from wpgen.bench.planner import bench_planner
from wpgen.errors import InputError
from wpgen.planner import WalkPlan, initial_state, merge_state, plan_walk, replan
from wpgen.planner.unicycle import velocity_limits
from wpgen.scenario import StepsReference, Waypoint, WaypointsReference, load_scenario

SCENARIOS = sorted((Path(__file__).parent.parent / "scenarios").glob("*.yaml"))
PARAMS = icub_params()


def steps_of(plan: WalkPlan) -> list:
    return [f for f in plan.footholds if f.lift_time is not None]


def walking_speed(plan: WalkPlan, t0: float, t1: float) -> float:
    """Mean forward speed [m/s] of the footholds landing between t0 and t1."""
    inside = [f for f in steps_of(plan) if t0 <= f.impact_time <= t1]
    return (inside[-1].x - inside[0].x) / (inside[-1].impact_time - inside[0].impact_time)


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_every_public_scenario_gives_a_valid_plan(path: Path) -> None:
    scenario = load_scenario(path)
    params = icub_params(**scenario.overrides("planner"))
    plan = plan_walk(scenario.reference, scenario.duration, params)
    assert plan.reference_kind == scenario.reference.kind
    assert plan_problems(plan, params, scenario.duration, steps_kind=scenario.reference.kind == "steps") == []
    assert len(steps_of(plan)) >= 5


def test_straight_reference_steps_along_x_with_zero_yaw() -> None:
    plan = plan_walk(joystick((0.0, 1.0, 0.0)), 20.0, PARAMS)
    steps = steps_of(plan)
    assert [f.foot for f in steps[:4]] == ["left", "right", "left", "right"]
    assert all(f.yaw == 0.0 and f.y == (0.07 if f.foot == "left" else -0.07) for f in steps)
    assert np.all(np.diff([f.x for f in steps]) >= 0) and steps[-1].x > 0.6
    assert plan_problems(plan, PARAMS, 20.0) == []


def test_still_reference_takes_no_step() -> None:
    plan = plan_walk(joystick((0.0, 0.0, 0.0)), 10.0, PARAMS)
    s = plan.schedule
    assert steps_of(plan) == []
    assert s.lfoot_contact.all() and s.rfoot_contact.all() and (s.left_load == 0.5).all()
    assert np.allclose(s.zmp_ref, [PARAMS.zmp_offset_x, 0.0])
    assert plan.stats["steps"] == 0 and plan_problems(plan, PARAMS, 10.0) == []


def test_a_slow_press_walks_slower_with_slower_and_shorter_steps() -> None:
    """Paper III-A: neither the step duration nor its length is fixed; speed follows the press."""
    full, quarter = (plan_walk(joystick((0.0, x, 0.0)), 40.0, PARAMS) for x in (1.0, 0.25))
    v_full, v_quarter = walking_speed(full, 10.0, 35.0), walking_speed(quarter, 10.0, 35.0)
    assert v_full == pytest.approx(velocity_limits(PARAMS)[0], rel=0.02)
    assert v_quarter == pytest.approx(v_full / 4, rel=0.05)
    durations = [np.diff([f.impact_time for f in steps_of(p)][2:-2]).mean() for p in (full, quarter)]
    lengths = [np.abs(np.diff([f.x for f in steps_of(p)][2:-2])).mean() for p in (full, quarter)]
    assert durations[1] > 2 * durations[0] and lengths[1] < lengths[0]


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_turning_changes_yaw_without_crossing_the_feet(side: float) -> None:
    plan = plan_walk(joystick((0.0, 1.0, 0.0), (3.0, 1.0, 0.6 * side)), 40.0, PARAMS)
    yaws = [f.yaw for f in steps_of(plan)]
    assert side * yaws[-1] > 1.0 and np.all(side * np.diff(yaws) >= -1e-12)
    assert plan_problems(plan, PARAMS, 40.0) == []  # includes eq. 17e on footholds and no overlap in swing


def test_turn_rate_follows_the_lateral_press() -> None:
    half, full = (plan_walk(joystick((0.0, 0.0, y)), 40.0, PARAMS) for y in (0.5, 1.0))
    rates = [steps_of(p)[-3].yaw / steps_of(p)[-3].impact_time for p in (half, full)]
    assert rates[0] == pytest.approx(rates[1] / 2, rel=0.15)


def test_backward_press_walks_backwards_within_the_constraints() -> None:
    plan = plan_walk(joystick((0.0, -1.0, 0.0)), 20.0, PARAMS)
    assert steps_of(plan)[-1].x < -0.5 and plan_problems(plan, PARAMS, 20.0) == []


def test_stop_and_go_stands_square_then_restarts() -> None:
    ref = joystick((0.0, 1.0, 0.0), (8.0, 1.0, 0.0), (8.5, 0.0, 0.0), (20.0, 0.0, 0.0), (20.5, 1.0, 0.0))
    plan = plan_walk(ref, 35.0, PARAMS)
    steps = steps_of(plan)
    gap = max(range(1, len(steps)), key=lambda i: steps[i].impact_time - steps[i - 1].impact_time)
    stopped, restart = steps[gap - 1], steps[gap]
    stance = next(f for f in reversed(plan.footholds[: plan.footholds.index(stopped)]) if f.foot != stopped.foot)
    assert stopped.x == pytest.approx(stance.x) and abs(stopped.y - stance.y) == pytest.approx(PARAMS.nominal_width)
    assert 20.0 < restart.lift_time < 26.0 and zmp_still(plan, stopped.impact_time, restart.lift_time)
    assert plan_problems(plan, PARAMS, 35.0) == []


def test_walk_that_never_stops_still_ends_standing_square_in_time() -> None:
    plan = plan_walk(joystick((0.0, 1.0, 0.4)), 25.0, PARAMS)
    last = max(f.impact_time for f in plan.footholds)
    assert last <= 25.0 - PARAMS.last_switch_time - PARAMS.rest_time + 1e-9
    assert plan_problems(plan, PARAMS, 25.0) == []


def test_unreachable_waypoints_are_followed_as_closely_as_the_constraints_allow() -> None:
    """F* runs at 0.3 m/s, four times v_max: the robot lags, reports it, and never breaks eq. 17."""
    ref = WaypointsReference(kind="waypoints", points=[Waypoint(t=0.0, x=0.1, y=0.0), Waypoint(t=10.0, x=3.1, y=1.0)])
    plan = plan_walk(ref, 30.0, PARAMS)
    assert plan.lag["saturated_time"] > 20.0 and plan.lag["error_max"] > 1.5 and plan.lag["feet_error_final"] > 1.0
    assert step_violations(plan, PARAMS) == {} and plan_problems(plan, PARAMS, 30.0) == []


def test_a_feasible_path_is_followed_closely() -> None:
    ref = WaypointsReference(
        kind="waypoints",
        points=[Waypoint(t=0.0, x=0.1, y=0.0), Waypoint(t=15.0, x=0.7, y=0.0), Waypoint(t=35.0, x=1.2, y=0.5)],
    )
    plan = plan_walk(ref, 45.0, PARAMS)
    assert plan.lag["error_max"] < 0.15 and plan.lag["feet_error_final"] < 0.05
    assert plan_problems(plan, PARAMS, 45.0) == []


def test_joystick_is_read_online_only() -> None:
    """Replans know the joystick at their merge time only: a later change leaves the earlier plan untouched."""
    base = [(0.0, 1.0, 0.0), (10.0, 1.0, 0.0)]
    a = plan_walk(joystick(*base, (12.0, 0.0, 1.0)), 25.0, PARAMS)
    b = plan_walk(joystick(*base, (12.0, -1.0, -1.0)), 25.0, PARAMS)
    merge = next(seg.t_merge for seg in a.segments if seg.t_merge > 10.0)
    k = round(merge / 0.01)
    assert np.array_equal(a.schedule.zmp_ref[:k], b.schedule.zmp_ref[:k])
    assert not np.array_equal(a.schedule.zmp_ref, b.schedule.zmp_ref)


def test_segments_are_the_replans_from_their_merge_points() -> None:
    plan = plan_walk(joystick((0.0, 1.0, 0.0), (10.0, 0.5, -0.5)), 30.0, PARAMS)
    merges = [seg.t_merge for seg in plan.segments]
    assert merges[0] == 0.0 and np.all(np.diff(merges) > 0) and plan.stats["replans"] == len(merges)
    walking = [seg for seg in plan.segments if 2.0 < seg.t_merge < 20.0]
    for seg in walking:  # a walking merge point lies in a double support, load moving from foot to foot
        assert seg.schedule.lfoot_contact[0] and seg.schedule.rfoot_contact[0]
        assert seg.schedule.t[-1] >= seg.t_merge + PARAMS.horizon - 1e-9 or seg.schedule.t[-1] == 30.0


def test_a_replan_starts_from_measured_feet() -> None:
    """Torque mode (paper IV-C): the next plan corrects a misplaced foot at the merge point."""
    state = initial_state(PARAMS)
    first = replan(state, joystick((0.0, 1.0, 0.0)), "joystick", PARAMS, k_end=600, k_stop=2000, dt=0.01)
    merge = first.timeline.merges[0]
    planned = merge_state(first.timeline, merge, 0.01)
    landed = planned.feet["left"]
    measured = {"left": (landed.x - 0.02, landed.y + 0.01, 0.02), "right": (0.0, -0.07, 0.0)}
    corrected = merge_state(first.timeline, merge, 0.01, measured_feet=measured)
    second = replan(corrected, joystick((0.0, 1.0, 0.0)), "joystick", PARAMS, k_end=merge.k + 600, k_stop=2000, dt=0.01)
    step = second.timeline.steps[0]
    assert second.timeline.feet["left"] == corrected.feet["left"] != landed
    assert step.foot == "right" and step.target.yaw == pytest.approx(0.02)  # the unicycle restarts from it
    assert math.hypot(step.target.x - (landed.x - 0.02), step.target.y - (landed.y + 0.01)) <= PARAMS.d_max


def test_initial_measured_feet_replace_the_nominal_stance() -> None:
    feet = {"left": (0.01, 0.08, 0.01), "right": (0.0, -0.07, 0.0)}
    plan = plan_walk(joystick((0.0, 1.0, 0.0)), 10.0, PARAMS, measured_feet=feet)
    assert plan.schedule.lfoot[0].tolist() == [0.01, 0.08, 0.0, 0.01]
    assert step_violations(plan, PARAMS) == {}


def test_fixed_steps_follow_the_sequence_and_close_the_feet() -> None:
    ref = StepsReference(kind="steps", count=6, length=0.1, duration=1.25, double_support=0.65, turn=0.05)
    params = icub_params(t_min=1.25)  # the paper's IV-A timing
    plan = plan_walk(ref, 15.0, params)
    steps = steps_of(plan)
    assert len(steps) == 7 and steps[0].foot == "left"
    assert np.allclose(np.diff([f.impact_time for f in steps]), 1.25)
    # 0.5 s standing lead-in, then a half switch of 0.325 s
    assert steps[0].lift_time == pytest.approx(PARAMS.steps_lead_in + 0.32)
    assert steps[1].impact_time - steps[1].lift_time == pytest.approx(0.6)
    assert [f.yaw for f in steps] == pytest.approx([0.05 * i for i in range(1, 7)] + [0.3])
    assert plan_problems(plan, params, 15.0, steps_kind=True) == []


def test_fixed_steps_that_do_not_fit_are_refused() -> None:
    ref = StepsReference(kind="steps", count=10, length=0.1, duration=1.3, double_support=0.65, turn=0.0)
    expected = (r"reference.count: 10 steps of 1.3 s \(after 0.5 s standing, plus the closing step\) end at t=14.47 s, "
                r"but the walk must be over by t=11.70 s")
    with pytest.raises(InputError, match=expected):
        plan_walk(ref, 14.0, PARAMS)


def test_impossible_parameters_are_refused_with_their_names() -> None:
    with pytest.raises(InputError, match=r"t_min \(6.0 s\) is larger than t_max \(5.0 s\)"):
        plan_walk(joystick((0.0, 1.0, 0.0)), 10.0, icub_params(t_min=6.0))
    with pytest.raises(InputError, match=r"w_min \(0.15 m\) exceeds nominal_width \(0.14 m\)"):
        plan_walk(joystick((0.0, 1.0, 0.0)), 10.0, icub_params(w_min=0.15))


def test_unknown_reference_kind_is_refused() -> None:
    with pytest.raises(InputError, match="unknown reference kind 'teleport'"):
        plan_walk(SimpleNamespace(kind="teleport"), 10.0, PARAMS)


def test_progress_is_reported_in_seconds_up_to_the_last_merge() -> None:
    seen: list[float] = []
    plan_walk(joystick((0.0, 1.0, 0.0)), 12.0, PARAMS, on_progress=seen.append)
    assert seen[0] == 0.0 and np.all(np.diff(seen) > 0) and seen[-1] <= 12.0


def test_benchmark_reports_its_figures() -> None:
    figures = bench_planner(duration=20.0, repeats=1)
    assert figures["steps"] >= 5 and figures["replans"] >= 5 and figures["wall_s"] > 0
    assert set(figures["per_replan_ms"]) == {"p50", "max"}
