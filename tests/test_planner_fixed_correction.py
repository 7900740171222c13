"""A fixed ``steps`` walk in a loop that measures the feet (torque mode, paper Fig. 8): at each merge point
the remaining footholds move with the measured stance foot, keeping the sequence's step lengths, turns and timing."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from test_planner_checks import icub_params

from wpgen.planner.stepper import RecedingPlanner
from wpgen.scenario import StepsReference

DT = 0.01
PARAMS = dataclasses.replace(icub_params(), t_min=1.25, d_max=0.2)
STEPS = StepsReference(kind="steps", count=6, length=0.14, duration=1.25, double_support=0.65, turn=0.15)
DURATION = 14.0


def planned_feet(planner: RecedingPlanner, k: int) -> dict[str, np.ndarray]:
    """The active segment's sole poses (x, y, yaw) at sample k."""
    segment = planner.segment
    i = k - round(segment.t_merge / DT)
    return {"left": segment.schedule.lfoot[i][[0, 1, 3]].copy(), "right": segment.schedule.rfoot[i][[0, 1, 3]].copy()}


def walk(offsets: dict[int, np.ndarray]) -> RecedingPlanner:
    """Run the planner to the end, feeding the feet of the plan moved by offsets[merge index] at those merges."""
    planner = RecedingPlanner(STEPS, DURATION, PARAMS, dt=DT)
    index = 0
    while (k := planner.next_merge_k) is not None:
        if index in offsets:
            feet = {f: pose + offsets[index] for f, pose in planned_feet(planner, k).items()}
            planner.advance(k, feet)
        else:
            planner.advance(k)
        index += 1
    return planner


def relative(a, b) -> tuple[float, float, float]:
    """Pose of foothold b in the frame of foothold a: (forward, left, turn)."""
    c, s = math.cos(a.yaw), math.sin(a.yaw)
    dx, dy = b.x - a.x, b.y - a.y
    return c * dx + s * dy, -s * dx + c * dy, b.yaw - a.yaw


def test_without_measured_feet_the_walk_is_the_offline_plan() -> None:
    offline, loop = walk({}), RecedingPlanner(STEPS, DURATION, PARAMS, dt=DT)
    while (k := loop.next_merge_k) is not None:
        loop.advance(k, None)
    assert loop.result() is loop._fixed and not loop.corrections
    assert [(f.x, f.y, f.yaw, f.impact_time) for f in offline.result().footholds] == \
        [(f.x, f.y, f.yaw, f.impact_time) for f in loop.result().footholds]


def test_remaining_footholds_move_with_the_measured_stance_foot() -> None:
    offset = np.array([0.012, -0.008, 0.03])  # both feet measured 12 mm ahead, 8 mm right, turned 0.03 rad
    plan0, planner = walk({}).result(), walk({1: offset})
    plan1 = planner.result()
    assert plan1.stats["feet_corrections"] == len(planner.corrections) == 1
    correction = planner.corrections[0]
    k = round(correction["t"] / DT)
    for foot in ("left", "right"):
        assert np.allclose(np.subtract(correction["measured"][foot], correction["planned"][foot]), offset)
    assert [f.impact_time for f in plan1.footholds] == [f.impact_time for f in plan0.footholds]  # timing kept
    before = [f for f in plan0.footholds if f.impact_time <= k * DT]
    assert plan1.footholds[: len(before)] == plan0.footholds[: len(before)]  # the landed steps are history
    # the stance foot at the correction (the one that does not lift next), planned and measured
    later = [i for i, f in enumerate(plan0.footholds) if f.impact_time > k * DT]
    stance_foot = "right" if plan0.footholds[later[0]].foot == "left" else "left"
    planned_stance = next(f for f in reversed(plan0.footholds[: later[0]]) if f.foot == stance_foot)
    measured = correction["measured"][stance_foot]
    turn = offset[2]
    for i in later:
        old, new = plan0.footholds[i], plan1.footholds[i]
        # a rigid motion that takes the planned stance foot onto the measured one
        c, s = math.cos(turn), math.sin(turn)
        dx, dy = old.x - planned_stance.x, old.y - planned_stance.y
        assert (new.x, new.y, new.yaw) == pytest.approx((measured[0] + c * dx - s * dy, measured[1] + s * dx + c * dy,
                                                         old.yaw + turn), abs=1e-12)
    for i, j in zip(later[:-1], later[1:]):  # step lengths and turns of the sequence kept
        assert relative(plan1.footholds[i], plan1.footholds[j]) == pytest.approx(
            relative(plan0.footholds[i], plan0.footholds[j]), abs=1e-12)
    # the schedule restarts from the measured feet at the merge point and the segments preview it
    s = plan1.schedule
    assert np.allclose(s.lfoot[k][[0, 1, 3]], correction["measured"]["left"])
    assert np.allclose(s.rfoot[k][[0, 1, 3]], correction["measured"]["right"])
    segment = plan1.segment_at(k * DT)
    assert segment.t_merge == pytest.approx(k * DT) and np.array_equal(segment.schedule.lfoot[0], s.lfoot[k])
    assert np.array_equal(s.left_load, plan0.schedule.left_load)  # the load transfers keep their timing


