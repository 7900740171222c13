"""The receding-horizon footstep planner as a steppable object (paper III-A, Fig. 4).

:class:`RecedingPlanner` holds the active replan and replans at its next merge point when
the loop reaches it, from the planned state at that instant or from measured feet (torque
control corrects foot misplacements this way, end of III-A, Fig. 8). ``plan_walk`` is its
offline special case: every replan starts from the predicted state.
"""

from __future__ import annotations

import math
import time
from typing import Any

from wpgen.errors import InfeasibleError
from wpgen.params import DT, PlannerParams
from wpgen.planner.fixed_steps import fixed_steps_timeline
from wpgen.planner.interpolation import concatenate, interpolate, slice_schedule
from wpgen.planner.lag import lag_metrics, stitch_unicycles
from wpgen.planner.references import reference_kind
from wpgen.planner.segment import MergeState, Replan, initial_state, replan
from wpgen.planner.timeline import MergePoint, Step, Timeline
from wpgen.planner.types import ContactSchedule, PlanSegment, WalkPlan
from wpgen.planner.unicycle import UnicycleTrajectory
from wpgen.timing import Timings


class RecedingPlanner:
    """Footholds, feet, load and ZMP reference, replanned at merge points as the walk advances.

    Args:
        reference: A joystick, waypoints or steps reference (``wpgen.scenario``).
        duration: Scenario length [s].
        params: Planner parameters (checked by the caller, see ``plan_walk``).
        dt: Control period [s].
        measured_feet: Optional sole poses at t = 0, {"left": (x, y, yaw), "right": (x, y, yaw)} [m, rad].
        timings: Receives ``"planner"`` [s] per replan.

    A fixed ``steps`` walk is one plan cut at its merge points: it never replans, measured feet or not.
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
        from wpgen.planner.receding import _refuse
        from wpgen.planner.rules import reference_problems, stop_sample

        _refuse(reference_problems(reference, duration, params, dt))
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
        self._segment_index = 0
        self.corrections: list[dict[str, Any]] = []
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
            return True
        from wpgen.planner.receding import merge_state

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

    def result(self) -> WalkPlan:
        """The executed walk so far: footholds, stitched schedule, every replan, lag and stats."""
        from wpgen.planner.receding import _footholds, _step_stats

        if self._fixed is not None:
            return self._fixed
        footholds = _footholds(self.start_feet, self._executed, self.dt)
        final_left = next((s.target for s in reversed(self._executed) if s.foot == "left"), self.start_feet["left"])
        lag = lag_metrics(stitch_unicycles(self._pieces), final_left, self.params, self.dt)
        stats = {"replans": len(self.segments), **_step_stats(footholds, self._executed, self.dt)}
        if self.corrections:
            stats["feet_corrections"] = len(self.corrections)
        return WalkPlan(footholds, concatenate(self._parts), tuple(self.segments), self.kind, lag=lag, stats=stats)

    # -- internals --------------------------------------------------------------------------------

    def _plan_fixed(self, state: MergeState) -> None:
        from wpgen.planner.receding import _fixed_walk

        started = time.perf_counter()
        self._fixed = _fixed_walk(self.reference, state, self.params, self.n, self.dt)
        self.segments = list(self._fixed.segments)
        if self.timings is not None:
            self.timings.add("planner", time.perf_counter() - started)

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


__all__ = ["RecedingPlanner"]
