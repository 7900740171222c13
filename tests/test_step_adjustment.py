"""Push recovery by step adjustment (issue 19): the capture QP keeps eq. 17, the retargeted swing has no jump,
an unpushed walk does not change, and a push that topples the robot without adjustment is survived with it."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wpgen.loop.pushes import push_time, stop_at, with_step_adjustment
from wpgen.params import DT, PlannerParams
from wpgen.planner.footsteps import CONSTRAINT_SLACK, feasible
from wpgen.planner.step_adjustment import CaptureProblem, StepAdjuster, plan_dcm
from wpgen.planner.stepper import RecedingPlanner
from wpgen.planner.timeline import SolePose
from wpgen.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"
QP_TOLERANCE = 1e-6
"""[m] the interior-point solver's round-off on eq. 17's bounds."""


@settings(max_examples=150, deadline=None)
@given(foot=st.sampled_from(["left", "right"]), yaw=st.floats(-math.pi, math.pi), step=st.floats(-0.1, 0.2),
       error=st.tuples(st.floats(-0.4, 0.4), st.floats(-0.4, 0.4)), remaining=st.floats(0.15, 0.6))
def test_adjusted_foothold_keeps_eq17_and_never_crosses(foot: str, yaw: float, step: float,
                                                        error: tuple[float, float], remaining: float) -> None:
    """Whatever the DCM error, the foothold is within d_max of the stance foot, turns as planned (<= theta_max) and
    keeps the left foot w_min to the left of the right one (eq. 17c-e), and the impact stays in its bounds."""
    params = PlannerParams(step_adjustment=True)
    adjuster = StepAdjuster(params, 0.52, DT)
    stance = SolePose(0.3, -0.1, yaw)
    side = params.nominal_width if foot == "left" else -params.nominal_width
    c, s = math.cos(yaw), math.sin(yaw)
    target = SolePose(stance.x + c * step - s * side, stance.y + s * step + c * side, yaw)
    stance_zmp = np.array([stance.x, stance.y])
    xi = stance_zmp + np.array([c, s]) * 0.05 + np.array(error)
    problem = CaptureProblem(xi, np.array([0.0, -0.05 if foot == "left" else 0.05]), stance_zmp, stance, foot, target,
                             np.zeros(2), remaining, (0.15, 0.8))
    capture = adjuster.solve(problem)
    pose = np.array([[capture.target.x, capture.target.y, capture.target.yaw]])
    loose = PlannerParams(d_max=params.d_max + QP_TOLERANCE, w_min=params.w_min - QP_TOLERANCE)
    assert feasible(pose, foot, stance, loose)[0], (capture, stance)
    assert math.hypot(pose[0, 0] - stance.x, pose[0, 1] - stance.y) <= params.d_max + QP_TOLERANCE + CONSTRAINT_SLACK
    assert 0.15 - 1e-9 <= capture.remaining <= 0.8 + 1e-9
    assert round(capture.remaining / DT, 6) == round(capture.remaining / DT)


def test_capture_without_limits_is_exact() -> None:
    """Inside the limits the QP lands the DCM on the plan's offset, (xi - u_0) tau + u_0 = u + d + b_nom, within the
    softness of its weights (w_u / w_b = 1e-3 of the foothold's move)."""
    params = PlannerParams(step_adjustment=True, d_max=1.0)
    adjuster = StepAdjuster(params, 0.52, DT)
    stance = SolePose(0.0, -0.07, 0.0)
    b_nom = np.array([0.02, -0.03])
    xi = np.array([0.02, -0.03])
    problem = CaptureProblem(xi, b_nom, np.array([0.0, -0.07]), stance, "left", SolePose(0.14, 0.07, 0.0), np.zeros(2),
                             0.3, (0.3, 0.3))
    capture = adjuster.solve(problem)
    tau = math.exp(adjuster.omega * 0.3)
    landed = (xi - np.array([0.0, -0.07])) * tau + np.array([0.0, -0.07])
    assert not capture.saturated
    np.testing.assert_allclose(landed, [capture.target.x, capture.target.y] + b_nom, atol=2e-4)


def test_plan_dcm_of_a_constant_zmp_is_the_zmp() -> None:
    zmp = np.tile([0.1, -0.2], (50, 1))
    np.testing.assert_allclose(plan_dcm(zmp, 4.3, DT), zmp)


def swing_planner(name: str) -> tuple[RecedingPlanner, int]:
    """A planner of a public walk and the middle sample of its first swing."""
    scenario = load_scenario(SCENARIOS / name)
    from wpgen.robot import load_robot
    from wpgen.scenario import stage_params

    params = stage_params(scenario, load_robot(scenario.robot).defaults)["planner"]
    planner = RecedingPlanner(scenario.reference, scenario.duration, params)
    k = 0
    while planner.swing(k) is None or planner.swing(k)[0].step.impact - k > 25:
        k += 1
        planner.advance(k)
    return planner, k


@pytest.mark.parametrize("name", ["straight.yaml", "straight_torque.yaml"])
def test_retargeted_swing_is_continuous_and_lands_on_the_new_foothold(name: str) -> None:
    """Mid-swing, the new foothold (4 cm out, impact 3 samples later): the foot reference keeps its position and
    velocity at the retarget (second differences as small as the plan's own), lands at the new foothold at the new
    impact, and the segment the MPC previews is the new one (fixed ``steps`` walk and joystick walk)."""
    planner, k = swing_planner(name)
    swing, _ = planner.swing(k)
    step = swing.step
    column = "lfoot" if step.foot == "left" else "rfoot"
    before = planner.segment
    first = round(before.t_merge / DT)
    old = getattr(before.schedule, column)[k - first - 3 : step.impact - first + 1].copy()
    target = SolePose(step.target.x - 0.01, step.target.y + (0.04 if step.foot == "left" else -0.04), step.target.yaw)
    planner.adjust(k, target, step.impact + 3, {"dcm_error": 0.05})
    segment = planner.segment
    assert segment is not before and round(segment.t_merge / DT) == k
    feet = getattr(segment.schedule, column)
    new = np.vstack([old[:4], feet[1 : step.impact + 4 - k]])  # samples k-3 .. new impact
    np.testing.assert_array_equal(feet[0], old[3])  # the reference issued at k is kept
    # C1 at the retarget (row 3 = k): the velocity changes across k by no more than the new curve's own acceleration
    # gives over one sample (a jump in velocity would be a spike of the second difference centred on k)
    for axes in ([0, 1], [2]):
        second = np.abs(np.diff(new[:, axes], 2, axis=0)).max(axis=1)
        assert second[2] <= second[3:].max() + 1e-9, (axes, second[:6])
        jump = np.abs(new[4, axes] - new[3, axes]).max()  # and no jump in position
        assert jump <= np.abs(old[4, axes] - old[3, axes]).max() + second[3:].max() + 1e-9
    landed = feet[step.impact + 3 - k]
    np.testing.assert_allclose(landed, [target.x, target.y, 0.0, target.yaw], atol=1e-12)
    contact = getattr(segment.schedule, f"{column}_contact")
    assert not contact[step.impact + 2 - k] and contact[step.impact + 3 - k]
    assert planner.adjustments[-1]["new"] == [target.x, target.y, target.yaw, round((step.impact + 3) * DT, 6)]
    swing_after, nominal = planner.swing(k + 1)
    assert swing_after.step.target == target and nominal == step


def walk(push: float | None, adjust: bool, until: float, planner: dict | None = None, controller: dict | None = None):
    """The straight walk in torque mode, optionally pushed (along y, `push` [N] signed, mid single support, 0.1 s),
    stopped at `until` [s]; `planner`, `controller`: overrides."""
    from wpgen.loop.closed_loop import simulate
    from wpgen.loop.pushes import with_planner
    from wpgen.pipeline import plan_scenario
    from wpgen.scenario.schema import ControllerOverrides, Push
    from wpgen.scenario.sensing import with_sensing

    # the ideal world, where the layer's pushes were measured (README "Push recovery by step adjustment")
    scenario = with_step_adjustment(with_sensing(load_scenario(SCENARIOS / "straight.yaml"), sensors="ideal"), adjust)
    if planner:
        scenario = with_planner(scenario, **planner)
    if controller:
        scenario = scenario.model_copy(update={"controller": ControllerOverrides.model_validate(
            {**scenario.controller.model_dump(exclude_none=True), **controller})})
    pushes = []
    if push is not None:
        pushes = [Push(t=push_time(plan_scenario(scenario).plan, "single"), body="chest", force=[0.0, push, 0.0],
                       duration=0.1)]
    return simulate(scenario.model_copy(update={"pushes": pushes}), "torque", should_stop=stop_at(until))


def test_unpushed_walk_is_identical_with_adjustment_on() -> None:
    """Below the threshold nothing moves: the first steps of an unpushed walk are the same bytes either way."""
    off, on = walk(None, False, 1.6), walk(None, True, 1.6)  # the first swing: 0.83 .. 1.43 s
    assert off.frame.equals(on.frame) and on.info["adjustments"] == []


EDGE_RECOVERY = {"planner": {"step_adjustment_sole_margin": 0.0}, "controller": {"torque_joint_limits": True}}
"""The recovery for a push towards the stance foot's side: the whole sole (no ZMP / CoP margin) while it lasts and
the torque QP's joint limits (the pushed torso no longer rolls into its stop)."""


def test_unpushed_walk_is_identical_with_the_edge_recovery_on() -> None:
    """The sole margin applies only in a recovery and the joint bounds never bind unpushed: the same bytes."""
    off, on = walk(None, False, 1.6), walk(None, True, 1.6, **EDGE_RECOVERY)
    assert off.frame.equals(on.frame) and on.info["adjustments"] == []


def test_push_towards_the_stance_side_is_survived_on_the_soles_edge() -> None:
    """80 N for 0.1 s at the chest towards the stance foot's side (-y, mid single support; threshold 66 N with and
    without adjustment): falls with step adjustment alone, survives with the edge recovery, whose CoP reached the
    stance sole's edge (further out than the 1 cm margin allows)."""
    t_push = 3.62
    old = walk(-80.0, True, t_push + 1.5)
    new = walk(-80.0, True, t_push + 1.5, **EDGE_RECOVERY)
    assert old.info["fell"] or old.info["failure"]
    assert not new.info["fell"] and new.info["failure"] is None, new.info["failure"]
    frame = new.frame[(new.frame["t"] > t_push) & (new.frame["t"] < t_push + 0.3)]
    edge = frame["rfoot_y"] - 0.041  # the right sole's outer edge (robot.yaml sole_rectangle y_min)
    assert float((frame["rfoot_cop_y"] - edge).min()) < 0.005


def test_push_that_topples_without_adjustment_is_survived_with_it() -> None:
    """95 N for 0.1 s at the chest mid single support (torque mode; today's threshold 75 N): falls without step
    adjustment, survives with it, whose log moved the swing foot outwards."""
    t_push = 3.62
    off, on = walk(95.0, False, t_push + 1.5), walk(95.0, True, t_push + 1.5)
    assert off.info["fell"] or off.info["failure"]
    assert not on.info["fell"] and not on.info["lost"] and on.info["failure"] is None, on.info["failure"]
    adjusted = on.info["adjustments"]
    assert adjusted and adjusted[0]["foot"] == "left" and adjusted[-1]["new"][1] > adjusted[0]["old"][1]


def test_a_recovery_shortens_the_next_double_support_and_moves_the_rest_earlier() -> None:
    """``step_adjustment_double_support``: the double support after the adjusted impact lasts that long, the next
    lift-off and everything after it come earlier by the cut, the events before the adjusted impact stay."""
    from wpgen.planner.adjusted_step import adjusted_timeline, swing_at

    planner, k = swing_planner("straight.yaml")
    timeline = planner._fixed_timeline
    swing = swing_at(timeline, k)
    assert swing is not None
    step = swing.step
    following = [s for s in timeline.steps if s.lift >= step.impact]
    planned = following[0].lift - step.impact
    impact = step.impact - 5
    ds = 10
    moved = adjusted_timeline(timeline, step, step.target, impact, double_support=ds)
    after = [s for s in moved.steps if s.lift >= impact]
    assert after[0].lift == impact + ds
    cut = planned - ds
    assert [s.impact for s in after] == [s.impact - 5 - cut for s in following]
    before = lambda steps: [(s.lift, s.impact) for s in steps if s.impact <= step.lift]  # noqa: E731
    assert before(moved.steps) == before(timeline.steps)
    assert all(t.end <= t2.start or t.start >= t2.end for t, t2 in zip(moved.transfers, moved.transfers[1:]))
    unchanged = adjusted_timeline(timeline, step, step.target, impact)
    assert [s.lift for s in unchanged.steps if s.lift >= impact][0] == impact + planned
