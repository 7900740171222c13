"""Model terms of eq. 12 and 20-22 on the measured state: M, h, task Jacobians and J'nu.

The Pinocchio model is a copy of ``robot.model`` with

- the joints' armature on the mass-matrix diagonal (``model.armature``, which Pinocchio's
  CRBA adds) and their viscous damping in the bias, ``h = C nu + G + D nu`` (the drive
  opposes ``-D nu``), both from the robot description (:mod:`wpgen.control.model`), the
  values the MJCF is built with, so that the QP and the simulated robot agree on M and h;
- one contact frame per foot at the bottom of the foot box, ``CONTACT_FRAMES``, with the
  sole frame's orientation: the URDF sole frames sit 10.5 mm above the surface that
  touches the floor (research/mujoco_walking.md), and a CoP constraint written about the
  sole frame would be 10.5 mm off in moment arm.

Velocities and accelerations are "world" quantities at a frame's origin, linear then
angular (Pinocchio's ``LOCAL_WORLD_ALIGNED``); drifts are the classical accelerations
``J'nu`` of the frame origin (or of the CoM) at zero ``nu_dot``.

On request (``compute(..., centroidal=True)``), the angular part of the centroidal momentum about
the CoM (Orin, Goswami & Lee 2013, "Centroidal dynamics of a humanoid robot"), in world axes:
``L = A_g,ang(q) nu`` [kg m^2/s] and its rate ``L_dot = A_g,ang nu_dot + A'_g,ang nu`` [N m], from
Pinocchio's ``computeCentroidalMapTimeVariation`` (A_g and its time derivative, rows linear then
angular, with the free-flyer's velocity convention of ``nu``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wpgen.control.model import ControlModel
from wpgen.robot import Robot

FEET = ("left", "right")
CONTACT_FRAMES = {"left": "l_contact", "right": "r_contact"}
"""Names of the added contact frames (bottom of the foot boxes, sole orientation)."""

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
LOCAL = pin.ReferenceFrame.LOCAL


@dataclass(frozen=True)
class FrameTerms:
    """Kinematics of one frame on the measured state (world axes at the frame origin).

    Attributes:
        position: (3,) origin [m]; rotation: (3, 3) R_world_frame.
        velocity: (6,) linear [m/s] then angular [rad/s].
        jacobian: (6, nv) world-aligned Jacobian; jacobian_local: (6, nv) in the frame's own axes.
        drift: (6,) J'nu, classical acceleration at zero nu_dot [m/s^2, rad/s^2].
    """

    position: np.ndarray
    rotation: np.ndarray
    velocity: np.ndarray
    jacobian: np.ndarray
    jacobian_local: np.ndarray
    drift: np.ndarray


@dataclass(frozen=True)
class CentroidalTerms:
    """Angular part of the centroidal momentum about the CoM, world axes: L_dot = A nu_dot + drift.

    Attributes:
        momentum: (3,) L = A nu [kg m^2/s].
        jacobian: (3, nv) A = A_g,ang, the angular rows of the centroidal momentum matrix [kg m^2].
        drift: (3,) A'_g,ang nu, the rate of L at zero nu_dot [N m].
    """

    momentum: np.ndarray
    jacobian: np.ndarray
    drift: np.ndarray


@dataclass(frozen=True)
class DynamicsTerms:
    """Eq. 12 and the task kinematics of eq. 20-22 at one state.

    Attributes:
        mass_matrix: (nv, nv) M(q), armature included.
        bias: (nv,) h = C(q, nu) nu + G(q) + D nu [N, N m].
        com, com_vel: (3,) CoM [m] and its velocity [m/s]; com_jacobian: (3, nv); com_drift: (3,) J'_G nu.
        feet: {"left", "right"}: the contact frames.
        chest: the torso frame.
        centroidal: the angular momentum terms, None unless asked for (``compute(..., centroidal=True)``).
    """

    mass_matrix: np.ndarray
    bias: np.ndarray
    com: np.ndarray
    com_vel: np.ndarray
    com_jacobian: np.ndarray
    com_drift: np.ndarray
    feet: dict[str, FrameTerms]
    chest: FrameTerms
    centroidal: CentroidalTerms | None = None


def with_contact_frames(robot: Robot, depth: float) -> pin.Model:
    """A copy of ``robot.model`` with ``CONTACT_FRAMES`` at ``depth`` [m] along each sole frame's z axis."""
    model = pin.Model(robot.model)
    for foot, sole in (("left", robot.frames.left_sole), ("right", robot.frames.right_sole)):
        parent = model.frames[model.getFrameId(sole)]
        placement = parent.placement * pin.SE3(np.eye(3), np.array([0.0, 0.0, depth]))
        model.addFrame(pin.Frame(CONTACT_FRAMES[foot], parent.parentJoint, placement, pin.FrameType.OP_FRAME))
    return model


