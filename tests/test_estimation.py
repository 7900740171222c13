"""Floating-base estimation (wpgen/estimation/) on a logged walk, contact detection, the delay line."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest
from estimation_walk import TURN, record_walk, run_estimator

from wpgen.errors import InputError
from wpgen.estimation import EstimatedState, SchmittTrigger
from wpgen.loop.delay import DelayLine, delay_ticks
from wpgen.sim.measure import Measurement

DEG = math.pi / 180.0


def test_estimation_imports_neither_mujoco_nor_sim():
    code = ("import sys, wpgen.estimation, wpgen.observation, wpgen.robot_sensors, wpgen.loop.delay; "
            "bad = [m for m in sys.modules if m == 'mujoco' or m.startswith(('mujoco.', 'wpgen.sim'))]; "
            "print(bad); sys.exit(1 if bad else 0)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stdout + done.stderr


# --- contacts ------------------------------------------------------------------------------------------------

def test_schmitt_trigger_dwell_and_hysteresis():
    trigger = SchmittTrigger(100.0, 50.0, make_time=0.05, break_time=0.02)
    times = np.arange(0.0, 0.2, 0.01)
    states = [trigger.update(t, 120.0) for t in times[:10]]
    # above the make threshold from t = 0: on once 0.05 s have passed, at t = 0.05
    assert [s.active for s in states] == [False] * 5 + [True] * 5
    assert states[5].switch_time == pytest.approx(0.05)
    # between the thresholds: stays on; below break for 0.01 s then back: stays on (the dip restarts the dwell)
    assert trigger.update(0.10, 70.0).active
    assert trigger.update(0.11, 40.0).active
    assert trigger.update(0.12, 70.0).active
    assert trigger.update(0.13, 40.0).active and trigger.update(0.14, 40.0).active
    off = trigger.update(0.15, 40.0)
    assert not off.active and off.switch_time == pytest.approx(0.15)
    # a bounce above make shorter than the make time does not make contact
    assert not any(trigger.update(t, 150.0).active for t in (0.16, 0.17, 0.18))
    assert not trigger.update(0.19, 0.0).active


def test_schmitt_trigger_zero_dwell_switches_at_once():
    trigger = SchmittTrigger(100.0, 50.0, 0.0, 0.0)
    assert trigger.update(0.0, 100.0).active and not trigger.update(0.01, 49.0).active
    with pytest.raises(ValueError):
        SchmittTrigger(50.0, 100.0, 0.0, 0.0)


def test_contact_detector_on_the_walk():
    """Flags follow the true load, one make and one break per step, no chatter."""
    rec = record_walk()
    run = run_estimator(rec, "icub")
    flags = np.array([[s.contacts[f].active for f in ("left", "right")] for s in run["states"]])
    true_fz = np.array([[m.contacts[f].fz for f in ("left", "right")] for m in rec.truth])
    assert flags.any(axis=1).all()  # a foot always stands
    switches = np.abs(np.diff(flags.astype(int), axis=0)).sum(axis=0)
    swings = []
    for foot in range(2):  # air phases longer than 0.2 s (the open-loop landing bounces once, for 80 ms)
        air = np.r_[False, true_fz[:, foot] < 1.0, False].astype(int)
        starts, ends = np.flatnonzero(np.diff(air) == 1), np.flatnonzero(np.diff(air) == -1)
        swings.append(int(np.sum(ends - starts > 20)))
    assert swings == [3, 3]  # five steps and the closing one
    assert switches.tolist() == [2 * n for n in swings]  # the bounce is not a contact
    for k in range(6, len(flags)):  # the flags lag the true load by the dwell times at most (0.02 s / 0.05 s)
        for foot in range(2):
            if flags[k, foot]:
                assert true_fz[k - 2 : k + 1, foot].max() >= 50.0, (k, foot)
            else:
                assert true_fz[k - 5 : k + 1, foot].min() < 100.0, (k, foot)


# --- the estimator on a logged walk --------------------------------------------------------------------------

@pytest.mark.parametrize("preset", ["ideal", "icub"])
def test_estimator_tracks_a_straight_walk(preset):
    """Issue 17's goals: drift <= 1 cm and <= 1 deg per metre walked, CoM RMS <= 2 mm (iCub-like sensors)."""
    rec = record_walk()
    assert rec.fell is None
    r = run_estimator(rec, preset)
    assert r["distance"] > 0.45
    assert r["position_drift_per_m"] <= 0.01, r["position_drift_per_m"]
    assert r["yaw_drift_per_m"] <= 1.0 * DEG, r["yaw_drift_per_m"]
    assert r["com_rms"] <= 0.002, r["com_rms"]
    assert r["com_vel_rms"] <= 0.02, r["com_vel_rms"]
    assert r["position_error_max"] <= 0.01 and r["yaw_error_max"] <= 1.0 * DEG


