"""The state a controller runs on, and its Pinocchio form ``(q, v)`` for ``robot.model``.

A controller reads any object with the fields of :class:`RobotState`, whoever produced it:
today the simulator's measurement (:class:`wpgen.sim.measure.Measurement`), later an
estimator's estimate. The conventions that differ from Pinocchio's (research/mujoco_walking.md,
"Conventions that bite"):

- base orientation: ``base_quat_wxyz`` is (w, x, y, z), Pinocchio's ``q[3:7]`` is (x, y, z, w);
- base velocity: ``base_velocity`` is the free-joint convention, linear in the world frame and
  angular in the base frame; Pinocchio's free-flyer ``v[0:3]`` is the linear velocity in the
  base frame, ``v[0:3] = R_world_base^T base_velocity[0:3]``, and ``v[3:6]`` the same angular one.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol

import numpy as np


class FootContactState(Protocol):
    """What the state says of one foot's contact with the floor."""

    @property
    def fz(self) -> float:
        """Normal force of the floor on the foot [N]."""

    @property
    def loaded(self) -> bool:
        """The state's contact detection puts the foot on the ground."""

    @property
    def cop(self) -> np.ndarray:
        """(2,) centre of pressure on the floor, world x-y [m] (NaN when the foot carries nothing)."""


class RobotState(Protocol):
    """The robot's state at one instant (world frame, CONTRACT.md conventions), as the controllers read it."""

    @property
    def base_position(self) -> np.ndarray:
        """(3,) base (root link) origin in the world [m]."""

    @property
    def base_quat_wxyz(self) -> np.ndarray:
        """(4,) base orientation R_world_base as a unit quaternion (w, x, y, z)."""

    @property
    def base_velocity(self) -> np.ndarray:
        """(6,) base twist: linear velocity in the world frame [m/s], angular velocity in the base frame [rad/s]."""

    @property
    def q(self) -> np.ndarray:
        """(23,) joint angles [rad] in ``robot.joints`` order."""

    @property
    def v(self) -> np.ndarray:
        """(23,) joint speeds [rad/s] in ``robot.joints`` order."""

    @property
    def com(self) -> np.ndarray:
        """(3,) centre of mass in the world [m]."""

    @property
    def com_vel(self) -> np.ndarray:
        """(3,) centre-of-mass velocity in the world [m/s]."""

    @property
    def lfoot(self) -> np.ndarray:
        """(4,) left sole frame pose (x, y, z, yaw) [m, m, m, rad]."""

    @property
    def rfoot(self) -> np.ndarray:
        """(4,) right sole frame pose (x, y, z, yaw) [m, m, m, rad]."""

    @property
    def contacts(self) -> Mapping[str, FootContactState]:
        """Contact of each foot, keys "left" and "right"."""


def quat_wxyz_to_rotation(quat_wxyz: np.ndarray) -> np.ndarray:
    """3x3 rotation of a unit quaternion given as (w, x, y, z)."""
    w, x, y, z = (float(c) for c in quat_wxyz)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def pinocchio_state(state: RobotState) -> tuple[np.ndarray, np.ndarray]:
    """(q (7 + 23,), v (6 + 23,)) of ``robot.model`` (free flyer, then ``robot.joints``) from a state.

    ``q`` = (base position [m], base quaternion x, y, z, w, joints [rad]); ``v`` = (base linear
    velocity in the base frame [m/s], base angular velocity in the base frame [rad/s], joint speeds [rad/s]).
    """
    w, x, y, z = (float(c) for c in state.base_quat_wxyz)
    q = np.concatenate([state.base_position, [x, y, z, w], state.q])
    R_world_base = quat_wxyz_to_rotation(state.base_quat_wxyz)
    v = np.concatenate([R_world_base.T.dot(state.base_velocity[:3]), state.base_velocity[3:6], state.v])
    return q, v


__all__ = ["FootContactState", "RobotState", "pinocchio_state", "quat_wxyz_to_rotation"]
