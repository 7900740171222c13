"""The plant's sensors: iCub's readings (:class:`~wpgen.observation.Observation`) from MuJoCo's exact state.

:meth:`SensorModel.truth` is what perfect sensors would read now; :meth:`SensorModel.observe` is what the
robot's read, with the noise, biases, offsets and sample-and-hold rates of :class:`SensorParams` (seeded).
The MJCF has no sensor elements and no IMU or F/T site: the sensor frames come from the URDF through
Pinocchio (``wpgen/robot_sensors.py``) and are placed on the MuJoCo body of their parent joint (an MJCF
body frame is its URDF joint frame, tested).

Exact quantities, all of the current ``qpos``/``qvel`` (kinematics and body velocities recomputed first):

- IMU orientation ``R_world_imu = R_world_body R_body_imu``; gyro = the body's angular velocity in the IMU
  frame; specific force at the IMU origin ``f = a - g``, ``a`` the mean acceleration of that point since
  the previous read (its velocity difference over the time: see :meth:`SensorModel._point_motion`).
- Foot F/T: the wrench the foot link below the sensor exerts on the leg, in the sensor frame:
  ``F = F_contact - m f_c``, ``tau_s = tau_contact(about the sensor) + (c - s) x (-m f_c)``, with the floor's
  wrench on the foot from :meth:`wpgen.sim.measure.Sensors.foot_contacts`, the foot link's mass ``m`` and
  CoM ``c`` from the URDF and ``f_c`` the specific force at ``c`` (mean since the previous read, as the
  IMU's; the foot link's rate of angular momentum is neglected: below 0.05 N m in swing, zero in stance).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from wpgen.observation import Observation
from wpgen.params import DT
from wpgen.robot import Robot
from wpgen.robot_sensors import sensor_frames
from wpgen.sim.measure import Sensors
from wpgen.sim.mujoco_index import MujocoIndex
from wpgen.sim.sensor_params import SensorParams

HOLD_TOLERANCE = 1e-9
"""A sensor due at t samples at every read with time >= t - this [s] (float time of the physics clock)."""

STREAMS = ("encoders", "imu", "gyro", "acc", "ft", "tau")
"""One random stream per sensor (``SeedSequence.spawn``): changing one sensor's noise leaves the others'."""


def _rot(axis: int, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R = np.eye(3)
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


def _quat_wxyz(R: np.ndarray) -> np.ndarray:
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(R).ravel())
    return quat


class _Attached:
    """A sensor frame fixed on a MuJoCo body: body id and the frame's placement in the body frame."""

    def __init__(self, robot: Robot, model: mujoco.MjModel, index: MujocoIndex, frame: str) -> None:
        pin_frame = robot.model.frames[robot.frame_id(frame)]
        joint = pin_frame.parentJoint
        if joint == 1:  # the free-flyer: the base link
            self.body = index.base_body
        else:
            self.body = int(model.jnt_bodyid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, robot.model.names[joint])])
        self.R_body_frame = np.array(pin_frame.placement.rotation)
        self.p_body_frame = np.array(pin_frame.placement.translation)

    def pose(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """(R_world_frame (3, 3), p_world_frame (3,) [m])."""
        R_wb = data.xmat[self.body].reshape(3, 3)
        return R_wb @ self.R_body_frame, data.xpos[self.body] + R_wb @ self.p_body_frame


class SensorModel:
    """iCub's sensors on a MuJoCo model: exact readings and noisy, held ones.

    Args:
        robot: The robot (its URDF gives the sensor frames).
        model, data, index: The plant's MuJoCo model, data and name maps.
        params: Noise, bias and rates (a preset of :mod:`wpgen.sim.sensor_params`).
        seed: Seed of every random stream (``plant.seed``): same seed, same noise.
        sensors: The plant's exact contact reader (default: a new one on the same data).
        dt: Read period [s] (the loop's), the sample period of a sensor whose period is 0.
    """

    def __init__(self, robot: Robot, model: mujoco.MjModel, data: mujoco.MjData, index: MujocoIndex,
                 params: SensorParams, seed: int = 0, *, sensors: Sensors | None = None, dt: float = DT) -> None:
        self.model, self.data, self.index, self.params, self.dt = model, data, index, params, dt
        self.sensors = sensors or Sensors(model, data, index)
        frames = sensor_frames(robot)
        self._imu = _Attached(robot, model, index, frames.imu)
        self._ft = {foot: _Attached(robot, model, index, ft.frame) for foot, ft in frames.feet.items()}
        self._ft_mass = {foot: ft.mass for foot, ft in frames.feet.items()}
        self._ft_com = {foot: ft.com_sensor for foot, ft in frames.feet.items()}
        self._gravity = np.array(model.opt.gravity)
        self._vel6 = np.zeros(6)
        self._tracks: dict[str, tuple[float, np.ndarray, np.ndarray]] = {}
        self.reset(seed)

    def reset(self, seed: int) -> None:
        """New random streams and per-run constants (offsets, turn-on biases); sample-and-hold restarts."""
        p = self.params
        self._rng = dict(zip(STREAMS, (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(len(STREAMS)))))
        self._tilt_offset = self._rng["imu"].normal(0.0, 1.0, 2) * p.imu_orientation_offset
        self._yaw = p.imu_yaw_offset
        self._gyro_bias = self._rng["gyro"].normal(0.0, 1.0, 3) * p.gyro_bias
        self._acc_bias = self._rng["acc"].normal(0.0, 1.0, 3) * p.acc_bias
        self._ft_offset = {foot: np.concatenate([self._rng["ft"].normal(0.0, 1.0, 3) * p.ft_force_offset,
                                                 self._rng["ft"].normal(0.0, 1.0, 3) * p.ft_torque_offset])
                           for foot in ("left", "right")}
        self._imu_due = self._ft_due = -math.inf
        self._imu_last = math.nan
        self._held_imu: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._held_ft: tuple[np.ndarray, np.ndarray] | None = None

    # --- exact readings -----------------------------------------------------------------------------------

    def _update(self) -> None:
        m, d = self.model, self.data
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_comVel(m, d)

    def _point_motion(self, key: str, body: int, p_world: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(angular velocity (3,) [rad/s], specific force (3,) [m/s^2]) of a point fixed on `body`, world axes.

        The acceleration is the mean over the time since the previous read, ``(v_now - v_then) / dt``, of
        the point's velocity: the velocity change the integrator realised (with ``implicitfast`` the
        forward dynamics' ``qacc`` is not it: the servos' damping acts implicitly), and what a 100 Hz IMU
        averaging over its period reports. At the first read (or two reads at one time) the previous value.
        """
        m, d = self.model, self.data
        vel = self._vel6
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_XBODY, body, vel, 0)
        omega = vel[:3].copy()
        v_point = vel[3:] + np.cross(omega, p_world - d.xpos[body])
        t = float(d.time)
        last = self._tracks.get(key)
        if last is None:
            acc = np.zeros(3)
        elif t > last[0]:
            acc = (v_point - last[1]) / (t - last[0])
        else:
            acc = last[2]
        self._tracks[key] = (t, v_point, acc)
        return omega, acc - self._gravity

    def _imu_exact(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(R_world_imu (3, 3), gyro (3,) [rad/s], specific force (3,) [m/s^2]) in the IMU frame."""
        R_wi, p_wi = self._imu.pose(self.data)
        omega, f = self._point_motion("imu", self._imu.body, p_wi)
        return R_wi, R_wi.T @ omega, R_wi.T @ f

    def _ft_exact(self) -> dict[str, np.ndarray]:
        """(6,) F/T reading per foot, exact (see the module docstring)."""
        d, ix = self.data, self.index
        contacts = self.sensors.foot_contacts()
        out = {}
        for foot, ft in self._ft.items():
            R_ws, p_ws = ft.pose(d)
            c = p_ws + R_ws @ self._ft_com[foot]
            _, f_c = self._point_motion(foot, ft.body, c)
            inertial = -self._ft_mass[foot] * f_c  # weight less the foot link's inertial force
            contact = contacts[foot]
            p_sole = d.site_xpos[ix.sole_sites[foot]]
            force = contact.force + inertial
            torque = contact.torque + np.cross(p_sole - p_ws, contact.force) + np.cross(c - p_ws, inertial)
            out[foot] = np.concatenate([R_ws.T @ force, R_ws.T @ torque])
        return out

    def truth(self) -> Observation:
        """What perfect sensors read now (no noise, no bias, no hold): the ``ideal`` preset's observation."""
        d, ix = self.data, self.index
        self._update()
        ft = self._ft_exact()
        R_wi, gyro, acc = self._imu_exact()
        return Observation(t=float(d.time), q=d.qpos[ix.qpos].copy(), dq=d.qvel[ix.qvel].copy(),
                           imu_quat_wxyz=_quat_wxyz(R_wi), imu_gyro=gyro, imu_acc=acc,
                           lfoot_wrench=ft["left"], rfoot_wrench=ft["right"], tau=d.qfrc_actuator[ix.qvel].copy())

    # --- the robot's readings -----------------------------------------------------------------------------

    def observe(self) -> Observation:
        """The sensors' readings now: noise, biases and offsets added, IMU and F/T held between their samples."""
        p, d, ix, rng = self.params, self.data, self.index, self._rng
        t = float(d.time)
        self._update()
        q, dq, tau = d.qpos[ix.qpos].copy(), d.qvel[ix.qvel].copy(), d.qfrc_actuator[ix.qvel].copy()
        n = q.size
        if p.encoder_noise:
            q += rng["encoders"].normal(0.0, p.encoder_noise, n)
        if p.joint_velocity_noise:
            dq += rng["encoders"].normal(0.0, p.joint_velocity_noise, n)
        if p.joint_torque_noise:
            tau += rng["tau"].normal(0.0, p.joint_torque_noise, n)
        if self._held_ft is None or t >= self._ft_due - HOLD_TOLERANCE:
            self._held_ft = self._sample_ft()
            self._ft_due = t + p.ft_period if p.ft_period else t
        if self._held_imu is None or t >= self._imu_due - HOLD_TOLERANCE:
            self._held_imu = self._sample_imu(t)
            self._imu_due = t + p.imu_period if p.imu_period else t
        quat, gyro, acc = self._held_imu
        lfoot, rfoot = self._held_ft
        return Observation(t=t, q=q, dq=dq, imu_quat_wxyz=quat.copy(), imu_gyro=gyro.copy(), imu_acc=acc.copy(),
                           lfoot_wrench=lfoot.copy(), rfoot_wrench=rfoot.copy(), tau=tau)

    def _sample_ft(self) -> tuple[np.ndarray, np.ndarray]:
        p, rng = self.params, self._rng["ft"]
        exact = self._ft_exact()
        out = []
        for foot in ("left", "right"):
            wrench = exact[foot] + self._ft_offset[foot]
            if p.ft_force_noise or p.ft_torque_noise:
                wrench[:3] += rng.normal(0.0, p.ft_force_noise, 3)
                wrench[3:] += rng.normal(0.0, p.ft_torque_noise, 3)
            out.append(wrench)
        return out[0], out[1]

    def _sample_imu(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One IMU sample: the biases and the yaw walk advance by the time since the previous sample."""
        p, rng = self.params, self._rng
        elapsed = 0.0 if math.isnan(self._imu_last) else max(t - self._imu_last, 0.0)
        self._imu_last = t
        period = p.imu_period or self.dt
        if elapsed > 0.0:
            if p.gyro_bias_walk:
                self._gyro_bias = self._gyro_bias + rng["gyro"].normal(0.0, p.gyro_bias_walk * math.sqrt(elapsed), 3)
            if p.acc_bias_walk:
                self._acc_bias = self._acc_bias + rng["acc"].normal(0.0, p.acc_bias_walk * math.sqrt(elapsed), 3)
            if p.imu_yaw_drift:
                self._yaw += float(rng["imu"].normal(0.0, p.imu_yaw_drift * math.sqrt(elapsed)))
        R_wi, gyro, acc = self._imu_exact()
        tilt = self._tilt_offset
        if p.imu_orientation_noise:
            tilt = tilt + rng["imu"].normal(0.0, p.imu_orientation_noise, 2)
        R = _rot(2, self._yaw) @ _rot(0, tilt[0]) @ _rot(1, tilt[1]) @ R_wi if (self._yaw or tilt.any()) else R_wi
        gyro = gyro + self._gyro_bias
        if p.gyro_noise_density:
            gyro += rng["gyro"].normal(0.0, p.gyro_noise_density / math.sqrt(period), 3)
        acc = acc + self._acc_bias
        if p.acc_noise_density:
            acc += rng["acc"].normal(0.0, p.acc_noise_density / math.sqrt(period), 3)
        return _quat_wxyz(R), gyro, acc


__all__ = ["SensorModel", "STREAMS"]
