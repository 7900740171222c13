"""The planner's rules: what a parameter set or a fixed step sequence must satisfy (paper eq. 16-17).

Every rule lives here once, as a function returning ``(field, message)`` problems (empty when
fine): the scenario validation reports the first one with its YAML line, and the planner refuses
the same combinations with :class:`~wpgen.errors.InputError` when called directly. Fields are
dotted paths of the scenario file (``planner.t_min``, ``reference.length``, ``duration``).

Rules:

- eq. 16-17 bounds are coherent (t_min <= t_max, nominal width below d_max, w_min below it);
- every phase lasts at least :data:`MIN_PHASE`, for every reference kind: the swing and the
  double support of the shortest step, the half double support that starts a walk from
  standing, and the final switch;
- the fastest walk the limits allow covers ``min_step_length`` within t_max (else the robot could
  only stand or stop and go), and a joystick ``joystick_reach`` makes a full press that fast;
- every time laid on the control grid (scenario duration, fixed step timings, planner times) is
  a whole number of control periods;
- a fixed ``steps`` sequence meets eq. 16 (its duration in [t_min, t_max]) and eq. 17 (each swing
  lands within d_max of the stance foot, turns at most theta_max, keeps w_min), and ends in time.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from wpgen.errors import InputError
from wpgen.params import DT, PlannerParams, field_problems
from wpgen.planner.angles import yaw_difference
from wpgen.planner.fixed_steps import last_impact_sample, step_targets
from wpgen.planner.footsteps import CONSTRAINT_SLACK, left_in_right_y
from wpgen.planner.timeline import SolePose, other
from wpgen.planner.unicycle import state_from_sole, velocity_limits

MIN_PHASE = 0.05
"""Shortest swing or double support [s] (5 control samples): shorter phases are a jump, not a step."""

GRID_TOLERANCE = 1e-9
"""[-] a time within this many control periods of the grid counts as on it (decimal round-off)."""

Problem = tuple[str, str]
"""(dotted field of the scenario file, message with units)."""

GRID_TIMES = ("last_switch_time", "rest_time", "standing_replan_period", "steps_lead_in")
"""Planner times laid on the control grid as they are [s] (t_min and t_max are bounds, rounded inwards)."""


def off_grid(value: float, dt: float = DT) -> bool:
    """True when `value` [s] is not a whole number of control periods `dt` [s]."""
    return abs(value / dt - round(value / dt)) > GRID_TOLERANCE * max(1.0, abs(value / dt))


def grid_problem(field: str, value: float, dt: float = DT) -> list[Problem]:
    """The problem of a time [s] that is not on the control grid, naming its neighbours on it."""
    if not off_grid(value, dt):
        return []
    below = math.floor(value / dt) * dt
    return [(field, f"{value} s is not a multiple of the {dt} s control period; use {below:.2f} s or "
                    f"{below + dt:.2f} s")]


def phase_problems(double_support: float, swing: float, where: str, what: str) -> list[Problem]:
    """The one phase rule (:data:`MIN_PHASE`) for a step of `double_support` and `swing` [s].

    A walk from standing starts with half a double support, so that half must last MIN_PHASE too.
    """
    problems = []
    if swing < MIN_PHASE - 1e-9:
        problems.append((where, f"{what} leaves a swing of {swing:.3f} s, shorter than {MIN_PHASE} s "
                                f"({round(MIN_PHASE / DT)} control samples)"))
    if double_support / 2.0 < MIN_PHASE - 1e-9:
        problems.append((where, f"{what} gives a double support of {double_support:.3f} s, whose first half "
                                f"(the switch that starts a walk) is shorter than {MIN_PHASE} s"))
    return problems


def planner_param_problems(params: PlannerParams, dt: float = DT) -> list[Problem]:
    """Every planner parameter combination the planner cannot honour (any reference kind), declared bounds first."""
    problems: list[Problem] = field_problems(params, "planner")
    if problems:
        return problems
    if params.t_min > params.t_max:
        problems.append(("planner.t_min", f"t_min ({params.t_min} s) is larger than t_max ({params.t_max} s)"))
    if params.nominal_width >= params.d_max:
        problems.append(("planner.nominal_width", f"nominal_width ({params.nominal_width} m) must be below d_max "
                                                  f"({params.d_max} m), or no step fits (eq. 17c)"))
    if params.w_min > params.nominal_width:
        problems.append(("planner.w_min", f"w_min ({params.w_min} m) exceeds nominal_width ({params.nominal_width} m):"
                                          " standing square would break eq. 17e"))
    if params.rest_time < 0.0 or params.standing_replan_period <= 0.0:
        problems.append(("planner.rest_time", f"rest_time ({params.rest_time} s) must be >= 0 and "
                                              f"standing_replan_period ({params.standing_replan_period} s) > 0"))
    problems += phase_problems(params.switch_ratio * params.t_min, (1.0 - params.switch_ratio) * params.t_min,
                               "planner.switch_ratio",
                               f"switch_ratio {params.switch_ratio} of the shortest step (t_min {params.t_min} s)")
    if params.last_switch_time < MIN_PHASE - 1e-9:
        problems.append(("planner.last_switch_time", f"last_switch_time ({params.last_switch_time} s) is shorter "
                                                     f"than {MIN_PHASE} s"))
    for name in GRID_TIMES:
        problems += grid_problem(f"planner.{name}", getattr(params, name), dt)
    if problems:
        return problems  # the speed rules below assume coherent bounds
    v_max, _ = velocity_limits(params)
    if v_max * params.t_max < params.min_step_length:
        problems.append(("planner.t_max", f"the fastest walk the limits allow ({v_max:.4f} m/s) covers "
                                          f"{v_max * params.t_max:.3f} m in t_max ({params.t_max} s), less than "
                                          f"min_step_length ({params.min_step_length} m): it could only stop and go"))
    derived = v_max / params.unicycle_gain
    if params.joystick_reach is not None and params.joystick_reach < derived * (1.0 - 1e-6):
        problems.append(("planner.joystick_reach", f"joystick_reach ({params.joystick_reach} m) makes a full press "
                                                   f"{params.joystick_reach * params.unicycle_gain:.4f} m/s, slower than "
                                                   f"the fastest walk the limits allow ({v_max:.4f} m/s); leave it out "
                                                   f"(derived: v_max / unicycle_gain = {derived:.4f} m) or set it "
                                                   "at least that large"))
    return problems


def steps_problems(reference: Any, duration: float, params: PlannerParams, dt: float = DT) -> list[Problem]:
    """Every rule a fixed ``steps`` sequence breaks with these planner limits (eq. 16-17, phases, grid, fit)."""
    problems: list[Problem] = []
    problems += grid_problem("reference.duration", reference.duration, dt)
    problems += grid_problem("reference.double_support", reference.double_support, dt)
    swing = reference.duration - reference.double_support
    problems += phase_problems(reference.double_support, swing, "reference.double_support",
                               f"double_support {reference.double_support} s in steps of {reference.duration} s")
    if not params.t_min - 1e-9 <= reference.duration <= params.t_max + 1e-9:
        problems.append(("reference.duration", f"steps of {reference.duration} s are outside [t_min, t_max] = "
                                               f"[{params.t_min}, {params.t_max}] s (eq. 16); change the duration or "
                                               "set planner.t_min / planner.t_max"))
    problems += _sequence_problems(reference, params)
    if problems:
        return problems
    last, stop = last_impact_sample(reference, params, dt), stop_sample(duration, params, dt)
    if last > stop:
        problems.append(("reference.count", f"{int(reference.count)} steps of {reference.duration} s (after "
                                            f"{params.steps_lead_in} s standing, plus the closing step) end at "
                                            f"t={last * dt:.2f} s, but the walk must be over by t={stop * dt:.2f} s "
                                            f"to switch ({params.last_switch_time} s) and stand still "
                                            f"({params.rest_time} s) before the scenario ends at {duration} s"))
    return problems


def _sequence_problems(reference: Any, params: PlannerParams) -> list[Problem]:
    """Eq. 17c-e for every swing of the sequence, the closing step included: the first problem found."""
    m = params.nominal_width / 2.0
    feet = {"left": SolePose(0.0, m, 0.0), "right": SolePose(0.0, -m, 0.0)}
    start = state_from_sole(0.0, m, 0.0, "left", params)
    for i, (foot, target) in enumerate(step_targets(reference, start, params), start=1):
        stance = feet[other(foot)]
        name = f"step {i} ({foot} foot{', the closing step' if i == reference.count + 1 else ''})"
        distance = math.hypot(target.x - stance.x, target.y - stance.y)
        if distance > params.d_max + CONSTRAINT_SLACK:
            return [("reference.length", f"{name} lands {distance:.3f} m from the {other(foot)} foot, more than "
                                         f"d_max ({params.d_max} m, eq. 17c); shorten the steps or set planner.d_max")]
        turn = abs(yaw_difference(target.yaw, stance.yaw))
        if turn > params.theta_max + CONSTRAINT_SLACK:
            return [("reference.turn", f"{name} turns {turn:.4f} rad from the {other(foot)} foot, more than "
                                       f"theta_max ({params.theta_max} rad, eq. 17d); turn less per step or set "
                                       "planner.theta_max")]
        feet[foot] = target
        left, right = feet["left"], feet["right"]
        width = float(left_in_right_y(np.array([left.x, left.y, left.yaw]), np.array([right.x, right.y, right.yaw]))[0])
        if width < params.w_min - CONSTRAINT_SLACK:
            return [("reference.turn", f"{name} puts the left sole {width:.3f} m to the left of the right sole, less "
                                       f"than w_min ({params.w_min} m, eq. 17e): the feet would cross; use a smaller "
                                       "turn or a longer step")]
    return []


def duration_problems(duration: float, dt: float = DT) -> list[Problem]:
    """The scenario duration [s] is a whole number of control periods (the plan ends exactly there)."""
    return grid_problem("duration", duration, dt)


def stop_sample(duration: float, params: PlannerParams, dt: float = DT) -> int:
    """Last sample at which a foot may land: the walk must then switch and stand still before `duration` [-]."""
    return math.floor((duration - params.last_switch_time - params.rest_time) / dt + 1e-9)


def reference_problems(reference: Any, duration: float, params: PlannerParams, dt: float = DT) -> list[Problem]:
    """Every planner rule a scenario breaks: duration on the grid, parameters, and a fixed sequence's steps."""
    problems = duration_problems(duration, dt) + planner_param_problems(params, dt)
    if not problems and getattr(reference, "kind", None) == "steps":
        problems += steps_problems(reference, duration, params, dt)
    return problems



def refuse(problems: list[Problem]) -> None:
    """Raise :class:`InputError` listing every (field, message) problem (nothing when the list is empty)."""
    if problems:
        raise InputError("; ".join(f"{field}: {message}" for field, message in problems))


__all__ = [
    "refuse",
    "GRID_TIMES",
    "MIN_PHASE",
    "Problem",
    "duration_problems",
    "grid_problem",
    "off_grid",
    "phase_problems",
    "planner_param_problems",
    "reference_problems",
    "steps_problems",
    "stop_sample",
]
