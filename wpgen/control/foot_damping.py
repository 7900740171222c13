"""Foot damping: an ankle admittance on the measured CoP of each foot (position mode, ``controller.foot_damping``).

Position servos hold the ankles where the IK puts them, whatever the ankle torque: when the body asks more of
a foot than its sole can give, the CoP reaches the sole's border and the foot rolls onto its edge, taking the
robot with it. Foot damping (Kajita et al. 2010, "Biped walking stabilization based on linear inverted pendulum
tracking", eq. 25; Caron et al. 2019, lipm_walking_controller's foot damping) makes each stance ankle yield to the
torque error, so that the sole stays flat and its CoP follows the desired one:

    d theta / dt = K (tau_measured - tau_desired) - theta / T          (per foot, theta = (roll, pitch) [rad])
    tau_measured - tau_desired = fz (e_y, -e_x),   e = R(yaw)^T (p_measured - p_desired)   [N m]

- theta: rotation of the sole relative to the leg's IK solution, about the sole frame's x (roll) and y (pitch)
  axes [rad]; bounded by ``max_angle`` per axis. Added to the IK's set-points through the two ankle joints
  nearest the sole: dq = M theta, M the inverse of the sole's angular Jacobian rows (x, y) over those joints,
  in the sole frame, at the nominal posture (iCub: ankle pitch about sole +y, ankle roll about sole +-x).
- tau: moment of the floor's reaction about the desired CoP, in the sole frame (x forward, y left) [N m];
  fz the measured normal force [N], p the CoP on the floor, world x-y [m]; R(yaw) the sole's yaw.
- K: admittance ``gain`` [rad/(N m s)]; T: the ``leak`` time constant [s] that brings theta back to 0.
- Signs: a CoP ahead of the desired one (e_x > 0) gives d theta_pitch < 0, toes up (the ankle lets go of its
  toe-down torque and the CoP moves back); a CoP left of it (e_y > 0) gives d theta_roll > 0, the left edge up.
- Desired CoP: the MPC's ZMP of the sample measured, p_ref = c - (c_z / g) c'' (table-cart, eq. 7), optionally
  shifted by the DCM error, p_des = p_ref + k_dcm (xi_measured - xi_ref), xi = c + c'/omega, omega = sqrt(g / c_z)
  (Kajita 2010's ZMP feedback in DCM form); then clamped into the foot's sole rectangle shrunk by ``cop_margin``.
  In double support each foot takes the point of its own (shrunk) sole nearest that ZMP (Kajita 2010's
  distribution); with ``double_support`` off the ankles are not regulated there (theta leaks back with T).
- A foot the plan lifts, or the state does not put on the ground (``contacts[foot].loaded``, a finite CoP),
  is not regulated: theta leaks back with ``swing_leak`` so that the foot lands flat.

It reads only the RobotState the controller is given (feet poses, contacts, CoM) and the sample's references.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wpgen.architecture import BodyReferences
from wpgen.control.state import RobotState
from wpgen.params import GRAVITY
from wpgen.robot import Robot
from wpgen.robot_feet import SoleRectangle

FEET = ("left", "right")


@dataclass(frozen=True)
class FootDampingGains:
    """Gains of the ankle admittance (``controller.foot_damping_*``).

    Attributes:
        gain: Admittance K [rad/(N m s)] from the torque error to the sole's roll / pitch rate.
        leak: Time constant T [s] with which theta returns to 0 while the foot is regulated.
        swing_leak: Time constant [s] with which theta returns to 0 while the foot is not regulated (swing).
        max_angle: Bound of |theta| per axis [rad].
        cop_margin: The desired CoP is kept this far inside the sole [m].
        double_support: Regulate the ankles in double support too.
        dcm_gain: k_dcm [-], shift of the desired ZMP by the DCM error (0: the MPC's ZMP).
    """

    gain: float = 0.003
    leak: float = 0.5
    swing_leak: float = 0.05
    max_angle: float = 0.02
    cop_margin: float = 0.01
    double_support: bool = False
    dcm_gain: float = 1.5


def ankle_map(robot: Robot, sole_frame: str) -> tuple[np.ndarray, np.ndarray]:
    """(joint indices (2,) in ``robot.joints``, M (2, 2)): dq[indices] = M (roll, pitch) of the sole [rad].

    The two joints nearest the sole in its kinematic chain; M inverts the (x, y) rows of the sole's angular
    Jacobian over them, in the sole frame, at the nominal posture.
    """
    import pinocchio as pin

    model = robot.model
    data = model.createData()
    q = robot.q_from_joints(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), robot.nominal_posture)
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    frame_id = model.getFrameId(sole_frame)
    J = pin.getFrameJacobian(model, data, frame_id, pin.LOCAL)
    last = model.frames[frame_id].parentJoint
    joints = (model.parents[last], last)
    indices = np.array([robot.joints.index(model.names[j]) for j in joints])
    columns = np.array([model.joints[j].idx_v for j in joints])
    return indices, np.linalg.inv(J[3:5, columns])


def desired_zmp(refs: BodyReferences, gains: FootDampingGains, state: RobotState | None = None) -> np.ndarray:
    """(2,) the desired ZMP [m], world x-y: the sample's table-cart ZMP, shifted by k_dcm times the DCM error."""
    height = float(refs.com[2])
    zmp = np.asarray(refs.com[:2], float) - height / GRAVITY * np.asarray(refs.com_acc[:2], float)
    if gains.dcm_gain != 0.0 and state is not None:
        omega = math.sqrt(GRAVITY / height)
        xi_ref = np.asarray(refs.com[:2], float) + np.asarray(refs.com_vel[:2], float) / omega
        xi = np.asarray(state.com[:2], float) + np.asarray(state.com_vel[:2], float) / omega
        zmp = zmp + gains.dcm_gain * (xi - xi_ref)
    return zmp


def _desired_zmp_list(refs: BodyReferences, gains: FootDampingGains, state: RobotState) -> list[float]:
    """:func:`desired_zmp` on Python floats (the same float operations in the same order)."""
    cx, cy, height = np.asarray(refs.com, float).tolist()[:3]
    ax, ay = np.asarray(refs.com_acc, float).tolist()[:2]
    k = height / GRAVITY
    zx, zy = cx - k * ax, cy - k * ay
    if gains.dcm_gain != 0.0:
        omega = math.sqrt(GRAVITY / height)
        vx, vy = np.asarray(refs.com_vel, float).tolist()[:2]
        sx, sy = np.asarray(state.com, float).tolist()[:2]
        svx, svy = np.asarray(state.com_vel, float).tolist()[:2]
        xi_ref_x, xi_ref_y = cx + vx / omega, cy + vy / omega
        xi_x, xi_y = sx + svx / omega, sy + svy / omega
        zx, zy = zx + gains.dcm_gain * (xi_x - xi_ref_x), zy + gains.dcm_gain * (xi_y - xi_ref_y)
    return [zx, zy]


def clamp_to_sole(point_sole: np.ndarray, sole: SoleRectangle) -> np.ndarray:
    """(2,) the point of the rectangle nearest a point, both in the sole frame [m]."""
    return np.array([min(max(point_sole[0], sole.x_min), sole.x_max), min(max(point_sole[1], sole.y_min), sole.y_max)])


class FootDamping:
    """The ankle admittance of both feet; :meth:`update` every tick on the measured state, :meth:`apply` to the IK's q.

    Args:
        robot: The robot (sole rectangles, the ankle joints).
        gains: The gains.
        dt: Control period [s].
    """

    def __init__(self, robot: Robot, gains: FootDampingGains, dt: float) -> None:
        self.gains = gains
        self.dt = dt
        self.theta = {foot: np.zeros(2) for foot in FEET}
        """(roll, pitch) of each sole relative to the IK's solution [rad]."""
        self.soles = {foot: robot.soles[foot].shrunk(gains.cop_margin) for foot in FEET}
        frames = {"left": robot.frames.left_sole, "right": robot.frames.right_sole}
        self.maps = {foot: ankle_map(robot, frames[foot]) for foot in FEET}
        self._leak = math.exp(-dt / gains.leak) if gains.leak > 0.0 else 0.0
        self._swing_leak = math.exp(-dt / gains.swing_leak) if gains.swing_leak > 0.0 else 0.0
        self.regulated_ticks = {foot: 0 for foot in FEET}

    def desired_cop(self, foot: str, pose: np.ndarray, zmp: np.ndarray) -> np.ndarray:
        """(2,) the foot's desired CoP in its sole frame [m]: the ZMP's nearest point of the shrunk sole."""
        c, s = math.cos(pose[3]), math.sin(pose[3])
        dx, dy = zmp[0] - pose[0], zmp[1] - pose[1]
        return clamp_to_sole(np.array([c * dx + s * dy, -s * dx + c * dy]), self.soles[foot])

    def update(self, refs: BodyReferences, state: RobotState) -> None:
        """Integrate theta over one period from the state measured at refs.t (the sample's plan and ZMP).

        On Python floats (``tolist``): the same float operations in the same order as :func:`desired_zmp`,
        :meth:`desired_cop` and numpy's on the (2,) arrays (``np.clip`` as ``min(max(x, -m), m)``), so the
        same bits, at a fraction of numpy's per-call cost on such small arrays.
        """
        planned = {"left": refs.lfoot_contact, "right": refs.rfoot_contact}
        double = planned["left"] and planned["right"]
        gains = self.gains
        zmp: list[float] | None = None
        for foot in FEET:
            contact = state.contacts[foot]
            cop = np.asarray(contact.cop, float).tolist()
            loaded = contact.loaded
            fz = float(contact.fz)
            regulate = (planned[foot] and loaded and fz > 0.0 and math.isfinite(cop[0]) and math.isfinite(cop[1])
                        and (gains.double_support or not double))
            if not regulate:
                leak = self._leak if planned[foot] and loaded else self._swing_leak
                self.theta[foot] = self.theta[foot] * leak
                continue
            if zmp is None:
                zmp = _desired_zmp_list(refs, gains, state)
            pose = np.asarray(state.lfoot if foot == "left" else state.rfoot, float).tolist()
            c, s = math.cos(pose[3]), math.sin(pose[3])
            dx, dy = cop[0] - pose[0], cop[1] - pose[1]
            zx, zy = zmp[0] - pose[0], zmp[1] - pose[1]
            sole = self.soles[foot]  # desired_cop: the ZMP's nearest point of the shrunk sole, in the sole frame
            desired_x = min(max(c * zx + s * zy, sole.x_min), sole.x_max)
            desired_y = min(max(-s * zx + c * zy, sole.y_min), sole.y_max)
            error_x, error_y = (c * dx + s * dy) - desired_x, (-s * dx + c * dy) - desired_y
            step = gains.gain * self.dt
            limit = gains.max_angle
            roll, pitch = self.theta[foot].tolist()
            roll = roll * self._leak + step * (fz * error_y)  # torque error (roll, pitch) = fz (e_y, -e_x) [N m]
            pitch = pitch * self._leak + step * (fz * -error_x)
            self.theta[foot] = np.array([min(max(roll, -limit), limit), min(max(pitch, -limit), limit)])
            self.regulated_ticks[foot] += 1

    def apply(self, q: np.ndarray) -> np.ndarray:
        """(23,) the IK's joint set-points with each foot's theta added through its ankle joints [rad]."""
        out = np.array(q, float)
        for foot in FEET:
            indices, M = self.maps[foot]
            out[indices] += M.dot(self.theta[foot])
        return out

    def stats(self) -> dict[str, object]:
        """Ticks regulated per foot (for the simulation's JSON)."""
        return {"regulated_ticks": dict(self.regulated_ticks)}


__all__ = ["FootDamping", "FootDampingGains", "ankle_map", "clamp_to_sole", "desired_zmp"]
