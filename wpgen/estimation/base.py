"""Floating-base estimator: legged odometry fused with the IMU by a complementary filter on SO(3).

Each tick, from an :class:`~wpgen.observation.Observation` only (equations numbered as in the code):

1. Kinematics with the base at the origin (encoders through Pinocchio): ``T_base_sole`` of each foot, the
   soles' twists relative to the base, ``com_base`` and the joints' share of the CoM velocity.
2. Each foot's contact wrench from its F/T, the foot link's weight removed, in the sole frame; the normal
   force feeds a Schmitt trigger (:mod:`wpgen.estimation.contacts`).
3. A foot that makes contact is pinned in the world where the estimate puts it (``T_world_sole =
   T_world_base T_base_sole``; with ``flat_floor``: roll and pitch 0, z the initial feet's); it stays there
   while in contact (legged odometry, BLF's ``LeggedOdometry``); a foot that breaks contact is released.
4. Orientation: the gyro's integral ``R- = R Exp(omega_gyro dt)`` pulled towards each pinned foot's
   ``R_kin = R_world_sole R_base_sole^T``: ``e = R- sum_i w_i Log(R-^T R_kin,i)`` (world axes), weights ``w_i``
   the feet's shares of the normal force, ``R = Exp(k_yaw e_z + k_tilt e_xy) R-`` with ``k = dt / tau``: yaw held
   to the pinned feet, tilt (roll, pitch) on its own, longer time constant, so that a stance foot rocking on its
   edge (not flat, as the pin assumes) is followed by the gyro; optionally towards the IMU filter's tilt.
   Before it (4b, ``slip_yaw_gate``): a pinned foot that turns on the floor (a slip about the normal, unseen by
   the encoders) is detected against the IMU filter's yaw and its pinned yaw follows (:meth:`_follow_slips`).
5. Position: ``p = sum_i w_i (p_world_sole,i - R p_base_sole,i)``. When every foot's contact breaks, the last
   pinned feet stay pinned (``keep_last_stance``: the F/T of a foot taking over the load can read below the
   break threshold for a few ticks while the other already lifts); without that option, no foot in contact (a
   jump) integrates the accelerometer's ``R R_base_imu f + g`` from the last velocity.
6. Twist from pinned feet not moving: angular ``omega_kin = -omega_rel`` (the sole's angular velocity
   relative to the base, base axes) blended with the bias-corrected gyro; linear (base axes)
   ``v = -omega x p_base_sole - v_rel``.
7. CoM ``com_world = p + R com_base``, ``com_vel = R (v + omega x com_base + vcom_rel)``; feet in the world.

The IMU must be rigid on the base link (iCub's waist IMU is).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from wpgen.errors import ModelError
from wpgen.estimation.contacts import ContactDetector
from wpgen.estimation.params import EstimatorParams
from wpgen.estimation.state import EstimatedContact, EstimatedState
from wpgen.observation import Observation
from wpgen.params import DT, GRAVITY
from wpgen.robot import Robot
from wpgen.robot_sensors import sensor_frames

FEET = ("left", "right")
COP_FORCE_MIN = 1.0
"""Below this normal force [N] a foot's centre of pressure is NaN."""
E_Z = np.array([0.0, 0.0, 1.0])
E_Z_LIST = E_Z.tolist()
LWA = pin.LOCAL_WORLD_ALIGNED


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b of two 3-vectors (``numpy.cross`` costs 10 times more on 3-vectors)."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def _wsum(weights: list[float], vectors: list[np.ndarray]) -> np.ndarray:
    """``sum(w * v for w, v in zip(weights, vectors))`` (the same float operations in the same order, 0 + first
    included) without the generator's overhead."""
    total = 0 + weights[0] * vectors[0]
    for w, v in zip(weights[1:], vectors[1:]):
        total = total + w * v
    return total


