"""Acceptance-style checks of a WalkPlan, re-implemented from ../shared/check_run.py (footstep, stance, start).

The helpers are used by the other planner tests; the tests here make sure the checks themselves
catch the violations they are meant to catch.
"""

from __future__ import annotations

import functools
import math
from dataclasses import replace

import numpy as np
from scipy.spatial import ConvexHull

from wpgen.params import PlannerParams, build_params
from wpgen.planner import Foothold, WalkPlan, plan_walk
from wpgen.planner.footsteps import SQUARE_POSITION_TOLERANCE, SQUARE_YAW_TOLERANCE
from wpgen.robot import read_robot_yaml
from wpgen.scenario import JoystickKeyframe, JoystickReference

STANCE_TOL = 2e-3  # [m] check_run STANCE_Z_TOL / STANCE_DRIFT_TOL
STEP_TOL = 1e-3  # check_run tolerance on eq. 17
STILL_ZMP = 1.0  # [s] ZMP reference at rest this long, both feet down: the CoM is at rest (check_run stood_still)


def icub_params(**overrides: float) -> PlannerParams:
    """The iCub planner defaults of models/icub/robot.yaml, with overrides."""
    return build_params(PlannerParams, read_robot_yaml("icub")["planner"], overrides, where="planner")


def joystick(*keyframes: tuple[float, float, float]) -> JoystickReference:
    return JoystickReference(kind="joystick", keyframes=[JoystickKeyframe(t=t, x=x, y=y) for t, x, y in keyframes])


def wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def left_in_right_y(left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """Lateral offset [m] of the left sole in the right sole frame, per row of (x, y, yaw) arrays."""
    c, s = np.cos(right[..., -1]), np.sin(right[..., -1])
    return -s * (left[..., 0] - right[..., 0]) + c * (left[..., 1] - right[..., 1])


def zmp_still(plan: WalkPlan, t0: float, t1: float) -> bool:
    """True when between t0 and t1 both feet stood with the ZMP reference at rest for STILL_ZMP seconds."""
    s = plan.schedule
    inside = (s.t >= t0 - 1e-9) & (s.t <= t1 + 1e-9)
    if inside.sum() < 3:
        return False
    zmp = s.zmp_ref[inside]
    moving = np.r_[True, np.linalg.norm(np.diff(zmp, axis=0), axis=1) > 1e-9]
    still = ~moving & s.lfoot_contact[inside] & s.rfoot_contact[inside]
    run = best = 0
    for flag in still:
        run = run + 1 if flag else 0
        best = max(best, run)
    return best * s.dt >= STILL_ZMP


def step_violations(plan: WalkPlan, params: PlannerParams) -> dict[str, float]:
    """Worst violations of eq. 16-17 over the footholds, with check_run's definitions (0 when they hold)."""
    worst = {"dt_low": 0.0, "dt_high": 0.0, "dx": 0.0, "dtheta": 0.0, "width": 0.0}
    last: dict[str, Foothold] = {}
    for f in plan.footholds:
        stance = last.get("right" if f.foot == "left" else "left")
        if f.impact_time > 0 and stance is not None and f.foot in last:
            d = math.hypot(f.x - stance.x, f.y - stance.y)
            lft, rgt = (f, stance) if f.foot == "left" else (stance, f)
            width = float(left_in_right_y(np.array([lft.x, lft.y, lft.yaw]), np.array([rgt.x, rgt.y, rgt.yaw])))
            if stance.impact_time > 0:
                dt_step = f.impact_time - stance.impact_time
                worst["dt_low"] = max(worst["dt_low"], params.t_min - dt_step)
                paused = f.lift_time is not None and zmp_still(plan, stance.impact_time, f.lift_time)
                if not paused:
                    worst["dt_high"] = max(worst["dt_high"], dt_step - params.t_max)
            worst["dx"] = max(worst["dx"], d - params.d_max)
            worst["dtheta"] = max(worst["dtheta"], abs(wrap(f.yaw - stance.yaw)) - params.theta_max)
            worst["width"] = max(worst["width"], params.w_min - width)
        last[f.foot] = f
    return {k: v for k, v in worst.items() if v > STEP_TOL}


def stance_problems(plan: WalkPlan) -> list[str]:
    """check_run's stance checks: a foot in contact lies on the ground and does not slide; swings stay above it."""
    s, problems = plan.schedule, []
    for name, pose, contact in (("lfoot", s.lfoot, s.lfoot_contact), ("rfoot", s.rfoot, s.rfoot_contact)):
        if np.abs(pose[contact, 2]).max(initial=0.0) > STANCE_TOL:
            problems.append(f"{name} above ground in contact")
        if (pose[~contact, 2] < -1e-4).any():
            problems.append(f"{name} below ground in swing")
        starts = np.flatnonzero(contact & ~np.r_[False, contact[:-1]])
        anchor = np.maximum.accumulate(np.where(np.isin(np.arange(len(s)), starts), np.arange(len(s)), 0))
        drift = np.linalg.norm(pose[:, :2] - pose[anchor, :2], axis=1)[contact]
        if drift.max(initial=0.0) > STANCE_TOL:
            problems.append(f"{name} slides {drift.max() * 1000:.1f} mm in contact")
    if ((s.left_load < -1e-9) | (s.left_load > 1 + 1e-9)).any():
        problems.append("left_load outside [0, 1]")
    return problems


@functools.lru_cache(maxsize=2)
def sole_rectangle(foot: str) -> tuple[float, float, float, float]:
    """(x_min, x_max, y_min, y_max) of a sole in its frame [m], from models/icub/robot.yaml."""
    r = read_robot_yaml("icub")["sole_rectangle"][foot]
    return r["x_min"], r["x_max"], r["y_min"], r["y_max"]


def sole_width() -> float:
    """Width [m] of the sole rectangle: two soles whose frames are this far apart sideways do not overlap."""
    x0, x1, y0, y1 = sole_rectangle("left")
    return y1 - y0


def zmp_outside(plan: WalkPlan, step: int = 5) -> float:
    """Largest distance [m] of the ZMP reference outside the bounding box of the feet in contact (0 if inside)."""
    s, worst = plan.schedule, 0.0
    for k in range(0, len(s), step):
        corners = []
        for foot, pose, on in (("left", s.lfoot[k], s.lfoot_contact[k]), ("right", s.rfoot[k], s.rfoot_contact[k])):
            if on:
                x0, x1, y0, y1 = sole_rectangle(foot)
                local = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
                c, sn = math.cos(pose[3]), math.sin(pose[3])
                corners.append(local @ np.array([[c, sn], [-sn, c]]) + pose[:2])
        if not corners:
            return math.inf
        hull = ConvexHull(np.vstack(corners))  # its facets' half-planes give the distance outside
        outside = max(0.0, float((hull.equations[:, :2] @ s.zmp_ref[k] + hull.equations[:, 2]).max()))
        worst = max(worst, outside)
    return worst


def plan_problems(plan: WalkPlan, params: PlannerParams, duration: float, *, steps_kind: bool = False) -> list[str]:
    """Everything a plan must satisfy (issue 3 and check_run), as a list of problems (empty when fine)."""
    s, problems = plan.schedule, []
    n = round(duration / s.dt) + 1
    if len(s) != n or abs(s.t[0]) > 1e-12 or not np.allclose(np.diff(s.t), 0.01):
        problems.append(f"schedule has {len(s)} samples from {s.t[0]}, expected {n} from 0")
    mid = (s.lfoot[0, :2] + s.rfoot[0, :2]) / 2
    if np.linalg.norm(mid) > 0.01 or abs(s.lfoot[0, 3]) > 0.02 or not s.lfoot[0, 1] > s.rfoot[0, 1]:
        problems.append(f"start pose: sole midpoint {mid}")
    if not steps_kind and (bad := step_violations(plan, params)):
        problems.append(f"eq. 17 violated: {bad}")
    problems += stance_problems(plan)
    clearance = left_in_right_y(s.lfoot[:, [0, 1, 3]], s.rfoot[:, [0, 1, 3]]).min()
    if clearance < sole_width():  # eq. 17e bounds the footholds; in swing the soles must not even overlap
        problems.append(f"feet cross: lateral offset {clearance * 1000:.1f} mm")
    if (out := zmp_outside(plan)) > 1e-6:
        problems.append(f"ZMP reference {out * 1000:.1f} mm outside the support polygon")
    last_impact = max((f.impact_time for f in plan.footholds if f.lift_time is not None), default=-math.inf)
    if duration - last_impact < params.last_switch_time + params.rest_time - 1e-6:
        problems.append(f"last impact at {last_impact:.2f} s leaves too little time to stand still")
    tail = s.t >= duration - params.rest_time + 1e-9
    standing = s.lfoot_contact[tail].all() and s.rfoot_contact[tail].all()
    if not standing or np.ptp(s.zmp_ref[tail], axis=0).max() > 1e-9:
        problems.append("the walk does not end standing still with a settled ZMP reference")
    left, right, w = s.lfoot[-1], s.rfoot[-1], params.nominal_width
    off = min(  # the planner squares whichever foot moved last next to the other
        np.linalg.norm(left[:2] - right[:2] - w * np.array([-math.sin(right[3]), math.cos(right[3])])),
        np.linalg.norm(right[:2] - left[:2] - w * np.array([math.sin(left[3]), -math.cos(left[3])])),
    )
    turn = abs(left[3] - right[3])
    if off > SQUARE_POSITION_TOLERANCE + 1e-6 or turn > SQUARE_YAW_TOLERANCE + 1e-6:
        problems.append(f"final feet not parallel at nominal width: {off * 1000:.1f} mm, {turn:.3f} rad off")
    problems += foothold_problems(plan)
    problems += merge_problems(plan)
    return problems


def foothold_problems(plan: WalkPlan) -> list[str]:
    """footsteps.csv agrees with the schedule: one swing per step, landing on its foothold at its impact time."""
    s, problems = plan.schedule, []
    for name, pose, contact in (("left", s.lfoot, s.lfoot_contact), ("right", s.rfoot, s.rfoot_contact)):
        steps = [f for f in plan.footholds if f.foot == name and f.lift_time is not None]
        lifts = np.flatnonzero(contact[:-1] & ~contact[1:])
        if len(lifts) != len(steps):
            problems.append(f"{name}: {len(lifts)} swings in the schedule, {len(steps)} steps in the footholds")
            continue
        for f, k_lift in zip(steps, lifts):
            k = round(f.impact_time / s.dt)
            if k_lift != round(f.lift_time / s.dt) or not contact[k] or contact[k - 1]:
                problems.append(f"{name} step at {f.impact_time:.2f} s: lift/impact disagree with the contacts")
            elif np.abs(pose[k, [0, 1, 3]] - [f.x, f.y, f.yaw]).max() > 1e-9:
                problems.append(f"{name} step at {f.impact_time:.2f} s lands away from its foothold")
    return problems


def merge_problems(plan: WalkPlan) -> list[str]:
    """Receding horizon: the stitched schedule is each active segment, and segments join continuously."""
    s, problems = plan.schedule, []
    starts = [round(seg.t_merge / s.dt) for seg in plan.segments]
    for i, seg in enumerate(plan.segments):
        k0, k1 = starts[i], starts[i + 1] if i + 1 < len(starts) else len(s)
        part = seg.schedule
        if abs(part.t[0] - seg.t_merge) > 1e-9 or len(part) < k1 - k0:
            problems.append(f"segment {i} does not cover its active interval")
            continue
        for name in ("lfoot", "rfoot", "left_load", "zmp_ref", "lfoot_contact", "rfoot_contact"):
            if not np.array_equal(getattr(part, name)[: k1 - k0], getattr(s, name)[k0:k1]):
                problems.append(f"stitched {name} differs from segment {i}")
        if i > 0:
            previous = plan.segments[i - 1].schedule
            j = k0 - starts[i - 1]
            jump = max(
                np.abs(previous.lfoot[j] - part.lfoot[0]).max(),
                np.abs(previous.rfoot[j] - part.rfoot[0]).max(),
                np.abs(previous.zmp_ref[j] - part.zmp_ref[0]).max(),
                abs(previous.left_load[j] - part.left_load[0]),
            )
            if jump > 1e-9 or not (part.lfoot_contact[0] and part.rfoot_contact[0]):
                problems.append(f"merge {i} at t={seg.t_merge:.2f} s: jump {jump:.2e} or a foot in the air")
    return problems


def test_plan_checks_accept_a_planned_walk() -> None:
    params = icub_params()
    plan = plan_walk(joystick((0.0, 0.0, 0.0), (1.0, 1.0, 0.3), (12.0, 1.0, 0.3), (13.0, 0.0, 0.0)), 20.0, params)
    assert plan_problems(plan, params, 20.0) == []


def test_step_check_catches_a_crossing_and_a_long_step() -> None:
    params = icub_params()
    plan = plan_walk(joystick((0.0, 1.0, 0.0)), 15.0, params)
    footholds = list(plan.footholds)
    i = next(i for i, f in enumerate(footholds) if f.foot == "left" and f.impact_time > 0)
    footholds[i] = replace(footholds[i], y=footholds[i].y - 0.3)  # the left foot lands 16 cm right of the right one
    assert {"width", "dx"} <= set(step_violations(replace(plan, footholds=tuple(footholds)), params))


def test_stance_check_catches_a_sliding_foot() -> None:
    params = icub_params()
    plan = plan_walk(joystick((0.0, 0.0, 0.0)), 5.0, params)
    lfoot = plan.schedule.lfoot.copy()
    lfoot[200:, 0] += 0.005
    sliding = replace(plan, schedule=replace(plan.schedule, lfoot=lfoot))
    assert stance_problems(sliding) == ["lfoot slides 5.0 mm in contact"]
