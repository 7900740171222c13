"""What the torque QP is asked (:class:`TorqueReference`) and what it answers (:class:`TorqueCommand`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class FootReference:
    """The plan for one sole at one sample (world frame).

    Attributes:
        pose: (4,) sole frame x, y, z, yaw [m, m, m, rad]; the yaw may be continuous (any multiple of 2 pi).
        velocity: (6,) linear [m/s] then angular [rad/s] velocity of the sole.
        acceleration: (6,) linear [m/s^2] then angular [rad/s^2] acceleration (feedforward).
        contact: The plan puts the foot on the ground.
    """

    pose: np.ndarray
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(6))
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(6))
    contact: bool = True


@dataclass(frozen=True)
class TorqueReference:
    """References of the high- and low-priority tasks at one QP tick (world frame).

    Attributes:
        com, com_vel, com_acc: (3,) CoM from the MPC [m, m/s, m/s^2] (feedforward in com_acc).
        left, right: The plan of each foot.
        left_load: Share of the weight the plan puts on the left foot [0, 1] (right: 1 - left_load).
        posture: (23,) joint angles [rad] in ``robot.joints`` order (e.g. the IK output of the plan).
        torso_yaw: Heading of the upright chest [rad] (e.g. the mean yaw of the feet).
        cop_margin: Distance [m] each foot's CoP keeps inside its sole (None: ``controller.torque_cop_margin``).
    """

    com: np.ndarray
    com_vel: np.ndarray
    com_acc: np.ndarray
    left: FootReference
    right: FootReference
    left_load: float
    posture: np.ndarray
    torso_yaw: float = 0.0
    cop_margin: float | None = None

    def foot(self, side: str) -> FootReference:
        """The plan of foot ``side`` ("left" or "right")."""
        return self.left if side == "left" else self.right


@dataclass(frozen=True)
class TorqueCommand:
    """The QP's answer at one tick.

    Attributes:
        tau: (23,) joint torques [N m] in ``robot.joints`` order, within the motors' limits, never NaN.
        wrenches: {"left", "right"}: (6,) planned contact wrench on each foot, force [N] then moment [N m]
            about the contact point (bottom of the foot box under the sole frame), world axes; zeros for a
            foot not in contact.
        contacts: {"left", "right"}: the foot was a contact of the QP (planned and loaded).
        strict: {"com", "left", "right"}: the task was an equality (True) or relaxed into the cost (False).
        status: "solved" (the stack as designed), "relaxed" (fallback: every high-priority task in the
            cost) or "held" (fallback: the last torque held; zeros before any solve succeeded).
        iterations: Solver iterations of the accepted solve (0 when held).
        fallback: A fallback produced this command.
        solve_time: QP backend time of the accepted solve (updates and solves of fallbacks included) [s].
        tick_time: Whole controller tick: model terms, task references, assembly and solves [s].
        nu_dot: (nv,) accelerations the QP predicts (Pinocchio's free-flyer convention).
        model_time: The dynamics terms (M, h, Jacobians) of this tick [s], part of tick_time.
        torque_excess: Largest amount [N m] by which the QP's own solution exceeded a torque limit before
            ``tau`` was clipped to it (0 within the limits, or when no solve succeeded).
        q_ref: (23,) the posture reference of the next sample [rad] and com_target: (3,) its CoM [m], what the
            loop logs (``q_ref_*``, ``com_target_*``); None on a command between ticks.
    """

    tau: np.ndarray
    wrenches: dict[str, np.ndarray]
    contacts: dict[str, bool]
    strict: dict[str, bool]
    status: str
    iterations: int
    fallback: bool
    solve_time: float
    tick_time: float
    nu_dot: np.ndarray
    model_time: float = 0.0
    torque_excess: float = 0.0
    q_ref: np.ndarray | None = None
    com_target: np.ndarray | None = None


__all__ = ["FootReference", "TorqueCommand", "TorqueReference"]
