"""Bisection of one parameter of a sweep: the threshold between variants that meet the requirements and those
that do not (e.g. the push force at which the robot falls), so a study does not need a dense grid.

Each group (a grid point and a mode) evaluates ``low`` and ``high`` first, in parallel, then halves the bracket
until it is narrower than ``tolerance``; groups run in parallel with each other.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass
class BisectGroup:
    """The bracket of one grid point in one mode: `passed` met the requirements, `failed` did not."""

    values: dict[str, Any]
    mode: str
    parameter: str
    low: float
    high: float
    tolerance: float
    outcomes: dict[float, bool] = field(default_factory=dict)
    pending: set[float] = field(default_factory=set)

    def next_values(self) -> list[float]:
        """The parameter values to evaluate now (none while one is running, or once the search is over)."""
        if self.pending or self.finished:
            return []
        todo = [v for v in (self.low, self.high) if v not in self.outcomes]
        if not todo:
            passed, failed = self.bracket()
            assert passed is not None and failed is not None  # low met and high did not: not finished
            todo = [round(0.5 * (passed + failed), 10)]
        self.pending.update(todo)
        return todo

    def record(self, value: float, meets: bool) -> None:
        self.pending.discard(value)
        self.outcomes[value] = meets

    def bracket(self) -> tuple[float | None, float | None]:
        """(value closest to the threshold that met, value closest to it that did not), on the low-high line."""
        sign = 1.0 if self.high > self.low else -1.0
        met = [v for v, ok in self.outcomes.items() if ok]
        missed = [v for v, ok in self.outcomes.items() if not ok]
        passed = max(met, key=lambda v: sign * v) if met else None
        failed = min((v for v in missed if passed is None or sign * v > sign * passed), key=lambda v: sign * v,
                     default=None)
        return passed, failed

    @property
    def finished(self) -> bool:
        if self.low not in self.outcomes or self.high not in self.outcomes:
            return False
        if not self.outcomes[self.low] or self.outcomes[self.high]:
            return True
        passed, failed = self.bracket()
        return passed is None or failed is None or abs(failed - passed) <= self.tolerance

    def summary(self) -> dict[str, Any]:
        passed, failed = self.bracket()
        if self.low in self.outcomes and not self.outcomes[self.low]:
            passed, failed = None, self.low
        return {"values": self.values, "mode": self.mode, "parameter": self.parameter, "passed": passed,
                "failed": failed, "trials": len(self.outcomes), "finished": self.finished,
                "note": ("low already fails" if passed is None and failed == self.low else
                         "high still meets the requirements" if failed is None and passed is not None else "")}

    def trials_bound(self) -> int:
        """Most evaluations this group needs (for the progress bar)."""
        width, count = abs(self.high - self.low), 2
        while width > self.tolerance:
            width /= 2
            count += 1
        return count


__all__ = ["BisectGroup"]
