"""The largest push a walk survives: bisection over the force of a chest push (issues 8, 9, 19).

A push of ``force`` [N] in the ground plane, along ``angle`` [deg] from world x (90: +y, -90: -y, 0: +x, 180: -x),
acts on the chest for ``duration`` (0.1 s; its impulse is ``force duration`` [N s]) in the middle of a double support or of a single support of the walk; the robot survives when it
has neither fallen nor got lost (stood with its CoM off the plan, :mod:`wpgen.loop.lost`) ``watch`` seconds later
(the rest of the walk is not simulated). The largest force
survived is bracketed to ``tolerance`` [N] by the sweeps' bisection (:class:`~wpgen.sweep.bisect.BisectGroup`),
one trial at a time. ``step_adjustment`` (None: the scenario's ``planner.step_adjustment``) turns the push
recovery by step adjustment on or off for every trial.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from wpgen.errors import InputError
from wpgen.params import DT

PHASES = ("double", "single")
"""Where the push lands: mid double support, or mid single support."""

DIRECTIONS = {"+y": 90.0, "y": 90.0, "1": 90.0, "+1": 90.0, "-y": -90.0, "-1": -90.0, "+x": 0.0, "x": 0.0, "-x": 180.0}
"""Names of push directions [deg from world x]; ``1`` and ``-1`` are the older ``--direction`` values (+y, -y)."""


def direction_angle(direction: str) -> float:
    """A push direction's angle [deg from world x]: a name of :data:`DIRECTIONS` or a number of degrees."""
    if direction.strip() in DIRECTIONS:
        return DIRECTIONS[direction.strip()]
    try:
        return float(direction)
    except ValueError:
        raise InputError(f"push direction '{direction}' is not one of {', '.join(DIRECTIONS)} nor an angle [deg]") from None


def direction_name(angle: float) -> str:
    """'+y', '-y', '+x', '-x' for the axes, else the angle [deg]."""
    names = {90.0: "+y", -90.0: "-y", 270.0: "-y", 0.0: "+x", 180.0: "-x", -180.0: "-x"}
    return names.get(float(angle), f"{angle:g} deg")


@dataclass(frozen=True)
class PushResult:
    """Largest force survived [N] (``survived``) and smallest that toppled the robot or left it lost (``fell``; None:
    none did).

    ``angle`` [deg from world x], ``duration`` [s], ``step_adjustment``: the recovery by step adjustment was on.
    """

    mode: str
    feedback: str
    phase: str
    angle: float
    t_push: float
    survived: float
    fell: float | None
    trials: int
    duration: float = 0.1
    step_adjustment: bool = False

    @property
    def impulse(self) -> float:
        """Impulse of the largest push survived [N s]."""
        return self.survived * self.duration


def push_time(plan: Any, phase: str, after: float = 3.0) -> float:
    """Time [s] of the middle of the first double (or single) support starting after `after` [s] in a plan."""
    if phase not in PHASES:
        raise InputError(f"push phase '{phase}' is not one of {', '.join(PHASES)}")
    s = plan.schedule
    both = np.asarray(s.lfoot_contact, bool) & np.asarray(s.rfoot_contact, bool)
    wanted = both if phase == "double" else ~both
    t = np.asarray(s.t)
    start = None
    for k in range(len(t)):
        if t[k] < after:
            continue
        if wanted[k] and start is None and (k == 0 or not wanted[k - 1]):
            start = k
        elif start is not None and not wanted[k]:
            return round(float(0.5 * (t[start] + t[k - 1])), 2)
    raise InputError(f"no {phase} support after t={after} s in the walk")


def stop_at(t_stop: float, dt: float = DT) -> Callable[[], bool]:
    """A ``should_stop`` for :func:`~wpgen.loop.closed_loop.simulate` that ends the run at `t_stop` [s] (polled once a tick)."""
    stop_tick = round(t_stop / dt)
    ticks = iter(range(10**9))
    return lambda: next(ticks) >= stop_tick


def with_planner(scenario: Any, **overrides: Any) -> Any:
    """`scenario` with these ``planner.*`` overrides added to its own (validated as a scenario's)."""
    from wpgen.scenario.schema import PlannerOverrides

    planner = scenario.planner.model_dump(exclude_none=True) if scenario.planner is not None else {}
    return scenario.model_copy(update={"planner": PlannerOverrides.model_validate({**planner, **overrides})})


def with_step_adjustment(scenario: Any, on: bool | None) -> Any:
    """`scenario` with ``planner.step_adjustment`` set to `on` (None: unchanged)."""
    return scenario if on is None else with_planner(scenario, step_adjustment=on)


def survives(scenario: Any, mode: str, feedback: str | None, t_push: float, force: float, *, duration: float = 0.1,
             watch: float = 2.5, body: str | None = None, angle: float = 90.0) -> bool:
    """Whether the walk survives a push of `force` [N] along `angle` [deg from world x] at `t_push` [s] (simulated
    until t_push + watch: neither fallen nor lost), on `body` (default: the robot's chest link, ``frames.chest`` of its robot.yaml)."""
    from wpgen.loop.closed_loop import simulate
    from wpgen.robot import load_robot
    from wpgen.scenario.schema import Push

    if body is None:
        body = load_robot(scenario.robot).frames.chest

    vector = [force * math.cos(math.radians(angle)), force * math.sin(math.radians(angle)), 0.0]
    pushed = scenario.model_copy(update={"pushes": [Push(t=t_push, body=body, force=vector, duration=duration)]})
    result = simulate(pushed, mode, feedback=feedback, should_stop=stop_at(t_push + watch))
    return not result.info["fell"] and not result.info.get("lost") and result.info["failure"] is None


def largest_push(scenario: Any, mode: str, phase: str, angle: float, *, feedback: str | None = None,
                 high: float = 300.0, tolerance: float = 5.0, duration: float = 0.1,
                 step_adjustment: bool | None = None) -> PushResult:
    """Bisection of the largest push survived in `phase` along `angle` [deg from world x; 90: +y] [N], lasting
    `duration` [s], with step adjustment on or off (None: the scenario's)."""
    from wpgen.pipeline import plan_scenario
    from wpgen.robot import load_robot
    from wpgen.scenario import stage_params
    from wpgen.sweep.bisect import BisectGroup

    scenario = with_step_adjustment(scenario, step_adjustment)
    t_push = push_time(plan_scenario(scenario).plan, phase)
    params = stage_params(scenario, load_robot(scenario.robot).defaults)
    if feedback is None and mode == "torque":
        feedback = "none"
    elif feedback is None:
        feedback = params["controller"].feedback
    group = BisectGroup({}, mode, "force", 0.0, high, tolerance)
    group.record(0.0, True)  # the walk without a push stands (not simulated)
    while values := group.next_values():
        for value in values:
            group.record(value, survives(scenario, mode, feedback, t_push, value, duration=duration, angle=angle))
    passed, failed = group.bracket()
    return PushResult(mode, feedback, phase, angle, t_push, passed if passed is not None else 0.0, failed,
                      len(group.outcomes) - 1, duration, params["planner"].step_adjustment)


__all__ = ["DIRECTIONS", "PHASES", "PushResult", "direction_angle", "direction_name", "largest_push", "push_time",
           "stop_at", "survives", "with_step_adjustment"]
