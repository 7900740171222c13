"""Noise, bias and rates of the simulated sensors (``plant.sensors``): the parameters and the presets.

Declared with :func:`wpgen.params.param` like every stage's parameters, so the integrator can hook them into
the scenario schema as they are (``plant.sensors: icub`` picks a preset, ``plant.sensor_params: {...}``
overrides fields). The field defaults are the ``icub`` preset; ``ideal`` zeroes every noise, bias and
offset and samples every sensor at every read. Sources: ``/work/shared/research/realism.md`` (cited as
"realism"); where it says "not found" the value is a choice, said so.

Noise densities follow the usual IMU data-sheet convention (Kalibr): a white noise of density ``N``
[unit/sqrt(Hz)] sampled every ``T`` [s] has a standard deviation ``N / sqrt(T)`` per sample; a bias random
walk of density ``B`` [unit sqrt(Hz)] moves by ``B sqrt(T)`` per sample.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from wpgen.errors import InputError
from wpgen.params import build_params, param

DEG = math.pi / 180.0


@dataclass(frozen=True)
class SensorParams:
    """The plant's sensor model (``wpgen/sim/sensors.py``); defaults: the ``icub`` preset."""

    encoder_noise: float = param(1.0e-4, "rad", "joint encoder white noise, std dev (realism: BLF's iCub "
                                 "estimator, encoders 1e-4)", bounds=(0.0, 0.1, True))
    joint_velocity_noise: float = param(0.01, "rad/s", "joint velocity white noise, std dev (not found; a plain "
                                        "difference of 1e-4 rad encoders at 10 ms gives 0.014)", bounds=(0.0, 10.0, True))
    joint_torque_noise: float = param(0.5, "N m", "joint torque estimate white noise, std dev (not found; the paper "
                                      "names joint-torque estimation the torque mode's bottleneck)", bounds=(0.0, 100.0, True))
    imu_period: float = param(0.01, "s", "IMU sample period, sample-and-hold between samples (realism: 100 Hz "
                              "YARP devices); 0: a fresh sample at every read", bounds=(0.0, 1.0, True))
    imu_orientation_offset: float = param(0.5 * DEG, "rad", "IMU filter roll/pitch error, constant per run: std "
                                          "dev per axis (realism: Xsens MTx/MTi class 0.5 deg static)",
                                          bounds=(0.0, 0.5, True))
    imu_orientation_noise: float = param(0.1 * DEG, "rad", "IMU filter roll/pitch white noise per sample, std dev "
                                         "(not found; the data sheets' 2 deg RMS dynamic is a slow error under "
                                         "motion, not modelled)", bounds=(0.0, 0.5, True))
    imu_yaw_offset: float = param(0.3, "rad", "yaw of the IMU filter's world w.r.t. wpgen's world (its own "
                                  "reference: start-up or magnetic north; a fixed choice, non-zero so that no "
                                  "consumer may take the IMU yaw as the world's)", bounds=(-math.pi, math.pi, True))
    imu_yaw_drift: float = param(1.0e-3, "rad/sqrt(s)", "IMU filter yaw random walk (not found; no magnetometer "
                                 "indoors)", bounds=(0.0, 1.0, True))
    gyro_noise_density: float = param(0.1 * DEG, "rad/s/sqrt(Hz)", "gyroscope white noise density (realism: MTx "
                                      "0.1 deg/s/sqrt(Hz); 0.0175 rad/s per 10 ms sample)", bounds=(0.0, 1.0, True))
    gyro_bias: float = param(0.005, "rad/s", "gyroscope turn-on bias, std dev per axis, constant per run (not "
                             "found; between MTi-630's 8 deg/h and MTx's 1 deg/s in-run stability)",
                             bounds=(0.0, 1.0, True))
    gyro_bias_walk: float = param(1.0e-4, "rad/s^2/sqrt(Hz)", "gyroscope bias random walk density (not found)",
                                  bounds=(0.0, 1.0, True))
    acc_noise_density: float = param(0.002, "m/s^2/sqrt(Hz)", "accelerometer white noise density (MTx class "
                                     "0.002; BLF's EKF assumes 0.1 m/s^2 per sample)", bounds=(0.0, 10.0, True))
    acc_bias: float = param(0.02, "m/s^2", "accelerometer turn-on bias, std dev per axis (MTx class bias "
                            "stability 0.02)", bounds=(0.0, 10.0, True))
    acc_bias_walk: float = param(1.0e-3, "m/s^3/sqrt(Hz)", "accelerometer bias random walk density (not found)",
                                 bounds=(0.0, 10.0, True))
    ft_period: float = param(0.01, "s", "feet F/T sample period, sample-and-hold (realism: 100 Hz, the URDF's "
                             "update_rate); 0: a fresh sample at every read", bounds=(0.0, 1.0, True))
    ft_force_noise: float = param(0.25, "N", "F/T force white noise, std dev per axis (realism: iCub FTS "
                                  "resolution 0.25 N)", bounds=(0.0, 100.0, True))
    ft_torque_noise: float = param(0.005, "N m", "F/T moment white noise, std dev per axis (realism: resolution "
                                   "0.005 N m)", bounds=(0.0, 10.0, True))
    ft_force_offset: float = param(2.0, "N", "F/T force offset, constant per run, std dev per axis (not found: "
                                   "the residual of the start-up calibration, a choice)", bounds=(0.0, 100.0, True))
    ft_torque_offset: float = param(0.05, "N m", "F/T moment offset, constant per run, std dev per axis (not "
                                    "found, a choice)", bounds=(0.0, 10.0, True))


IDEAL = {f.name: 0.0 for f in dataclasses.fields(SensorParams)}
"""Overrides of the ``ideal`` preset: exact readings, fresh at every read (today's behaviour)."""

SENSOR_PRESETS: dict[str, dict[str, Any]] = {"ideal": IDEAL, "icub": {}}
"""``plant.sensors`` presets: field overrides of :class:`SensorParams` (whose defaults are ``icub``)."""


def sensor_params(preset: str = "icub", overrides: dict[str, Any] | None = None) -> SensorParams:
    """The parameters of a preset, with field overrides (e.g. from a scenario).

    Raises:
        InputError: An unknown preset (listing the valid ones) or field.
    """
    if preset not in SENSOR_PRESETS:
        raise InputError(f"plant.sensors: '{preset}' is not one of {', '.join(SENSOR_PRESETS)}")
    return build_params(SensorParams, SENSOR_PRESETS[preset], overrides, where="plant.sensor_params")


__all__ = ["IDEAL", "SENSOR_PRESETS", "SensorParams", "sensor_params"]
