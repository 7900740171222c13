"""Where the robot's sensors sit: the IMU frame and the feet's force/torque sensor frames, from the URDF.

Shared by the plant's sensor model (``wpgen/sim/sensors.py``) and the estimator (``wpgen/estimation/``):
both must agree on frames, and neither owns the robot description. No MuJoCo here.

iCub (iCubGazeboV2_5):
- IMU: ``root_link_ems_gyro_eb5``, the waist board's gyroscope (its accelerometer ``root_link_ems_acc_eb5``
  has the same pose; the URDF's ``<sensor>`` tags), rigid on ``root_link``, 0.12 m below and 0.05 m behind the
  base origin. The other IMU, ``head_imu_0`` / ``imu_frame`` (the head's Xsens), sits behind the torso and
  neck joints; the base-mounted one is what a floating-base estimator wants (BLF assumes the IMU rigid on the
  base).
- Feet F/T: ``l_foot_ft_sensor`` / ``r_foot_ft_sensor``, the fixed joints between ``l_ankle_2`` and ``l_foot``;
  the sensor frame is the ``l_foot`` link frame (z pointing down into the foot when the sole is flat). The
  URDF's ``measure_direction child_to_parent``: the reading is the wrench the foot link (child, below the
  sensor) exerts on the ankle (parent), expressed in the sensor frame, moments about the sensor origin.
  Between sensor and floor sits the ``l_foot`` link (0.383 kg): its weight is in the reading.
"""

from __future__ import annotations

import functools
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from wpgen.errors import ModelError
from wpgen.robot import Robot

IMU_FRAME = "root_link_ems_gyro_eb5"
"""iCub's waist IMU frame (URDF link, rigid on root_link)."""
FOOT_FT_FRAMES = {"left": "l_foot_ft_sensor", "right": "r_foot_ft_sensor"}
"""iCub's feet F/T sensor frames (URDF fixed joints; Pinocchio frames of the same name)."""


@dataclass(frozen=True)
class FootFt:
    """One foot's F/T sensor and the link below it.

    Attributes:
        frame: Pinocchio frame of the sensor (``l_foot_ft_sensor``).
        link: URDF child link of the sensor joint (``l_foot``): the part whose weight the sensor carries.
        mass: That link's mass [kg].
        com_sensor: (3,) its centre of mass in the sensor frame [m].
        sole: Pinocchio frame of the sole below it (``l_sole``).
    """

    frame: str
    link: str
    mass: float
    com_sensor: np.ndarray
    sole: str


@dataclass(frozen=True)
class SensorFrames:
    """The robot's IMU and feet F/T sensors (see the module docstring for iCub's)."""

    imu: str
    feet: dict[str, FootFt]


def _link_inertial(root: ET.Element, link: str) -> tuple[float, np.ndarray]:
    """(mass [kg], CoM (3,) in the link frame [m]) of a URDF link (0, 0 without an inertial)."""
    for element in root.iter("link"):
        if element.get("name") == link:
            inertial = element.find("inertial")
            if inertial is None:
                return 0.0, np.zeros(3)
            origin, mass = inertial.find("origin"), inertial.find("mass")
            xyz = np.array([float(v) for v in (origin.get("xyz", "0 0 0") if origin is not None else "0 0 0").split()])
            return float(mass.get("value", "0") if mass is not None else 0.0), xyz
    raise ModelError(f"URDF has no link '{link}'")


@functools.lru_cache(maxsize=4)
def sensor_frames(robot: Robot, imu: str = IMU_FRAME, feet_ft: tuple[tuple[str, str], ...] = tuple(FOOT_FT_FRAMES.items())
                  ) -> SensorFrames:
    """The IMU and feet F/T sensors of `robot` (default: iCub's frames).

    Raises:
        ModelError: A frame the model lacks, or an F/T joint that is not a fixed joint of the URDF.
    """
    robot.frame_id(imu)
    root = ET.parse(robot.urdf_path).getroot()
    joints = {j.get("name"): j for j in root.iter("joint")}
    soles = {"left": robot.frames.left_sole, "right": robot.frames.right_sole}
    feet = {}
    for foot, frame in feet_ft:
        robot.frame_id(frame)
        joint = joints.get(frame)
        if joint is None or joint.get("type") != "fixed":
            raise ModelError(f"F/T sensor '{frame}' is not a fixed joint of {robot.urdf_path}")
        child = joint.find("child")
        link = child.get("link") if child is not None else None
        if link is None:
            raise ModelError(f"F/T sensor joint '{frame}' has no child link in {robot.urdf_path}")
        mass, com_link = _link_inertial(root, link)
        # The child link frame is the joint frame: the sensor frame (URDF convention).
        feet[foot] = FootFt(frame=frame, link=link, mass=mass, com_sensor=com_link, sole=soles[foot])
    return SensorFrames(imu=imu, feet=feet)


__all__ = ["FOOT_FT_FRAMES", "IMU_FRAME", "FootFt", "SensorFrames", "sensor_frames"]
