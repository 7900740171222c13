"""Torque control in the loop (paper III-C, experiment IV-C): the stack-of-tasks QP on the measured state.

Every tick the QP (:class:`~wpgen.control.torque_qp.TorqueQp`, eq. 20-28) turns the references of
the current sample (the MPC's CoM with its acceleration as feedforward, the planned soles with
their velocities and accelerations, the planner's load) and the measured state
(:class:`~wpgen.control.state.RobotState`) into joint torques for the motors, held over the control
period. The postural task follows the whole-body
IK of the same references (the paper's Fig. 6: the IK output feeds the QP's posture), solved
one sample ahead.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import numpy as np

from wpgen.architecture import BodyReferences
from wpgen.control.base import PositionCommand
from wpgen.control.state import RobotState, pinocchio_state
from wpgen.control.torque_qp import TorqueQp
from wpgen.control.torque_types import FootReference, TorqueCommand, TorqueReference
from wpgen.errors import InputError
from wpgen.ik.whole_body import UnreachableTargetError, WholeBodyIk, mean_yaw
from wpgen.params import DT, ControllerParams, IkParams
from wpgen.robot import Robot
from wpgen.timing import Timings


class TorqueController:
    """Torque QP + IK posture, commanding the joint motors.

    Args:
        robot: The robot: the QP's model (armature, damping, torque limits, foot contact geometry) is its description.
        params: Controller parameters (``torque_*`` gains and weights, ``contact_force_min``).
        ik_params: IK parameters (posture references).
        dt: Control period [s].
    """

    mode = "torque"
    foot_motion = True
    leads_delay = False

    def __init__(self, robot: Robot, params: ControllerParams, ik_params: IkParams, dt: float = DT) -> None:
        substeps = dt / params.torque_qp_period
        if abs(substeps - round(substeps)) > 1e-9:
            raise InputError(f"controller.torque_qp_period: {params.torque_qp_period} s does not divide the control "
                             f"period {dt} s")
        self.substeps = int(round(substeps))
        self.period = params.torque_qp_period
        self.robot = robot
        self.qp = TorqueQp(robot, params, dt)
        self.ik = WholeBodyIk(robot, ik_params, dt=dt)
        self.posture = robot.nominal_posture.copy()
        self.ik_failures = 0

    def start(self, refs: BodyReferences) -> PositionCommand:
        """Settle the IK at sample 0: the robot's initial configuration, and the first posture reference."""
        self.ik.reset(refs.lfoot, refs.rfoot)
        self.ik.solve(refs.lfoot, refs.rfoot, refs.com, refs.t, settle=True)
        base_position, base_quat_wxyz, q = self.ik.configuration()
        self.posture = q.copy()
        return PositionCommand(q, base_position, base_quat_wxyz, np.asarray(refs.com, float))

    def reference(self, refs: BodyReferences) -> TorqueReference:
        """The QP's references of one sample (feet motion from the plan's finite differences)."""
        feet = {}
        for side, pose, contact, motion in (("left", refs.lfoot, refs.lfoot_contact, refs.lfoot_motion),
                                           ("right", refs.rfoot, refs.rfoot_contact, refs.rfoot_motion)):
            velocity, acceleration = motion if motion is not None else (np.zeros(6), np.zeros(6))
            feet[side] = FootReference(pose=pose, velocity=velocity, acceleration=acceleration, contact=contact)
        return TorqueReference(com=refs.com, com_vel=refs.com_vel, com_acc=refs.com_acc, left=feet["left"],
                               right=feet["right"], left_load=refs.left_load, posture=self.posture,
                               torso_yaw=mean_yaw(float(refs.lfoot[3]), float(refs.rfoot[3])),
                               cop_margin=refs.sole_margin)

    def hold(self, refs: BodyReferences, state: RobotState) -> TorqueCommand:
        """The QP standing on the references of sample 0 (settling before t = 0; not timed)."""
        return self.torque(refs, state)

    def inner(self, refs_now: BodyReferences, state: RobotState, timings: Timings | None = None) -> TorqueCommand:
        """A QP solve between two ticks (``torque_qp_period`` below 10 ms), on the references of the tick."""
        return self.torque(refs_now, state, timings)

    def torque(self, refs_now: BodyReferences, measured: RobotState, timings: Timings | None = None) -> TorqueCommand:
        """Torques for the period starting at refs_now.t, from the state measured then.

        The QP's contacts are its own decision (planned AND the state's normal force ``contacts[foot].fz`` above
        ``contact_force_min``: MuJoCo's force, or the F/T's under estimation), not the estimator's Schmitt trigger:
        measured, a 100 N make threshold never lets a landing foot become a contact (the QP loads a foot only once
        it is one) and ``straight_torque`` falls at its first landing.

        Args:
            timings: Receives "qp_model" (the dynamics terms, eq. 12) and "qp" (state conversion, tasks eq.
                20-22, assembly eq. 23-28 and the QP backend) [s] of this solve; None: not timed (e.g. settling).
        """
        started = time.perf_counter()
        q, v = pinocchio_state(measured)
        fz = {foot: contact.fz for foot, contact in measured.contacts.items()}
        command = self.qp.solve(q, v, self.reference(refs_now), fz)
        if timings is not None:
            timings.add("qp_model", command.model_time)
            timings.add("qp", time.perf_counter() - started - command.model_time)
        return command

    def command(self, refs_next: BodyReferences, refs_now: BodyReferences, measured: RobotState,
                timings: Timings | None = None) -> TorqueCommand:
        """Torques for [t_k, t_k+1) (references and state of sample k), then the posture of sample k+1.

        Args:
            timings: Receives the QP's "qp_model" and "qp" (:meth:`torque`) and the posture IK's "ik_posture" [s].
        """
        command = self.torque(refs_now, measured, timings)
        started = time.perf_counter()
        try:
            self.ik.solve(refs_next.lfoot, refs_next.rfoot, refs_next.com, refs_next.t, diagnose=False)
            self.posture = self.ik.configuration()[2]
        except UnreachableTargetError:
            self.ik_failures += 1  # keep the last posture reference
        if timings is not None:
            timings.add("ik_posture", time.perf_counter() - started)
        return dataclasses.replace(command, q_ref=self.posture, com_target=np.asarray(refs_next.com, float))

    def metrics(self) -> dict[str, Any]:
        """``torque_clipped_ticks`` (QP solves whose own solution exceeded a torque limit beyond the solver's
        tolerance, before clipping; settling included) and ``torque_excess_max`` [N m] (the largest excess)."""
        limits: Any = self.qp.statistics()["limits"]
        return {"torque_clipped_ticks": int(limits["clipped_solves"]), "torque_excess_max": float(limits["excess_max"])}

    def stats(self) -> dict[str, Any]:
        """QP statuses, fallbacks, structures, torque limits, its own timings [ms] (the QP backend alone as "qp",
        settling included) and the IK posture failures."""
        return {"qp": self.qp.statistics(), "ik_posture_failures": self.ik_failures}


__all__ = ["TorqueController"]