@pytest.mark.slow
def test_estimator_tracks_a_turning_walk():
    rec = record_walk(TURN, ("icub",))
    assert rec.fell is None
    r = run_estimator(rec, "icub")
    truth_yaw = [m.lfoot[3] for m in rec.truth]
    assert truth_yaw[-1] > 0.5  # it turned
    assert r["position_drift_per_m"] <= 0.01 and r["yaw_drift_per_m"] <= 1.0 * DEG
    assert r["com_rms"] <= 0.002
    final, true = r["states"][-1], rec.truth[-1]
    for foot in ("lfoot", "rfoot"):
        est, tru = getattr(final, foot), getattr(true, foot)
        assert np.linalg.norm(est[:3] - tru[:3]) < 0.005 and abs(math.remainder(est[3] - tru[3], math.tau)) < 1 * DEG


def test_estimator_seeds_differ_but_all_track():
    rec = record_walk()
    other, again = run_estimator(rec, "icub:1"), run_estimator(rec, "icub")
    assert other["com_rms"] != again["com_rms"]
    assert other["com_rms"] <= 0.002 and other["position_drift_per_m"] <= 0.01
    assert other["yaw_drift_per_m"] <= 1.0 * DEG


def test_estimated_state_offers_what_measurement_offers():
    """A controller reading a Measurement reads an EstimatedState: the overlapping fields and methods."""
    shared = {f.name for f in dataclasses.fields(Measurement)} - {"qpos", "qvel"}
    assert shared <= {f.name for f in dataclasses.fields(EstimatedState)}
    rec = record_walk()
    state = run_estimator(rec, "icub")["states"][300]
    truth = rec.truth[300]
    for foot in ("left", "right"):
        c, t = state.contacts[foot], truth.contacts[foot]
        assert c.loaded == (t.fz > 50.0)
        assert c.fz == pytest.approx(t.fz, abs=5.0)
        if c.loaded:
            np.testing.assert_allclose(c.cop, t.cop, atol=0.002)
    assert set(state.feet_xy_yaw()) == {"left", "right"}
    np.testing.assert_allclose(state.cop(), truth.cop(), atol=0.002)
    assert state.q_pinocchio.shape == (30,) and state.v_pinocchio.shape == (29,)
    # Pinocchio's conventions: quaternion x, y, z, w; base linear velocity in base axes
    np.testing.assert_array_equal(state.q_pinocchio[:3], state.base_position)
    np.testing.assert_array_equal(state.q_pinocchio[3:7], state.base_quat_wxyz[[1, 2, 3, 0]])
    w, x, y, z = state.base_quat_wxyz
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    np.testing.assert_allclose(R @ state.v_pinocchio[:3], state.base_velocity[:3], atol=1e-12)
    np.testing.assert_allclose(state.base_velocity, truth.base_velocity, atol=0.05)


def test_estimator_before_reset_refuses():
    from wpgen.estimation import FloatingBaseEstimator
    from wpgen.robot import load_robot

    with pytest.raises(RuntimeError, match="before reset"):
        FloatingBaseEstimator(load_robot()).update(record_walk().observations["ideal"][0])


# --- the delay line ------------------------------------------------------------------------------------------

def test_delay_line_shifts_by_d_ticks():
    line = DelayLine(2, initial="hold")
    assert [line.push(k) for k in range(5)] == ["hold", "hold", 0, 1, 2]
    assert line.pending() == [3, 4]
    zero = DelayLine(0, initial="hold")
    assert [zero.push(k) for k in range(3)] == [0, 1, 2]


def test_delay_ticks():
    assert delay_ticks(0.0) == 0 and delay_ticks(0.01) == 1 and delay_ticks(0.02) == 2
    with pytest.raises(InputError, match="whole number"):
        delay_ticks(0.005)
    with pytest.raises(InputError):
        delay_ticks(-0.01)