def _cross3(a: list[float], b: list[float]) -> list[float]:
    """:func:`_cross` of two 3-vectors given as Python floats (the same operations)."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    return [a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0]


def _wsum3(weights: list[float], vectors: list[list[float]]) -> list[float]:
    """:func:`_wsum` of 3-vectors given as Python floats (the same float operations in the same order)."""
    w = weights[0]
    total = [0 + w * x for x in vectors[0]]
    for w, vector in zip(weights[1:], vectors[1:]):
        total = [t + w * x for t, x in zip(total, vector)]
    return total


def _rz(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _yaw(R: np.ndarray) -> float:
    return math.atan2(R[1, 0], R[0, 0])


class FloatingBaseEstimator:
    """Base pose and twist, CoM, feet and contacts from encoders, IMU and feet F/T (module docstring).

    Args:
        robot: The robot (Pinocchio model with a free-flyer; its URDF's sensor frames).
        params: Contact detection and filter settings.
        dt: Tick period [s].

    Raises:
        ModelError: An IMU not rigid on the base, or an F/T sensor on another joint than its sole.
    """

    def __init__(self, robot: Robot, params: EstimatorParams | None = None, dt: float = DT) -> None:
        self.robot, self.params, self.dt = robot, params or EstimatorParams(), dt
        model = robot.model
        self.model, self.data = model, model.createData()
        self._vcom = self.data.vcom  # Pinocchio's list of subtree CoM velocities (a view of data's, fetched once)
        frames = sensor_frames(robot)
        imu = model.frames[robot.frame_id(frames.imu)]
        if imu.parentJoint != 1:
            raise ModelError(f"IMU frame '{frames.imu}' is not rigid on the base link")
        self._R_base_imu = np.array(imu.placement.rotation)
        self._sole_id, self._X_sole_ft, self._K_lift = {}, {}, {}
        for foot, ft in frames.feet.items():
            sole = model.frames[robot.frame_id(ft.sole)]
            sensor = model.frames[robot.frame_id(ft.frame)]
            if sole.parentJoint != sensor.parentJoint:
                raise ModelError(f"F/T '{ft.frame}' and sole '{ft.sole}' are not on the same joint")
            T_sole_ft = sole.placement.actInv(sensor.placement)
            self._sole_id[foot] = robot.frame_id(ft.sole)
            # (2) W_sole = X (W_ft + L lift): X moves a wrench from the sensor to the sole frame (moments about
            # the sole origin); lift = m g R_ft_world e_z (the link's weight, reversed), L = [I; com_ft x]
            R, p = np.array(T_sole_ft.rotation), np.array(T_sole_ft.translation)
            X = np.zeros((6, 6))
            X[:3, :3], X[3:, 3:], X[3:, :3] = R, R, pin.skew(p) @ R
            L = np.vstack([np.eye(3), pin.skew(ft.com_sensor)])
            self._X_sole_ft[foot] = X
            # lift = m g (e_z^T R_world_base R_base_sole R_sole_ft)^T: K maps (e_z^T R_world_base R_base_sole)^T
            self._K_lift[foot] = ft.mass * GRAVITY * (X @ L @ R.T)
        self._sole_ids = tuple(self._sole_id[foot] for foot in FEET)
        self._X_list = tuple(self._X_sole_ft[foot] for foot in FEET)
        self._K_list = tuple(self._K_lift[foot] for foot in FEET)
        self.detector = ContactDetector(self.params)
        self._q0 = pin.neutral(model)
        self._v0 = np.zeros(model.nv)
        prm = self.params
        self._k_kin = min(1.0, dt / prm.kinematic_orientation_time) if prm.kinematic_orientation_time else 1.0
        tilt_time = prm.kinematic_tilt_time if prm.kinematic_tilt_time is not None else prm.kinematic_orientation_time
        self._k_tilt = min(1.0, dt / tilt_time) if tilt_time else 1.0
        self._k_imu = min(1.0, dt / self.params.imu_tilt_time) if self.params.imu_tilt_time else 0.0
        self._k_bias = min(1.0, dt / self.params.gyro_bias_time) if self.params.gyro_bias_time else 0.0
        self.R = np.eye(3)
        self.p = np.zeros(3)
        self.v_world = np.zeros(3)
        self.gyro_bias = np.zeros(3)
        self.pinned: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        self._slip_reference: dict[str, tuple[float, float]] = {}
        """A pinned foot's yaw of its kinematic base orientation minus the IMU filter's [rad], and the time [s],
        when it was pinned (:meth:`_follow_slips`)."""
        self.slip_corrections = 0
        """Ticks on which a pinned foot's yaw followed the IMU (:meth:`_follow_slips`)."""
        self.floor_z = 0.0
        self.state: EstimatedState | None = None

    # --- public ---------------------------------------------------------------------------------------------

    def reset(self, obs: Observation, lfoot: np.ndarray, rfoot: np.ndarray) -> EstimatedState:
        """Start standing on both feet at known poses (x, y, z, yaw) [m, rad] in the world (CONTRACT.md: at
        t = 0 the soles' midpoint is the origin); both feet in contact since ``obs.t``."""
        self.detector.reset(obs.t, active=True)
        self.pinned = {foot: (_rz(float(pose[3])), np.array(pose[:3], float)) for foot, pose in (("left", lfoot), ("right", rfoot))}
        self.floor_z = 0.5 * float(lfoot[2] + rfoot[2])
        self.gyro_bias = np.zeros(3)
        self.v_world = np.zeros(3)
        self.R = np.eye(3)
        self._slip_reference.clear()
        return self._tick(obs, first=True)

    def update(self, obs: Observation) -> EstimatedState:
        """The estimate after one more observation (call :meth:`reset` first)."""
        if self.state is None:
            raise RuntimeError("FloatingBaseEstimator.update before reset")
        return self._tick(obs, first=False)

    # --- one tick -------------------------------------------------------------------------------------------

    def _tick(self, obs: Observation, first: bool) -> EstimatedState:
        """One estimate (module docstring, steps 1-7).

        The 3-vector arithmetic between the matrix products runs on Python floats (``tolist``): the same
        float operations in the same order as on numpy 3-vectors, so the same bits, at a fraction of numpy's
        per-call cost on such small arrays; every matrix product stays a numpy ``dot`` on the same operands
        (BLAS's products of small matrices do not round as the written-out sums do).
        """
        model, data, prm, dt = self.model, self.data, self.params, self.dt
        # (1) kinematics, base at the origin and at rest
        q0, v0 = self._q0, self._v0
        q0[7:] = obs.q
        v0[6:] = obs.dq
        com_base = pin.centerOfMass(model, data, q0, v0, False).copy()
        vcom_rel = self._vcom[0].tolist()
        R_bs, p_bs, v_rel, w_rel = {}, {}, {}, {}
        wrench, normal = {}, {}
        up_base = self.R[2]  # e_z^T R_world_base with the last orientation
        for foot, sole_id, X, K, reading in zip(FEET, self._sole_ids, self._X_list, self._K_list,
                                                (obs.lfoot_wrench, obs.rfoot_wrench)):
            T = pin.updateFramePlacement(model, data, sole_id)
            R_bs[foot], p_bs[foot] = R_b, _ = T.rotation, T.translation
            # base at the origin: world-aligned = base axes; the sole's velocity relative to the base
            twist = pin.getFrameVelocity(model, data, sole_id, LWA)
            v_rel[foot], w_rel[foot] = twist.linear.tolist(), twist.angular.tolist()
            # (2) contact wrenches in the sole frames (the foot link's weight removed, with the last orientation)
            w = X.dot(reading) + K.dot(up_base.dot(R_b))
            wrench[foot] = (w[:3], w[3:])
            normal[foot] = float(w[2])
        contacts = self.detector.update(obs.t, normal)
        if first:
            contacts = {foot: self.detector.triggers[foot].state for foot in FEET}
        # (4) orientation predicted by the gyro
        gyro_base = self._R_base_imu.dot(obs.imu_gyro).tolist()
        b0, b1, b2 = self.gyro_bias.tolist()
        omega_gyro = [gyro_base[0] - b0, gyro_base[1] - b1, gyro_base[2] - b2]
        released = [f for f in self.pinned if not contacts[f].active]
        if prm.keep_last_stance and len(released) == len(self.pinned):
            released = []  # (3) no foot left: the last pinned feet stay (a walking robot does not fly)
        for foot in released:
            del self.pinned[foot]
        held = [f for f in FEET if f in self.pinned]
        if prm.slip_yaw_gate is not None:
            self._follow_slips(obs, held, R_bs, first)
        if first:  # the first foot's kinematics: the filter's error below stays small (no Log near pi)
            R_pred = self.pinned[held[0]][0].dot(R_bs[held[0]].T)
        else:
            R_pred = self.R.dot(pin.exp3(np.array([w * dt for w in omega_gyro])))
        weights = self._weights(held, normal)
        if held:
            error = _wsum3(weights, [pin.log3(R_pred.T.dot(self.pinned[f][0].dot(R_bs[f].T))).tolist() for f in held])
            if first:
                R = R_pred.dot(pin.exp3(np.array(error)))
            else:  # yaw and tilt (world z and the rest) pulled with their own time constants
                e0, e1, e2 = R_pred.dot(np.array(error)).tolist()
                y0, y1, y2 = e2 * E_Z_LIST[0], e2 * E_Z_LIST[1], e2 * E_Z_LIST[2]  # the yaw part, e_z e_z^T e
                k_kin, k_tilt = self._k_kin, self._k_tilt
                R = pin.exp3(np.array([k_kin * y0 + k_tilt * (e0 - y0), k_kin * y1 + k_tilt * (e1 - y1),
                                       k_kin * y2 + k_tilt * (e2 - y2)])).dot(R_pred)
        else:
            R = R_pred
        if self._k_imu and not first:
            w, x, y, z = obs.imu_quat_wxyz
            R_imuworld_imu = pin.Quaternion(w, x, y, z).toRotationMatrix()
            up_imu = self._R_base_imu.dot(R_imuworld_imu.T.dot(E_Z))
            R = R.dot(pin.exp3(self._k_imu * _cross(up_imu, R.T.dot(E_Z))))
        # (5) position
        R_p_bs = {"left": R.dot(p_bs["left"]), "right": R.dot(p_bs["right"])}
        R_p_bs_list = {"left": R_p_bs["left"].tolist(), "right": R_p_bs["right"].tolist()}
        if held:
            p = np.array(_wsum3(weights, [[a - b for a, b in zip(self.pinned[f][1].tolist(), R_p_bs_list[f])]
                                          for f in held]))
        else:  # no foot stands: the accelerometer integrated (its lever arm to the base origin neglected)
            v_flight = self.v_world + (R.dot(self._R_base_imu.dot(obs.imu_acc)) - GRAVITY * E_Z) * dt
            p = self.p + 0.5 * (self.v_world + v_flight) * dt
        # (3) feet that make contact are pinned where the estimate puts them
        for foot in FEET:
            if contacts[foot].active and foot not in self.pinned:
                if held and prm.pin_from_kinematics:  # T_world_new = T_world_old T_old_new (BLF's switch)
                    i = held[int(np.argmax(weights))]
                    R_wi = self.pinned[i][0]
                    R_ws = R_wi.dot(R_bs[i].T).dot(R_bs[foot])
                    p_ws = _wsum(weights, [self.pinned[f][1] + self.pinned[f][0].dot(R_bs[f].T).dot(p_bs[foot] - p_bs[f])
                                           for f in held])
                else:
                    R_ws, p_ws = R.dot(R_bs[foot]), p + R_p_bs[foot]
                if prm.flat_floor:
                    R_ws, p_ws = _rz(_yaw(R_ws)), np.array([p_ws[0], p_ws[1], self.floor_z])
                self.pinned[foot] = (R_ws, p_ws)
        # (6) twist
        if held:
            omega_kin = [-w for w in _wsum3(weights, [w_rel[f] for f in held])]
            gyro_weight = prm.gyro_weight
            omega_list = [gyro_weight * g + (1.0 - gyro_weight) * k for g, k in zip(omega_gyro, omega_kin)]
            if self._k_bias and not first:
                self.gyro_bias = np.array([b + self._k_bias * (g - k - b)
                                           for b, g, k in zip(self.gyro_bias.tolist(), gyro_base, omega_kin)])
            v_base_list = [-v for v in _wsum3(weights, [[c + v for c, v in zip(_cross3(omega_list, p_bs[f].tolist()), v_rel[f])]
                                                         for f in held])]
            omega, v_base = np.array(omega_list), np.array(v_base_list)
        else:
            omega = np.array(omega_gyro)
            v_base = R.T.dot(v_flight)
            omega_list, v_base_list = omega_gyro, v_base.tolist()
        self.R, self.p, self.v_world = R, p, R.dot(v_base)
        # (7) CoM, feet, contacts in the world
        com = p + R.dot(com_base)
        com_vel = R.dot(np.array([v + c + r for v, c, r in zip(v_base_list, _cross3(omega_list, com_base.tolist()), vcom_rel)]))
        p_list = p.tolist()
        feet, tilts, out_contacts = {}, {}, {}
        for foot in FEET:
            R_ws = R.dot(R_bs[foot])
            (r00, _, _), (r10, _, _), (r20, r21, r22) = R_ws.tolist()
            sole = [a + b for a, b in zip(p_list, R_p_bs_list[foot])]  # p_world_sole = p + R p_base_sole
            feet[foot] = np.array([sole[0], sole[1], sole[2], math.atan2(r10, r00)])
            tilts[foot] = np.array([math.atan2(r21, r22), math.asin(max(-1.0, min(1.0, -r20)))])
            f_sole, t_sole = wrench[foot]
            fz = normal[foot]
            if fz > COP_FORCE_MIN:
                tx, ty, _ = t_sole.tolist()
                offset = R_ws.dot(np.array([-ty / fz, tx / fz, 0.0])).tolist()
                cop = np.array([sole[0] + offset[0], sole[1] + offset[1]])
            else:
                cop = np.array([math.nan, math.nan])
            out_contacts[foot] = EstimatedContact(contacts[foot].active, contacts[foot].switch_time,
                                                  R_ws.dot(f_sole), R_ws.dot(t_sole), cop)
        quat_xyzw = pin.Quaternion(R).coeffs()
        x, y, z, w = quat_xyzw.tolist()
        q_pin = np.concatenate([p, quat_xyzw, obs.q])
        v_pin = np.concatenate([v_base, omega, obs.dq])
        self.state = EstimatedState(
            t=obs.t, base_position=p.copy(), base_quat_wxyz=np.array([w, x, y, z]),
            base_velocity=np.concatenate([self.v_world, omega]),
            q=obs.q, v=obs.dq, com=com, com_vel=com_vel, lfoot=feet["left"], rfoot=feet["right"],
            contacts=out_contacts, tau=obs.tau, lfoot_tilt=tilts["left"], rfoot_tilt=tilts["right"], q_pinocchio=q_pin, v_pinocchio=v_pin, gyro_bias=self.gyro_bias.copy())
        return self.state

    def _follow_slips(self, obs: Observation, held: list[str], R_bs: dict[str, np.ndarray], first: bool) -> None:
        """(4b) A pinned foot that turns on the floor: the vertical component of ``Log(R_kin R_imu^T)``, the
        rotation from the IMU filter's base orientation ``R_imu = R_imuworld_imu R_base_imu^T`` to the foot's
        ``R_kin = R_world_sole R_base_sole^T``, is compared with its value when the foot was pinned; beyond the
        gate ``slip_yaw_gate + slip_yaw_walk sqrt(t - t_pinned)`` [rad] the foot is taken as turned by the excess
        and its pinned yaw follows (about the sole origin). Within the gate the kinematic yaw stays the
        measurement (the outlier test of Bloesch et al. 2013's kinematic-inertial filter, on the yaw alone); the
        IMU filter's own yaw drift (its random walk, a constant offset cancels) enters only through a slip's
        excess. The world z of the Log: the IMU's tilt errors are about horizontal axes and stay out of it.
        """
        w, x, y, z = obs.imu_quat_wxyz
        R_imuworld_base = pin.Quaternion(w, x, y, z).toRotationMatrix().dot(self._R_base_imu.T)
        gate0, walk = float(self.params.slip_yaw_gate or 0.0), self.params.slip_yaw_walk
        for foot in [f for f in self._slip_reference if f not in held]:
            del self._slip_reference[foot]
        for foot in held:
            R_ws, p_ws = self.pinned[foot]
            difference = float(pin.log3(R_ws.dot(R_bs[foot].T).dot(R_imuworld_base.T))[2])
            if first or foot not in self._slip_reference:
                self._slip_reference[foot] = (difference, obs.t)
                continue
            reference, since = self._slip_reference[foot]
            turn = math.remainder(difference - reference, math.tau)
            gate = gate0 + walk * math.sqrt(max(obs.t - since, 0.0))
            if abs(turn) > gate:
                excess = turn - math.copysign(gate, turn)
                self.pinned[foot] = (_rz(-excess).dot(R_ws), p_ws)
                self.slip_corrections += 1

    @staticmethod
    def _weights(held: list[str], normal: dict[str, float]) -> list[float]:
        """Shares of the pinned feet in the odometry: their normal forces' [N] (equal when none pushes)."""
        forces = [max(normal[f], 0.0) for f in held]
        total = sum(forces)
        if total <= 0.0:
            return [1.0 / len(held)] * len(held) if held else []
        return [f / total for f in forces]


__all__ = ["FloatingBaseEstimator"]
