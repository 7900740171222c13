"""Contact detection from the feet's F/T: a Schmitt trigger on each foot's normal force with dwell times.

As on the robot (iDynTree's / BLF's ``SchmittTriggerDetector``): a foot out of contact makes contact once
its normal force has stayed >= the make threshold for the make time; a foot in contact breaks it once the
force has stayed < the break threshold for the break time. Unlike BLF's (whose timer is not restarted by a
dip), a dip back across the threshold restarts the dwell. Thresholds and times: :class:`EstimatorParams`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from wpgen.estimation.params import EstimatorParams

DWELL_TOLERANCE = 1e-9
"""Slack on the dwell comparison [s] (ticks of 10 ms in float time)."""


@dataclass(frozen=True)
class ContactState:
    """One contact's state: ``active`` and the time [s] of its last switch (when the dwell completed)."""

    active: bool
    switch_time: float


class SchmittTrigger:
    """Hysteresis with dwell times on one signal.

    Args:
        make_threshold, break_threshold: On at >= make, off at < break (make >= break) [signal unit].
        make_time, break_time: How long the signal must stay across a threshold to switch [s].
        active: Initial state; t0: its switch time [s].
    """

    def __init__(self, make_threshold: float, break_threshold: float, make_time: float, break_time: float,
                 active: bool = False, t0: float = -math.inf) -> None:
        if break_threshold > make_threshold:
            raise ValueError(f"break threshold {break_threshold} above the make threshold {make_threshold}")
        self.make_threshold, self.break_threshold = make_threshold, break_threshold
        self.make_time, self.break_time = make_time, break_time
        self.reset(active, t0)

    def reset(self, active: bool, t: float) -> None:
        self.state = ContactState(active, t)
        self._since: float | None = None

    def update(self, t: float, value: float) -> ContactState:
        """The state after a sample ``value`` at time ``t`` [s] (times must not decrease)."""
        active = self.state.active
        crossing = value < self.break_threshold if active else value >= self.make_threshold
        if not crossing:
            self._since = None
            return self.state
        if self._since is None:
            self._since = t
        dwell = self.break_time if active else self.make_time
        if t - self._since >= dwell - DWELL_TOLERANCE:
            self.state = ContactState(not active, t)
            self._since = None
        return self.state


class ContactDetector:
    """The two feet's Schmitt triggers on their normal forces [N]."""

    FEET = ("left", "right")

    def __init__(self, params: EstimatorParams) -> None:
        self.triggers = {foot: SchmittTrigger(params.contact_make_force, params.contact_break_force,
                                              params.contact_make_time, params.contact_break_time) for foot in self.FEET}

    def reset(self, t: float, active: bool = True) -> None:
        """Both feet in (or out of) contact since ``t`` [s] (the robot starts standing)."""
        for trigger in self.triggers.values():
            trigger.reset(active, t)

    def update(self, t: float, normal_force: dict[str, float]) -> dict[str, ContactState]:
        """{foot: ContactState} after the feet's normal forces [N] at time ``t`` [s]."""
        return {foot: self.triggers[foot].update(t, normal_force[foot]) for foot in self.FEET}


__all__ = ["ContactDetector", "ContactState", "SchmittTrigger"]
