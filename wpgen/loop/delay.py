"""Measurement-to-actuation delay: the command computed from observation k acts at tick k + d.

``controller.delay`` [ms] over the 10 ms tick gives d (0, 5 -> refused, 10 -> 1, 20 -> 2). The loop pushes
every command it computes and applies what comes out; until d commands have been pushed the output is the
initial command (the robot holds its start: the standing posture or its holding torques).
"""

from __future__ import annotations

from collections import deque
from typing import Generic, TypeVar

from wpgen.errors import InputError
from wpgen.params import DT

C = TypeVar("C")

TICK_TOLERANCE = 1e-9
"""A delay within this of a whole number of ticks [s] counts as one."""


def delay_ticks(delay_s: float, dt: float = DT) -> int:
    """d: the delay [s] in whole ticks of `dt` [s].

    Raises:
        InputError: A negative delay, or one that is not a whole number of ticks.
    """
    ticks = delay_s / dt
    if delay_s < 0.0 or abs(ticks - round(ticks)) > TICK_TOLERANCE / dt:
        raise InputError(f"controller.delay: {delay_s * 1e3:g} ms is not a whole number of {dt * 1e3:g} ms ticks")
    return round(ticks)


class DelayLine(Generic[C]):
    """FIFO of d commands: ``push(c_k)`` returns ``c_{k-d}`` (``initial`` while k < d; ``c_k`` itself for d = 0).

    Args:
        ticks: d >= 0.
        initial: The command acting before the first delayed one arrives.
    """

    def __init__(self, ticks: int, initial: C) -> None:
        if ticks < 0:
            raise InputError(f"controller.delay: {ticks} ticks is negative")
        self.ticks = ticks
        self._queue: deque[C] = deque([initial] * ticks)

    def push(self, command: C) -> C:
        """Enqueue the command computed at this tick; the one that acts now."""
        if self.ticks == 0:
            return command
        self._queue.append(command)
        return self._queue.popleft()

    def pending(self) -> list[C]:
        """The commands computed but not yet acting, oldest first."""
        return list(self._queue)


__all__ = ["DelayLine", "delay_ticks"]
