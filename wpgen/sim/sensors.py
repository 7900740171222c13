"""The plant's sensors: iCub's readings (:class:`~wpgen.observation.Observation`) from MuJoCo's exact state.

:meth:`SensorModel.truth` is what perfect sensors would read now; :meth:`SensorModel.observe` is what the
robot's read, with the noise, biases, offsets and sample-and-hold rates of :class:`SensorParams` (seeded).
The MJCF has no sensor elements and no IMU or F/T site: the sensor frames come from the URDF through
Pinocchio (``wpgen/robot_sensors.py``) and are placed on the MuJoCo body of their parent joint (an MJCF
body frame is its URDF joint frame, tested).

Exact quantities, all of the current ``qpos``/``qvel`` (kinematics and body velocities recomputed first):

- IMU orientation ``R_world_imu = R_world_body R_body_imu``; gyro = the body's angular velocity in the IMU
  frame; specific force at the IMU origin ``f = a - g``, ``a`` the mean acceleration of that point since
  the previous read (its velocity difference over the time: see :meth:`SensorModel._exact`).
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
from wpgen.sim.measure import Measurement, Sensors
from wpgen.sim.mujoco_index import MujocoIndex
from wpgen.sim.sensor_params import SensorParams

HOLD_TOLERANCE = 1e-9
"""A sensor due at t samples at every read with time >= t - this [s] (float time of the physics clock)."""

STREAMS = ("constants", "joints", "imu", "ft")
"""One random stream per sensor group (``SeedSequence.spawn``), each drawing a fixed count per sample: changing
one sensor's noise or rate leaves the other groups' noise as it was; the per-run constants have their own. The
samples are drawn in blocks (:class:`_Normals`), the same numbers in the same order as one draw a sample."""


def _cross3(a: list[float], b: list[float]) -> list[float]:
    """a x b of two 3-vectors given as Python floats (``numpy.cross`` and column gathers cost several times more
    on such small arrays; the same float operations either way)."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    return [a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0]


def _tilt_yaw(yaw: float, roll: float, pitch: float) -> np.ndarray:
    """Rz(yaw) Rx(roll) Ry(pitch)."""
    cy, sy, cr, sr, cp, sp = math.cos(yaw), math.sin(yaw), math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    Rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    Rxy = np.array([[cp, 0.0, sp], [sr * sp, cr, -sr * cp], [-cr * sp, sr, cr * cp]])
    return Rz.dot(Rxy)


def _quat_wxyz(R: np.ndarray) -> np.ndarray:
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(R).ravel())
    return quat


NOISE_BLOCK = 100
"""Samples drawn at once from a stream (:class:`_Normals`)."""


