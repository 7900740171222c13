"""Foot yaws near +-pi (issue 11): every yaw difference of the planner is wrapped.

A simulator reports yaws in (-pi, pi], so the feet of a robot facing -x come back as 3.13 and -3.13 rad.
Planned from such feet, a walk must turn its swing foot the short way and never cross the feet.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_planner_checks import icub_params, joystick, left_in_right_y, sole_width, step_violations

from wpgen.planner import initial_state, merge_state, plan_walk, replan
from wpgen.planner.angles import unwrap_near, yaw_difference
from wpgen.planner.interpolation import feet_trajectories
from wpgen.planner.timeline import SolePose, Step, Timeline
from wpgen.planner.types import ContactSchedule

PARAMS = icub_params()
FACING_MINUS_X = {"left": (0.0, -0.07, 3.13), "right": (0.0, 0.07, -3.13)}  # [m, m, rad], as a simulator reports them


def wrapped(angle: np.ndarray) -> np.ndarray:
    return (np.asarray(angle) + math.pi) % (2 * math.pi) - math.pi


def swing_turns(lfoot: np.ndarray, rfoot: np.ndarray, lcontact: np.ndarray, rcontact: np.ndarray) -> list[float]:
    """Total yaw travelled [rad] by the swing foot during each swing (wrapped sample-to-sample changes)."""
    turns = []
    for pose, contact in ((lfoot, lcontact), (rfoot, rcontact)):
        change = np.abs(wrapped(np.diff(pose[:, 3])))
        moving = ~contact[1:] | ~contact[:-1]
        edges = np.flatnonzero(np.diff(np.r_[0, moving.astype(int), 0]))
        turns += [float(change[a:b].sum()) for a, b in zip(edges[::2], edges[1::2])]
    return turns


def assert_turns_short_and_feet_apart(s: ContactSchedule) -> None:
    turns = swing_turns(s.lfoot, s.rfoot, s.lfoot_contact, s.rfoot_contact)
    assert len(turns) >= 3 and max(turns) < PARAMS.theta_max
    # the feet never cross: at every sample the left sole is a sole's width left of the right sole
    assert left_in_right_y(s.lfoot[:, [0, 1, 3]], s.rfoot[:, [0, 1, 3]]).min() > sole_width()
    assert np.abs(np.diff(s.lfoot[:, 3])).max() < 0.01 and np.abs(np.diff(s.rfoot[:, 3])).max() < 0.01  # continuous


def test_yaw_difference_is_wrapped_and_unwrap_keeps_the_branch() -> None:
    assert yaw_difference(3.13, -3.13) == pytest.approx(2 * 3.13 - 2 * math.pi)
    assert yaw_difference(np.array([-3.13]), np.array([3.13]))[0] == pytest.approx(2 * math.pi - 2 * 3.13)
    assert yaw_difference(0.3, 0.1) == pytest.approx(0.2)
    assert unwrap_near(-3.13, 3.13) == pytest.approx(2 * math.pi - 3.13)
    assert unwrap_near(0.2 + 4 * math.pi, 0.0) == pytest.approx(0.2)


def test_measured_feet_near_pi_plan_short_turns_without_crossing() -> None:
    plan = plan_walk(joystick((0.0, 0.0, 0.0), (1.0, 1.0, 0.0), (20.0, 1.0, 0.3)), 25.0, PARAMS,
                     measured_feet=FACING_MINUS_X)
    s = plan.schedule
    assert_turns_short_and_feet_apart(s)
    assert s.lfoot[-1, 0] < -1.0  # it walked forward, i.e. towards -x
    assert step_violations(plan, PARAMS) == {}


def test_replans_from_measured_feet_near_pi_turn_the_short_way() -> None:
    """A closed loop whose measured feet come back wrapped to (-pi, pi] at every merge point."""
    reference = joystick((0.0, 1.0, -0.4))
    state = initial_state(PARAMS, FACING_MINUS_X)
    parts, k, k_stop = [], 0, 2000
    for _ in range(8):
        result = replan(state, reference, "joystick", PARAMS, k_end=k + 600, k_stop=k_stop, dt=0.01)
        merge = result.timeline.merges[0]
        feet = feet_trajectories(result.timeline, PARAMS)
        parts.append([feet[f][i][: merge.k - k] for f in ("left", "right") for i in (0, 1)])
        planned = merge_state(result.timeline, merge, 0.01)
        measured = {f: (p.x, p.y, float(wrapped(p.yaw))) for f, p in planned.feet.items()}
        state, k = merge_state(result.timeline, merge, 0.01, measured_feet=measured), merge.k
    lfoot, lcontact, rfoot, rcontact = (np.concatenate([p[i] for p in parts]) for i in range(4))
    s = ContactSchedule(np.arange(len(lfoot)) * 0.01, lfoot, rfoot, lcontact, rcontact, np.zeros(len(lfoot)),
                        np.zeros((len(lfoot), 2)))
    assert_turns_short_and_feet_apart(s)


def test_a_swing_across_pi_turns_the_short_way() -> None:
    start, target = SolePose(0.0, 0.07, -3.13), SolePose(0.05, 0.07, 3.13)
    timeline = Timeline(0, 100, {"left": start, "right": SolePose(0.0, -0.07, 3.13)}, {"left": 0, "right": 0}, 0.5,
                        (Step("left", start, target, 10, 90),), (), ())
    yaw = feet_trajectories(timeline, PARAMS)["left"][0][:, 3]
    assert np.abs(wrapped(yaw - 3.14159)).max() < 0.02


def test_mean_yaw_takes_the_shorter_arc_and_lives_with_the_yaw_helpers() -> None:
    from wpgen.ik import whole_body
    from wpgen.planner.angles import mean_yaw

    assert whole_body.mean_yaw is mean_yaw  # one definition, re-exported for the IK's users
    assert mean_yaw(0.2, 0.4) == pytest.approx(0.3)
    assert mean_yaw(math.pi - 0.1, -math.pi + 0.1) == pytest.approx(math.pi)  # across the cut, not through 0
    assert mean_yaw(7.0, 7.2) == pytest.approx(7.1)  # on the first yaw's branch
