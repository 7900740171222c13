"""Floating-base estimation from sensor readings only (issue 17): contacts from the feet's F/T, base pose and
twist from legged odometry fused with the IMU, CoM and feet from those and the encoders.

Imports neither ``mujoco`` nor ``wpgen.sim`` (tested): it takes the robot description (Pinocchio model, URDF
sensor frames) and :class:`~wpgen.observation.Observation`, so it could run on the robot.
"""

from wpgen.estimation.base import FloatingBaseEstimator
from wpgen.estimation.contacts import ContactDetector, ContactState, SchmittTrigger
from wpgen.estimation.params import EstimatorParams
from wpgen.estimation.state import EstimatedContact, EstimatedState

__all__ = ["ContactDetector", "ContactState", "EstimatedContact", "EstimatedState", "EstimatorParams",
           "FloatingBaseEstimator", "SchmittTrigger"]