class _Normals:
    """A stream's standard normals ``size`` at a time, drawn NOISE_BLOCK samples at once: the same numbers in
    the same order as one ``standard_normal(size)`` a sample (a generator fills its output in order), at a
    fraction of the call overhead."""

    def __init__(self, rng: np.random.Generator, size: int) -> None:
        self.rng, self.size = rng, size
        self._block = np.empty((0, size))
        self._next = 0

    def draw(self) -> np.ndarray:
        """The next ``size`` normals (a read-only view: multiply, do not modify)."""
        if self._next >= len(self._block):
            self._block = self.rng.standard_normal((NOISE_BLOCK, self.size))
            self._block.flags.writeable = False
            self._next = 0
        row = self._block[self._next]
        self._next += 1
        return row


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
        attached = [_Attached(robot, model, index, frame)
                    for frame in (frames.imu, frames.feet["left"].frame, frames.feet["right"].frame)]
        self._bodies = np.array([a.body for a in attached])
        self._roots = model.body_rootid[self._bodies]
        self._R_body_frame = np.array([a.R_body_frame for a in attached])
        self._p_body_frame = np.array([a.p_body_frame for a in attached])[:, :, None]
        self._point_offset = np.array([np.zeros(3), frames.feet["left"].com_sensor, frames.feet["right"].com_sensor])[:, :, None]
        self._ft_mass = np.array([frames.feet["left"].mass, frames.feet["right"].mass])
        self._minus_ft_mass = -self._ft_mass[:, None]
        """(2, 1) the foot links' masses, negated [kg]: the inertial wrench is -m f_c."""
        self._soles = np.array([index.sole_sites["left"], index.sole_sites["right"]])
        self._gravity = np.array(model.opt.gravity)
        self._gravity_list: list[float] = self._gravity.tolist()
        self._minus_ft_mass_list: list[float] = self._minus_ft_mass[:, 0].tolist()
        self._last: tuple[float, list[list[float]], list[list[float]]] | None = None
        self.reset(seed)

    def reset(self, seed: int) -> None:
        """New random streams and per-run constants (offsets, turn-on biases); sample-and-hold restarts."""
        p = self.params
        self._rng = dict(zip(STREAMS, (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(len(STREAMS)))))
        constants = self._rng["constants"]
        draw = constants.standard_normal(2 + 3 + 3 + 12)
        self._tilt_offset = draw[0:2] * p.imu_orientation_offset
        self._gyro_bias: list[float] = (draw[2:5] * p.gyro_bias).tolist()
        self._acc_bias: list[float] = (draw[5:8] * p.acc_bias).tolist()
        offset = draw[8:20] * np.repeat([p.ft_force_offset, p.ft_torque_offset, p.ft_force_offset, p.ft_torque_offset], 3)
        self._ft_offset = offset.reshape(2, 6)
        """(2, 6) F/T offsets, left then right: force [N], moment [N m]."""
        self._yaw = p.imu_yaw_offset
        n = len(self.index.joints)
        self._joint_count = n
        joint = np.repeat([p.encoder_noise, p.joint_velocity_noise, p.joint_torque_noise], n)
        self._joint_sigma = joint if joint.any() else None
        ft = np.repeat([p.ft_force_noise, p.ft_torque_noise, p.ft_force_noise, p.ft_torque_noise], 3)
        self._ft_sigma = ft if ft.any() else None
        period = p.imu_period or self.dt
        imu = np.concatenate([[p.imu_orientation_noise] * 2, [p.gyro_noise_density / math.sqrt(period)] * 3,
                              [p.acc_noise_density / math.sqrt(period)] * 3, [p.gyro_bias_walk] * 3,
                              [p.acc_bias_walk] * 3, [p.imu_yaw_drift]])
        stationary = not (self._yaw or self._tilt_offset.any() or any(self._gyro_bias) or any(self._acc_bias))
        self._imu_sigma = None if (stationary and not imu.any()) else imu
        self._normals = {"joints": _Normals(self._rng["joints"], 3 * n), "ft": _Normals(self._rng["ft"], 12),
                         "imu": _Normals(self._rng["imu"], 15)}
        self._imu_due = self._ft_due = -math.inf
        self._imu_last = math.nan
        self._last = None
        self._held_imu: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._held_ft: tuple[np.ndarray, np.ndarray] | None = None

    # --- exact readings -----------------------------------------------------------------------------------

    def _update(self, kinematics: bool = True) -> None:
        """Kinematics of the current qpos (unless ``Sensors.read`` just did them) and the bodies' velocities."""
        m, d = self.model, self.data
        if kinematics:
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
        mujoco.mj_comVel(m, d)

    def _exact(self, measured: Measurement | None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Exact readings: (R_world_imu (3, 3), gyro (3,) [rad/s], specific force (3,) [m/s^2] in the IMU
        frame, F/T wrenches (2, 6) left then right in their sensor frames), see the module docstring.

        Vectorised over three points: the IMU origin and the two foot links' CoMs, each fixed on a body.
        A point's velocity is MuJoCo's ``cvel`` of its body (a spatial velocity at the subtree CoM, world
        axes) moved to the point; its acceleration is the mean over the time since the previous read,
        ``(v_now - v_then) / dt``: the velocity change the integrator realised (with ``implicitfast`` the
        forward dynamics' ``qacc`` is not it: the servos' damping acts implicitly), and what a 100 Hz IMU
        averaging over its period reports. At the first read the acceleration is 0 (the robot at rest).
        """
        d = self.data  # rows gathered with take(axis=0): the same copies as fancy indexing, at half its cost
        R_wb = d.xmat.take(self._bodies, axis=0).reshape(3, 3, 3)
        R_wf = R_wb @ self._R_body_frame
        p_wf = d.xpos.take(self._bodies, axis=0) + (R_wb @ self._p_body_frame)[:, :, 0]
        points = p_wf + (R_wf @ self._point_offset)[:, :, 0]
        cvel = d.cvel.take(self._bodies, axis=0)
        # the 3-vector arithmetic between the matrix products on Python floats: the same float operations in the
        # same order as numpy's on the (k, 3) arrays, the same bits at a fraction of the calls
        lever = (points - d.subtree_com.take(self._roots, axis=0)).tolist()
        velocity = [[v0 + (w1 * l2 - w2 * l1), v1 + (w2 * l0 - w0 * l2), v2 + (w0 * l1 - w1 * l0)]
                    for (w0, w1, w2, v0, v1, v2), (l0, l1, l2) in zip(cvel.tolist(), lever)]
        t = float(d.time)
        last = self._last
        if last is None:
            acc = [[0.0, 0.0, 0.0] for _ in range(3)]
        elif t > last[0]:
            elapsed = t - last[0]
            acc = [[(a - b) / elapsed for a, b in zip(now, then)] for now, then in zip(velocity, last[1])]
        else:
            acc = last[2]
        self._last = (t, velocity, acc)
        gx, gy, gz = self._gravity_list
        specific = [[ax - gx, ay - gy, az - gz] for ax, ay, az in acc]
        R_wi = R_wf[0]
        # F/T: the floor's wrench on the foot (moment about the sole origin) plus the foot link's -m f_c
        if measured is not None:
            contacts = measured.contacts
        else:
            contacts = self.sensors.foot_contacts()
        left, right = contacts["left"], contacts["right"]
        p_list = p_wf.tolist()
        points_list = points.tolist()
        soles = d.site_xpos.take(self._soles, axis=0).tolist()
        force, torque = [], []
        for i, contact in enumerate((left, right)):
            f = contact.force.tolist()
            minus_mass = self._minus_ft_mass_list[i]
            inertial = [minus_mass * a for a in specific[i + 1]]
            p_s = p_list[i + 1]
            arm_sole = [a - b for a, b in zip(soles[i], p_s)]
            arm_point = [a - b for a, b in zip(points_list[i + 1], p_s)]
            force.append([a + b for a, b in zip(f, inertial)])
            torque.append([(t_s + c_s) + c_p for t_s, c_s, c_p in zip(contact.torque.tolist(), _cross3(arm_sole, f),
                                                                     _cross3(arm_point, inertial))])
        R_sw = R_wf[1:].transpose(0, 2, 1)
        wrench = np.concatenate([(R_sw @ np.array(force)[:, :, None])[:, :, 0],
                                 (R_sw @ np.array(torque)[:, :, None])[:, :, 0]], axis=1)
        return R_wi, R_wi.T.dot(cvel[0, :3]), R_wi.T.dot(np.array(specific[0])), wrench

    def truth(self, measured: Measurement | None = None) -> Observation:
        """What perfect sensors read now (no noise, no bias, no hold): the ``ideal`` preset's observation.

        Args:
            measured: The plant's :class:`Measurement` of this instant, if the caller has it: its contact
                wrenches are reused (and its kinematics, recomputed by ``Sensors.read``), saving their cost.
        """
        d, ix = self.data, self.index
        self._update(measured is None)
        R_wi, gyro, acc, wrench = self._exact(measured)
        return Observation(t=float(d.time), q=d.qpos[ix.qpos].copy(), dq=d.qvel[ix.qvel].copy(),
                           imu_quat_wxyz=_quat_wxyz(R_wi), imu_gyro=gyro, imu_acc=acc,
                           lfoot_wrench=wrench[0], rfoot_wrench=wrench[1], tau=d.qfrc_actuator[ix.qvel].copy())

    # --- the robot's readings -----------------------------------------------------------------------------

    def observe(self, measured: Measurement | None = None) -> Observation:
        """The sensors' readings now: noise, biases and offsets added, IMU and F/T held between their samples.

        Args:
            measured: The plant's :class:`Measurement` of this instant (the truth channel), as :meth:`truth`.
        """
        d, ix, n = self.data, self.index, self._joint_count
        t = float(d.time)
        self._update(measured is None)
        joints = np.concatenate([d.qpos[ix.qpos], d.qvel[ix.qvel], d.qfrc_actuator[ix.qvel]])  # q, dq, tau
        if self._joint_sigma is not None:
            joints += self._normals["joints"].draw() * self._joint_sigma
        q, dq, tau = joints[:n], joints[n : 2 * n], joints[2 * n :]
        exact = self._exact(measured)  # every read: the accelerations are means since the previous read
        if self._held_ft is None or t >= self._ft_due - HOLD_TOLERANCE:
            self._held_ft = self._sample_ft(exact[3])
            self._ft_due = t + self.params.ft_period if self.params.ft_period else t
        if self._held_imu is None or t >= self._imu_due - HOLD_TOLERANCE:
            self._held_imu = self._sample_imu(t, *exact[:3])
            self._imu_due = t + self.params.imu_period if self.params.imu_period else t
        quat, gyro, acc = self._held_imu
        lfoot, rfoot = self._held_ft
        return Observation(t=t, q=q, dq=dq, imu_quat_wxyz=quat.copy(), imu_gyro=gyro.copy(), imu_acc=acc.copy(),
                           lfoot_wrench=lfoot.copy(), rfoot_wrench=rfoot.copy(), tau=tau)

    def _sample_ft(self, wrench: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One F/T sample of the exact (2, 6) wrenches: offsets, then white noise (12 normals) added."""
        sample = wrench + self._ft_offset
        if self._ft_sigma is not None:
            sample += (self._normals["ft"].draw() * self._ft_sigma).reshape(2, 6)
        return sample[0], sample[1]

    def _sample_imu(self, t: float, R_wi: np.ndarray, gyro: np.ndarray, acc: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One IMU sample: the biases and the yaw walk advance by the time since the previous sample.

        One draw of 15 normals per sample: tilt noise (2), gyro (3) and accelerometer (3) white noise, then
        the gyro bias (3), accelerometer bias (3) and yaw (1) random walks.
        """
        if self._imu_sigma is None:
            return _quat_wxyz(R_wi), gyro, acc
        elapsed = 0.0 if math.isnan(self._imu_last) else max(t - self._imu_last, 0.0)
        self._imu_last = t
        noise = (self._normals["imu"].draw() * self._imu_sigma).tolist()
        root = math.sqrt(elapsed)
        # 3-vectors on Python floats: the same operations as numpy's, without its per-call cost
        self._gyro_bias = [b + root * w for b, w in zip(self._gyro_bias, noise[8:11])]
        self._acc_bias = [b + root * w for b, w in zip(self._acc_bias, noise[11:14])]
        self._yaw += root * noise[14]
        roll_offset, pitch_offset = self._tilt_offset.tolist()
        R = _tilt_yaw(self._yaw, roll_offset + noise[0], pitch_offset + noise[1]).dot(R_wi)
        gyro_sample = [g + b + w for g, b, w in zip(gyro.tolist(), self._gyro_bias, noise[2:5])]
        acc_sample = [a + b + w for a, b, w in zip(acc.tolist(), self._acc_bias, noise[5:8])]
        return _quat_wxyz(R), np.array(gyro_sample), np.array(acc_sample)


__all__ = ["STREAMS", "SensorModel"]
