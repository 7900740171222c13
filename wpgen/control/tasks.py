"""Reference accelerations of the tasks (eq. 24-26): feedforward + PD, PD on SO(3) for rotations.

Rotation errors are taken on rotation matrices, ``log(R_ref R^T)`` (world axes): a plan yaw
that is continuous (beyond pi) and a measured yaw in (-pi, pi] give the right error with
no wrapping (research/mujoco_walking.md).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def yaw_rotation(yaw: float) -> np.ndarray:
    """3x3 rotation about world z by ``yaw`` [rad]."""
    return pin.rpy.rpyToMatrix(0.0, 0.0, float(yaw))


def rotation_error(R_world_ref: np.ndarray, R_world_frame: np.ndarray) -> np.ndarray:
    """(3,) rotation vector taking the frame to its reference, world axes [rad]."""
    return pin.log3(R_world_ref.dot(R_world_frame.T))


def linear_pd(acc_ref: np.ndarray, vel_ref: np.ndarray, pos_ref: np.ndarray, vel: np.ndarray, pos: np.ndarray,
              kp: np.ndarray | float, kd: np.ndarray | float) -> np.ndarray:
    """``acc_ref + kd (vel_ref - vel) + kp (pos_ref - pos)``."""
    return acc_ref + kd * (vel_ref - vel) + kp * (pos_ref - pos)


def rotation_pd(acc_ref: np.ndarray, vel_ref: np.ndarray, R_ref: np.ndarray, vel: np.ndarray, R: np.ndarray,
                kp: np.ndarray | float, kd: np.ndarray | float) -> np.ndarray:
    """PD on SO(3): ``acc_ref + kd (omega_ref - omega) + kp log(R_ref R^T)`` (world axes)."""
    return acc_ref + kd * (vel_ref - vel) + kp * rotation_error(R_ref, R)


def pose_pd(acc_ref: np.ndarray, vel_ref: np.ndarray, position_ref: np.ndarray, R_ref: np.ndarray,
            vel: np.ndarray, position: np.ndarray, R: np.ndarray, kp: np.ndarray, kd: np.ndarray) -> np.ndarray:
    """(6,) linear then angular reference acceleration of a frame; kp, kd (6,) per axis."""
    return np.concatenate([
        linear_pd(acc_ref[:3], vel_ref[:3], position_ref, vel[:3], position, kp[:3], kd[:3]),
        rotation_pd(acc_ref[3:], vel_ref[3:], R_ref, vel[3:], R, kp[3:], kd[3:]),
    ])


__all__ = ["linear_pd", "pose_pd", "rotation_error", "rotation_pd", "yaw_rotation"]
