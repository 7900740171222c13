"""The largest push a walk survives: bisection over the force of a lateral chest push (issues 8, 9).

A push of ``force`` [N] along world y (sign: direction) acts on the chest for ``duration`` (0.1 s)
in the middle of a double support or of a single support of the walk; the robot survives when it
has not fallen ``watch`` seconds later (the rest of the walk is not simulated). The largest force
survived is bracketed by bisection to ``tolerance`` [N].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wpgen.errors import InputError

PHASES = ("double", "single")
"""Where the push lands: mid double support, or mid single support."""


@dataclass(frozen=True)
class PushResult:
    """Largest force survived [N] (``survived``) and smallest that toppled the robot (``fell``; None: none did)."""

    mode: str
    feedback: str
    phase: str
    direction: int
    t_push: float
    survived: float
    fell: float | None
    trials: int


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


def survives(scenario: Any, mode: str, feedback: str | None, t_push: float, force: float, *, duration: float = 0.1,
             watch: float = 2.5, body: str = "chest") -> bool:
    """Whether the walk survives a push of `force` [N] along world y at `t_push` [s] (simulated until t_push + watch)."""
    from wpgen.scenario.schema import Push
    from wpgen.sim.runner import simulate

    pushed = scenario.model_copy(update={"pushes": [Push(t=t_push, body=body, force=[0.0, force, 0.0], duration=duration)]})
    ticks = iter(range(10**9))
    stop_tick = round((t_push + watch) / 0.01)
    result = simulate(pushed, mode, feedback=feedback, should_stop=lambda: next(ticks) >= stop_tick)
    return not result.info["fell"] and result.info["failure"] is None


def largest_push(scenario: Any, mode: str, phase: str, direction: int, *, feedback: str | None = None,
                 high: float = 300.0, tolerance: float = 5.0) -> PushResult:
    """Bisection of the largest lateral push survived in `phase`, `direction` (+1: +y, -1: -y) [N]."""
    from wpgen.pipeline import plan_scenario
    from wpgen.robot import load_robot
    from wpgen.scenario import stage_params

    t_push = push_time(plan_scenario(scenario).plan, phase)
    if feedback is None and mode == "torque":
        feedback = "none"
    elif feedback is None:
        feedback = stage_params(scenario, load_robot(scenario.robot).defaults)["controller"].feedback
    low, fell, trials = 0.0, None, 0
    if survives(scenario, mode, feedback, t_push, direction * high):
        return PushResult(mode, feedback, phase, direction, t_push, high, None, 1)
    top = high
    trials = 1
    while top - low > tolerance:
        mid = 0.5 * (low + top)
        trials += 1
        if survives(scenario, mode, feedback, t_push, direction * mid):
            low = mid
        else:
            top = fell = mid
    return PushResult(mode, feedback, phase, direction, t_push, low, fell if fell is not None else top, trials)


__all__ = ["PHASES", "PushResult", "largest_push", "push_time", "survives"]
