"""A timeline whose swing in progress lands elsewhere and at another time (step adjustment, issue 19).

The swing keeps its lift-off and lands at the adjusted foothold at the adjusted impact; everything planned
after the old impact moves with it: every later event (lift-offs, impacts, load transfers, merge points)
by the same number of samples, and every later foothold by the rigid planar motion that takes the old
foothold to the new one (:func:`~wpgen.planner.fixed_steps.moved_with`), so the rest of the plan keeps its
step lengths, widths and turns relative to where the foot now lands. The next replan (at the next merge
point) starts from the adjusted footholds.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from wpgen.planner.fixed_steps import moved_with
from wpgen.planner.timeline import MergePoint, SolePose, Step, Timeline, Transfer, other
from wpgen.planner.types import Foot


@dataclass(frozen=True)
class Swing:
    """The swing in progress at a sample of a timeline.

    Attributes:
        step: The step (lift-off < k < impact).
        stance: The stance sole pose.
        stance_impact: Sample of the stance foot's impact (the step's duration counts from it, eq. 16).
    """

    step: Step
    stance: SolePose
    stance_impact: int


def swing_at(timeline: Timeline, k: int) -> Swing | None:
    """The swing in progress at sample k (None in a double support or standing)."""
    feet: dict[Foot, SolePose] = dict(timeline.feet)
    impacts = dict(timeline.impacts)
    for step in timeline.steps:
        if step.lift < k < step.impact:
            stance = other(step.foot)
            return Swing(step, feet[stance], impacts[stance])
        if step.impact <= k:
            feet[step.foot], impacts[step.foot] = step.target, step.impact
    return None


def adjusted_timeline(timeline: Timeline, step: Step, target: SolePose, impact: int,
                      double_support: int | None = None) -> Timeline:
    """`timeline` with `step` landing at `target` at sample `impact` and the rest of the plan moved with it.

    `double_support` [samples]: the double support after the adjusted impact shortened to this (None, or a
    shorter one planned: kept); the events inside it are compressed, the later ones moved earlier by the cut.
    """
    shift = impact - step.impact
    next_lift = min((s.lift for s in timeline.steps if s.lift >= step.impact), default=None)
    planned = None if next_lift is None else next_lift - step.impact
    cut = 0 if double_support is None or planned is None else max(0, planned - double_support)

    def later(k: int) -> int:
        if k < step.impact:
            return k
        if cut and planned and k <= step.impact + planned:
            return impact + round((k - step.impact) * (planned - cut) / planned)
        return k + shift - cut

    def moved(pose: SolePose) -> SolePose:
        return moved_with(pose, step.target, target)

    steps, feet = [], dict(timeline.feet)
    for s in timeline.steps:
        if s is step:
            s = replace(s, target=target, impact=impact)
        elif s.impact > step.impact:
            s = Step(s.foot, feet[s.foot], moved(s.target), later(s.lift), later(s.impact), s.from_standing)
        steps.append(s)
        feet[s.foot] = s.target
    transfers = tuple(Transfer(later(t.start), later(t.end), t.load_start, t.load_end, t.rate_start)
                      if t.start >= step.impact else t for t in timeline.transfers)
    merges = tuple(
        MergePoint(later(m.k), None if m.standing_since is None else later(m.standing_since), later(m.earliest_start))
        if m.k >= step.impact else m for m in timeline.merges
    )
    return replace(timeline, steps=tuple(steps), transfers=transfers,
                   merges=tuple(m for m in merges if m.k <= timeline.end))


__all__ = ["Swing", "adjusted_timeline", "swing_at"]