def test_every_merge_point_corrects_from_the_feet_of_that_instant() -> None:
    offsets = {i: np.array([0.002 * (i + 1), 0.001, -0.004]) for i in range(4)}
    planner = walk(offsets)
    assert len(planner.corrections) == 4
    plan = planner.result()
    for c in planner.corrections:  # each correction starts from the plan as corrected by the previous ones
        k = round(c["t"] / DT)
        assert np.allclose(plan.schedule.lfoot[k][[0, 1, 3]], c["measured"]["left"])


def test_a_torque_mode_fixed_step_walk_corrects_its_footholds_from_the_measured_feet() -> None:
    """Paper Fig. 8 on a fixed sequence: at each merge point the next foothold keeps its offset from the measured
    stance foot (MuJoCo measures the feet; sub-millimetre here), with the sequence's timing."""
    from types import SimpleNamespace

    from wpgen.loop.closed_loop import simulate
    from wpgen.planner import plan_walk
    from wpgen.robot import load_robot
    from wpgen.scenario import parse_scenario, stage_params

    scenario = parse_scenario("""
name: torque_steps
robot: icub
duration: 6.5
reference: {kind: steps, count: 2, length: 0.08, duration: 1.3, double_support: 0.4, turn: 0.1}
""", "<steps>")
    params = stage_params(scenario, load_robot(scenario.robot).defaults)["planner"]
    offline = plan_walk(scenario.reference, scenario.duration, params).footholds
    result = simulate(scenario, "torque")
    assert result.info["completed"] and not result.info["fell"]
    corrections, loop = result.info["feet_corrections"], result.plan.footholds
    assert len(corrections) >= 3 and result.plan.stats["feet_corrections"] == len(corrections)
    assert [f.impact_time for f in loop] == [f.impact_time for f in offline]
    moved = 0.0
    for c in corrections:
        nxt = next((i for i, f in enumerate(offline) if f.impact_time > c["t"] + 1e-9), None)
        if nxt is None:
            continue
        stance = "right" if offline[nxt].foot == "left" else "left"
        planned_stance = next(f for f in reversed(offline[:nxt]) if f.foot == stance)
        measured = SimpleNamespace(**dict(zip(("x", "y", "yaw"), c["measured"][stance])))
        assert relative(measured, loop[nxt]) == pytest.approx(relative(planned_stance, offline[nxt]), abs=1e-9)
        moved = max(moved, math.hypot(loop[nxt].x - offline[nxt].x, loop[nxt].y - offline[nxt].y))
    assert 1e-6 < moved < 5e-3  # the footholds did move, by what the feet were off
