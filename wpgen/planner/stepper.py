"""The receding-horizon footstep planner as a steppable object (paper III-A, Fig. 4).

:class:`RecedingPlanner` holds the active replan and replans at its next merge point when
the loop reaches it, from the planned state at that instant or from measured feet (torque
control corrects foot misplacements this way, end of III-A, Fig. 8). A fixed ``steps`` walk is
one plan cut at its merge points; given measured feet at a merge point its remaining footholds are
corrected the same way (the sequence's step lengths and turns kept relative to the measured stance
foot, the timing unchanged). ``plan_walk`` is the offline special case: every replan starts from the
predicted state.

Step adjustment (issue 19) moves the swing in progress at any sample (:meth:`RecedingPlanner.adjust`): the
active plan is replaced from that sample by one whose swing lands at the adjusted foothold and impact, the
rest of the plan moved with it (:mod:`wpgen.planner.adjusted_step`), the swing foot's reference retargeted
without a jump (:mod:`wpgen.planner.retarget`); the next replan starts from the adjusted footholds.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from wpgen.errors import InfeasibleError
from wpgen.params import DT, PlannerParams
from wpgen.planner.adjusted_step import Swing, adjusted_timeline, swing_at
from wpgen.planner.fixed_steps import corrected_timeline, fixed_steps_timeline
from wpgen.planner.interpolation import concatenate, interpolate, load_profile, local_zmp, slice_schedule
from wpgen.planner.lag import lag_metrics, stitch_unicycles
from wpgen.planner.references import reference_kind
from wpgen.planner.retarget import retarget_swing
from wpgen.planner.rules import reference_problems, refuse, stop_sample
from wpgen.planner.segment import MergeState, Replan, initial_state, measured_sole, replan
from wpgen.planner.timeline import FEET, MergePoint, SolePose, Step, Timeline
from wpgen.planner.types import ContactSchedule, Foot, Foothold, PlanSegment, WalkPlan
from wpgen.planner.unicycle import UnicycleTrajectory
from wpgen.timing import Timings


def merge_state(
    timeline: Timeline, merge: MergePoint, dt: float, measured_feet: dict[str, Any] | None = None
) -> MergeState:
    """The robot at a merge point of a replan, optionally with measured sole poses.

    Args:
        timeline: The active replan.
        merge: One of its merge points.
        dt: Control period [s].
        measured_feet: {"left": (x, y, yaw), "right": (x, y, yaw)} measured sole poses [m, rad] that replace
            the planned footholds (both feet are on the ground at a merge point); wrapped yaws are taken on the
            planned yaws' branch.
    """
    feet = dict(timeline.feet)
    impacts = dict(timeline.impacts)
    for step in timeline.steps:
        if step.impact <= merge.k:
            feet[step.foot], impacts[step.foot] = step.target, step.impact
    if measured_feet is not None:
        feet = {foot: measured_sole(measured_feet[foot], feet[foot].yaw) for foot in FEET}
    load, rate = load_profile(timeline, np.array([merge.k]), dt)
    return MergeState(
        merge.k, feet, impacts, float(load[0]), float(rate[0]), merge.standing_since, merge.earliest_start
    )


def footholds_of(initial: dict[Foot, SolePose], steps: list[Step], dt: float) -> tuple[Foothold, ...]:
    """footsteps.csv rows: the initial feet (impact 0, no lift), then every executed step in time order."""
    rows = [Foothold(foot, initial[foot].x, initial[foot].y, initial[foot].yaw, 0.0) for foot in FEET]
    rows += [
        Foothold(s.foot, s.target.x, s.target.y, s.target.yaw, s.impact * dt, s.lift * dt)
        for s in sorted(steps, key=lambda s: s.impact)
    ]
    return tuple(rows)


def step_stats(footholds: tuple[Foothold, ...], steps: list[Step], dt: float) -> dict[str, Any]:
    """Figures of the executed walk: steps and pauses apart.

    A step's duration runs from the other foot's previous impact to its impact (eq. 16). A step that starts
    from standing (after a stop) does not have one: the impact-to-impact interval that contains a stop is a
    pause, reported as ``pauses`` and ``pause_interval_max`` [s]. Swing lengths cover every step.
    """
    from_standing = {s.impact * dt for s in steps if s.from_standing}
    last: dict[str, Foothold] = {}
    durations: list[float] = []
    pauses: list[float] = []
    lengths: list[float] = []
    for f in footholds:
        stance = last.get("right" if f.foot == "left" else "left")
        if f.lift_time is not None and stance is not None:
            if stance.impact_time > 0:
                (pauses if f.impact_time in from_standing else durations).append(f.impact_time - stance.impact_time)
            previous = last[f.foot]
            lengths.append(math.hypot(f.x - previous.x, f.y - previous.y))
        last[f.foot] = f
    summary: dict[str, Any] = {"steps": len(lengths), "pauses": len(pauses)}
    if durations:
        summary.update(step_duration_min=min(durations), step_duration_max=max(durations))
    if pauses:
        summary.update(pause_interval_max=max(pauses))
    if lengths:
        summary.update(swing_length_mean=float(np.mean(lengths)), swing_length_max=max(lengths))
    return summary


def fixed_segments(schedule: ContactSchedule, starts: list[int], n: int, horizon: int, dt: float) -> list[PlanSegment]:
    """The segments of a fixed walk's schedule (rows 0..n) that start at samples `starts`, `horizon` samples long."""
    return [PlanSegment(k * dt, slice_schedule(schedule, k, min(k + horizon, n) + 1)) for k in starts]


