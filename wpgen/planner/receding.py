"""The receding-horizon footstep planner over a whole scenario (paper III-A, "merge points").

A replan covers ``horizon`` seconds, but only its part up to its first merge point (the
middle of the next double support, or the next check while standing) is executed: there
the next replan takes over, from the state of the robot at that instant and the newest
reference, as if the joystick had been read online. The new plan starts from the same
feet, load and load rate, so feet, ZMP reference and load are continuous across the merge
(the feet do not move in a double support, so no velocity needs matching). A caller that
measures the feet (torque control, paper IV-C) passes them to :func:`merge_state` and the
new plan starts from the measured footholds instead.

:func:`plan_walk` runs the loop offline; :func:`initial_state`, :func:`replan` and
:func:`merge_state` are the same steps for a closed loop that interleaves them with a simulation.
"""

from __future__ import annotations

import math
import time
from typing import Any, Callable

import numpy as np

from wpgen.errors import InfeasibleError, InputError
from wpgen.params import DT, PlannerParams
from wpgen.timing import Timings
from wpgen.planner.fixed_steps import fixed_steps_timeline
from wpgen.planner.interpolation import concatenate, interpolate, load_profile, slice_schedule
from wpgen.planner.lag import lag_metrics, stitch_unicycles
from wpgen.planner.references import reference_kind
from wpgen.planner.rules import Problem, planner_param_problems, reference_problems, stop_sample
from wpgen.planner.segment import MergeState, Replan, initial_state, measured_sole, replan
from wpgen.planner.timeline import FEET, MergePoint, SolePose, Step, Timeline
from wpgen.planner.types import ContactSchedule, Foot, Foothold, PlanSegment, WalkPlan
from wpgen.planner.unicycle import UnicycleTrajectory


def check_planner_params(params: PlannerParams, dt: float = DT) -> None:
    """Refuse parameter combinations the planner cannot honour, with :class:`InputError` (rules.py)."""
    _refuse(planner_param_problems(params, dt))


def _refuse(problems: list[Problem]) -> None:
    if problems:
        raise InputError("; ".join(f"{field}: {message}" for field, message in problems))


def merge_state(
    timeline: Timeline, merge: MergePoint, dt: float, measured_feet: dict[str, Any] | None = None
) -> MergeState:
    """The robot at a merge point of a replan, optionally with measured sole poses.

    Args:
        timeline: The active replan.
        merge: One of its merge points.
        dt: Control period [s].
        measured_feet: {"left": (x, y, yaw), "right": (x, y, yaw)} measured sole poses [m, rad] that replace
            the planned footholds (both feet are on the ground at a merge point); wrapped yaws are taken on the
            planned yaws' branch.
    """
    feet = dict(timeline.feet)
    impacts = dict(timeline.impacts)
    for step in timeline.steps:
        if step.impact <= merge.k:
            feet[step.foot], impacts[step.foot] = step.target, step.impact
    if measured_feet is not None:
        feet = {foot: measured_sole(measured_feet[foot], feet[foot].yaw) for foot in FEET}
    load, rate = load_profile(timeline, np.array([merge.k]), dt)
    return MergeState(
        merge.k, feet, impacts, float(load[0]), float(rate[0]), merge.standing_since, merge.earliest_start
    )


def _footholds(initial: dict[Foot, SolePose], steps: list[Step], dt: float) -> tuple[Foothold, ...]:
    """footsteps.csv rows: the initial feet (impact 0, no lift), then every executed step in time order."""
    rows = [Foothold(foot, initial[foot].x, initial[foot].y, initial[foot].yaw, 0.0) for foot in FEET]
    rows += [
        Foothold(s.foot, s.target.x, s.target.y, s.target.yaw, s.impact * dt, s.lift * dt)
        for s in sorted(steps, key=lambda s: s.impact)
    ]
    return tuple(rows)


