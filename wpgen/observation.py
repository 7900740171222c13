"""What the robot measures, and nothing else: the boundary between a plant and its controllers.

An :class:`Observation` holds the readings iCub's sensors give at one instant (issue 17): joint encoders,
the waist IMU, the feet's 6-axis force/torque sensors, the joint torque estimates and the time. No base
pose, no CoM, no contact flag: those are estimated (``wpgen/estimation/``). No MuJoCo type: a real robot's
driver could fill it. Frames (``wpgen/robot_sensors.py``):

- IMU: the URDF frame ``root_link_ems_gyro_eb5`` (rigid on ``root_link``).
- Feet F/T: the URDF frames ``l_foot_ft_sensor`` / ``r_foot_ft_sensor``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Observation:
    """Sensor readings at time ``t``.

    Attributes:
        t: Time of the reading [s] (the loop's clock).
        q: (n,) joint encoders in ``robot.joints`` order [rad].
        dq: (n,) joint velocities as the boards estimate them [rad/s].
        imu_quat_wxyz: (4,) orientation of the IMU frame as the IMU's own filter gives it: ``R_imuworld_imu``,
            where the IMU's world is gravity-aligned (z up) but has its own yaw reference (not wpgen's world
            yaw: an estimator may use its tilt and its yaw changes only).
        imu_gyro: (3,) angular velocity of the IMU frame w.r.t. the inertial world, in the IMU frame [rad/s].
        imu_acc: (3,) specific force (acceleration minus gravity; +9.81 along the IMU's "up" at rest), in the
            IMU frame [m/s^2].
        lfoot_wrench, rfoot_wrench: (6,) force [N] then moment [N m] about the sensor origin, in the sensor
            frame: the wrench the foot (the URDF child link of the sensor joint) exerts on the leg
            (``measure_direction child_to_parent``); it includes the weight of the foot below the sensor.
        tau: (n,) joint torques as estimated on the robot [N m] (torque mode; the plant fills it in position
            mode too).
    """

    t: float
    q: np.ndarray
    dq: np.ndarray
    imu_quat_wxyz: np.ndarray
    imu_gyro: np.ndarray
    imu_acc: np.ndarray
    lfoot_wrench: np.ndarray
    rfoot_wrench: np.ndarray
    tau: np.ndarray

    def foot_wrench(self, foot: str) -> np.ndarray:
        """(6,) F/T reading of ``foot`` ("left" or "right"), as :attr:`lfoot_wrench`."""
        return self.lfoot_wrench if foot == "left" else self.rfoot_wrench


__all__ = ["Observation"]
