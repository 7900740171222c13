"""Walk plans built by hand for the MPC tests (independent of the footstep planner).

A plan is a fixed step sequence: the robot stands, then alternates double
support (the ZMP reference and the load move smoothly to the next stance
sole) and single support (the swing foot travels to its next foothold), then
stands again with the ZMP reference between the feet.
"""

from __future__ import annotations

import math

import numpy as np

from wpgen.planner.types import ContactSchedule, Foothold, PlanSegment, WalkPlan

SOLE_CENTRE_X = 0.0265
"""ZMP reference in the sole frame [m]: the centre of iCub's sole rectangle."""

START_HOLD = 0.5
"""Standing time before the first double support [s]."""


def walking_footholds(
    count: int, length: float, turn: float = 0.0, width: float = 0.14, turn_from: int = 0
) -> list[Foothold]:
    """The two initial feet then `count` steps, right foot first, the last one bringing the feet together.

    Args:
        count: Number of steps.
        length: Advance of the walking centreline per step [m].
        turn: Yaw change per step from step `turn_from` on [rad].
        width: Distance between the feet [m].
        turn_from: Index of the first turning step.
    """
    feet = [Foothold("left", 0.0, width / 2, 0.0, 0.0), Foothold("right", 0.0, -width / 2, 0.0, 0.0)]
    centre, yaw = np.zeros(2), 0.0
    for i in range(count):
        if i < count - 1:
            dyaw = turn if i >= turn_from else 0.0
            centre = centre + length * np.array([math.cos(yaw + dyaw / 2), math.sin(yaw + dyaw / 2)])
            yaw += dyaw
        foot = "right" if i % 2 == 0 else "left"
        side = -1.0 if foot == "right" else 1.0
        pos = centre + side * width / 2 * np.array([-math.sin(yaw), math.cos(yaw)])
        feet.append(Foothold(foot, float(pos[0]), float(pos[1]), yaw, 0.0))
    return feet


def _sole_centre(pose: np.ndarray) -> np.ndarray:
    return pose[:2] + SOLE_CENTRE_X * np.array([math.cos(pose[3]), math.sin(pose[3])])


def _smooth(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s * s * (3.0 - 2.0 * s)


def schedule_from_footholds(
    footholds: list[Foothold],
    step_time: float = 1.3,
    double_support: float = 0.65,
    end_hold: float = 2.0,
    step_height: float = 0.02,
    dt: float = 0.01,
) -> tuple[ContactSchedule, tuple[Foothold, ...]]:
    """Sample a step sequence every dt; returns the schedule and the footholds with their times."""
    pose = {f.foot: np.array([f.x, f.y, 0.0, f.yaw]) for f in footholds[:2]}
    zmp = (_sole_centre(pose["left"]) + _sole_centre(pose["right"])) / 2
    # Each phase: (t_start, t_end, feet at the start, swing foot or None, swing target, zmp from, zmp to, load from, load to)
    phases = [(0.0, START_HOLD, dict(pose), None, None, zmp, zmp, 0.5, 0.5)]
    timed = list(footholds[:2])
    t, load = START_HOLD, 0.5
    for f in footholds[2:]:
        stance = "left" if f.foot == "right" else "right"
        target, goal = _sole_centre(pose[stance]), 1.0 if stance == "left" else 0.0
        phases.append((t, t + double_support, dict(pose), None, None, zmp, target, load, goal))
        t += double_support
        new = np.array([f.x, f.y, 0.0, f.yaw])
        phases.append((t, t + step_time - double_support, dict(pose), f.foot, new, target, target, goal, goal))
        timed.append(Foothold(f.foot, f.x, f.y, f.yaw, impact_time=round(t + step_time - double_support, 9),
                              lift_time=round(t, 9)))
        t += step_time - double_support
        pose[f.foot], zmp, load = new, target, goal
    mid = (_sole_centre(pose["left"]) + _sole_centre(pose["right"])) / 2
    phases.append((t, t + double_support, dict(pose), None, None, zmp, mid, load, 0.5))
    t += double_support
    phases.append((t, t + end_hold, dict(pose), None, None, mid, mid, 0.5, 0.5))
    samples = int(round((t + end_hold) / dt)) + 1
    times = np.arange(samples) * dt
    feet = {"left": np.zeros((samples, 4)), "right": np.zeros((samples, 4))}
    contact = {"left": np.ones(samples, bool), "right": np.ones(samples, bool)}
    left_load, zmp_ref = np.zeros(samples), np.zeros((samples, 2))
    index = 0
    for k, tk in enumerate(times):
        while index < len(phases) - 1 and tk >= phases[index][1] - 1e-9:
            index += 1
        t0, t1, start, swing, target, z0, z1, l0, l1 = phases[index]
        s = _smooth((tk - t0) / (t1 - t0))
        for side in ("left", "right"):
            feet[side][k] = start[side]
        if swing is not None:
            feet[swing][k] = start[swing] + s * (target - start[swing])
            feet[swing][k, 2] = step_height * math.sin(math.pi * (tk - t0) / (t1 - t0))
            contact[swing][k] = tk <= t0 + 1e-9
        zmp_ref[k] = z0 + s * (z1 - z0)
        left_load[k] = l0 + s * (l1 - l0)
    schedule = ContactSchedule(
        t=times, lfoot=feet["left"], rfoot=feet["right"], lfoot_contact=contact["left"],
        rfoot_contact=contact["right"], left_load=left_load, zmp_ref=zmp_ref,
    )
    return schedule, tuple(timed)


def walk_plan(count: int = 4, length: float = 0.1, turn: float = 0.0, **timing: float) -> WalkPlan:
    """A single-segment plan of `count` steps (see :func:`walking_footholds`)."""
    schedule, footholds = schedule_from_footholds(walking_footholds(count, length, turn), **timing)
    return WalkPlan(footholds=footholds, schedule=schedule, segments=(PlanSegment(0.0, schedule),),
                    reference_kind="steps")


def slice_schedule(schedule: ContactSchedule, t_from: float) -> ContactSchedule:
    """The part of a schedule from time `t_from` [s] on."""
    k = int(round((t_from - schedule.t[0]) / schedule.dt))
    return ContactSchedule(
        t=schedule.t[k:], lfoot=schedule.lfoot[k:], rfoot=schedule.rfoot[k:],
        lfoot_contact=schedule.lfoot_contact[k:], rfoot_contact=schedule.rfoot_contact[k:],
        left_load=schedule.left_load[k:], zmp_ref=schedule.zmp_ref[k:],
    )


def replanned_walk(count: int = 6, length: float = 0.1, turn_after: int = 2, turn: float = 0.15) -> WalkPlan:
    """Two segments: a straight walk, replaced at a merge point by one that turns from step `turn_after` on.

    The merge point is the middle of the double support before step
    `turn_after`; both plans share every foothold before it, so the stitched
    schedule is the second plan's.
    """
    straight, _ = schedule_from_footholds(walking_footholds(count, length))
    stitched, footholds = schedule_from_footholds(walking_footholds(count, length, turn, turn_from=turn_after))
    t_merge = round(START_HOLD + 1.3 * turn_after + 0.65 / 2, 2)
    segments = (PlanSegment(0.0, straight), PlanSegment(t_merge, slice_schedule(stitched, t_merge)))
    return WalkPlan(footholds=footholds, schedule=stitched, segments=segments, reference_kind="steps")
