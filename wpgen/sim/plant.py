"""The iCub in MuJoCo as the loop's plant (upkie's backends' interface): start, ``step(command) -> Observation``.

Physics runs at ``controller.physics_timestep`` (1 ms) inside each command period (the controller's:
10 ms, or ``controller.torque_qp_period``). Position mode drives the position actuators
(``<joint>_position``, kp/kv from ``controller.position_kp``/``position_kv``) with set-points
interpolated linearly from the previously applied command to the new one at the physics rate; torque
mode drives the motors (``<joint>_motor``) with a torque held over the period. After each step the
plant returns what the robot's sensors read (:class:`~wpgen.sim.sensors.SensorModel`, the controllers'
only input); :meth:`MujocoPlant.truth` is MuJoCo's exact state, for the log and the metrics only.
Pushes are external forces on a body (``xfrc_applied``, at the body's centre of mass, world frame)
while they last. Falls are checked after every physics step (:class:`FallMonitor`), not only at the
10 ms samples.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Literal

import mujoco
import numpy as np

from wpgen.command import SetPoints, Torques
from wpgen.errors import InputError
from wpgen.observation import Observation
from wpgen.params import DT, ControllerParams
from wpgen.robot import Robot
from wpgen.sim.measure import Measurement, Sensors
from wpgen.sim.mujoco_index import mujoco_index
from wpgen.sim.plant_model import build_plant_model
from wpgen.sim.plant_params import PlantParams, plant_params
from wpgen.sim.sensor_params import SensorParams, sensor_params
from wpgen.sim.sensors import SensorModel
from wpgen.timing import Timings

FALL_HEIGHT_RATIO = 0.7
"""The robot has fallen when its base is below this share of its height at t = 0 (CONTRACT.md)."""


class FallMonitor:
    """The one fall rule (the simulation loop and ``wpgen.bench.torque`` both use it), checked after every
    physics step: a body other than the feet touches the floor, or the base origin drops below
    FALL_HEIGHT_RATIO of its height at the start. The first offending step is kept (a fall is final), so
    a contact that lasts less than a control period between two measurements is not missed.

    Args:
        sensors: The robot's sensors (floor contacts).
        base_height0: Base origin height at t = 0 [m] (world z).
    """

    def __init__(self, sensors: Sensors, base_height0: float = float("nan")) -> None:
        self.sensors = sensors
        self.base_height0 = base_height0
        self._base_z = sensors.index.base_qpos + 2
        self._reason: str | None = None
        self.t_fall: float | None = None

    def reset(self, base_height0: float) -> None:
        """Forget any fall (e.g. during settling) and take `base_height0` [m] as the start height."""
        self.base_height0 = base_height0
        self._reason, self.t_fall = None, None

    def step(self) -> None:
        """Check the state after one physics step."""
        if self._reason is not None:
            return
        d = self.sensors.data
        if self.sensors.floor_touched():
            self._reason = f"{', '.join(self.sensors.body_names(self.sensors.floor_touchers()))} touched the floor"
        elif d.qpos[self._base_z] < FALL_HEIGHT_RATIO * self.base_height0:
            self._reason = (f"base at {d.qpos[self._base_z]:.3f} m, below {FALL_HEIGHT_RATIO:.0%} of its "
                            f"{self.base_height0:.3f} m start")
        if self._reason is not None:
            self.t_fall = float(d.time)
            self._reason += f" (physics step at {self.t_fall:.3f} s)"

    def reason(self) -> str | None:
        """Why the robot has fallen since the last reset, or None."""
        return self._reason


@dataclass(frozen=True)
class Push:
    """An external force [N] (world frame) on body ``body_id`` during [t_start, t_end) [s]."""

    t_start: float
    t_end: float
    body_id: int
    force: np.ndarray


class MujocoPlant:
    """The scene ``models/<robot>/scene.xml`` with one actuator set enabled, and the robot's sensors.

    Args:
        robot: The robot.
        mode: "position" or "torque".
        params: Controller parameters (servo gains, physics timestep).
        period: How long each command acts [s] (a whole number of physics steps).
        sensors: The sensor model's noise, biases and rates (default: the ``ideal`` preset, exact readings).
        seed: Seed of the sensor noise and of the plant's draws (``plant.seed``).
        plant: The plant's description (``plant.preset`` with ``plant.params``; default: ``ideal``, the MJCF as built).
        preset: The preset ``plant`` came from, for the record (``sim_<mode>.json`` ``plant``).
        timings: Receives "physics" (the MuJoCo steps of :meth:`step`) and "sensors" (the simulated sensors' reading, :meth:`step`) [s].

    Raises:
        InputError: A period that is not a whole number of physics steps.
    """

    def __init__(self, robot: Robot, mode: Literal["position", "torque"], params: ControllerParams,
                 period: float = DT, sensors: SensorParams | None = None, seed: int = 0,
                 timings: Timings | None = None, plant: PlantParams | None = None, preset: str = "ideal") -> None:
        self.robot = robot
        self.timings = timings or Timings()
        self.mode = mode
        self.built = build_plant_model(robot, mode, plant or plant_params(preset), seed, preset=preset,
                                       controller=params)
        """The plant as built: its drives, the leg collision counter, everything applied (``plant`` in the JSON)."""
        self.model = self.built.model
        self.actuators = self.built.actuators
        self.self_collisions = self.built.self_collisions
        steps = period / params.physics_timestep
        if abs(steps - round(steps)) > 1e-9 or round(steps) < 1:
            what = "controller.torque_qp_period" if mode == "torque" else "the control period"
            raise InputError(f"{what}: {period} s is not a whole number of physics steps "
                             f"(controller.physics_timestep {params.physics_timestep} s)")
        self.steps = int(round(steps))
        """Physics steps per command."""
        self.period = period
        self.index = mujoco_index(robot, self.model)
        self.data = mujoco.MjData(self.model)
        self.sensors = Sensors(self.model, self.data, self.index)
        """The exact state (the truth channel)."""
        self._sensor_settings = (sensors or sensor_params("ideal"), seed)
        self._sensor_model: SensorModel | None = None
        self.pushes: list[Push] = []
        self.base_height0 = float("nan")
        self.falls = FallMonitor(self.sensors)
        self._fractions = np.arange(1, self.steps + 1) / self.steps
        self._applied = np.zeros(len(robot.joints))
        self._truth: Measurement | None = None

    def body_id(self, name: str) -> int:
        """MuJoCo body id of a URDF link name.

        Raises:
            InputError: Unknown body, listing a few valid names.
        """
        body = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, name)
        if body < 0:
            names = [self.model.body(i).name for i in range(1, self.model.nbody)]
            raise InputError(f"pushes: no body '{name}' in the robot; valid: {', '.join(names)}")
        return body

    def add_push(self, t: float, body: str, force: list[float], duration: float) -> None:
        """Schedule an external force [N] on `body` from t [s] for `duration` [s]."""
        self.pushes.append(Push(float(t), float(t) + float(duration), self.body_id(body), np.asarray(force, float)))

    def start(self, base_position: np.ndarray, base_quat_wxyz: np.ndarray, q: np.ndarray, settle_time: float,
              hold: Callable[[Measurement], Torques] | None = None) -> None:
        """Put the robot at rest in a configuration, hold it there `settle_time` [s], then start the clock at 0.

        Args:
            base_position: (3,) [m] and base_quat_wxyz: (4,): the base pose of the start (world).
            q: (23,) joint angles [rad] of the start; position mode holds them as set-points.
            hold: Torque mode: called with the exact state every command period while settling (the controller
                standing on its first references: settling runs on the ground truth); without it, a stiff joint PD.
        """
        m, d, ix = self.model, self.data, self.index
        q = np.asarray(q, float)
        mujoco.mj_resetData(m, d)
        d.qpos[ix.base_qpos : ix.base_qpos + 3] = base_position
        d.qpos[ix.base_qpos + 3 : ix.base_qpos + 7] = base_quat_wxyz
        d.qpos[ix.qpos] = q
        self._hold = q.copy()
        self._applied = q.copy()
        if self.mode == "position":
            d.ctrl[ix.position_actuators] = q
        mujoco.mj_forward(m, d)
        if self.mode == "torque" and hold is not None:
            for _ in range(int(round(settle_time / self.period))):
                d.ctrl[ix.motor_actuators] = hold(self.sensors.read()).tau
                for _ in range(self.steps):
                    mujoco.mj_step(m, d)
        else:
            for _ in range(int(round(settle_time / m.opt.timestep))):
                if self.mode == "torque":
                    d.ctrl[ix.motor_actuators] = self._gravity_hold()
                mujoco.mj_step(m, d)
        d.time = 0.0
        self.actuators.reset(d.ctrl[ix.position_actuators if self.mode == "position" else ix.motor_actuators])
        self.self_collisions.reset()
        self.base_height0 = float(d.qpos[ix.base_qpos + 2])
        self.falls.reset(self.base_height0)
        self._truth = None

    def _gravity_hold(self) -> np.ndarray:
        """A stiff joint PD around the start configuration (settling in torque mode only)."""
        ix, d = self.index, self.data
        return 2000.0 * (self._hold - d.qpos[ix.qpos]) - 50.0 * d.qvel[ix.qvel]

    def _apply_pushes(self) -> None:
        d = self.data
        t = d.time + 1e-9
        d.xfrc_applied[:] = 0.0
        for push in self.pushes:
            if push.t_start <= t < push.t_end:
                d.xfrc_applied[push.body_id, :3] += push.force

    def step(self, command: SetPoints | Torques) -> Observation:
        """Apply a command for one period (:meth:`actuate`) and read the sensors."""
        self.actuate(command)
        started = time.perf_counter()
        obs = self.observe()
        self.timings.add("sensors", time.perf_counter() - started)
        return obs

    def actuate(self, command: SetPoints | Torques) -> None:
        """Apply a command for one period (position: set-points ``q`` from the previous ones; torque: ``tau``
        held), without reading the sensors (a loop on the ground truth with ideal sensors needs no reading)."""
        started = time.perf_counter()
        if self.mode == "position":
            q = np.asarray(command.q, float)  # type: ignore[union-attr]
            self.step_position(self._applied, q)
            self._applied = q
        else:
            self.step_torque(command.tau)  # type: ignore[union-attr]
        self.timings.add("physics", time.perf_counter() - started)

    def step_position(self, q_from: np.ndarray, q_to: np.ndarray) -> None:
        """One period of position control: set-points from q_from to q_to (23,) [rad], linear in time."""
        m, d = self.model, self.data
        actuators, qvel, drives = self.index.position_actuators, self.index.qvel, self.actuators
        delta = np.asarray(q_to) - q_from
        self._truth = None
        for fraction in self._fractions:
            d.ctrl[actuators] = drives.step(q_from + fraction * delta, d.qvel[qvel])
            if self.pushes:
                self._apply_pushes()
            mujoco.mj_step(m, d)
            self.falls.step()
            self.self_collisions.step(d)

    def step_torque(self, tau: np.ndarray, steps: int | None = None) -> None:
        """Torque control: joint torques tau (23,) [N m] held (zero-order hold) for `steps` physics steps
        (default: one period)."""
        m, d = self.model, self.data
        motors, qvel, drives = self.index.motor_actuators, self.index.qvel, self.actuators
        self._truth = None
        for _ in range(self.steps if steps is None else steps):
            d.ctrl[motors] = drives.step(tau, d.qvel[qvel])
            if self.pushes:
                self._apply_pushes()
            mujoco.mj_step(m, d)
            self.falls.step()
            self.self_collisions.step(d)

    def truth(self) -> Measurement:
        """MuJoCo's exact state now (base, CoM, soles, contact forces): the log's and the metrics' channel."""
        if self._truth is None:
            self._truth = self.sensors.read()
        return self._truth

    @property
    def sensor_model(self) -> SensorModel:
        """The robot's sensors (the controllers' channel), built at the first reading: a loop on the ground truth with
        ideal sensors never reads them, and a robot whose URDF has no IMU or F/T frame can still be simulated so."""
        if self._sensor_model is None:
            params, seed = self._sensor_settings
            self._sensor_model = SensorModel(self.robot, self.model, self.data, self.index, params, seed,
                                             sensors=self.sensors, dt=self.period)
        return self._sensor_model

    def observe(self) -> Observation:
        """What the robot's sensors read now (:meth:`step` returns it)."""
        return self.sensor_model.observe(self.truth())

    def fall(self) -> str | None:
        """Why the robot has fallen at any physics step since the start (:class:`FallMonitor`), or None."""
        return self.falls.reason()


__all__ = ["FALL_HEIGHT_RATIO", "FallMonitor", "MujocoPlant", "Push"]
