"""Candidate footholds and the impact-time optimisation (paper III-A, eq. 14-17).

The unicycle, sampled every dt, gives at each sample k a candidate foothold for each
foot (eq. 14): ``x_l = x_k + R(theta_k) [0, m]``, ``x_r = x_k + R(theta_k) [0, -m]``, both
with yaw ``theta_k``. Choosing the impact time of the next step is choosing k; the
problem of eq. 17 is solved as the reference implementation does, by evaluating every
candidate of the window at once and keeping the feasible argmin of
``phi = k_t / dt^2 + k_x ||dx||^2`` (eq. 15; reference_impl.md section 3).

All functions work on arrays of candidates, one row per sample of the window.
"""

from __future__ import annotations

import numpy as np

from wpgen.params import PlannerParams
from wpgen.planner.angles import yaw_difference
from wpgen.planner.foot_offset import foot_offset, lateral_offset
from wpgen.planner.timeline import SolePose, other
from wpgen.planner.types import Foot
from wpgen.planner.unicycle import UnicycleTrajectory

CONSTRAINT_SLACK = 1e-9
"""Round-off allowance on the bounds of eq. 17 [m] / [rad]."""

SQUARE_POSITION_TOLERANCE = 0.01
"""[m] feet closer than this to parallel-at-nominal-width stand square; a smaller correction would be a
step in place (a fifth of the iCub min_step_length, walkingV2Unicycle.ini)."""

SQUARE_YAW_TOLERANCE = 0.02
"""[rad] yaw counterpart of SQUARE_POSITION_TOLERANCE (about a fifth of min_step_turn)."""


def candidate_poses(unicycle: UnicycleTrajectory, foot: Foot, params: PlannerParams) -> np.ndarray:
    """(n, 3) candidate footholds (x, y, yaw) of `foot` at every unicycle sample (eq. 14)."""
    dx, dy = foot_offset(unicycle.theta, lateral_offset(foot, params.nominal_width))
    return np.column_stack((unicycle.position[:, 0] + dx, unicycle.position[:, 1] + dy, unicycle.theta))


def left_in_right_y(left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """Lateral offset of the left sole in the right sole frame, ^r P_l,y of eq. 17e [m].

    Args:
        left, right: (n, 3) or (3,) sole poses (x, y, yaw); broadcast against each other.
    """
    left, right = np.atleast_2d(left), np.atleast_2d(right)
    yaw = right[:, 2]
    return -np.sin(yaw) * (left[:, 0] - right[:, 0]) + np.cos(yaw) * (left[:, 1] - right[:, 1])


def feasible(candidates: np.ndarray, foot: Foot, stance: SolePose, params: PlannerParams) -> np.ndarray:
    """(n,) True where the swing foot `foot` landing at a candidate meets eq. 17c-e w.r.t. the stance foot.

    17c: ``||x_swing - x_stance|| <= d_max``; 17d: ``|theta_swing - theta_stance| <= theta_max`` (wrapped);
    17e: the left foot's y in the right foot's frame ``>= w_min`` (the feet never cross).
    """
    stance_pose = np.array([stance.x, stance.y, stance.yaw])
    distance = np.hypot(candidates[:, 0] - stance.x, candidates[:, 1] - stance.y)
    turn = np.abs(yaw_difference(candidates[:, 2], stance.yaw))
    if foot == "left":
        width = left_in_right_y(candidates, stance_pose)
    else:
        width = left_in_right_y(stance_pose, candidates)
    return (
        (distance <= params.d_max + CONSTRAINT_SLACK)
        & (turn <= params.theta_max + CONSTRAINT_SLACK)
        & (width >= params.w_min - CONSTRAINT_SLACK)
    )


def is_tiny(candidates: np.ndarray, current: SolePose, params: PlannerParams) -> np.ndarray:
    """(n,) True where moving the foot from `current` to a candidate is too small to be worth a step.

    A step is tiny when it is shorter than ``min_step_length`` and turns less than ``min_step_turn``
    (walkingV2Unicycle.ini minStepLength / minAngleVariation): the robot stands instead of stepping in place.
    """
    length = np.hypot(candidates[:, 0] - current.x, candidates[:, 1] - current.y)
    turn = np.abs(yaw_difference(candidates[:, 2], current.yaw))
    return (length < params.min_step_length) & (turn < params.min_step_turn)


def step_cost(durations: np.ndarray, candidates: np.ndarray, stance: SolePose, params: PlannerParams) -> np.ndarray:
    """phi = k_t / dt^2 + k_x ||dx||^2 (eq. 15) for step durations [s] and candidate footholds."""
    dx2 = (candidates[:, 0] - stance.x) ** 2 + (candidates[:, 1] - stance.y) ** 2
    return params.k_t / durations**2 + params.k_x * dx2


def best_candidate(cost: np.ndarray, admissible: np.ndarray) -> int | None:
    """Index of the admissible candidate of least cost (the latest one on ties), or None if there is none."""
    if not admissible.any():
        return None
    masked = np.where(admissible, cost, np.inf)
    reversed_index = int(np.argmin(masked[::-1]))
    return len(masked) - 1 - reversed_index


def is_square(foot_pose: SolePose, foot: Foot, stance: SolePose, params: PlannerParams) -> bool:
    """True when `foot` stands parallel to the other foot at nominal width (within the square tolerances)."""
    distance, turn = foot_pose.distance(stance.parallel(other(foot), params.nominal_width))
    return distance <= SQUARE_POSITION_TOLERANCE and turn <= SQUARE_YAW_TOLERANCE


__all__ = [
    "CONSTRAINT_SLACK",
    "SQUARE_POSITION_TOLERANCE",
    "SQUARE_YAW_TOLERANCE",
    "best_candidate",
    "candidate_poses",
    "feasible",
    "is_square",
    "is_tiny",
    "left_in_right_y",
    "step_cost",
]