def fixed_walk(timeline: Timeline, params: PlannerParams, n: int, dt: float) -> WalkPlan:
    """A ``steps`` reference's timeline (``fixed_steps_timeline``): one plan for the whole walk, cut at its merge
    points into segments."""
    schedule = interpolate(timeline, params, dt)
    starts = [0] + [m.k for m in timeline.merges if m.k < n]
    segments = tuple(fixed_segments(schedule, starts, n, round(params.horizon / dt), dt))
    footholds = footholds_of(timeline.feet, list(timeline.steps), dt)
    stats = {"replans": len(segments), **step_stats(footholds, list(timeline.steps), dt)}
    return WalkPlan(footholds, schedule, segments, "steps", lag={}, stats=stats)


class RecedingPlanner:
    """Footholds, feet, load and ZMP reference, replanned at merge points as the walk advances.

    Args:
        reference: A joystick, waypoints or steps reference (``wpgen.scenario``).
        duration: Scenario length [s].
        params: Planner parameters (checked by the caller, see ``plan_walk``).
        dt: Control period [s].
        measured_feet: Optional sole poses at t = 0, {"left": (x, y, yaw), "right": (x, y, yaw)} [m, rad].
        timings: Receives ``"planner"`` [s] per replan.

    A fixed ``steps`` walk is one plan cut at its merge points. It is not replanned from the reference, but
    at a merge point given measured feet its remaining footholds are moved with the measured stance foot
    (:func:`~wpgen.planner.fixed_steps.corrected_timeline`): step lengths, turns and timing are kept.
    """

    def __init__(
        self,
        reference: Any,
        duration: float,
        params: PlannerParams,
        *,
        dt: float = DT,
        measured_feet: dict[str, Any] | None = None,
        timings: Timings | None = None,
    ) -> None:
        refuse(reference_problems(reference, duration, params, dt))
        self.reference = reference
        self.kind = reference_kind(reference)
        self.params = params
        self.dt = dt
        self.timings = timings
        self.n = round(duration / dt)
        self.k_stop = stop_sample(duration, params, dt)
        self.horizon = round(params.horizon / dt)
        # a replan that reaches the last regular steps plans up to the end, so it squares the feet in time
        self.k_final = self.k_stop - math.ceil(params.t_min / dt - 1e-9) - self.horizon
        state = initial_state(params, measured_feet)
        self.start_feet = state.feet
        self.segments: list[PlanSegment] = []
        self._parts: list[ContactSchedule] = []
        self._executed: list[Step] = []
        self._pieces: list[tuple[UnicycleTrajectory, int, int]] = []
        self._timeline: Timeline | None = None
        self._merge: MergePoint | None = None
        self._fixed: WalkPlan | None = None
        self._fixed_timeline: Timeline | None = None  # a fixed walk as corrected so far
        self._fixed_done: list[Step] = []  # its steps landed before the last correction
        self._segment_index = 0
        self.corrections: list[dict[str, Any]] = []
        self.adjustments: list[dict[str, Any]] = []
        self._nominal_steps: dict[tuple[str, int], Step] = {}  # (foot, lift) -> the step as planned, before adjusting
        if self.kind == "steps":
            self._plan_fixed(state)
        else:
            self._replan(state)

    # -- the loop's interface -------------------------------------------------------------------

    @property
    def next_merge_k(self) -> int | None:
        """Sample of the next merge point (None: the active plan runs to the end)."""
        if self._fixed is not None:
            nxt = self._segment_index + 1
            return round(self.segments[nxt].t_merge / self.dt) if nxt < len(self.segments) else None
        return self._merge.k if self._merge is not None else None

    @property
    def segment(self) -> PlanSegment:
        """The plan active now (what the MPC previews)."""
        return self.segments[-1] if self._fixed is None else self.segments[self._segment_index]

    def advance(self, k: int, measured_feet: dict[str, Any] | None = None) -> bool:
        """Called at every tick k: replan if k is the next merge point.

        Args:
            k: Current sample.
            measured_feet: Measured sole poses {"left": (x, y, yaw), ...} [m, rad] to replan from
                (both feet are on the ground at a merge point); None replans from the plan.

        Returns:
            True when a new plan took over at this tick.
        """
        merge_k = self.next_merge_k
        if merge_k is None or k != merge_k:
            return False
        if self._fixed is not None:
            self._segment_index += 1
            if measured_feet is not None:
                self._correct_fixed(k, measured_feet)
            return True
        assert self._timeline is not None and self._merge is not None
        state = merge_state(self._timeline, self._merge, self.dt, measured_feet)
        if measured_feet is not None:
            planned = merge_state(self._timeline, self._merge, self.dt)
            self.corrections.append({
                "t": round(k * self.dt, 6),
                "planned": {f: [p.x, p.y, p.yaw] for f, p in planned.feet.items()},
                "measured": {f: [p.x, p.y, p.yaw] for f, p in state.feet.items()},
            })
        self._replan(state)
        return True

    def swing(self, k: int) -> tuple[Swing, Step] | None:
        """(the swing in progress at sample k in the active plan, that step as planned before any adjustment);
        None in a double support."""
        timeline = self._fixed_timeline if self._fixed is not None else self._timeline
        assert timeline is not None
        swing = swing_at(timeline, k)
        if swing is None:
            return None
        return swing, self._nominal_steps.get((swing.step.foot, swing.step.lift), swing.step)

    def zmp_preview(self, k: int) -> np.ndarray:
        """(L, 2) the active plan's ZMP reference [m] from sample k to its end (on the stance foot in a swing)."""
        segment = self.segment
        return np.asarray(segment.schedule.zmp_ref[k - round(segment.t_merge / self.dt):], float)

    def landing_zmp(self, foot: Foot, target: SolePose) -> np.ndarray:
        """(2,) world offset [m] from a foothold of `foot` to its local ZMP (paper III-A zmp_offset)."""
        pose = np.array([[target.x, target.y, 0.0, target.yaw]])
        return local_zmp(pose, -1.0 if foot == "left" else 1.0, self.params)[0] - pose[0, :2]

    def adjust(self, k: int, target: SolePose, impact: int, record: dict[str, Any]) -> None:
        """Land the swing in progress at sample k at `target` at sample `impact` (> k + 1): the plan from k+1 on.

        The references of samples <= k are kept; from k+1 the swing foot follows :func:`retarget_swing` and the
        rest of the plan is :func:`adjusted_timeline`'s. `record` (DCM error, reason) goes to ``adjustments``
        with the old and new footholds.
        """
        found = self.swing(k)
        assert found is not None and impact > k + 1
        swing, nominal = found
        step = swing.step
        self._nominal_steps.setdefault((step.foot, step.lift), nominal)
        self.adjustments.append({
            "t": round(k * self.dt, 6), "foot": step.foot,
            "old": [step.target.x, step.target.y, step.target.yaw, round(step.impact * self.dt, 6)],
            "new": [target.x, target.y, target.yaw, round(impact * self.dt, 6)], **record,
        })
        started = time.perf_counter()
        if self._fixed is not None:
            self._adjust_fixed(k, step, target, impact)
        else:
            self._adjust_receding(k, step, target, impact)
        if self.timings is not None:
            self.timings.add("planner", time.perf_counter() - started)

    def result(self) -> WalkPlan:
        """The executed walk so far: footholds, stitched schedule, every replan, lag and stats."""
        if self._fixed is not None:
            return self._fixed if not (self.corrections or self.adjustments) else self._corrected_result()
        footholds = footholds_of(self.start_feet, self._executed, self.dt)
        final_left = next((s.target for s in reversed(self._executed) if s.foot == "left"), self.start_feet["left"])
        lag = lag_metrics(stitch_unicycles(self._pieces), final_left, self.params, self.dt)
        stats = {"replans": len(self.segments), **step_stats(footholds, self._executed, self.dt)}
        if self.corrections:
            stats["feet_corrections"] = len(self.corrections)
        if self.adjustments:
            stats["step_adjustments"] = len(self.adjustments)
        return WalkPlan(footholds, concatenate(self._parts), tuple(self.segments), self.kind, lag=lag, stats=stats)

    # -- internals --------------------------------------------------------------------------------

    def _plan_fixed(self, state: MergeState) -> None:
        started = time.perf_counter()
        self._fixed_timeline = fixed_steps_timeline(self.reference, state, self.params, k_end=self.n, dt=self.dt)
        self._fixed = fixed_walk(self._fixed_timeline, self.params, self.n, self.dt)
        self.segments = list(self._fixed.segments)
        if self.timings is not None:
            self.timings.add("planner", time.perf_counter() - started)

    def _correct_fixed(self, k: int, measured_feet: dict[str, Any]) -> None:
        """Restart the rest of a fixed walk at merge sample k from the measured feet (rows k.. of its plan)."""
        assert self._fixed is not None and self._fixed_timeline is not None
        started = time.perf_counter()
        timeline = self._fixed_timeline
        planned = merge_state(timeline, MergePoint(k), self.dt).feet
        measured = {foot: measured_sole(measured_feet[foot], planned[foot].yaw) for foot in FEET}
        self.corrections.append({
            "t": round(k * self.dt, 6),
            "planned": {f: [p.x, p.y, p.yaw] for f, p in planned.items()},
            "measured": {f: [p.x, p.y, p.yaw] for f, p in measured.items()},
        })
        self._fixed_done += [s for s in timeline.steps if s.impact <= k]
        self._fixed_timeline = corrected_timeline(timeline, k, planned, measured)
        rest = interpolate(self._fixed_timeline, self.params, self.dt)
        schedule = concatenate([slice_schedule(self._fixed.schedule, 0, k), rest])
        starts = [round(seg.t_merge / self.dt) for seg in self.segments[self._segment_index:]]
        self.segments[self._segment_index:] = fixed_segments(schedule, starts, self.n, self.horizon, self.dt)
        self._fixed = WalkPlan(self._fixed.footholds, schedule, tuple(self.segments), "steps", lag={},
                               stats=self._fixed.stats)
        if self.timings is not None:
            self.timings.add("planner", time.perf_counter() - started)

    def _corrected_result(self) -> WalkPlan:
        """A fixed walk corrected from measured feet: its executed footholds, schedule and segments."""
        assert self._fixed is not None and self._fixed_timeline is not None
        steps = self._fixed_done + list(self._fixed_timeline.steps)
        footholds = footholds_of(self.start_feet, steps, self.dt)
        stats = {"replans": len(self.segments), **step_stats(footholds, steps, self.dt)}
        if self.corrections:
            stats["feet_corrections"] = len(self.corrections)
        if self.adjustments:
            stats["step_adjustments"] = len(self.adjustments)
        return WalkPlan(footholds, self._fixed.schedule, tuple(self.segments), "steps", lag={}, stats=stats)

    def _retargeted(self, old: ContactSchedule, new: ContactSchedule, k: int, step: Step,
                    old_impact: int) -> ContactSchedule:
        """Rows 0..k of `old`, then `new`'s with the adjusted swing `step` retargeted at k (:func:`retarget_swing`
        from `old`'s swing, which lands at sample `old_impact`); both schedules start at the same sample."""
        i = k - round(float(old.t[0]) / self.dt)
        merged = concatenate([slice_schedule(old, 0, i + 1), slice_schedule(new, i + 1, len(new))])
        poses = merged.lfoot if step.foot == "left" else merged.rfoot
        previous = old.lfoot if step.foot == "left" else old.rfoot
        samples = step.impact - k
        rows = previous[i - 1 : i + old_impact - k + 1]
        poses[i + 1 : i + samples] = retarget_swing(rows, step.target, samples, self.dt)
        return merged

    def _adjust_fixed(self, k: int, step: Step, target: SolePose, impact: int) -> None:
        """A fixed walk's rest moved with the adjusted swing (segments from k, the later ones shifted)."""
        assert self._fixed is not None and self._fixed_timeline is not None
        timeline = adjusted_timeline(self._fixed_timeline, step, target, impact, self._recovery_double_support())
        new_step = next(s for s in timeline.steps if s.foot == step.foot and s.lift == step.lift)
        rows = interpolate(timeline, self.params, self.dt)
        old = slice_schedule(self._fixed.schedule, timeline.start, len(self._fixed.schedule))
        rest = self._retargeted(old, rows, k, new_step, step.impact)
        schedule = concatenate([slice_schedule(self._fixed.schedule, 0, timeline.start), rest])
        starts = [k] + [m.k for m in timeline.merges if k < m.k < self.n]
        self.segments[self._segment_index:] = fixed_segments(schedule, starts, self.n, self.horizon, self.dt)
        self._fixed_timeline = timeline
        self._fixed = WalkPlan(self._fixed.footholds, schedule, tuple(self.segments), "steps", lag={},
                               stats=self._fixed.stats)

    def _recovery_double_support(self) -> int | None:
        ds = self.params.step_adjustment_double_support
        return None if ds is None else round(ds / self.dt)

    def _adjust_receding(self, k: int, step: Step, target: SolePose, impact: int) -> None:
        """The active replan's rest moved with the adjusted swing: a new segment from k, its part, steps and
        next merge point."""
        assert self._timeline is not None
        old_timeline = self._timeline
        timeline = adjusted_timeline(old_timeline, step, target, impact, self._recovery_double_support())
        new_step = next(s for s in timeline.steps if s.foot == step.foot and s.lift == step.lift)
        segment = self.segment
        first = round(segment.t_merge / self.dt)
        rows = slice_schedule(interpolate(timeline, self.params, self.dt), first - timeline.start, timeline.end + 1)
        schedule = self._retargeted(segment.schedule, rows, k, new_step, step.impact)
        self.segments.append(PlanSegment(k * self.dt, slice_schedule(schedule, k - first, len(schedule))))
        merge = next((m for m in timeline.merges if k < m.k < self.n), None)
        stop = merge.k if merge is not None else self.n + 1
        unicycle, part_start, _ = self._pieces[-1]
        part = self._parts[-1]
        self._parts[-1] = concatenate([slice_schedule(part, 0, k + 1 - part_start),
                                       slice_schedule(schedule, k + 1 - first, stop - first)])
        replaced = [s for s in old_timeline.steps if s.impact > k]
        self._executed = [s for s in self._executed if not any(s is r for r in replaced)]
        self._executed += [s for s in timeline.steps if k < s.impact <= stop]
        self._pieces[-1] = (unicycle, part_start, min(stop, unicycle.k0 + len(unicycle)))
        self._timeline, self._merge = timeline, merge

    def _replan(self, state: MergeState) -> None:
        started = time.perf_counter()
        k_end = self.n if state.k >= self.k_final else min(self.n, state.k + self.horizon)
        result: Replan = replan(state, self.reference, self.kind, self.params, k_end=k_end, k_stop=self.k_stop, dt=self.dt)
        schedule = interpolate(result.timeline, self.params, self.dt)
        if self.timings is not None:
            self.timings.add("planner", time.perf_counter() - started)
        self.segments.append(PlanSegment(state.k * self.dt, schedule))
        merge = next((m for m in result.timeline.merges if m.k < self.n), None)
        if merge is None and k_end < self.n:
            raise InfeasibleError("planner", state.k * self.dt, f"no merge point within the {self.params.horizon} s horizon")
        stop = merge.k if merge is not None else self.n + 1
        self._parts.append(slice_schedule(schedule, 0, stop - state.k))
        self._executed += [s for s in result.timeline.steps if s.impact <= stop]  # merge points are never in a swing
        self._pieces.append((result.unicycle, state.k, stop))
        self._timeline, self._merge = result.timeline, merge


__all__ = ["RecedingPlanner", "fixed_segments", "fixed_walk", "footholds_of", "merge_state", "step_stats"]
