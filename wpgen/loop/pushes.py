"""The largest push a walk survives: bisection over the force of a lateral chest push (issues 8, 9).

A push of ``force`` [N] along world y (sign: direction) acts on the chest for ``duration`` (0.1 s)
in the middle of a double support or of a single support of the walk; the robot survives when it
has not fallen ``watch`` seconds later (the rest of the walk is not simulated). The largest force
survived is bracketed to ``tolerance`` [N] by the sweeps' bisection (:class:`~wpgen.sweep.bisect.BisectGroup`),
one trial at a time.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from wpgen.errors import InputError
from wpgen.params import DT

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


def stop_at(t_stop: float, dt: float = DT) -> Callable[[], bool]:
    """A ``should_stop`` for :func:`~wpgen.loop.closed_loop.simulate` that ends the run at `t_stop` [s] (polled once a tick)."""
    stop_tick = round(t_stop / dt)
    ticks = iter(range(10**9))
    return lambda: next(ticks) >= stop_tick


def survives(scenario: Any, mode: str, feedback: str | None, t_push: float, force: float, *, duration: float = 0.1,
             watch: float = 2.5, body: str = "chest") -> bool:
    """Whether the walk survives a push of `force` [N] along world y at `t_push` [s] (simulated until t_push + watch)."""
    from wpgen.loop.closed_loop import simulate
    from wpgen.scenario.schema import Push

    pushed = scenario.model_copy(update={"pushes": [Push(t=t_push, body=body, force=[0.0, force, 0.0], duration=duration)]})
    result = simulate(pushed, mode, feedback=feedback, should_stop=stop_at(t_push + watch))
    return not result.info["fell"] and result.info["failure"] is None


def largest_push(scenario: Any, mode: str, phase: str, direction: int, *, feedback: str | None = None,
                 high: float = 300.0, tolerance: float = 5.0) -> PushResult:
    """Bisection of the largest lateral push survived in `phase`, `direction` (+1: +y, -1: -y) [N]."""
    from wpgen.pipeline import plan_scenario
    from wpgen.robot import load_robot
    from wpgen.scenario import stage_params
    from wpgen.sweep.bisect import BisectGroup

    t_push = push_time(plan_scenario(scenario).plan, phase)
    if feedback is None and mode == "torque":
        feedback = "none"
    elif feedback is None:
        feedback = stage_params(scenario, load_robot(scenario.robot).defaults)["controller"].feedback
    group = BisectGroup({}, mode, "force", 0.0, high, tolerance)
    group.record(0.0, True)  # the walk without a push stands (not simulated)
    while values := group.next_values():
        for value in values:
            group.record(value, survives(scenario, mode, feedback, t_push, direction * value))
    passed, failed = group.bracket()
    return PushResult(mode, feedback, phase, direction, t_push, passed if passed is not None else 0.0, failed,
                      len(group.outcomes) - 1)


__all__ = ["PHASES", "PushResult", "largest_push", "push_time", "stop_at", "survives"]
