"""The estimator's output, shaped like :class:`wpgen.sim.measure.Measurement` where they overlap.

A controller written against ``Measurement`` (``base_position``, ``com``, ``lfoot``, ``contacts[foot].fz`` /
``.loaded`` / ``.cop``, ``feet_xy_yaw()``, ...) takes an :class:`EstimatedState` unchanged. Instead of
MuJoCo's ``qpos``/``qvel`` it carries Pinocchio's configuration and velocity of the estimate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class EstimatedContact:
    """One foot's contact as the F/T and the Schmitt trigger give it (duck-types ``sim.measure.FootContact``).

    Attributes:
        active: The Schmitt trigger's state; switch_time: its last switch [s].
        force: (3,) floor's force on the foot, world axes [N] (F/T reading less the foot link's weight).
        torque: (3,) its moment about the sole frame origin, world axes [N m].
        cop: (2,) centre of pressure on the sole plane, world [m] (NaN below 1 N).
    """

    active: bool
    switch_time: float
    force: np.ndarray
    torque: np.ndarray
    cop: np.ndarray

    @property
    def fz(self) -> float:
        """Normal force [N] (world z)."""
        return float(self.force[2])

    @property
    def loaded(self) -> bool:
        """In contact: the Schmitt trigger's state (not a threshold on ``fz``)."""
        return self.active


@dataclass(frozen=True)
class EstimatedState:
    """The robot's state as estimated from one observation (world frame, CONTRACT.md conventions).

    Attributes:
        t: Time of the observation [s].
        base_position: (3,) root link origin, world [m]; base_quat_wxyz: (4,) its orientation ``R_world_base``.
        base_velocity: (6,) linear velocity of the base origin, world axes [m/s], then angular velocity,
            base axes [rad/s] (MuJoCo free-joint convention, as ``Measurement``).
        q: (n,) joint encoders [rad]; v: (n,) joint velocities [rad/s] (``robot.joints`` order, as read).
        com: (3,) centre of mass ``com_world`` [m]; com_vel: (3,) its velocity [m/s].
        lfoot, rfoot: (4,) sole poses (x, y, z, yaw) [m, m, m, rad], yaw in (-pi, pi].
        lfoot_tilt, rfoot_tilt: (2,) sole roll and pitch [rad], ZYX Euler angles of the estimated sole frame in
            the world (R = Rz(yaw) Ry(pitch) Rx(roll)), as ``Measurement``'s; a pinned foot on a flat floor reads 0.
        contacts: {"left": EstimatedContact, "right": EstimatedContact}.
        tau: (n,) joint torques as read [N m].
        q_pinocchio: (nq,) Pinocchio configuration: base position, quaternion (x, y, z, w), joints.
        v_pinocchio: (nv,) Pinocchio velocity: base linear and angular velocity in base axes, joints.
        gyro_bias: (3,) estimated gyroscope bias, base axes [rad/s].
    """

    t: float
    base_position: np.ndarray
    base_quat_wxyz: np.ndarray
    base_velocity: np.ndarray
    q: np.ndarray
    v: np.ndarray
    com: np.ndarray
    com_vel: np.ndarray
    lfoot: np.ndarray
    rfoot: np.ndarray
    contacts: dict[str, EstimatedContact]
    tau: np.ndarray
    lfoot_tilt: np.ndarray
    rfoot_tilt: np.ndarray
    q_pinocchio: np.ndarray
    v_pinocchio: np.ndarray
    gyro_bias: np.ndarray

    def cop(self) -> np.ndarray:
        """(2,) centre of pressure of both feet [m] (NaN when neither carries weight)."""
        loaded = [c for c in self.contacts.values() if c.fz > 0.0 and np.all(np.isfinite(c.cop))]
        total = sum(c.fz for c in loaded)
        if total <= 0.0:
            return np.full(2, np.nan)
        return np.asarray(sum(c.fz * c.cop for c in loaded)) / total

    def feet_xy_yaw(self) -> dict[str, tuple[float, float, float]]:
        """Estimated sole poses as the planner takes them: {"left": (x, y, yaw), ...} [m, rad]."""
        return {"left": (float(self.lfoot[0]), float(self.lfoot[1]), float(self.lfoot[3])),
                "right": (float(self.rfoot[0]), float(self.rfoot[1]), float(self.rfoot[3]))}


__all__ = ["EstimatedContact", "EstimatedState"]