def test_estimator_without_contact_integrates_the_imu_and_pins_again():
    """Feet unloaded for 0.2 s (F/T reads nothing), ``keep_last_stance`` off: no contact, the base moves on the
    accelerometer; then back."""
    from wpgen.estimation import EstimatorParams, FloatingBaseEstimator
    from wpgen.robot import load_robot

    rec = record_walk()
    observations = rec.observations["icub"]
    estimator = FloatingBaseEstimator(load_robot(), EstimatorParams(keep_last_stance=False))
    state = estimator.reset(observations[0], rec.lfoot0, rec.rfoot0)
    for k, obs in enumerate(observations[1:300], start=1):
        if 100 <= k < 120:
            obs = dataclasses.replace(obs, lfoot_wrench=np.zeros(6), rfoot_wrench=np.zeros(6))
        state = estimator.update(obs)
        if k == 119:
            assert not state.contacts["left"].active and not state.contacts["right"].active
            assert np.all(np.isfinite(state.com)) and np.linalg.norm(state.com - rec.truth[k].com) < 0.01
    assert state.contacts["left"].active or state.contacts["right"].active
    assert np.linalg.norm(state.com - rec.truth[299].com) < 0.01


def test_gyro_bias_is_estimated_while_standing():
    """The estimated bias (base axes) approaches the sensor's turn-on bias: 0.005 rad/s class, within 1 mrad/s."""
    from wpgen.robot import load_robot
    from wpgen.robot_sensors import sensor_frames
    from wpgen.sim.sensor_params import sensor_params

    rec = record_walk()
    state = run_estimator(rec, "icub")["states"][-1]
    robot = load_robot()
    R_bi = robot.model.frames[robot.frame_id(sensor_frames(robot).imu)].placement.rotation
    ideal = np.array([o.imu_gyro for o in rec.observations["ideal"]])
    icub = np.array([o.imu_gyro for o in rec.observations["icub"]])
    true_bias = R_bi @ np.mean((icub - ideal)[-200:], axis=0)  # the last 2 s: bias + averaged white noise
    assert np.linalg.norm(true_bias) > 3e-3 and sensor_params("icub").gyro_bias > 0
    assert np.linalg.norm(state.gyro_bias - true_bias) < 1e-3


def test_contact_wrench_from_the_ft_is_the_floors():
    """Ideal sensors: F/T less the foot link's weight, moved to the sole = MuJoCo's floor wrench (stance feet)."""
    rec = record_walk()
    run = run_estimator(rec, "ideal")
    checked, cop_errors = 0, []
    for state, truth in list(zip(run["states"], rec.truth))[::10]:
        for foot in ("left", "right"):
            c, t = state.contacts[foot], truth.contacts[foot]
            if c.loaded and t.fz > 100.0:
                # 1 N of the foot link's inertia; 1 N of 322 N rotated by a 0.2 deg tilt the flat estimate lacks
                np.testing.assert_allclose(c.force, t.force, atol=2.0)
                np.testing.assert_allclose(c.torque, t.torque, atol=0.1)
                sole_est, sole_true = getattr(state, foot[0] + "foot"), getattr(truth, foot[0] + "foot")
                # the CoP relative to the sole (the estimate's sole is 1-3 mm off in the world); a foot rolling on
                # an edge (the true CoP on it) reads 1-4 mm inside: its tilt is not in the flat-foot estimate
                cop_errors.append(np.linalg.norm((c.cop - sole_est[:2]) - (t.cop - sole_true[:2])))
                checked += 1
    assert np.median(cop_errors) < 2e-3 and max(cop_errors) < 5e-3
    assert checked > 100


def test_estimator_keeps_the_last_stance_when_every_contact_breaks():
    """``keep_last_stance`` (default): the feet unloaded for 0.2 s break both contacts but stay pinned, so the
    estimate goes on from the legs' kinematics (within 2 mm of the truth) instead of the accelerometer."""
    from wpgen.estimation import FloatingBaseEstimator
    from wpgen.robot import load_robot

    rec = record_walk()
    observations = rec.observations["icub"]
    estimator = FloatingBaseEstimator(load_robot())
    estimator.reset(observations[0], rec.lfoot0, rec.rfoot0)
    for k, obs in enumerate(observations[1:300], start=1):
        if 100 <= k < 120:
            obs = dataclasses.replace(obs, lfoot_wrench=np.zeros(6), rfoot_wrench=np.zeros(6))
        state = estimator.update(obs)
        if 105 <= k < 120:
            assert not state.contacts["left"].active and not state.contacts["right"].active
            assert estimator.pinned, "a stance foot stays pinned"
            assert np.linalg.norm(state.com - rec.truth[k].com) < 0.002


