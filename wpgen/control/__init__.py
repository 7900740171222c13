"""Whole-body controllers (paper III-B, III-C): joint-position control through the IK, and the torque QP.

Both take the :class:`~wpgen.architecture.BodyReferences` of the next sample and the measured
state (:class:`~wpgen.control.state.RobotState`), and say what the actuators should do
(:mod:`wpgen.control.base`). Nothing here imports MuJoCo or :mod:`wpgen.sim`: the controllers'
model is the robot's description (:mod:`wpgen.control.model`), so they could run on a robot.
"""

from wpgen.control.base import Controller, PositionCommand
from wpgen.control.feedback import FEEDBACK_KINDS, ComFeedback
from wpgen.control.position import PositionController
from wpgen.control.torque_qp import TorqueQp
from wpgen.control.torque_types import FootReference, TorqueCommand, TorqueReference

__all__ = [
    "FEEDBACK_KINDS",
    "ComFeedback",
    "Controller",
    "FootReference",
    "PositionCommand",
    "PositionController",
    "TorqueCommand",
    "TorqueQp",
    "TorqueReference",
]
