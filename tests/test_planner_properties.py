"""Property tests: over random joystick and waypoint profiles, every plan meets eq. 16-17 and the check_run checks."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_planner_checks import icub_params, joystick, plan_problems

from wpgen.planner import plan_walk
from wpgen.scenario import Waypoint, WaypointsReference

PARAMS = icub_params()
SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])

axis = st.one_of(st.just(0.0), st.floats(-1.0, 1.0))


@st.composite
def joystick_profiles(draw: st.DrawFn) -> tuple[object, float]:
    duration = round(draw(st.floats(0.5, 50.0)), 2)  # [s] on the 10 ms grid
    times = sorted(set(draw(st.lists(st.floats(0.0, duration), min_size=1, max_size=6))))
    return joystick(*[(t, draw(axis), draw(axis)) for t in times]), duration


@st.composite
def waypoint_profiles(draw: st.DrawFn) -> tuple[object, float]:
    duration = round(draw(st.floats(0.5, 50.0)), 2)  # [s] on the 10 ms grid
    times = sorted(set(draw(st.lists(st.floats(0.0, duration), min_size=1, max_size=5))))
    coordinate = st.floats(-1.5, 1.5)
    points = [Waypoint(t=t, x=draw(coordinate), y=draw(coordinate)) for t in times]
    return WaypointsReference(kind="waypoints", points=points), duration


@SETTINGS
@given(joystick_profiles())
def test_joystick_plans_always_meet_the_constraints(profile: tuple[object, float]) -> None:
    reference, duration = profile
    plan = plan_walk(reference, duration, PARAMS)
    assert plan_problems(plan, PARAMS, duration) == []


@SETTINGS
@given(waypoint_profiles())
def test_waypoint_plans_always_meet_the_constraints(profile: tuple[object, float]) -> None:
    reference, duration = profile
    plan = plan_walk(reference, duration, PARAMS)
    assert plan_problems(plan, PARAMS, duration) == []


@settings(max_examples=30, deadline=None)
@given(joystick_profiles(), st.floats(0.8, 3.0), st.floats(0.2, 0.8), st.floats(2.0, 3.0))
def test_constraints_hold_for_other_step_timings(
    profile: tuple[object, float], t_min: float, switch_ratio: float, t_max_over_t_min: float
) -> None:
    reference, duration = profile
    params = icub_params(t_min=t_min, t_max=t_min * t_max_over_t_min, switch_ratio=switch_ratio)
    plan = plan_walk(reference, duration, params)
    assert plan_problems(plan, params, duration) == []
