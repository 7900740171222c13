"""Floating-base estimation from sensor readings only (issue 17): contacts from the feet's F/T, base pose and
twist from legged odometry fused with the IMU, CoM and feet from those and the encoders.

Imports neither ``mujoco`` nor ``wpgen.sim`` (tested): it takes the robot description (Pinocchio model, URDF
sensor frames) and :class:`~wpgen.observation.Observation`, so it could run on the robot.

Wiring into the loop (one 10 ms tick; ``wpgen/sim/sensors.py`` is the plant side, ``wpgen/loop/delay.py``
the latency)::

    sensors = SensorModel(robot, plant.model, plant.data, plant.index, sensor_params(preset, overrides),
                          seed, sensors=plant.sensors)
    estimator = FloatingBaseEstimator(robot, EstimatorParams(...))       # dt = the tick
    delay = DelayLine(delay_ticks(delay_s), initial=first_command)
    plant.start(...)
    truth = plant.measure()
    state = estimator.reset(sensors.observe(truth), refs.lfoot, refs.rfoot)   # the planned initial feet
    for k in ticks:
        truth = plant.measure()                  # the log's and the metrics' channel, never a controller's
        obs = sensors.observe(truth)             # the controllers' only input (reuses truth's contacts)
        state = estimator.update(obs)            # or truth, for state_estimation: ground_truth
        command = controller.command(refs_next, refs, state)
        plant.step_...(delay.push(command))      # the command of observation k acts from tick k + d
        log(truth, est_* = state)

:class:`EstimatedState` has ``Measurement``'s fields (``contacts[foot].loaded`` is the Schmitt trigger);
instead of MuJoCo's ``qpos``/``qvel`` it carries ``q_pinocchio``/``v_pinocchio`` of the estimate.
"""

from wpgen.estimation.base import FloatingBaseEstimator
from wpgen.estimation.contacts import ContactDetector, ContactState, SchmittTrigger
from wpgen.estimation.params import EstimatorParams
from wpgen.estimation.state import EstimatedContact, EstimatedState

__all__ = ["ContactDetector", "ContactState", "EstimatedContact", "EstimatedState", "EstimatorParams",
           "FloatingBaseEstimator", "SchmittTrigger"]
