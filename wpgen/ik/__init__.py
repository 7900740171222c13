"""Whole-body inverse kinematics (paper III-B): CoM and soles exact, chest upright, posture regularised."""

from wpgen.ik.standing import standing_configuration
from wpgen.ik.trajectory import solve_trajectory
from wpgen.ik.types import JointTrajectory
from wpgen.ik.whole_body import TaskErrors, UnreachableTargetError, WholeBodyIk

__all__ = [
    "JointTrajectory",
    "TaskErrors",
    "UnreachableTargetError",
    "WholeBodyIk",
    "solve_trajectory",
    "standing_configuration",
]
