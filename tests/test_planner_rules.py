"""The planner's rules (wpgen/planner/rules.py), refused at validation and by the planner alike (issue 11)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from test_planner_checks import icub_params, joystick, plan_problems, step_violations

from wpgen.errors import InputError, ScenarioError
from wpgen.planner import MergeState, plan_walk, replan
from wpgen.planner.footsteps import candidate_poses
from wpgen.planner.references import joystick_axes
from wpgen.planner.timeline import SolePose
from wpgen.planner.unicycle import joystick_reach, velocity_limits
from wpgen.scenario import parse_scenario

PARAMS = icub_params()


def scenario_text(reference: dict, duration: float = 30.0, **stages: dict) -> str:
    return yaml.safe_dump({"name": "case", "robot": "icub", "duration": duration, "reference": reference, **stages},
                          sort_keys=False)


def refused(text: str) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, "case.yaml")
    return info.value


def steps(length: float = 0.1, turn: float = 0.0, duration: float = 1.3, double_support: float = 0.65,
          count: int = 6) -> dict:
    return {"kind": "steps", "count": count, "length": length, "duration": duration,
            "double_support": double_support, "turn": turn}


# ---------------------------------------------------------------------------------------------------------------
# Fixed steps against eq. 16-17


def test_a_fixed_step_longer_than_d_max_is_refused_naming_the_step_and_the_limit() -> None:
    text = scenario_text(steps(length=0.45))
    error = refused(text)
    assert error.field == "reference.length"
    assert error.message.startswith("step 1 (left foot) lands 0.471 m from the right foot, more than d_max (0.175 m")
    assert error.line == next(i for i, line in enumerate(text.splitlines(), 1) if "length:" in line)


def test_a_fixed_turn_beyond_theta_max_is_refused() -> None:
    error = refused(scenario_text(steps(length=0.05, turn=math.radians(45))))
    assert error.field == "reference.turn"
    assert "turns 0.7854 rad from the right foot, more than theta_max (0.17453 rad, eq. 17d)" in error.message


@pytest.mark.parametrize("duration, words", [(1.0, "[1.3, 5.0] s (eq. 16)"), (6.0, "[1.3, 5.0] s (eq. 16)")])
def test_a_fixed_step_duration_outside_t_min_t_max_is_refused(duration: float, words: str) -> None:
    error = refused(scenario_text(steps(duration=duration, double_support=0.5)))
    assert error.field == "reference.duration" and words in error.message


def test_raised_limits_are_honoured_by_the_plan() -> None:
    ref = steps(length=0.2)
    assert refused(scenario_text(ref)).field == "reference.length"
    scenario = parse_scenario(scenario_text(ref, planner={"d_max": 0.3}), "case.yaml")
    params = icub_params(d_max=0.3)
    plan = plan_walk(scenario.reference, scenario.duration, params)
    assert step_violations(plan, params) == {}
    longest = max(math.hypot(a.x - b.x, a.y - b.y) for a, b in zip(plan.footholds[1:], plan.footholds[2:]))
    assert 0.175 < longest <= 0.3
    with pytest.raises(InputError, match=r"reference.length: step 1 \(left foot\) lands 0.2\d+ m"):
        plan_walk(scenario.reference, scenario.duration, PARAMS)


def test_every_public_steps_scenario_meets_its_limits() -> None:
    from pathlib import Path

    for path in sorted((Path(__file__).parent.parent / "scenarios").glob("*.yaml")):
        scenario = parse_scenario(path.read_text(), str(path))
        if scenario.reference.kind == "steps":
            params = icub_params(**scenario.overrides("planner"))
            assert step_violations(plan_walk(scenario.reference, scenario.duration, params), params) == {}


# ---------------------------------------------------------------------------------------------------------------
# One phase rule for every reference kind


def test_a_joystick_walk_with_too_short_swings_is_refused() -> None:
    error = refused(scenario_text({"kind": "joystick", "keyframes": [{"t": 0.0, "x": 1.0, "y": 0.0}]},
                                  planner={"t_min": 0.2, "t_max": 0.3, "switch_ratio": 0.9}))
    assert error.field == "planner.switch_ratio"
    assert "leaves a swing of 0.020 s, shorter than 0.05 s (5 control samples)" in error.message
    with pytest.raises(InputError, match="planner.switch_ratio"):
        plan_walk(joystick((0.0, 1.0, 0.0)), 10.0, icub_params(t_min=0.2, t_max=0.3, switch_ratio=0.9))


def test_a_fixed_double_support_whose_first_half_is_too_short_is_refused() -> None:
    error = refused(scenario_text(steps(double_support=0.06)))
    assert error.field == "reference.double_support" and "first half" in error.message


# ---------------------------------------------------------------------------------------------------------------
# Joystick reach follows the limits; steps and pauses are reported apart


@pytest.mark.parametrize("overrides", [{}, {"t_min": 3.0}, {"t_min": 0.2, "t_max": 0.3}, {"d_max": 0.2}])
def test_a_full_press_asks_for_the_fastest_walk_the_limits_allow(overrides: dict) -> None:
    params = icub_params(**overrides)
    v_max, _ = velocity_limits(params)
    assert joystick_reach(params) * params.unicycle_gain == pytest.approx(v_max, rel=1e-12)


def test_a_full_press_with_brisk_limits_walks_without_stopping() -> None:
    params = icub_params(t_min=0.2, t_max=0.3)
    plan = plan_walk(joystick((0.0, 1.0, 0.0)), 10.0, params)
    assert plan.stats["pauses"] == 0 and plan.stats["steps"] > 20
    assert plan.stats["step_duration_max"] <= 0.3 + 1e-9
    assert plan_problems(plan, params, 10.0) == []


def test_a_reach_too_short_for_a_full_press_is_refused() -> None:
    error = refused(scenario_text({"kind": "joystick", "keyframes": [{"t": 0.0, "x": 1.0, "y": 0.0}]},
                                  planner={"joystick_reach": 0.1}))
    assert error.field == "planner.joystick_reach" and "slower than the fastest walk" in error.message


def test_stats_report_steps_and_pauses_apart() -> None:
    plan = plan_walk(joystick((0.0, 1.0, 0.0), (6.0, 1.0, 0.0), (6.5, 0.0, 0.0), (14.0, 0.0, 0.0), (14.5, 1.0, 0.0)),
                     25.0, PARAMS)
    stats = plan.stats
    assert stats["pauses"] == 1 and stats["pause_interval_max"] >= PARAMS.last_switch_time + PARAMS.rest_time
    assert PARAMS.t_min - 1e-9 <= stats["step_duration_min"] <= stats["step_duration_max"] <= PARAMS.t_max + 1e-9


# ---------------------------------------------------------------------------------------------------------------
# Times on the control grid; the joystick before its first keyframe


def test_a_duration_off_the_control_grid_is_refused() -> None:
    error = refused(scenario_text({"kind": "joystick", "keyframes": [{"t": 0.0, "x": 0.0, "y": 0.0}]}, duration=7.337))
    assert error.field == "duration" and error.line == 3
    assert error.message == "7.337 s is not a multiple of the 0.01 s control period; use 7.33 s or 7.34 s"
    with pytest.raises(InputError, match="duration: 7.337 s"):
        plan_walk(joystick((0.0, 0.0, 0.0)), 7.337, PARAMS)
    assert len(plan_walk(joystick((0.0, 0.0, 0.0)), 7.34, PARAMS).schedule.t) == 735


def test_fixed_step_timings_off_the_grid_are_refused() -> None:
    assert refused(scenario_text(steps(duration=1.305))).field == "reference.duration"


def test_the_joystick_rests_before_its_first_keyframe() -> None:
    reference = joystick((5.0, 1.0, 0.0), (12.0, 1.0, 0.0), (12.5, 0.0, 0.0))
    assert joystick_axes(reference, 4.99) == (0.0, 0.0) and joystick_axes(reference, 5.0) == (1.0, 0.0)
    plan = plan_walk(reference, 25.0, PARAMS)
    first_lift = min(f.lift_time for f in plan.footholds if f.lift_time is not None)
    assert first_lift >= 5.0
    s = plan.schedule
    assert np.all(s.left_load[s.t < 5.0] == 0.5)


# ---------------------------------------------------------------------------------------------------------------
# Eq. 15 on a hand-computed case


def test_eq_15_picks_the_impact_time_of_least_cost() -> None:
    """Walking at half press, the right foot's next impact minimises k_t / T^2 + k_x ||dx||^2 over eq. 16-17.

    With k_x = 50 the optimum is interior: T* = (k_t / (k_x v^2))^(1/4) = 2.48 s at v = v_max / 2, inside
    [t_min, t_max] and before the swing reaches d_max (2.89 s).
    """
    params = icub_params(k_x=50.0)
    v = velocity_limits(params)[0] / 2.0
    left, right = SolePose(0.2, 0.07, 0.0), SolePose(0.1, -0.07, 0.0)
    state = MergeState(k=110, feet={"left": left, "right": right}, impacts={"left": 100, "right": 0}, load=0.8,
                       load_rate=0.5, standing_since=None, earliest_start=0)
    result = replan(state, joystick((0.0, 0.5, 0.0)), "joystick", params, k_end=800, k_stop=5000, dt=0.01)
    step = result.timeline.steps[0]
    # by hand: every impact sample of eq. 16 after the left impact at k = 100, its candidate (eq. 14) and cost
    k = np.arange(100 + 130, 100 + 500 + 1)
    T = (k - 100) * 0.01
    poses = candidate_poses(result.unicycle, "right", params)[k - result.unicycle.k0]
    distance2 = (poses[:, 0] - left.x) ** 2 + (poses[:, 1] - left.y) ** 2
    phi = params.k_t / T**2 + params.k_x * distance2
    phi[distance2 > params.d_max**2] = np.inf  # eq. 17c
    expected = int(k[np.argmin(phi)])
    assert step.foot == "right" and step.impact == expected
    t_star = (params.k_t / (params.k_x * v**2)) ** 0.25
    assert abs((expected - 100) * 0.01 - t_star) <= 0.01 and 1.3 < t_star < 2.85
    assert (step.target.x, step.target.y) == pytest.approx((left.x + v * t_star, -0.07), abs=2e-3)