def _step_stats(footholds: tuple[Foothold, ...], steps: list[Step], dt: float) -> dict[str, Any]:
    """Figures of the executed walk: steps and pauses apart.

    A step's duration runs from the other foot's previous impact to its impact (eq. 16). A step that starts
    from standing (after a stop) does not have one: the impact-to-impact interval that contains a stop is a
    pause, reported as ``pauses`` and ``pause_interval_max`` [s]. Swing lengths cover every step.
    """
    from_standing = {s.impact * dt for s in steps if s.from_standing}
    last: dict[str, Foothold] = {}
    durations, pauses, lengths = [], [], []
    for f in footholds:
        stance = last.get("right" if f.foot == "left" else "left")
        if f.lift_time is not None and stance is not None:
            if stance.impact_time > 0:
                (pauses if f.impact_time in from_standing else durations).append(f.impact_time - stance.impact_time)
            previous = last[f.foot]
            lengths.append(math.hypot(f.x - previous.x, f.y - previous.y))
        last[f.foot] = f
    summary: dict[str, Any] = {"steps": len(lengths), "pauses": len(pauses)}
    if durations:
        summary.update(step_duration_min=min(durations), step_duration_max=max(durations))
    if pauses:
        summary.update(pause_interval_max=max(pauses))
    if lengths:
        summary.update(swing_length_mean=float(np.mean(lengths)), swing_length_max=max(lengths))
    return summary


def _fixed_walk(reference: Any, state: MergeState, params: PlannerParams, n: int, dt: float) -> WalkPlan:
    """A ``steps`` reference: one plan for the whole walk, cut at its merge points into segments."""
    timeline = fixed_steps_timeline(reference, state, params, k_end=n, dt=dt)
    schedule = interpolate(timeline, params, dt)
    horizon = round(params.horizon / dt)
    starts = [0] + [m.k for m in timeline.merges if m.k < n]
    segments = tuple(PlanSegment(k * dt, slice_schedule(schedule, k, min(k + horizon, n) + 1)) for k in starts)
    footholds = _footholds(timeline.feet, list(timeline.steps), dt)
    stats = {"replans": len(segments), **_step_stats(footholds, list(timeline.steps), dt)}
    return WalkPlan(footholds, schedule, segments, "steps", lag={}, stats=stats)


def plan_walk(
    reference: Any,
    duration: float,
    params: PlannerParams,
    *,
    dt: float = DT,
    measured_feet: dict[str, Any] | None = None,
    on_progress: Callable[[float], None] | None = None,
    timings: Timings | None = None,
) -> WalkPlan:
    """Plan footholds, phases, feet, load and ZMP reference for a scenario (paper III-A).

    Args:
        reference: A joystick, waypoints or steps reference (wpgen.scenario, or any object with its attributes).
        duration: Scenario length [s]; the schedule covers t = 0, dt, ..., duration and ends standing still,
            the last impact at least last_switch_time + rest_time before the end.
        params: Planner parameters.
        dt: Control period [s].
        measured_feet: Optional measured sole poses at t = 0, {"left": (x, y, yaw), "right": (x, y, yaw)}.
        on_progress: Called with the time [s] of every merge point as the plan advances.
        timings: Receives ``"planner"`` [s] per replan (once for a fixed ``steps`` walk).

    Returns:
        The executed footholds, the stitched schedule, every replan and the lag of the unicycle.

    Raises:
        InputError: Unknown reference kind, or a rule of :mod:`wpgen.planner.rules` broken: impossible parameters,
            a duration off the control grid, a steps sequence breaking eq. 16-17 or too long for the scenario.
        InfeasibleError: A replan has no merge point within its horizon.
    """
    from wpgen.planner.stepper import RecedingPlanner

    planner = RecedingPlanner(reference, duration, params, dt=dt, measured_feet=measured_feet, timings=timings)
    if on_progress is not None:
        on_progress(0.0)
    while (k := planner.next_merge_k) is not None:
        if on_progress is not None and planner.kind != "steps":
            on_progress(k * dt)
        planner.advance(k)
    return planner.result()


__all__ = ["check_planner_params", "merge_state", "plan_walk", "planner_param_problems", "stop_sample"]
