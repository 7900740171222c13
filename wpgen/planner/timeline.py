"""A replan's walk timeline: swings, load transfers and merge points on the sample grid (paper III-A).

A replan decides which foot lifts and lands when and where (:class:`Step`) and how the
normalised load of the left foot moves between the feet (:class:`Transfer`); the
interpolation turns this into the sampled :class:`~wpgen.planner.types.ContactSchedule`.
Every time is a global sample index k (t = k dt), so lift-offs, impacts and merge points
fall exactly on control samples and a foot in contact never moves between two samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from wpgen.planner.angles import yaw_difference
from wpgen.planner.foot_offset import foot_offset
from wpgen.planner.types import Foot

FEET: tuple[Foot, Foot] = ("left", "right")


def other(foot: Foot) -> Foot:
    """The other foot."""
    return "right" if foot == "left" else "left"


def full_load(foot: Foot) -> float:
    """``left_load`` when `foot` carries all the weight (1 for the left foot, 0 for the right)."""
    return 1.0 if foot == "left" else 0.0


@dataclass(frozen=True)
class SolePose:
    """Planar pose of a sole frame on the ground: (x, y) [m] and yaw [rad], world."""

    x: float
    y: float
    yaw: float

    def parallel(self, foot: Foot, width: float) -> "SolePose":
        """Where the other foot stands parallel to this `foot`, `width` [m] apart (eq. 14 with equal theta)."""
        side = -1.0 if foot == "left" else 1.0  # the other foot is to the right of a left foot
        dx, dy = foot_offset(self.yaw, side * width)
        return SolePose(self.x + dx, self.y + dy, self.yaw)

    def distance(self, other_pose: "SolePose") -> tuple[float, float]:
        """(planar distance [m], absolute wrapped yaw difference [rad]) to another pose."""
        return math.hypot(self.x - other_pose.x, self.y - other_pose.y), abs(yaw_difference(self.yaw, other_pose.yaw))


@dataclass(frozen=True)
class Step:
    """One swing of a foot.

    Attributes:
        foot: The swinging foot.
        start: Its pose at lift-off.
        target: Its foothold at impact.
        lift: Sample of lift-off (the last sample in contact at `start`).
        impact: Sample of impact (the first sample in contact at `target`).
        from_standing: The step starts a walk from standing still (its switch starts from rest).
    """

    foot: Foot
    start: SolePose
    target: SolePose
    lift: int
    impact: int
    from_standing: bool = False


@dataclass(frozen=True)
class Transfer:
    """The left-foot load moving from ``load_start`` to ``load_end`` between samples ``start`` and ``end``.

    The profile is a cubic Hermite that leaves with ``rate_start`` [1/s] (continuity at a merge point)
    and arrives with zero rate; the load is held between transfers.
    """

    start: int
    end: int
    load_start: float
    load_end: float
    rate_start: float = 0.0


@dataclass(frozen=True)
class MergePoint:
    """A sample at which the next replan may take over (paper III-A: middle of a double support).

    Attributes:
        k: The sample.
        standing_since: Sample at which the robot settled standing still, or None in a walking
            double support. While standing every instant can be a merge point.
        earliest_start: First sample at which a standing robot may start moving its load again.
    """

    k: int
    standing_since: int | None = None
    earliest_start: int = 0


@dataclass(frozen=True, eq=False)
class Timeline:
    """A replan: from its first sample to its horizon end.

    Attributes:
        start, end: First and last sample (inclusive).
        feet: Sole poses at ``start``.
        impacts: Sample of the last impact of each foot before ``start``.
        initial_load: ``left_load`` at ``start`` (held until the first transfer).
        steps: Swings in time order.
        transfers: Load transfers in time order, never overlapping.
        merges: Merge points after ``start``, in time order.
    """

    start: int
    end: int
    feet: dict[Foot, SolePose]
    impacts: dict[Foot, int]
    initial_load: float
    steps: tuple[Step, ...]
    transfers: tuple[Transfer, ...]
    merges: tuple[MergePoint, ...]


__all__ = ["FEET", "MergePoint", "SolePose", "Step", "Timeline", "Transfer", "full_load", "other"]
