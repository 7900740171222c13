"""What the MPC previews at a tick: the active plan's ZMP reference and support polygons.

At tick t the plan active at t (``WalkPlan.segment_at``) gives, for the
preview samples t + dt ... t + N dt, its ZMP reference and the support
polygon of its planned contacts (eq. 18); past the end of the plan its last
sample is held. Polygons are computed once per plan segment over its whole
schedule, then every tick only slices them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wpgen.mpc.backends.base import TickData
from wpgen.mpc.polygon import SupportPolygons, support_polygons, sustained_contacts
from wpgen.planner.types import ContactSchedule, PlanSegment, WalkPlan
from wpgen.robot import SoleRectangle


@dataclass(frozen=True, eq=False)
class SegmentPreview:
    """ZMP reference and constrained support polygons of every sample of one plan segment.

    Attributes:
        t0: Time of the segment's first sample [s].
        zmp_ref: (L, 2) ZMP reference [m].
        polygons: Support polygons shrunk by the margin, of the contacts held
            over both intervals around each sample (:func:`sustained_contacts`).
    """

    t0: float
    zmp_ref: np.ndarray
    polygons: SupportPolygons


def segment_preview(schedule: ContactSchedule, soles: dict[str, SoleRectangle], margin: float) -> SegmentPreview:
    """The preview data of one segment's schedule (margin [m] inside the soles)."""
    lcontact = sustained_contacts(np.asarray(schedule.lfoot_contact, bool))
    rcontact = sustained_contacts(np.asarray(schedule.rfoot_contact, bool))
    neither = ~(lcontact | rcontact)
    lcontact = lcontact | (neither & schedule.lfoot_contact)  # a foot touching for one sample only
    rcontact = rcontact | (neither & schedule.rfoot_contact)
    polygons = support_polygons(schedule.t, schedule.lfoot, schedule.rfoot, lcontact, rcontact, soles, margin)
    zmp_ref = np.array(schedule.zmp_ref, float)
    for array in (zmp_ref, polygons.normals, polygons.offsets):  # ticks may hand out views of them
        array.setflags(write=False)
    return SegmentPreview(float(schedule.t[0]), zmp_ref, polygons)


class PreviewWindows:
    """Builds the :class:`TickData` of each tick of a receding-horizon run over a :class:`WalkPlan`."""

    def __init__(self, plan: WalkPlan | None, soles: dict[str, SoleRectangle], margin: float, horizon: int, dt: float):
        self.plan = plan
        self.soles = soles
        self.margin = margin
        self.horizon = horizon
        self.dt = dt
        self._steps = np.arange(1, horizon + 1)
        self._cache: dict[int, SegmentPreview] = {}

    def segment(self, segment: PlanSegment) -> SegmentPreview:
        """The (cached) preview data of a plan segment."""
        key = id(segment)
        if key not in self._cache:
            self._cache[key] = segment_preview(segment.schedule, self.soles, self.margin)
        return self._cache[key]

    def tick(self, chi: np.ndarray, t: float, segment: PlanSegment | None = None) -> TickData:
        """The QP data at time t [s] for the current state chi (3, 2), previewing `segment`
        (default: the plan's segment active at t)."""
        if segment is None:
            if self.plan is None:
                raise ValueError("PreviewWindows.tick: no segment given and no plan to take it from")
            segment = self.plan.segment_at(t)
        data = self.segment(segment)
        first = int(round((t - data.t0) / self.dt))
        if first >= 0 and first + self.horizon < len(data.zmp_ref):  # inside the segment: read-only views
            window = slice(first + 1, first + 1 + self.horizon)
            polygons = SupportPolygons(data.polygons.normals[window], data.polygons.offsets[window])
            return TickData(chi, data.zmp_ref[window], polygons)
        index = np.minimum(np.maximum(first + self._steps, 0), len(data.zmp_ref) - 1)  # np.clip, without its overhead
        return TickData(chi, data.zmp_ref[index], data.polygons.take(index))


__all__ = ["PreviewWindows", "SegmentPreview", "segment_preview"]
