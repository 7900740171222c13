"""Floating-base estimation from sensor readings only (issue 17): contacts from the feet's F/T, base pose and
twist from legged odometry fused with the IMU, CoM and feet from those and the encoders.

Imports neither ``mujoco`` nor ``wpgen.sim`` (tested): it takes the robot description (Pinocchio model, URDF
sensor frames) and :class:`~wpgen.observation.Observation`, so it could run on the robot.

Wired into the loop by :mod:`wpgen.loop.closed_loop` (one command period; ``wpgen/sim/sensors.py`` is the
plant side, ``wpgen/loop/delay.py`` the latency)::

    plant.start(...)                             # settling on the truth
    state = estimator.reset(plant.observe(), refs.lfoot, refs.rfoot)   # the planned initial feet
    for k in ticks:
        log(plant.truth(), est_* = state)        # the log's and the metrics' channel, never a controller's
        command = controller.command(refs_next, refs, state)   # state: the estimate, or the truth (ground_truth)
        obs = plant.step(delay.push(command))    # the command of observation k acts from tick k + d
        state = estimator.update(obs)

:class:`EstimatedState` has ``Measurement``'s fields (``contacts[foot].loaded`` is the Schmitt trigger);
instead of MuJoCo's ``qpos``/``qvel`` it carries ``q_pinocchio``/``v_pinocchio`` of the estimate.
"""

from wpgen.estimation.base import FloatingBaseEstimator
from wpgen.estimation.contacts import ContactDetector, ContactState, SchmittTrigger
from wpgen.estimation.params import EstimatorParams
from wpgen.estimation.state import EstimatedContact, EstimatedState

__all__ = ["ContactDetector", "ContactState", "EstimatedContact", "EstimatedState", "EstimatorParams",
           "FloatingBaseEstimator", "SchmittTrigger"]
