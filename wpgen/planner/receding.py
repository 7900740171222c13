"""The receding-horizon footstep planner over a whole scenario (paper III-A, "merge points").

A replan covers ``horizon`` seconds, but only its part up to its first merge point (the
middle of the next double support, or the next check while standing) is executed: there
the next replan takes over, from the state of the robot at that instant and the newest
reference, as if the joystick had been read online. The new plan starts from the same
feet, load and load rate, so feet, ZMP reference and load are continuous across the merge
(the feet do not move in a double support, so no velocity needs matching). A caller that
measures the feet (torque control, paper IV-C) passes them to :func:`merge_state` and the
new plan starts from the measured footholds instead.

:func:`plan_walk` runs the loop offline: it is the special case of
:class:`~wpgen.planner.stepper.RecedingPlanner` (the steppable planner of a closed loop) where
every replan starts from the predicted state.
"""

from __future__ import annotations

from typing import Any, Callable

from wpgen.params import DT, PlannerParams
from wpgen.planner.rules import planner_param_problems, refuse, stop_sample
from wpgen.planner.stepper import RecedingPlanner, merge_state
from wpgen.planner.types import WalkPlan
from wpgen.timing import Timings


def check_planner_params(params: PlannerParams, dt: float = DT) -> None:
    """Refuse parameter combinations the planner cannot honour, with :class:`InputError` (rules.py)."""
    refuse(planner_param_problems(params, dt))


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
    planner = RecedingPlanner(reference, duration, params, dt=dt, measured_feet=measured_feet, timings=timings)
    if on_progress is not None:
        on_progress(0.0)
    while (k := planner.next_merge_k) is not None:
        if on_progress is not None and planner.kind != "steps":
            on_progress(k * dt)
        planner.advance(k)
    return planner.result()


__all__ = ["check_planner_params", "merge_state", "plan_walk", "planner_param_problems", "stop_sample"]
