"""A fixed footstep sequence, without optimisation (reference kind ``steps``, paper IV-A).

``{count, length, duration, double_support, turn}``: the unicycle advances ``length`` [m]
along its heading and turns ``turn`` [rad] per step; each footfall is the foothold of
eq. 14 at the new unicycle pose, the feet alternating (the left first, the right first
when turning right). After the ``count`` steps one more step brings the trailing foot
parallel to the other at nominal width, and the robot stands. Every step lasts
``duration`` from impact to impact with ``double_support`` of it spent in double support;
the robot first stands ``steps_lead_in`` seconds (so that the CoM can start moving before
the first switch: with short double supports a start at t = 0 cannot be balanced), then
the first switch, from standing, lasts half of a double support.

In a closed loop that measures the feet (torque control, paper Fig. 8) the remaining footholds are
corrected at each merge point (:func:`corrected_timeline`): both feet are reset to the measured ones
and the rest of the sequence keeps its step lengths and turns relative to the measured stance foot
(the planned remaining footholds moved rigidly with it); the timing does not change.
"""

from __future__ import annotations

import math
from typing import Any

from wpgen.params import PlannerParams
from wpgen.planner.angles import yaw_difference
from wpgen.planner.foot_offset import foot_offset, lateral_offset
from wpgen.planner.segment import MIDDLE_LOAD, GaitSamples, MergeState
from wpgen.planner.timeline import MergePoint, SolePose, Step, Timeline, Transfer, full_load, other
from wpgen.planner.types import Foot
from wpgen.planner.unicycle import UnicycleState, state_from_sole


def step_targets(reference: Any, start: UnicycleState, params: PlannerParams) -> list[tuple[Foot, SolePose]]:
    """The footholds of the sequence, the closing (parallel) step included, in order."""
    foot: Foot = "right" if reference.turn < 0 else "left"
    x, y, theta = start.x, start.y, start.theta
    targets: list[tuple[Foot, SolePose]] = []
    for _ in range(int(reference.count)):
        heading = theta + reference.turn / 2.0  # advance along the mean heading of the arc
        x, y = x + reference.length * math.cos(heading), y + reference.length * math.sin(heading)
        theta += reference.turn
        dx, dy = foot_offset(theta, lateral_offset(foot, params.nominal_width))
        targets.append((foot, SolePose(x + dx, y + dy, theta)))
        foot = other(foot)
    last_foot, last_pose = targets[-1]
    targets.append((foot, last_pose.parallel(last_foot, params.nominal_width)))
    return targets


def last_impact_sample(reference: Any, params: PlannerParams, dt: float) -> int:
    """Sample of the last impact (closing step included) of a ``steps`` walk started at t = 0 [-]."""
    step = round(reference.duration / dt)
    double = round(reference.double_support / dt)
    first_lift = round(params.steps_lead_in / dt) + max(1, double // 2)
    return first_lift + step - double + int(reference.count) * step


def fixed_steps_timeline(
    reference: Any, state: MergeState, params: PlannerParams, *, k_end: int, dt: float
) -> Timeline:
    """The whole walk of a ``steps`` reference, from the initial state to the scenario end.

    The sequence must meet the rules of :func:`wpgen.planner.rules.steps_problems` (eq. 16-17, phases,
    its last impact in time to stand still before ``k_end``); :func:`wpgen.planner.receding.plan_walk`
    checks them first.
    """
    gait = GaitSamples.from_params(params, dt)
    step = round(reference.duration / dt)
    double = round(reference.double_support / dt)
    left = state.feet["left"]
    targets = step_targets(reference, state_from_sole(left.x, left.y, left.yaw, "left", params), params)
    lead_in = round(params.steps_lead_in / dt)
    first_lift = lead_in + max(1, double // 2)
    feet = dict(state.feet)
    steps, transfers, merges = [], [], []
    load, switch_start, lift = MIDDLE_LOAD, lead_in, first_lift
    for i, (foot, target) in enumerate(targets):
        impact = lift + step - double
        transfers.append(Transfer(switch_start, lift, load, full_load(other(foot))))
        if i > 0:
            merges.append(MergePoint(switch_start + round(gait.merge_ratio * (lift - switch_start))))
        steps.append(Step(foot, feet[foot], target, lift, impact, from_standing=i == 0))
        feet[foot] = target
        load, switch_start, lift = full_load(other(foot)), impact, impact + double
    settled = switch_start + gait.final_switch
    transfers.append(Transfer(switch_start, settled, load, MIDDLE_LOAD))
    merges.append(MergePoint(switch_start + round(gait.merge_ratio * gait.final_switch)))
    standing = range(settled + gait.standing_replan, k_end + 1, gait.standing_replan)
    merges.extend(MergePoint(k, settled, settled + gait.rest) for k in standing)
    return Timeline(
        start=state.k,
        end=k_end,
        feet=dict(state.feet),
        impacts=dict(state.impacts),
        initial_load=state.load,
        steps=tuple(steps),
        transfers=tuple(transfers),
        merges=tuple(m for m in merges if state.k < m.k <= k_end),
    )


def moved_with(pose: SolePose, planned: SolePose, measured: SolePose) -> SolePose:
    """`pose` carried by the rigid planar motion that takes `planned` to `measured` (positions [m], yaws [rad])."""
    turn = yaw_difference(measured.yaw, planned.yaw)
    c, s = math.cos(turn), math.sin(turn)
    dx, dy = pose.x - planned.x, pose.y - planned.y
    return SolePose(measured.x + c * dx - s * dy, measured.y + s * dx + c * dy, pose.yaw + turn)


def corrected_timeline(timeline: Timeline, k: int, planned: dict[Foot, SolePose],
                       measured: dict[Foot, SolePose]) -> Timeline:
    """The rest of a fixed walk from merge sample `k`, restarted from measured feet (closed loop, Fig. 8).

    Args:
        timeline: The walk in force (its steps that land after `k` are the remaining ones).
        k: A merge point of it (both feet on the ground).
        planned: The sole poses it plans at `k`.
        measured: The measured sole poses at `k` (yaws on the planned branch).

    Returns:
        A timeline from `k` with the same lift-offs, impacts, transfers and merge points; both feet start
        measured, and every remaining foothold is the planned one moved rigidly with the stance foot of the
        next step (the foot that does not lift next), so the sequence's step lengths and turns are kept
        relative to where that foot really is.
    """
    remaining = [s for s in timeline.steps if s.impact > k]
    stance: Foot = other(remaining[0].foot) if remaining else "left"
    feet = dict(measured)
    steps = []
    for step in remaining:
        target = moved_with(step.target, planned[stance], measured[stance])
        steps.append(Step(step.foot, feet[step.foot], target, step.lift, step.impact, step.from_standing))
        feet[step.foot] = target
    impacts = dict(timeline.impacts)
    for step in timeline.steps:
        if step.impact <= k:
            impacts[step.foot] = step.impact
    return Timeline(
        start=k,
        end=timeline.end,
        feet=dict(measured),
        impacts=impacts,
        initial_load=timeline.initial_load,
        steps=tuple(steps),
        transfers=timeline.transfers,
        merges=tuple(m for m in timeline.merges if m.k > k),
    )


__all__ = ["corrected_timeline", "fixed_steps_timeline", "last_impact_sample", "moved_with", "step_targets"]
