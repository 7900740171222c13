"""Names and addresses of the robot inside a compiled MuJoCo model, and its standing state.

The MJCF built by :mod:`wpgen.models.mjcf_build` names every element after the URDF:
joints as in ``robot.joints``, the free joint ``root``, sites at the sole and chest
frames, foot boxes as in robot.yaml. Actuators are ``<joint>_position`` (group 0)
and ``<joint>_motor`` (group 1). :func:`mujoco_index` turns those names into the
ids and ``qpos`` / ``qvel`` addresses a simulator needs.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from wpgen.errors import ModelError
from wpgen.robot import Robot
from wpgen.sim.mjcf_names import FREE_JOINT

POSITION_SUFFIX = "_position"
"""Position actuator of joint j: ``j + POSITION_SUFFIX``."""
MOTOR_SUFFIX = "_motor"
"""Torque motor of joint j: ``j + MOTOR_SUFFIX``."""
POSITION_GROUP = 0
"""Actuator group of the position actuators (bit 0 of ``opt.disableactuator``)."""
MOTOR_GROUP = 1
"""Actuator group of the torque motors (bit 1 of ``opt.disableactuator``)."""
FLOOR = "floor"
"""Name of the floor geom of the scenes."""
FLAT_TOLERANCE = 1e-6
"""Largest rotation [rad] between the two soles that still counts as both flat."""


@dataclass(frozen=True, eq=False)
class MujocoIndex:
    """Ids and addresses of a compiled robot model, in ``robot.joints`` order.

    Attributes:
        joints: The controlled joint names (``robot.joints``).
        qpos: (23,) ``data.qpos`` address of each joint [rad].
        qvel: (23,) ``data.qvel`` / ``data.qfrc_*`` address of each joint [rad/s].
        position_actuators: (23,) actuator ids of the position actuators (ctrl: angle [rad]).
        motor_actuators: (23,) actuator ids of the motors (ctrl: torque [N m]).
        base_body: Body id of the base link (``robot.frames.base``).
        base_qpos: Address of the free joint in qpos: position [m] at [0:3], quaternion w-x-y-z at [3:7].
        base_qvel: Address of the free joint in qvel: linear velocity (world) at [0:3],
            angular velocity (base frame) at [3:6].
        chest_body: Body id of the chest link (pushes are applied there).
        chest_site: Site id at the chest frame origin.
        sole_sites: Site id of the sole frame per foot ("left", "right").
        foot_geoms: Geom id of the foot's first contact geometry per foot ("left", "right"): the box of a one-box
            foot (iCub, Talos).
        foot_geom_sets: Geom ids of every contact geometry per foot (the G1's four spheres).
        floor_geom: Geom id of the floor (-1 when the model has no floor).
    """

    joints: tuple[str, ...]
    qpos: np.ndarray
    qvel: np.ndarray
    position_actuators: np.ndarray
    motor_actuators: np.ndarray
    base_body: int
    base_qpos: int
    base_qvel: int
    chest_body: int
    chest_site: int
    sole_sites: dict[str, int]
    foot_geoms: dict[str, int]
    floor_geom: int
    foot_geom_sets: dict[str, tuple[int, ...]]

    def all_foot_geoms(self) -> tuple[int, ...]:
        """Every contact geometry of both feet (geom ids)."""
        return self.foot_geom_sets["left"] + self.foot_geom_sets["right"]


def mujoco_index(robot: Robot, model: mujoco.MjModel) -> MujocoIndex:
    """Name maps of a compiled model of ``robot``.

    Raises:
        ModelError: naming the first joint, actuator, site or geom the model lacks.
    """

    def find(kind: mujoco.mjtObj, name: str) -> int:
        obj_id = mujoco.mj_name2id(model, kind, name)
        if obj_id < 0:
            raise ModelError(f"MuJoCo model of '{robot.name}' has no {kind.name[6:].lower()} '{name}'")
        return obj_id

    joints = [find(mujoco.mjtObj.mjOBJ_JOINT, name) for name in robot.joints]
    free = find(mujoco.mjtObj.mjOBJ_JOINT, FREE_JOINT)
    frames = robot.frames
    return MujocoIndex(
        joints=robot.joints,
        qpos=read_only(model.jnt_qposadr[joints]),
        qvel=read_only(model.jnt_dofadr[joints]),
        position_actuators=read_only([find(mujoco.mjtObj.mjOBJ_ACTUATOR, n + POSITION_SUFFIX) for n in robot.joints]),
        motor_actuators=read_only([find(mujoco.mjtObj.mjOBJ_ACTUATOR, n + MOTOR_SUFFIX) for n in robot.joints]),
        base_body=find(mujoco.mjtObj.mjOBJ_BODY, frames.base),
        base_qpos=int(model.jnt_qposadr[free]),
        base_qvel=int(model.jnt_dofadr[free]),
        chest_body=find(mujoco.mjtObj.mjOBJ_BODY, frames.chest),
        chest_site=find(mujoco.mjtObj.mjOBJ_SITE, frames.chest),
        sole_sites={
            "left": find(mujoco.mjtObj.mjOBJ_SITE, frames.left_sole),
            "right": find(mujoco.mjtObj.mjOBJ_SITE, frames.right_sole),
        },
        foot_geoms={
            "left": find(mujoco.mjtObj.mjOBJ_GEOM, frames.left_foot_box),
            "right": find(mujoco.mjtObj.mjOBJ_GEOM, frames.right_foot_box),
        },
        floor_geom=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, FLOOR),
        foot_geom_sets={side: tuple(find(mujoco.mjtObj.mjOBJ_GEOM, g) for g in frames.foot(side))
                        for side in ("left", "right")},
    )


def standing_state(robot: Robot, model: mujoco.MjModel) -> np.ndarray:
    """``qpos`` of the robot standing in the nominal posture at t=0 (CONTRACT.md world frame).

    Both soles flat on z=0, their midpoint at (0, 0), sole x axes along world +x (so iCub's base,
    whose x axis points backwards, has yaw pi; Talos' and the G1's yaw 0).

    Raises:
        ModelError: if the nominal posture does not put both soles parallel.
    """
    index = mujoco_index(robot, model)
    data = mujoco.MjData(model)
    data.qpos[:] = model.qpos0
    data.qpos[index.qpos] = robot.nominal_posture
    data.qpos[index.base_qpos : index.base_qpos + 7] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    mujoco.mj_kinematics(model, data)
    left, right = index.sole_sites["left"], index.sole_sites["right"]
    R_base_left = data.site_xmat[left].reshape(3, 3)
    R_base_right = data.site_xmat[right].reshape(3, 3)
    R_world_base = R_base_left.T  # puts the left sole frame on the world axes
    R_left_right = R_base_left.T @ R_base_right
    tilt = float(np.arccos(np.clip((np.trace(R_left_right) - 1.0) / 2.0, -1.0, 1.0)))
    if tilt > FLAT_TOLERANCE:
        raise ModelError(f"nominal posture of '{robot.name}': soles not parallel ({tilt:.2e} rad apart)")
    p_base_mid = 0.5 * (data.site_xpos[left] + data.site_xpos[right])
    quat_world_base = np.zeros(4)
    mujoco.mju_mat2Quat(quat_world_base, R_world_base.ravel())
    qpos = data.qpos.copy()
    qpos[index.base_qpos : index.base_qpos + 3] = -R_world_base @ p_base_mid
    qpos[index.base_qpos + 3 : index.base_qpos + 7] = quat_world_base
    return qpos


def read_only(array: np.ndarray | list[int]) -> np.ndarray:
    """An integer copy of ``array`` that cannot be written to."""
    out = np.array(array, dtype=int)
    out.setflags(write=False)
    return out


__all__ = [
    "FLOOR",
    "MOTOR_GROUP",
    "MOTOR_SUFFIX",
    "POSITION_GROUP",
    "POSITION_SUFFIX",
    "MujocoIndex",
    "mujoco_index",
    "standing_state",
]