class WholeBodyDynamics:
    """Computes :class:`DynamicsTerms` of the robot on a Pinocchio state, armature and damping included.

    Args:
        robot: The robot.
        control: Its armature, damping and foot contact geometry (:func:`wpgen.control.model.control_model`).
    """

    def __init__(self, robot: Robot, control: ControlModel) -> None:
        self.depth = control.contact_depth
        """Height of the contact frames in the sole frames [m] (negative: below)."""
        self.model = with_contact_frames(robot, self.depth)
        self.model.armature[:] = control.armature
        self.data = self.model.createData()
        self.damping = control.damping
        """(nv,) viscous damping [N m s/rad] in h."""
        self.frame_ids = {foot: self.model.getFrameId(CONTACT_FRAMES[foot]) for foot in FEET}
        self.chest_id = self.model.getFrameId(robot.frames.chest)
        self._zero = np.zeros(self.model.nv)
        self._lower = np.tril_indices(self.model.nv, -1)
        """Below the diagonal: CRBA fills the upper triangle of M only."""

    def compute(self, q: np.ndarray, v: np.ndarray, centroidal: bool = False) -> DynamicsTerms:
        """The model terms at configuration ``q`` (nq,) and velocity ``v`` (nv,) (Pinocchio conventions);
        `centroidal`: also the angular momentum terms (:class:`CentroidalTerms`)."""
        model, data = self.model, self.data
        # Kinematics with nu_dot = 0 first: data.a is then J'nu (RNEA below overwrites it).
        pin.centerOfMass(model, data, q, v, self._zero)
        com, com_vel, com_drift = data.com[0].copy(), data.vcom[0].copy(), data.acom[0].copy()
        pin.updateFramePlacements(model, data)
        motion = {fid: self._motion(fid) for fid in (*self.frame_ids.values(), self.chest_id)}
        pin.computeJointJacobians(model, data, q)
        frames = {fid: self._frame(fid, *motion[fid]) for fid in motion}
        J_com = pin.jacobianCenterOfMass(model, data, q, False).copy()
        M = pin.crba(model, data, q)  # a copy of data.M, upper triangle filled
        M[self._lower] = M.T[self._lower]
        h = pin.nonLinearEffects(model, data, q, v) + self.damping * v
        momentum = self._centroidal(q, v) if centroidal else None
        return DynamicsTerms(
            mass_matrix=M,
            bias=h,
            com=com,
            com_vel=com_vel,
            com_jacobian=J_com,
            com_drift=com_drift,
            feet={foot: frames[fid] for foot, fid in self.frame_ids.items()},
            chest=frames[self.chest_id],
            centroidal=momentum,
        )

    def _centroidal(self, q: np.ndarray, v: np.ndarray) -> CentroidalTerms:
        """L, A_g,ang and A'_g,ang nu at (q, v): Pinocchio's A_g (data.Ag) and its time derivative (returned)."""
        dAg = pin.computeCentroidalMapTimeVariation(self.model, self.data, q, v)
        A = self.data.Ag[3:].copy()
        return CentroidalTerms(momentum=A.dot(v), jacobian=A, drift=dAg[3:].dot(v))

    def _motion(self, frame_id: int) -> tuple[np.ndarray, np.ndarray]:
        """(velocity, drift) of a frame from the current kinematics (world axes, linear then angular)."""
        model, data = self.model, self.data
        velocity = pin.getFrameVelocity(model, data, frame_id, LWA).vector.copy()
        drift = pin.getFrameClassicalAcceleration(model, data, frame_id, LWA).vector.copy()
        return velocity, drift

    def _frame(self, frame_id: int, velocity: np.ndarray, drift: np.ndarray) -> FrameTerms:
        placement = self.data.oMf[frame_id]
        return FrameTerms(  # getFrameJacobian returns a new array (Pinocchio's by-value return)
            position=placement.translation.copy(),
            rotation=placement.rotation.copy(),
            velocity=velocity,
            jacobian=pin.getFrameJacobian(self.model, self.data, frame_id, LWA),
            jacobian_local=pin.getFrameJacobian(self.model, self.data, frame_id, LOCAL),
            drift=drift,
        )


__all__ = ["CONTACT_FRAMES", "FEET", "CentroidalTerms", "DynamicsTerms", "FrameTerms", "WholeBodyDynamics", "with_contact_frames"]
