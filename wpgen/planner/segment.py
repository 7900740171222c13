"""One replan, the plan of one receding-horizon segment (paper III-A): from a merge point to the horizon end.

The closed-loop unicycle is integrated over the horizon from the foot that landed last,
starting at its impact (so that, walking steadily, the robot keeps the unicycle's pace), or,
when that unicycle has run out of reach of the next step (the reference sped up during a long
double support), starting at the merge instant as the reference implementation always does
(the robot lags). Its samples give the candidate footholds (eq. 14), and the steps are chosen
one after the other, each as the feasible argmin of eq. 15 over its window of impact
times (eq. 16-17; :mod:`wpgen.planner.footsteps`). Around the footholds the replan lays
out the phases of the paper:

- a step of duration dt (impact to impact, eq. 16) spends ``switch_ratio dt`` in double
  support (the load moves from the old to the new stance foot) and the rest in swing;
- a replan that starts at a merge point, in the middle of a double support, completes that
  switch before the next lift-off: it lasts at least the second half of the shortest switch,
  and the swing that follows at least the swing of the shortest step;
- a robot that stands still starts walking with a switch of half the normal length
  ("the first switch lasts half of a normal one");
- when no step is feasible and worth taking before t_max (the reference stands still or
  moves too little: steps shorter than min_step_length are never taken), the robot brings
  its feet parallel at nominal width if they are not, moves its load to the middle in
  ``last_switch_time`` (the rest of it when stopping from a merge point) and stands; after
  a stop it rests ``rest_time`` before walking again, so that the pause is a real stop
  (eq. 16 bounds steps, not stops);
- no step lands after ``k_stop``, and the last regular step leaves room for a squaring one,
  so every walk ends standing still with parallel feet.

Merge points are the middle of every double support of the replan (not the one it starts
in) and, while standing, every ``standing_replan_period``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from wpgen.params import PlannerParams
from wpgen.planner.angles import unwrap_near
from wpgen.planner.footsteps import best_candidate, candidate_poses, feasible, is_square, is_tiny, step_cost
from wpgen.planner.references import joystick_axes, waypoint_path
from wpgen.planner.timeline import FEET, MergePoint, SolePose, Step, Timeline, Transfer, full_load, other
from wpgen.planner.types import Foot
from wpgen.planner.unicycle import UnicycleTrajectory, integrate_carrot, integrate_tracking, state_from_sole

MIDDLE_LOAD = 0.5
"""``left_load`` of a robot standing on both feet."""


@dataclass(frozen=True)
class GaitSamples:
    """The timing parameters of the gait as sample counts on the control grid.

    Attributes:
        step_min, step_max: Bounds of eq. 16 [samples].
        final_switch: Duration of the switch to the middle when stopping [samples].
        rest: Standing time after a stop before the load may move again [samples].
        standing_replan: Period of the merge points while standing [samples].
        min_transfer: Shortest switch left after a merge point: the second half of the shortest
            switch, one sample less for rounding [samples].
        min_swing: Shortest swing: the swing of the shortest step [samples].
        switch_ratio, merge_ratio: Share of a step in double support; position of a merge point in it.
    """

    step_min: int
    step_max: int
    final_switch: int
    rest: int
    standing_replan: int
    min_transfer: int
    min_swing: int
    switch_ratio: float
    merge_ratio: float

    @classmethod
    def from_params(cls, params: PlannerParams, dt: float) -> "GaitSamples":
        step_min = math.ceil(params.t_min / dt - 1e-9)
        return cls(
            step_min=step_min,
            step_max=math.floor(params.t_max / dt + 1e-9),
            final_switch=max(1, round(params.last_switch_time / dt)),
            rest=round(params.rest_time / dt),
            standing_replan=max(1, round(params.standing_replan_period / dt)),
            min_transfer=max(1, int((1.0 - params.merge_point_ratio) * params.switch_ratio * step_min) - 1),
            min_swing=max(1, round((1.0 - params.switch_ratio) * step_min)),
            switch_ratio=params.switch_ratio,
            merge_ratio=params.merge_point_ratio,
        )


@dataclass(frozen=True)
class MergeState:
    """What a replan starts from: the robot at a merge point.

    Attributes:
        k: The merge sample.
        feet: Sole poses (planned, or measured when the caller corrects them).
        impacts: Sample of the last impact of each foot.
        load: ``left_load`` at k.
        load_rate: Its time derivative [1/s] (continuity of the switch in progress).
        standing_since: Sample since which the robot stands still, None in a walking double support.
        earliest_start: First sample at which a standing robot may move its load again.
    """

    k: int
    feet: dict[Foot, SolePose]
    impacts: dict[Foot, int]
    load: float
    load_rate: float
    standing_since: int | None
    earliest_start: int

    @property
    def last_foot(self) -> Foot | None:
        """The foot that landed last, None when both landed together (the initial stance)."""
        if self.impacts["left"] == self.impacts["right"]:
            return None
        return "left" if self.impacts["left"] > self.impacts["right"] else "right"


@dataclass(frozen=True, eq=False)
class Replan:
    """The output of one replan: its timeline and the unicycle it was sampled from."""

    timeline: Timeline
    unicycle: UnicycleTrajectory


def initial_state(params: PlannerParams, measured_feet: dict[str, Any] | None = None) -> MergeState:
    """The robot standing still at t = 0 (CONTRACT.md): sole midpoint at the origin, facing +x.

    Args:
        params: Planner parameters (nominal_width).
        measured_feet: Optional measured sole poses {"left": (x, y, yaw), "right": (x, y, yaw)} [m, rad]
            replacing the nominal ones; yaws may be wrapped (the right yaw is taken on the left one's branch).
    """
    half = params.nominal_width / 2.0
    feet: dict[Foot, SolePose] = {"left": SolePose(0.0, half, 0.0), "right": SolePose(0.0, -half, 0.0)}
    if measured_feet is not None:
        left = SolePose(*map(float, measured_feet["left"]))
        feet = {"left": left, "right": measured_sole(measured_feet["right"], left.yaw)}
    return MergeState(0, feet, {"left": 0, "right": 0}, MIDDLE_LOAD, 0.0, standing_since=0, earliest_start=0)


def measured_sole(pose: Any, planned_yaw: float) -> SolePose:
    """A measured sole pose (x [m], y [m], yaw [rad]) with its yaw on the branch of `planned_yaw` [rad].

    Measured yaws are often wrapped to (-pi, pi]; the plan's yaws are continuous, so the measured one is
    replaced by the equal angle nearest to the plan (outputs stay continuous, swings turn the short way).
    """
    x, y, yaw = map(float, pose)
    return SolePose(x, y, unwrap_near(yaw, planned_yaw))


def unicycle_from(
    reference: Any, kind: str, state: MergeState, k0: int, k_end: int, params: PlannerParams, dt: float
) -> UnicycleTrajectory:
    """Integrate the closed-loop unicycle (eq. 1-5) over [k0, k_end], starting from the foot that landed last.

    The joystick is read once, at the merge time, and held (online semantics); a waypoints path is
    known over the whole horizon.
    """
    foot = state.last_foot or "left"
    pose = state.feet[foot]
    start = state_from_sole(pose.x, pose.y, pose.yaw, foot, params)
    n = k_end - k0 + 1
    if kind == "joystick":
        return integrate_carrot(start, k0, n, joystick_axes(reference, state.k * dt), params, dt)
    point_ref, point_rate = waypoint_path(reference, (k0 + np.arange(n)) * dt, dt)
    return integrate_tracking(start, k0, point_ref, point_rate, params, dt)


@dataclass(frozen=True)
class _Choice:
    """A chosen step: the foothold, its impact and lift samples, and where its switch starts."""

    foot: Foot
    target: SolePose
    impact: int
    lift: int
    switch_start: int
    cost: float
    from_standing: bool = False


@dataclass
class _Builder:
    """The mutable state of the greedy scan of one replan (private to :func:`replan`)."""

    params: PlannerParams
    gait: GaitSamples
    unicycle: UnicycleTrajectory
    candidates: dict[Foot, np.ndarray]
    k_start: int
    k_end: int
    k_stop: int
    dt: float
    feet: dict[Foot, SolePose]
    impacts: dict[Foot, int]
    load: float
    load_rate: float
    k_now: int
    standing_since: int | None
    earliest_start: int
    steps: list[Step] = field(default_factory=list)
    transfers: list[Transfer] = field(default_factory=list)
    merges: list[MergePoint] = field(default_factory=list)

    @property
    def k_regular_end(self) -> int:
        """Last impact of a regular step: room is left for a squaring step before k_stop."""
        return self.k_stop - self.gait.step_min

    def poses(self, foot: Foot, k: np.ndarray) -> np.ndarray:
        return self.candidates[foot][k - self.unicycle.k0]

    def walking_window(self, swing: Foot, after_merge: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Impact samples of the next step of `swing` while walking (eq. 16), their lift-offs and timing mask.

        The step lasts [t_min, t_max] from the stance foot's impact and swings for (1 - switch_ratio) of
        that; after a merge point the switch in progress must also last min_transfer more samples, which
        may shorten the swing down to min_swing.
        """
        k_stance = self.impacts[other(swing)]
        gait = self.gait
        impact = np.arange(k_stance + gait.step_min, min(k_stance + gait.step_max, self.k_end) + 1)
        lift = impact - np.rint((1.0 - gait.switch_ratio) * (impact - k_stance)).astype(int)
        if not after_merge:
            return impact, lift, np.ones(impact.size, dtype=bool)
        lift = np.maximum(lift, self.k_now + gait.min_transfer)
        return impact, lift, impact - lift >= gait.min_swing

    def walking_choice(self, swing: Foot, after_merge: bool) -> _Choice | None:
        """The best regular next step of `swing`: feasible (eq. 17), worth taking, in time for the walk's end."""
        impact, lift, timing = self.walking_window(swing, after_merge)
        if impact.size == 0:
            return None
        stance = other(swing)
        stance_pose = self.feet[stance]
        poses = self.poses(swing, impact)
        admissible = (
            timing
            & (impact <= self.k_regular_end)
            & feasible(poses, swing, stance_pose, self.params)
            & ~is_tiny(poses, self.feet[swing], self.params)
        )
        cost = step_cost((impact - self.impacts[stance]) * self.dt, poses, stance_pose, self.params)
        best = best_candidate(cost, admissible)
        if best is None:
            return None
        target = SolePose(*map(float, poses[best]))
        return _Choice(swing, target, int(impact[best]), int(lift[best]), self.k_now, float(cost[best]))

    def squaring_choice(self, swing: Foot, after_merge: bool) -> _Choice | None:
        """A step of `swing` to parallel at nominal width beside the stance foot, if the feet are not square.

        It lands by k_stop and satisfies eq. 17 by construction (width = nominal_width >= w_min, no turn).
        """
        stance = other(swing)
        stance_pose = self.feet[stance]
        if is_square(self.feet[swing], swing, stance_pose, self.params):
            return None
        impact, lift, timing = self.walking_window(swing, after_merge)
        if impact.size == 0:
            return None
        square = stance_pose.parallel(stance, self.params.nominal_width)
        poses = np.tile([square.x, square.y, square.yaw], (impact.size, 1))
        admissible = timing & (impact <= self.k_stop) & feasible(poses, swing, stance_pose, self.params)
        cost = step_cost((impact - self.impacts[stance]) * self.dt, poses, stance_pose, self.params)
        best = best_candidate(cost, admissible)
        if best is None:
            return None
        return _Choice(swing, square, int(impact[best]), int(lift[best]), self.k_now, float(cost[best]))

    def standing_choice(self, swing: Foot) -> _Choice | None:
        """The first step of `swing` from standing: a half switch, then the swing.

        As in the reference scan, the time the candidates stay tiny is a pause: the step's own
        duration T (eq. 16, in the cost of eq. 15) counts from the moment the step becomes worth taking.
        """
        gait = self.gait
        ramp = 1.0 - gait.switch_ratio / 2.0  # impact = switch start + ramp T
        earliest = max(self.k_now, self.earliest_start)
        last = min(self.k_end, self.k_regular_end)
        impact = np.arange(earliest + math.ceil(ramp * gait.step_min), last + 1)
        if impact.size == 0:
            return None
        poses = self.poses(swing, impact)
        worth = ~is_tiny(poses, self.feet[swing], self.params)
        if not worth.any():
            return None
        switch_start = max(earliest, int(impact[np.argmax(worth)]) - math.ceil(ramp * gait.step_min))
        window = (impact >= switch_start + math.ceil(ramp * gait.step_min)) & (
            impact <= switch_start + math.floor(ramp * gait.step_max)
        )
        stance_pose = self.feet[other(swing)]
        duration = (impact - switch_start) / ramp  # T [samples]
        admissible = window & worth & feasible(poses, swing, stance_pose, self.params)
        cost = step_cost(np.maximum(duration, 1.0) * self.dt, poses, stance_pose, self.params)
        best = best_candidate(cost, admissible)
        if best is None:
            return None
        lift = int(impact[best]) - round((1.0 - gait.switch_ratio) * duration[best])
        target = SolePose(*map(float, poses[best]))
        return _Choice(swing, target, int(impact[best]), lift, switch_start, float(cost[best]), from_standing=True)

    def take(self, choice: _Choice, merge_in_switch: bool) -> None:
        """Append a step, its switch (load onto the stance foot by lift-off) and the switch's merge point."""
        stance = other(choice.foot)
        self.transfers.append(
            Transfer(choice.switch_start, choice.lift, self.load, full_load(stance), self.load_rate)
        )
        if merge_in_switch:
            self.double_support_merge(choice.switch_start, choice.lift)
        self.steps.append(
            Step(choice.foot, self.feet[choice.foot], choice.target, choice.lift, choice.impact, choice.from_standing)
        )
        self.feet[choice.foot] = choice.target
        self.impacts[choice.foot] = choice.impact
        self.load, self.load_rate = full_load(stance), 0.0
        self.k_now = choice.impact
        self.standing_since = None

    def stop(self, after_merge: bool) -> None:
        """Move the load to the middle in last_switch_time and stand (paper: lastStepSwitchTime).

        From a merge point the switch in progress becomes the stop and lasts the rest of a final
        switch, (1 - merge_point_ratio) last_switch_time, so a stop planned before ends on time.
        """
        gait = self.gait
        length = max(1, round((1.0 - gait.merge_ratio) * gait.final_switch)) if after_merge else gait.final_switch
        end = self.k_now + length
        self.transfers.append(Transfer(self.k_now, end, self.load, MIDDLE_LOAD, self.load_rate))
        if not after_merge:
            self.double_support_merge(self.k_now, end)
        self.load, self.load_rate = MIDDLE_LOAD, 0.0
        self.k_now = end
        self.standing_since = end
        self.earliest_start = end + self.gait.rest

    def double_support_merge(self, start: int, end: int) -> None:
        """The merge point at merge_point_ratio of the double support [start, end], clipped to the horizon end.

        Any instant of a double support would do (the feet do not move); the clip keeps a merge point in
        every replan whose horizon ends in the double support after its first step.
        """
        if start <= self.k_end:
            self.merges.append(MergePoint(min(start + round(self.gait.merge_ratio * (end - start)), self.k_end)))

    def standing_merges(self, since: int, until: int) -> None:
        """Merge points every standing_replan samples of a standing that began at `since`, before `until`."""
        period = self.gait.standing_replan
        k = since + period * (max(0, self.k_start - since) // period + 1)
        while k < min(until, self.k_end + 1):
            self.merges.append(MergePoint(k, since, self.earliest_start))
            k += period

    def walking_step(self, after_merge: bool) -> _Choice | None:
        """The next step while walking: the best regular one, else a squaring one (None: stop here)."""
        swing = other(_last_landed(self.impacts))
        return self.walking_choice(swing, after_merge) or self.squaring_choice(swing, after_merge)


def _builder(
    state: MergeState, unicycle: UnicycleTrajectory, params: PlannerParams, k_end: int, k_stop: int, dt: float
) -> _Builder:
    walking = state.standing_since is None and state.last_foot is not None
    return _Builder(
        params=params,
        gait=GaitSamples.from_params(params, dt),
        unicycle=unicycle,
        candidates={foot: candidate_poses(unicycle, foot, params) for foot in FEET},
        k_start=state.k,
        k_end=k_end,
        k_stop=k_stop,
        dt=dt,
        feet=dict(state.feet),
        impacts=dict(state.impacts),
        load=state.load,
        load_rate=state.load_rate,
        k_now=state.k,
        standing_since=None if walking else (state.standing_since if state.standing_since is not None else state.k),
        earliest_start=state.earliest_start,
    )


def _last_landed(impacts: dict[Foot, int]) -> Foot:
    return "left" if impacts["left"] > impacts["right"] else "right"


def replan(
    state: MergeState, reference: Any, kind: str, params: PlannerParams, *, k_end: int, k_stop: int, dt: float
) -> Replan:
    """Plan footholds and phases from a merge state to the horizon end `k_end`.

    Args:
        state: The robot at the merge point.
        reference: A joystick or waypoints reference (see references.py).
        kind: Its kind, "joystick" or "waypoints".
        params: Planner parameters.
        k_end: Last sample of the replan (horizon end or scenario end).
        k_stop: Last sample at which a foot may land (the walk ends standing still).
        dt: Control period [s].
    """
    walking = state.standing_since is None and state.last_foot is not None
    k0 = state.impacts[_last_landed(state.impacts)] if walking else state.k
    builder = _builder(state, unicycle_from(reference, kind, state, k0, k_end, params, dt), params, k_end, k_stop, dt)
    if walking:  # finish the double support the replan starts in
        swing = other(_last_landed(state.impacts))
        if builder.walking_choice(swing, after_merge=True) is None and k0 < state.k:
            restarted = unicycle_from(reference, kind, state, state.k, k_end, params, dt)
            candidate = _builder(state, restarted, params, k_end, k_stop, dt)
            builder = candidate if candidate.walking_choice(swing, after_merge=True) is not None else builder
        first = builder.walking_step(after_merge=True)
        if first is None:
            builder.stop(after_merge=True)
        else:
            builder.take(first, merge_in_switch=False)
    while True:
        if builder.standing_since is None:
            choice = builder.walking_step(after_merge=False)
            if choice is None:
                builder.stop(after_merge=False)
            else:
                builder.take(choice, merge_in_switch=True)
            continue
        since = builder.standing_since
        options = [c for c in (builder.standing_choice(foot) for foot in FEET) if c is not None]
        if not options:
            builder.standing_merges(since, until=k_end + 1)
            break
        choice = min(options, key=lambda c: (c.cost, c.foot != "left"))
        builder.standing_merges(since, until=choice.switch_start)
        builder.take(choice, merge_in_switch=False)
    timeline = Timeline(
        start=state.k,
        end=k_end,
        feet=dict(state.feet),
        impacts=dict(state.impacts),
        initial_load=state.load,
        steps=tuple(builder.steps),
        transfers=tuple(builder.transfers),
        merges=_committed(builder.merges, builder.steps, state.k, k_end),
    )
    return Replan(timeline, builder.unicycle)


def _committed(merges: list[MergePoint], steps: list[Step], k_start: int, k_end: int) -> tuple[MergePoint, ...]:
    """The replan's merge points, without the standing ones before its first step.

    A standing robot that has decided when to start walking keeps to it until the double support after
    its first step: replanning while it waits would restart the unicycle from the feet every time and,
    under a slow reference, postpone the start for ever.
    """
    inside = [m for m in merges if k_start < m.k <= k_end]
    if not steps:
        return tuple(inside)
    return tuple(m for m in inside if m.standing_since is None or m.k > steps[0].impact)


__all__ = ["GaitSamples", "MIDDLE_LOAD", "MergeState", "Replan", "initial_state", "measured_sole", "replan", "unicycle_from"]
