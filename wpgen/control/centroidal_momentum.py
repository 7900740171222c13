"""The angular momentum about the CoM that a push gave the body: measured minus the reference motion's (issue 19).

``L = A_g,ang(q) nu`` [kg m^2/s], world axes (Orin, Goswami & Lee 2013), from Pinocchio's
``computeCentroidalMomentum`` on ``robot.model``:

- measured: on the state the controllers see (:func:`~wpgen.control.state.pinocchio_state`, its joints and base
  velocity: the ground truth, or the estimate under ``icub`` sensing); the same L as the torque QP's momentum
  task (:class:`~wpgen.control.dynamics.CentroidalTerms`), without the armature (which adds to M only);
- reference: of the whole-body IK's configurations, one per sample (position mode's set-points, torque mode's
  posture reference), with ``nu_ref = q_k (-) q_k-1 / dt`` (Pinocchio's ``difference``, the base's velocity in
  its own frame as ``nu``). An unpushed walk swings its legs: on ``straight.yaml`` in torque control L_y
  reaches -1.8 kg m^2/s at a lift-off, 24 mm of the momentum DCM (:mod:`wpgen.planner.momentum_dcm`), more than
  the step adjustment's threshold; the reference motion carries the same swing, a push does not.

The recovery counts the difference, ``L - L_ref``. With ``controller.delay_compensation`` and a delay of d ticks
the IK runs d samples ahead of the state (a reference d ticks early).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from wpgen.control.state import RobotState, pinocchio_state
from wpgen.robot import Robot


class CentroidalMomentum:
    """L of a :class:`~wpgen.control.state.RobotState` and of the IK's reference motion (module docstring).

    Args:
        robot: The robot (its Pinocchio model).
        dt: Period between two reference configurations [s].
    """

    def __init__(self, robot: Robot, dt: float) -> None:
        self.robot = robot
        self.model = robot.model
        self.data = self.model.createData()
        self.dt = dt
        self._previous: np.ndarray | None = None  # the last reference configuration (nq,)

    def angular(self, state: RobotState) -> np.ndarray:
        """(3,) measured angular momentum about the CoM, world axes [kg m^2/s]."""
        q, v = pinocchio_state(state)
        return np.array(pin.computeCentroidalMomentum(self.model, self.data, q, v).angular)

    def reference(self, base_position: np.ndarray, base_quat_wxyz: np.ndarray, joints: np.ndarray) -> np.ndarray:
        """(3,) angular momentum [kg m^2/s] of the reference motion at this configuration, from the one before
        (the IK's :meth:`~wpgen.ik.whole_body.WholeBodyIk.configuration`, once per sample; 0 at the first)."""
        w, x, y, z = (float(c) for c in base_quat_wxyz)
        q = self.robot.q_from_joints(np.asarray(base_position, float), np.array([x, y, z, w]), np.asarray(joints, float))
        previous, self._previous = self._previous, q
        if previous is None:
            return np.zeros(3)
        v = pin.difference(self.model, previous, q) / self.dt
        return np.array(pin.computeCentroidalMomentum(self.model, self.data, q, v).angular)


__all__ = ["CentroidalMomentum"]
