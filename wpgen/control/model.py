"""What the torque controller knows of the robot: its description (robot.yaml + URDF), never the simulator's model.

The MJCF is built from the same description (``robot.actuation``, the URDF foot boxes), so
today the controller and the simulated robot agree (tests/test_boundary.py); a plant made to
differ on purpose (model mismatch) leaves the controller's model as it is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wpgen.actuation import BASE_NV
from wpgen.robot import Robot
from wpgen.robot_feet import foot_points


@dataclass(frozen=True, eq=False)
class ControlModel:
    """The robot's drives, limits and contact geometry as the torque QP uses them.

    Attributes:
        armature: (nv,) rotor inertia on the mass-matrix diagonal [kg m^2], 0 on the base dofs
            (robot.yaml ``actuation.armature``).
        damping: (nv,) viscous damping [N m s/rad], 0 on the base dofs: the joints feel ``-damping * v``
            (URDF ``<dynamics damping>``).
        torque_limits: (23,) symmetric torque bound per joint [N m], ``robot.joints`` order (URDF efforts,
            placeholders replaced by ``controller.torque_max``: ``robot.actuation.effort_limit``).
        contact_depth: Height of the bottom of the foot collision boxes in the sole frames [m]
            (-0.0105 for iCub: the URDF sole frames sit above the surface that touches the floor).
        R_world_chest_upright: (3, 3) chest orientation standing in the nominal posture, soles flat
            and facing world +x: the torso reference at yaw 0.
    """

    armature: np.ndarray
    damping: np.ndarray
    torque_limits: np.ndarray
    contact_depth: float
    R_world_chest_upright: np.ndarray


def control_model(robot: Robot) -> ControlModel:
    """The :class:`ControlModel` of ``robot`` from its description alone."""
    base = np.zeros(BASE_NV)
    drives = robot.actuation
    return ControlModel(
        armature=np.concatenate([base, drives.armature]),
        damping=np.concatenate([base, drives.damping]),
        torque_limits=drives.effort_limit.copy(),
        contact_depth=contact_depth(robot),
        R_world_chest_upright=upright_chest_rotation(robot),
    )


def contact_depth(robot: Robot) -> float:
    """Height [m] of the lowest contact point of the feet (URDF collision primitives) in their sole frames.

    The lower of the two feet (iCub's agree): a box's bottom corners, or the bottom of the lowest sphere
    (:func:`wpgen.robot_feet.foot_points`); the MJCF's foot geometry is this geometry.
    """
    return min(float(foot_points(robot.model, robot.collision_model, sole, robot.frames.foot(side))[:, 2].min())
               for side, sole in (("left", robot.frames.left_sole), ("right", robot.frames.right_sole)))


def upright_chest_rotation(robot: Robot) -> np.ndarray:
    """R_world_chest (3, 3) in the nominal posture with the left sole frame on the world axes (facing +x).

    As :func:`wpgen.sim.mujoco_index.standing_state` stands the robot: R_world_base = R_base_lsole^T.
    """
    model = robot.model
    data = model.createData()
    q = robot.q_from_joints(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), robot.nominal_posture)
    pin.framesForwardKinematics(model, data, q)
    R_base_lsole = data.oMf[robot.frame_id(robot.frames.left_sole)].rotation
    R_base_chest = data.oMf[robot.frame_id(robot.frames.chest)].rotation
    return R_base_lsole.T @ R_base_chest


__all__ = ["ControlModel", "contact_depth", "control_model", "upright_chest_rotation"]
