"""The robot as placo sees it: the full URDF, kinematics and inertias only.

placo's ``RobotWrapper`` loads every joint of the URDF (32 for iCub; plus the frames robot.yaml adds) and its
own configuration layout ``[x, y, z, qx, qy, qz, qw, joints in placo's order]``.
The joints wpgen does not control are masked in the solver so they stay at
0 rad, which makes this model and :attr:`wpgen.robot.Robot.model` (those
joints locked at 0) the same kinematic chain. Joints are always mapped by name.
"""

from __future__ import annotations

import numpy as np
import placo

from wpgen.errors import ModelError
from wpgen.robot import Robot, urdf_without_meshes


def placo_robot(robot: Robot) -> placo.RobotWrapper:
    """A fresh placo model of `robot` (neutral configuration: every joint at 0 rad)."""
    wrapper = placo.RobotWrapper(
        "", placo.Flags.ignore_collisions, urdf_without_meshes(robot.urdf_root(), keep_primitive_collisions=False)
    )
    missing = [name for name in robot.joints if name not in set(wrapper.joint_names())]
    if missing:
        raise ModelError(f"ik: joints {missing} of robot '{robot.name}' are not in placo's model of {robot.urdf_path}")
    return wrapper


def joint_q_indices(wrapper: placo.RobotWrapper, joints: tuple[str, ...]) -> np.ndarray:
    """Index in placo's ``state.q`` of each joint of `joints`, in that order."""
    return np.array([wrapper.get_joint_offset(name) for name in joints], dtype=int)


def locked_joints(wrapper: placo.RobotWrapper, joints: tuple[str, ...]) -> list[str]:
    """The URDF joints that are not in `joints` (held at 0 rad), in placo's order."""
    controlled = set(joints)
    return [name for name in wrapper.joint_names() if name not in controlled]


__all__ = ["joint_q_indices", "locked_joints", "placo_robot"]