def test_a_separate_tilt_time_constant_equal_to_the_yaw_one_changes_nothing():
    """``kinematic_tilt_time`` split from ``kinematic_orientation_time``: equal, the estimate is the single one's
    (to rounding); longer, the base tilt follows the gyro and the estimate still tracks (CoM within 2 mm RMS)."""
    from wpgen.estimation import EstimatorParams

    rec = record_walk()
    single, split = run_estimator(rec, "icub"), run_estimator(rec, "icub", EstimatorParams(kinematic_tilt_time=0.02))
    np.testing.assert_allclose([s.com for s in split["states"]], [s.com for s in single["states"]], atol=1e-9)
    slow = run_estimator(rec, "icub", EstimatorParams(kinematic_tilt_time=0.5))
    assert slow["com_rms"] <= 0.002 and slow["position_drift_per_m"] <= 0.01


def _turned_under_the_encoders(rec, start: float, duration: float, angle: float) -> list:
    """The icub observations of `rec` as if the robot had turned by `angle` [rad] about the vertical from `start`
    over `duration` [s] while its stance foot slid round on the floor: the IMU filter's orientation and the gyro
    see the turn, the encoders and the F/T do not."""
    import pinocchio as pin

    out = []
    for obs in rec.observations["icub"]:
        share = min(max((obs.t - start) / duration, 0.0), 1.0)
        w, x, y, z = obs.imu_quat_wxyz
        R = pin.utils.rpyToMatrix(0.0, 0.0, share * angle) @ pin.Quaternion(w, x, y, z).toRotationMatrix()
        q = pin.Quaternion(R).coeffs()  # x, y, z, w
        rate = angle / duration if 0.0 < obs.t - start < duration else 0.0
        gyro = obs.imu_gyro + rate * (R.T @ np.array([0.0, 0.0, 1.0]))  # the world's z in the IMU frame
        out.append(dataclasses.replace(obs, imu_quat_wxyz=np.array([q[3], q[0], q[1], q[2]]), imu_gyro=gyro))
    return out


def test_slip_gate_follows_a_stance_foot_that_turns_on_the_floor():
    """A turn the IMU sees and the legs do not (a stance foot sliding round): with ``slip_yaw_gate`` the
    estimated yaw follows it, less the gate; without, legged odometry holds the yaw where the feet were pinned."""
    from dataclasses import replace

    from wpgen.estimation import EstimatorParams, FloatingBaseEstimator
    from wpgen.robot import load_robot

    rec = record_walk()
    turn, start = 2.0 * DEG, 4.0
    observations = _turned_under_the_encoders(rec, start, 1.0, turn)
    robot = load_robot("icub")

    def final_yaw_change(params):
        estimator = FloatingBaseEstimator(robot, params)
        states = [estimator.reset(observations[0], rec.lfoot0, rec.rfoot0)]
        states += [estimator.update(obs) for obs in observations[1:]]
        before = next(s for s in states if s.t >= start - 0.01)
        yaw = lambda s: math.atan2(2 * (s.base_quat_wxyz[0] * s.base_quat_wxyz[3] + s.base_quat_wxyz[1] * s.base_quat_wxyz[2]),
                                   1 - 2 * (s.base_quat_wxyz[2] ** 2 + s.base_quat_wxyz[3] ** 2))
        truth_change = math.remainder(_truth_yaw(rec, states[-1].t) - _truth_yaw(rec, before.t), math.tau)
        return math.remainder(yaw(states[-1]) - yaw(before), math.tau) - truth_change, estimator

    gate = 0.001
    held, _ = final_yaw_change(EstimatorParams())
    followed, estimator = final_yaw_change(replace(EstimatorParams(), slip_yaw_gate=gate, slip_yaw_walk=0.002))
    assert abs(held) < 0.3 * DEG, math.degrees(held)
    assert estimator.slip_corrections > 0
    assert turn - 3 * gate - 0.3 * DEG < followed <= turn + 0.3 * DEG, math.degrees(followed)


def _truth_yaw(rec, t: float) -> float:
    m = min(rec.truth, key=lambda m: abs(m.t - t))
    w, x, y, z = m.base_quat_wxyz
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
