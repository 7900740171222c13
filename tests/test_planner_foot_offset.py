"""Eq. 14 lives once (wpgen/planner/foot_offset.py): every user of it agrees with it."""

from __future__ import annotations

import numpy as np
import pytest
from test_planner_checks import icub_params

from wpgen.planner.fixed_steps import step_targets
from wpgen.planner.foot_offset import foot_offset, lateral_offset
from wpgen.planner.footsteps import candidate_poses
from wpgen.planner.timeline import SolePose
from wpgen.planner.unicycle import UnicycleState, UnicycleTrajectory, state_from_sole
from wpgen.scenario import StepsReference

PARAMS = icub_params()
THETA = np.array([-3.0, -0.4, 0.0, 0.7, 2.5, 7.0])  # [rad]


def test_the_offset_is_the_rotated_half_width() -> None:
    dx, dy = foot_offset(THETA, lateral_offset("left", 0.14))
    assert np.allclose(np.hypot(dx, dy), 0.07) and np.allclose(np.arctan2(dy, dx), np.angle(np.exp(1j * (THETA + np.pi / 2))))
    assert foot_offset(0.3, lateral_offset("right", 0.14)) == pytest.approx(tuple(-v for v in foot_offset(0.3, 0.07)))


@pytest.mark.parametrize("foot", ["left", "right"])
def test_candidates_parallel_feet_sequences_and_their_inverse_agree(foot: str) -> None:
    position = np.column_stack((np.linspace(0.0, 1.0, THETA.size), np.linspace(0.5, -0.5, THETA.size)))
    unicycle = UnicycleTrajectory(0, position, THETA, np.zeros(THETA.size, dtype=bool))
    mine, theirs = candidate_poses(unicycle, foot, PARAMS), candidate_poses(unicycle, "right" if foot == "left" else "left", PARAMS)
    for i in range(THETA.size):
        back = state_from_sole(*mine[i], foot, PARAMS)
        assert (back.x, back.y, back.theta) == pytest.approx((*position[i], THETA[i]))
        other = SolePose(*mine[i]).parallel(foot, PARAMS.nominal_width)
        assert (other.x, other.y, other.yaw) == pytest.approx(tuple(theirs[i]))
    steps = StepsReference(kind="steps", count=1, length=0.0, duration=1.3, double_support=0.65, turn=0.0)
    start = UnicycleState(*position[2], THETA[2])
    (first_foot, first), _ = step_targets(steps, start, PARAMS)
    assert (first.x, first.y) == pytest.approx(tuple(candidate_poses(unicycle, first_foot, PARAMS)[2, :2]))
