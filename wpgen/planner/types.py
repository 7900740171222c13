"""Typed outputs of the footstep planner (paper III-A)."""

from __future__ import annotations

import bisect
import functools
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

Foot = Literal["left", "right"]


@dataclass(frozen=True)
class Foothold:
    """One foothold: where a sole lands and when (a row of footsteps.csv).

    Attributes:
        foot: "left" or "right".
        x, y: Sole frame origin in the world [m].
        yaw: Sole rotation about world z [rad].
        impact_time: When the foot lands [s] (0 for the initial feet).
        lift_time: When the foot left its previous foothold [s] (None for the initial feet).
    """

    foot: Foot
    x: float
    y: float
    yaw: float
    impact_time: float
    lift_time: float | None = None


@dataclass(frozen=True, eq=False)
class ContactSchedule:
    """Everything the planner interpolates, sampled every dt from ``t[0]``.

    All arrays have N rows. Feet are sole poses (x, y, z, yaw) in the world.

    Attributes:
        t: Sample times [s] (t[k] = t[0] + k dt).
        lfoot, rfoot: (N, 4) planned left/right sole poses [m, m, m, rad].
        lfoot_contact, rfoot_contact: (N,) bool, the foot is on the ground.
        left_load: (N,) normalised load of the left foot in [0, 1] (right = 1 - left).
        zmp_ref: (N, 2) ZMP reference for the MPC, world [m].
        phase: (N,) int8 phase code of the left foot (see ``PHASES``), for reports.
    """

    t: np.ndarray
    lfoot: np.ndarray
    rfoot: np.ndarray
    lfoot_contact: np.ndarray
    rfoot_contact: np.ndarray
    left_load: np.ndarray
    zmp_ref: np.ndarray
    phase: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @property
    def dt(self) -> float:
        return float(self.t[1] - self.t[0]) if len(self) > 1 else 0.01


PHASES = {"switch_in": 0, "stance": 1, "switch_out": 2, "swing": 3}
"""Phase codes of a foot (paper III-A: switch-in -> stance -> switch-out -> swing)."""


@dataclass(frozen=True, eq=False)
class PlanSegment:
    """One replan of the receding-horizon planner, valid from its merge point on.

    Attributes:
        t_merge: Time [s] of the merge point at which this plan takes over (0 for the first plan).
        schedule: The plan's own schedule from ``t_merge`` to its horizon end (what the MPC previews).
    """

    t_merge: float
    schedule: ContactSchedule


@dataclass(frozen=True, eq=False)
class WalkPlan:
    """Output of the receding-horizon planner for a whole scenario.

    Attributes:
        footholds: Executed footholds in time order, the two initial feet first.
        schedule: The executed (stitched) schedule from t = 0 to the scenario's end.
        segments: Every replan, in time order; ``segments[i]`` is active on
            [segments[i].t_merge, segments[i+1].t_merge).
        reference_kind: "joystick" | "waypoints" | "steps".
        lag: How far the unicycle lagged the reference (metrics for meta.json).
        stats: Other planner figures for meta.json (replans, steps, ...).
    """

    footholds: tuple[Foothold, ...]
    schedule: ContactSchedule
    segments: tuple[PlanSegment, ...]
    reference_kind: str
    lag: dict[str, Any] = field(default_factory=dict)
    stats: dict[str, Any] = field(default_factory=dict)

    def segment_at(self, t: float) -> PlanSegment:
        """The plan active at time t [s] (binary search over the merge times)."""
        i = bisect.bisect_right(self._merge_times, t + 1e-9) - 1
        return self.segments[max(i, 0)]

    @functools.cached_property
    def _merge_times(self) -> list[float]:
        return [seg.t_merge for seg in self.segments]
