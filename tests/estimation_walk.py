"""A logged walk for the estimator's tests: the plan played back open loop in MuJoCo, every tick's raw data.

``wpgen.loop.closed_loop.simulate`` does not expose the raw readings of each tick, so this helper steps a
:class:`~wpgen.sim.plant.MujocoPlant` with the planned joint trajectory (position mode, ``--feedback none``
style: the set-points of sample k to k+1 over each 10 ms period) and records, every tick, the exact
:class:`~wpgen.sim.measure.Measurement` and one :class:`~wpgen.observation.Observation` per sensor preset,
all from the same physics. Short flat walks walk this way (tested: no fall).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from wpgen.estimation import EstimatorParams, FloatingBaseEstimator
from wpgen.observation import Observation
from wpgen.pipeline import plan_scenario
from wpgen.scenario.validation import parse_scenario
from wpgen.sim.measure import Measurement
from wpgen.sim.plant import MujocoPlant
from wpgen.sim.sensor_params import sensor_params
from wpgen.sim.sensors import SensorModel

STRAIGHT = """
name: estimation_straight
description: Five 10 cm steps (0.5 m), 10.6 s, played back open loop for the estimator's tests.
robot: icub
duration: 10.6
reference: {kind: steps, count: 5, length: 0.10, duration: 1.3, double_support: 0.4, turn: 0.0}
"""

TURN = """
name: estimation_turn
description: Five 8 cm steps turning left 0.15 rad each, 10.6 s, played back open loop.
robot: icub
duration: 10.6
reference: {kind: steps, count: 5, length: 0.08, duration: 1.3, double_support: 0.4, turn: 0.15}
"""


@dataclass(frozen=True)
class Recording:
    """Per tick: the truth and the observation of each preset; the planned initial feet."""

    truth: list[Measurement]
    observations: dict[str, list[Observation]]
    lfoot0: np.ndarray
    rfoot0: np.ndarray
    fell: str | None


@functools.lru_cache(maxsize=4)
def record_walk(scenario_text: str = STRAIGHT, presets: tuple[str, ...] = ("ideal", "icub", "icub:1"), seed: int = 0
                ) -> Recording:
    """Play the scenario's plan back; observations per preset, ``"name:seed"`` for another seed than `seed`."""
    result = plan_scenario(parse_scenario(scenario_text))
    joints, robot = result.joints, result.robot
    plant = MujocoPlant(robot, "position", result.params["controller"])
    plant.start(joints.base_position[0], joints.base_quat_wxyz[0], joints.q[0], result.params["controller"].settle_time)
    models = {}
    for name in presets:
        preset, _, own_seed = name.partition(":")
        models[name] = SensorModel(robot, plant.model, plant.data, plant.index, sensor_params(preset),
                                   int(own_seed) if own_seed else seed, sensors=plant.sensors)
    truth: list[Measurement] = []
    observations: dict[str, list[Observation]] = {name: [] for name in presets}
    fell = None
    for k in range(len(joints.t)):
        if k > 0:
            plant.step_position(joints.q[k - 1], joints.q[k])
        measured = plant.truth()
        truth.append(measured)
        for name, model in models.items():
            observations[name].append(model.observe(measured))
        fell = plant.fall()
        if fell:
            break
    schedule = result.plan.schedule
    return Recording(truth, observations, np.array(schedule.lfoot[0]), np.array(schedule.rfoot[0]), fell)


def _yaw(quat_wxyz: np.ndarray) -> float:
    w, x, y, z = quat_wxyz
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def run_estimator(recording: Recording, preset: str, params: EstimatorParams | None = None) -> dict[str, Any]:
    """Feed the estimator the preset's observations; its errors against the truth.

    Returns:
        "distance" walked by the soles' midpoint [m]; "position_drift" final base position error [m] and
        per metre walked [m/m]; "yaw_drift" final base yaw error [rad] and per metre [rad/m]; "com_rms" [m],
        "com_vel_rms" [m/s], "base_vel_rms" [m/s], "omega_rms" [rad/s]; "states" the estimates;
        "tick_times" [s] per update.
    """
    import time

    from wpgen.robot import load_robot

    robot = load_robot("icub")
    estimator = FloatingBaseEstimator(robot, params)
    observations, truth = recording.observations[preset], recording.truth
    states = [estimator.reset(observations[0], recording.lfoot0, recording.rfoot0)]
    times = []
    for obs in observations[1:]:
        started = time.perf_counter()
        states.append(estimator.update(obs))
        times.append(time.perf_counter() - started)
    mid = np.array([(m.lfoot[:2] + m.rfoot[:2]) / 2 for m in truth])
    distance = float(np.sum(np.linalg.norm(np.diff(mid, axis=0), axis=1)))
    com_err = np.array([s.com - m.com for s, m in zip(states, truth)])
    com_vel_err = np.array([s.com_vel - m.com_vel for s, m in zip(states, truth)])
    vel_err = np.array([s.base_velocity - m.base_velocity for s, m in zip(states, truth)])
    pos_err = np.array([s.base_position - m.base_position for s, m in zip(states, truth)])
    yaw_err = np.array([math.remainder(_yaw(s.base_quat_wxyz) - _yaw(m.base_quat_wxyz), math.tau)
                        for s, m in zip(states, truth)])
    rms = lambda e: float(np.sqrt(np.mean(np.sum(e ** 2, axis=1))))
    return {
        "distance": distance,
        "position_drift": float(np.linalg.norm(pos_err[-1])),
        "position_drift_per_m": float(np.linalg.norm(pos_err[-1])) / distance,
        "position_error_max": float(np.max(np.linalg.norm(pos_err, axis=1))),
        "yaw_drift": float(abs(yaw_err[-1])),
        "yaw_drift_per_m": float(abs(yaw_err[-1])) / distance,
        "yaw_error_max": float(np.max(np.abs(yaw_err))),
        "com_rms": rms(com_err),
        "com_max": float(np.max(np.linalg.norm(com_err, axis=1))),
        "com_vel_rms": rms(com_vel_err),
        "base_vel_rms": rms(vel_err[:, :3]),
        "omega_rms": rms(vel_err[:, 3:]),
        "states": states,
        "tick_times": np.array(times),
    }


def main() -> None:
    """Print the estimator's errors on both logged walks, ``ideal`` and ``icub`` seeds 0-4 (the issue's table):
    ``PYTHONPATH=. python tests/estimation_walk.py``."""
    presets = ("ideal",) + tuple(f"icub:{seed}" for seed in range(5))
    for name, text in (("straight 0.5 m", STRAIGHT), ("turn 5 x 0.15 rad", TURN)):
        recording = record_walk(text, presets)
        print(f"{name}: fell={recording.fell}")
        for preset in presets:
            r = run_estimator(recording, preset)
            print(f"  {preset:7s} distance {r['distance']:.3f} m | drift {r['position_drift_per_m'] * 1e3:4.1f} mm/m, "
                  f"yaw {math.degrees(r['yaw_drift_per_m']):5.3f} deg/m | CoM RMS {r['com_rms'] * 1e3:4.2f} mm "
                  f"(max {r['com_max'] * 1e3:3.1f}) | CoM vel RMS {r['com_vel_rms'] * 1e3:4.1f} mm/s | base vel RMS "
                  f"{r['base_vel_rms'] * 1e3:4.1f} mm/s, {r['omega_rms']:.4f} rad/s | tick p50 "
                  f"{np.median(r['tick_times']) * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
