"""The momentum correction in a closed loop reads the ZMP shift of the loop's own plan (issue 16), not the offline
plan's by absolute sample: on a walk whose step timing the loop changes (a waypoints walk replanned from feet that
land 3 cm short), the shift each tick used is the whole-body ZMP shift of the plan the loop walks, in its phases."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from wpgen.architecture import PlanningLoop
from wpgen.dynamics.correction import multibody_zmp
from wpgen.ik import WholeBodyIk
from wpgen.ik.trajectory import joint_trajectory
from wpgen.pipeline import plan_pass
from wpgen.robot import load_robot
from wpgen.scenario import Scenario, stage_params
from wpgen.timing import Timings

DT = 0.01
SCENARIO = Scenario.model_validate({
    "name": "loop_shift", "robot": "icub", "duration": 12.0,
    "reference": {"kind": "waypoints", "points": [{"t": 0.0, "x": 0.1, "y": 0.0}, {"t": 9.0, "x": 0.6, "y": 0.0}]},
})
LANDING_ERROR = np.array([-0.03, 0.0, 0.0])  # every foot lands 3 cm behind its foothold (x, y, yaw)


def rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum(a**2, axis=1))))


def norm(a: np.ndarray) -> np.ndarray:
    return np.hypot(a[:, 0], a[:, 1])


def walk_landing_short(loop: PlanningLoop) -> None:
    """Run the loop, replanning at each merge point from feet that landed LANDING_ERROR off their footholds."""
    true: dict[str, np.ndarray] = {}
    for k in range(loop.n - 1):
        feet = None
        if loop.planner.next_merge_k == k + 1:
            segment = loop.planner.segment
            i = k + 1 - round(segment.t_merge / DT)
            planned = {"left": segment.schedule.lfoot[i][[0, 1, 3]], "right": segment.schedule.rfoot[i][[0, 1, 3]]}
            for foot, pose in planned.items():
                if foot not in true:
                    true[foot] = pose.copy()
                elif not np.allclose(pose, true[foot]):  # it stepped since: it landed off its foothold
                    true[foot] = pose + LANDING_ERROR
            feet = {foot: pose.copy() for foot, pose in true.items()}
        loop.tick(k, measured_feet=feet)


def whole_body_shift(robot, params, plan, com) -> np.ndarray:
    """The momentum correction's shift (whole-body minus table-cart ZMP) of a plan and CoM, as a planning pass has it."""
    ik = WholeBodyIk(robot, params["ik"], dt=DT)
    s = plan.schedule
    states, errors = np.empty((len(s.t), ik.wrapper.model.nq)), []
    ik.reset(s.lfoot[0], s.rfoot[0])
    for k in range(len(s.t)):
        errors.append(ik.solve(s.lfoot[k], s.rfoot[k], com.com[k], float(s.t[k]), settle=k == 0))
        states[k] = ik.state_q()
    return multibody_zmp(robot, plan, com, joint_trajectory(ik, s.t, states, errors)).shift


@pytest.fixture(scope="module")
def walks() -> SimpleNamespace:
    robot = load_robot(SCENARIO.robot)
    params = stage_params(SCENARIO, robot.defaults)
    offline_plan, offline_com, offline_joints = plan_pass(SCENARIO, robot, params, Timings(), None, lambda f: None)
    offline_shift = multibody_zmp(robot, offline_plan, offline_com, offline_joints).shift
    loop = PlanningLoop(SCENARIO, robot, params, plan_shift=True)
    walk_landing_short(loop)
    plan, com = loop.result()
    return SimpleNamespace(loop=loop, plan=plan, offline_plan=offline_plan, offline_shift=offline_shift,
                           loop_plan_shift=whole_body_shift(robot, params, plan, com))


def test_the_loop_changes_the_step_timing(walks: SimpleNamespace) -> None:
    loop_impacts = [f.impact_time for f in walks.plan.footholds]
    offline_impacts = [f.impact_time for f in walks.offline_plan.footholds]
    assert loop_impacts != offline_impacts and len(walks.loop.planner.corrections) >= 4


def test_each_tick_uses_the_shift_of_the_plan_in_force(walks: SimpleNamespace) -> None:
    applied, mine, offline = walks.loop.shift.applied, walks.loop_plan_shift, walks.offline_shift
    keep = np.ones(len(applied), dtype=bool)
    keep[0] = False
    for c in walks.loop.planner.corrections:  # the stitched plan's feet jump to the measured ones there
        k = round(c["t"] / DT)
        keep[max(k - 6, 0) : k + 6] = False
    signal = rms(mine[keep])
    assert signal > 0.002  # a few millimetres of shift to follow
    assert rms((applied - mine)[keep]) < 0.05 * signal  # the loop's own plan, in its own timing
    assert rms((offline - mine)[keep]) > 0.5 * signal  # the offline plan's by sample: out of step
    # the swings: where the loop's plan is in single support and the offline plan still in double support,
    # the shift applied is the swing's (as large as the loop plan's), not the offline plan's double support's
    s, o = walks.plan.schedule, walks.offline_plan.schedule
    single_loop = ~(s.lfoot_contact & s.rfoot_contact) & (o.lfoot_contact & o.rfoot_contact) & keep
    assert single_loop.sum() > 50
    assert norm(applied)[single_loop].mean() == pytest.approx(norm(mine)[single_loop].mean(), rel=0.05)
    assert norm(applied)[single_loop].mean() > 2.0 * norm(offline)[single_loop].mean()


def test_the_shift_is_refreshed_at_every_replan_over_the_next_step_and_the_mpc_horizon(walks: SimpleNamespace) -> None:
    shift = walks.loop.shift
    starts = [round(seg.t_merge / DT) for seg in walks.plan.segments]
    assert [w[0] for w in shift.windows] == starts and shift.ik_failures == 0
    n = walks.loop.n
    for (first, last), segment, merge in zip(shift.windows, walks.plan.segments, starts[1:] + [None]):
        assert last == min(first + len(segment.schedule) - 1, n - 1, (n if merge is None else merge) + shift.preview)


def test_a_planning_pass_and_the_loop_shift_exclude_each_other() -> None:
    robot = load_robot(SCENARIO.robot)
    with pytest.raises(ValueError):
        PlanningLoop(SCENARIO, robot, stage_params(SCENARIO, robot.defaults), zmp_shift=np.zeros((10, 2)),
                     plan_shift=True)
