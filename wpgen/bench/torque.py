"""Playback of a planned run folder in MuJoCo under the torque QP: a measurement, not a test.

The plan (``wpgen plan``: ``trajectory.parquet`` at 10 ms) gives the CoM and its velocity
and acceleration, the soles (their velocities and accelerations by finite differences
here), contacts, load and the IK posture; :class:`TorqueQp` runs every ``qp_period`` on the
measured MuJoCo state, its torque held between QP ticks, physics at the MJCF's 1 kHz. The
robot starts in the IK's configuration of t = 0. A fall is the simulation's rule
(:class:`~wpgen.sim.plant.FallMonitor`, checked after every physics step) and the landing
errors are taken LANDING_DELAY after impact, as ``wpgen simulate`` does. Nothing replans: this measures the
controller alone (the simulation loop with planner and MPC is ``wpgen simulate``).

    python -c "from wpgen.bench.torque import play_run; print(play_run('runs/straight'))"
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pandas as pd

from wpgen.architecture import sole_derivatives
from wpgen.control.state import pinocchio_state
from wpgen.control.torque_qp import TorqueQp
from wpgen.control.torque_types import FootReference, TorqueReference
from wpgen.ik.whole_body import mean_yaw
from wpgen.loop.metrics import LANDING_DELAY
from wpgen.params import ControllerParams, build_params
from wpgen.planner.angles import yaw_difference
from wpgen.robot import Robot, load_robot
from wpgen.sim.measure import Sensors
from wpgen.sim.mujoco_model import MujocoIndex, load_scene, mujoco_index, use_actuators
from wpgen.sim.plant import FallMonitor


@dataclass(frozen=True)
class PlaybackResult:
    """What a torque-mode playback measured (lengths [m], angles [rad], times [ms]).

    Attributes:
        duration: Simulated time [s]; fell: the robot fell (then ``duration`` is when).
        com_rms, com_max: CoM error to the plan (3D) at the QP ticks.
        landing_mean, landing_max: Horizontal distance of each landed sole from its planned foothold,
            LANDING_DELAY (``wpgen.loop.metrics``, as the simulation) after impact; landing_yaw_max: its yaw error.
        qp_p50, qp_p95, tick_p50, tick_p95: the QP backend and whole controller tick [ms].
        real_time_factor: Simulated time / wall time of the whole loop (physics included).
        counts: Statuses of the QP.
    """

    duration: float
    fell: bool
    com_rms: float
    com_max: float
    landing_mean: float
    landing_max: float
    landing_yaw_max: float
    qp_p50: float
    qp_p95: float
    tick_p50: float
    tick_p95: float
    real_time_factor: float
    counts: dict[str, int]


def plan_references(trajectory: pd.DataFrame, robot: Robot, dt: float) -> list[TorqueReference]:
    """One :class:`TorqueReference` per sample of a ``trajectory.parquet``."""
    com = trajectory[["com_x", "com_y", "com_z"]].to_numpy()
    com_vel = np.gradient(com, dt, axis=0)
    com_acc = np.gradient(com_vel, dt, axis=0)
    com_vel[:, :2] = trajectory[["com_vx", "com_vy"]].to_numpy()
    com_acc[:, :2] = trajectory[["com_ax", "com_ay"]].to_numpy()
    feet = {}
    for side, prefix in (("left", "lfoot"), ("right", "rfoot")):
        poses = trajectory[[f"{prefix}_x", f"{prefix}_y", f"{prefix}_z", f"{prefix}_yaw"]].to_numpy()
        velocity, acceleration = sole_derivatives(poses, dt)  # as the closed loop's feedforward
        contact = trajectory[f"{prefix}_contact"].to_numpy().astype(bool)
        feet[side] = (poses, velocity, acceleration, contact)
    posture = trajectory[[f"q_{j}" for j in robot.joints]].to_numpy()
    refs = []
    for i in range(len(trajectory)):
        foot = {side: FootReference(pose=f[0][i], velocity=f[1][i], acceleration=f[2][i], contact=bool(f[3][i]))
                for side, f in feet.items()}
        yaw_l, yaw_r = feet["left"][0][i, 3], feet["right"][0][i, 3]
        refs.append(TorqueReference(com=com[i], com_vel=com_vel[i], com_acc=com_acc[i], left=foot["left"],
                                    right=foot["right"], left_load=float(trajectory["left_load"].iloc[i]),
                                    posture=posture[i], torso_yaw=mean_yaw(float(yaw_l), float(yaw_r))))
    return refs


def initial_qpos(trajectory: pd.DataFrame, robot: Robot, model: mujoco.MjModel, index: MujocoIndex) -> np.ndarray:
    """MuJoCo qpos of the plan's t = 0 configuration (the IK's base pose and joints)."""
    row = trajectory.iloc[0]
    qpos = model.qpos0.copy()
    b = index.base_qpos
    qpos[b : b + 3] = row[["base_x", "base_y", "base_z"]].to_numpy(dtype=float)
    qpos[b + 3 : b + 7] = row[["base_qw", "base_qx", "base_qy", "base_qz"]].to_numpy(dtype=float)
    qpos[index.qpos] = row[[f"q_{j}" for j in robot.joints]].to_numpy(dtype=float)
    return qpos


def play_run(run_dir: str | Path, *, qp_period: float = 0.01, duration: float | None = None,
             params: ControllerParams | None = None, rebuild: bool = False) -> PlaybackResult:
    """Play the plan of ``run_dir`` in MuJoCo under the torque QP and measure it."""
    run = Path(run_dir)
    meta = json.loads((run / "meta.json").read_text())
    trajectory = pd.read_parquet(run / "trajectory.parquet")
    robot = load_robot(meta["robot"])
    params = params or build_params(ControllerParams, robot.defaults["controller"])
    model = load_scene(robot)
    use_actuators(model, "torque")
    plan_dt = float(meta["dt"])
    controller = TorqueQp(robot, params, qp_period, rebuild=rebuild)
    refs = plan_references(trajectory, robot, plan_dt)
    index = mujoco_index(robot, model)
    data = mujoco.MjData(model)
    data.qpos[:] = initial_qpos(trajectory, robot, model, index)
    mujoco.mj_forward(model, data)
    sensors = Sensors(model, data, index)
    motors = index.motor_actuators
    falls = FallMonitor(sensors, float(data.qpos[index.base_qpos + 2]))
    steps_per_tick = max(1, round(qp_period / model.opt.timestep))
    end = duration if duration is not None else float(trajectory["t"].iloc[-1])
    n_steps = round(end / model.opt.timestep)
    com_errors, soles, fell = [], [], False
    start = time.perf_counter()
    for step in range(n_steps):
        if step % steps_per_tick == 0:
            t = step * model.opt.timestep
            ref = refs[min(round(t / plan_dt), len(refs) - 1)]
            measurement = sensors.read()
            com_errors.append(np.linalg.norm(measurement.com - ref.com))
            soles.append((t, measurement.lfoot, measurement.rfoot))
            q, v = pinocchio_state(measurement)
            command = controller.solve(q, v, ref, {foot: c.fz for foot, c in measurement.contacts.items()})
            data.ctrl[motors] = command.tau
            if falls.reason() is not None:
                fell = True
                break
        mujoco.mj_step(model, data)
        falls.step()
    wall = time.perf_counter() - start
    simulated = data.time
    landing, landing_yaw = landing_errors(run, soles)
    timings = controller.timings.summary()
    errors = np.asarray(com_errors)
    return PlaybackResult(
        duration=float(simulated), fell=fell, com_rms=float(np.sqrt(np.mean(errors**2))), com_max=float(errors.max()),
        landing_mean=float(np.mean(landing)) if landing else math.nan,
        landing_max=float(np.max(landing)) if landing else math.nan,
        landing_yaw_max=float(np.max(landing_yaw)) if landing_yaw else math.nan,
        qp_p50=timings["qp"]["p50"], qp_p95=timings["qp"]["p95"], tick_p50=timings["tick"]["p50"],
        tick_p95=timings["tick"]["p95"], real_time_factor=float(simulated / wall), counts=dict(controller.counts),
    )


def landing_errors(run: Path, soles: list[tuple[float, np.ndarray, np.ndarray]],
                   settle: float = LANDING_DELAY) -> tuple[list[float], list[float]]:
    """Horizontal [m] and yaw [rad] errors of each landed foot ``settle`` s after its planned impact."""
    footsteps = pd.read_csv(run / "footsteps.csv")
    times = np.array([s[0] for s in soles])
    distances, yaws = [], []
    for _, step in footsteps[footsteps["impact_time"] > 0].iterrows():
        i = int(np.searchsorted(times, step["impact_time"] + settle))
        if i >= len(times):
            continue
        sole = soles[i][1] if step["foot"] == "left" else soles[i][2]
        distances.append(float(np.hypot(sole[0] - step["x"], sole[1] - step["y"])))
        yaws.append(abs(yaw_difference(float(sole[3]), float(step["yaw"]))))
    return distances, yaws


__all__ = ["PlaybackResult", "plan_references", "play_run"]
