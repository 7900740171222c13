"""MuJoCo state <-> Pinocchio state of ``robot.model``, and the MJCF's joint armature and damping.

The two conventions that differ (research/mujoco_walking.md, "Conventions that bite"):

- base quaternion: MuJoCo ``qpos[3:7]`` is (w, x, y, z), Pinocchio ``q[3:7]`` is (x, y, z, w);
- base linear velocity: MuJoCo ``qvel[0:3]`` is in the world frame, Pinocchio's free-flyer
  ``v[0:3]`` in the base frame, ``v = R_world_base^T qvel``; the angular part is in the base
  frame in both.

Joints go through names (:func:`wpgen.sim.mujoco_index.mujoco_index`): MuJoCo's order
(right leg first in the generated XML) is not the model's.
"""

from __future__ import annotations

import mujoco
import numpy as np

from wpgen.robot import Robot
from wpgen.sim.mujoco_index import MujocoIndex, mujoco_index

BASE_NV = 6
"""Velocity dimension of the free-flyer base."""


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


class StateMap:
    """Converts the state of a compiled MuJoCo model of ``robot`` to and from ``robot.model``.

    Args:
        robot: The robot (Pinocchio model with a free flyer and ``robot.joints``).
        mj_model: A compiled model of the same robot (``load_scene``).
    """

    def __init__(self, robot: Robot, mj_model: mujoco.MjModel) -> None:
        self.robot = robot
        self.mj_model = mj_model
        self.index: MujocoIndex = mujoco_index(robot, mj_model)
        self.nq = robot.model.nq
        self.nv = robot.model.nv

    def to_pinocchio(self, qpos: np.ndarray, qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(q (nq,), v (nv,)) of ``robot.model`` from MuJoCo's ``qpos`` / ``qvel``."""
        b, bv, ix = self.index.base_qpos, self.index.base_qvel, self.index
        q = np.empty(self.nq)
        q[:3] = qpos[b : b + 3]
        q[3:6] = qpos[b + 4 : b + 7]
        q[6] = qpos[b + 3]
        q[7:] = qpos[ix.qpos]
        R_world_base = quat_wxyz_to_rotation(qpos[b + 3 : b + 7])
        v = np.empty(self.nv)
        v[:3] = R_world_base.T @ qvel[bv : bv + 3]
        v[3:6] = qvel[bv + 3 : bv + 6]
        v[BASE_NV:] = qvel[ix.qvel]
        return q, v

    def to_mujoco(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(qpos, qvel) of the MuJoCo model from ``robot.model``'s (q, v); other entries from ``qpos0`` / 0."""
        b, bv, ix = self.index.base_qpos, self.index.base_qvel, self.index
        qpos = self.mj_model.qpos0.copy()
        qvel = np.zeros(self.mj_model.nv)
        quat_wxyz = np.array([q[6], q[3], q[4], q[5]])
        qpos[b : b + 3] = q[:3]
        qpos[b + 3 : b + 7] = quat_wxyz
        qpos[ix.qpos] = q[7:]
        qvel[bv : bv + 3] = quat_wxyz_to_rotation(quat_wxyz) @ v[:3]
        qvel[bv + 3 : bv + 6] = v[3:6]
        qvel[ix.qvel] = v[BASE_NV:]
        return qpos, qvel

    def from_data(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """(q, v) of ``robot.model`` for the current state of ``data``."""
        return self.to_pinocchio(data.qpos, data.qvel)

    def joint_dof_property(self, values: np.ndarray) -> np.ndarray:
        """(nv,) per-dof MuJoCo property (e.g. ``dof_armature``) in Pinocchio's v order (base dofs from MuJoCo too)."""
        bv = self.index.base_qvel
        out = np.empty(self.nv)
        out[:BASE_NV] = values[bv : bv + BASE_NV]
        out[BASE_NV:] = values[self.index.qvel]
        return out

    def armature(self) -> np.ndarray:
        """(nv,) rotor inertia added to the mass matrix diagonal [kg m^2] (MJCF ``armature``)."""
        return self.joint_dof_property(self.mj_model.dof_armature)

    def damping(self) -> np.ndarray:
        """(nv,) viscous joint damping [N m s/rad] (MJCF ``damping``): MuJoCo applies -damping * v."""
        return self.joint_dof_property(self.mj_model.dof_damping)

    def torque_limits(self) -> np.ndarray:
        """(23,) symmetric torque bound per joint [N m] in ``robot.joints`` order, from the motors' ranges."""
        m, ix = self.mj_model, self.index
        ctrl = np.abs(m.actuator_ctrlrange[ix.motor_actuators]).min(axis=1)
        ctrl[~m.actuator_ctrllimited[ix.motor_actuators].astype(bool)] = np.inf
        joint_ids = m.dof_jntid[ix.qvel]
        force = np.abs(m.jnt_actfrcrange[joint_ids]).min(axis=1)
        force[~m.jnt_actfrclimited[joint_ids].astype(bool)] = np.inf
        return np.minimum(ctrl, force)


__all__ = ["StateMap", "quat_wxyz_to_rotation"]
