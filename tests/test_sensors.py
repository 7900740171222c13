"""The plant's sensor model (wpgen/sim/sensors.py): exact readings, presets, seeded noise, sample-and-hold."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest
from estimation_walk import STRAIGHT, record_walk

from wpgen.errors import InputError
from wpgen.robot import load_robot
from wpgen.robot_sensors import sensor_frames
from wpgen.sim.plant import MujocoPlant
from wpgen.sim.sensor_params import SensorParams, sensor_params
from wpgen.sim.sensors import SensorModel


@pytest.fixture(scope="module")
def plan():
    from wpgen.pipeline import plan_scenario
    from wpgen.scenario.validation import parse_scenario

    return plan_scenario(parse_scenario(STRAIGHT))


@pytest.fixture()
def walking_plant(plan):
    """A plant 1.4 s into the straight walk's playback (single support on the right foot), and the plan."""
    j = plan.joints
    plant = MujocoPlant(plan.robot, "position", plan.params["controller"])
    plant.start(j.base_position[0], j.base_quat_wxyz[0], j.q[0], plan.params["controller"].settle_time)
    for k in range(1, 141):
        plant.step_position(j.q[k - 1], j.q[k])
    return plant, j


def _model(plant, params, seed=0):
    return SensorModel(plant.robot, plant.model, plant.data, plant.index, params, seed, sensors=plant.sensors)


def test_presets():
    ideal = sensor_params("ideal")
    assert all(getattr(ideal, f.name) == 0.0 for f in dataclasses.fields(SensorParams))
    assert sensor_params("icub") == SensorParams()
    assert sensor_params("icub", {"encoder_noise": 2e-4}).encoder_noise == 2e-4
    with pytest.raises(InputError, match="not one of ideal, icub"):
        sensor_params("perfect")
    with pytest.raises(InputError, match="unknown parameter"):
        sensor_params("icub", {"gyro_noise": 1.0})


def test_sensor_frames_of_icub():
    frames = sensor_frames(load_robot())
    assert frames.imu == "root_link_ems_gyro_eb5"
    assert frames.feet["left"].frame == "l_foot_ft_sensor" and frames.feet["left"].link == "l_foot"
    assert frames.feet["left"].mass == pytest.approx(0.383, abs=1e-3)


def test_ideal_observation_is_the_truth(walking_plant):
    plant, j = walking_plant
    ideal, truth, reusing = (_model(plant, sensor_params("ideal")) for _ in range(3))
    for k in range(141, 171):
        observed, exact = ideal.observe(), truth.truth()
        given = reusing.observe(plant.truth())  # the plant's Measurement reused: the same readings
        for f in dataclasses.fields(observed):
            np.testing.assert_array_equal(getattr(observed, f.name), getattr(exact, f.name), err_msg=f.name)
            np.testing.assert_array_equal(getattr(given, f.name), getattr(exact, f.name), err_msg=f.name)
        plant.step_position(j.q[k - 1], j.q[k])


def test_exact_readings_match_the_state(walking_plant):
    """IMU pose and rate from Pinocchio FK of MuJoCo's base; F/T = floor wrench less the foot's weight."""
    plant, _ = walking_plant
    robot = plant.robot
    obs = _model(plant, sensor_params("ideal")).truth()
    m = plant.truth()
    q = robot.q_from_joints(m.base_position, m.base_quat_wxyz[[1, 2, 3, 0]], m.q)
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    R_wi = data.oMf[robot.frame_id("root_link_ems_gyro_eb5")].rotation
    R_obs = pin.Quaternion(*obs.imu_quat_wxyz).toRotationMatrix()
    assert np.linalg.norm(pin.log3(R_obs.T @ R_wi)) < 1e-9
    R_bi = robot.model.frames[robot.frame_id("root_link_ems_gyro_eb5")].placement.rotation
    np.testing.assert_allclose(obs.imu_gyro, R_bi.T @ m.base_velocity[3:], atol=1e-9)
    for foot, wrench in (("left", obs.lfoot_wrench), ("right", obs.rfoot_wrench)):
        R_ws = data.oMf[robot.frame_id(f"{foot[0]}_foot_ft_sensor")].rotation
        force = R_ws @ wrench[:3]
        mass = sensor_frames(robot).feet[foot].mass
        contact = m.contacts[foot].force
        # a foot in the air: only its own weight and inertia; a stance foot: the floor's force less 3.8 N
        np.testing.assert_allclose(force, contact + mass * np.array([0, 0, -9.81]), atol=2.0)
    assert m.contacts["right"].fz > 300.0 and m.contacts["left"].fz == 0.0  # single support


def test_accelerometer_is_the_imu_point_acceleration(walking_plant):
    """Specific force + g = the IMU origin's velocity change over the last tick (Pinocchio, from MuJoCo's state)."""
    plant, j = walking_plant
    robot = plant.robot
    model = _model(plant, sensor_params("ideal"))
    data = robot.model.createData()
    fid = robot.frame_id("root_link_ems_gyro_eb5")

    def imu_velocity():
        m = plant.truth()
        R = pin.Quaternion(*m.base_quat_wxyz).toRotationMatrix()
        q = robot.q_from_joints(m.base_position, m.base_quat_wxyz[[1, 2, 3, 0]], m.q)
        v = np.concatenate([R.T @ m.base_velocity[:3], m.base_velocity[3:], m.v])
        pin.forwardKinematics(robot.model, data, q, v)
        return np.array(pin.getFrameVelocity(robot.model, data, fid, pin.LOCAL_WORLD_ALIGNED).linear)

    first = model.truth()
    R0 = pin.Quaternion(*first.imu_quat_wxyz).toRotationMatrix()
    np.testing.assert_allclose(R0 @ first.imu_acc, [0.0, 0.0, 9.81], atol=1e-12)  # first read: at rest
    v_prev, largest = imu_velocity(), 0.0
    for k in range(141, 171):  # through the left foot's landing
        plant.step_position(j.q[k - 1], j.q[k])
        obs = model.truth()
        v_now = imu_velocity()
        a_world = pin.Quaternion(*obs.imu_quat_wxyz).toRotationMatrix() @ obs.imu_acc + np.array([0, 0, -9.81])
        np.testing.assert_allclose(a_world, (v_now - v_prev) / 0.01, atol=1e-6)
        largest = max(largest, float(np.linalg.norm(a_world)))
        v_prev = v_now
    assert largest > 0.5  # it did accelerate


def test_same_seed_same_noise_other_seed_other_noise(walking_plant):
    plant, _ = walking_plant
    icub = sensor_params("icub")
    a, b, c = _model(plant, icub, 7).observe(), _model(plant, icub, 7).observe(), _model(plant, icub, 8).observe()
    for f in dataclasses.fields(a):
        np.testing.assert_array_equal(getattr(a, f.name), getattr(b, f.name))
        if f.name != "t":
            assert not np.array_equal(getattr(a, f.name), getattr(c, f.name)), f.name


def test_icub_noise_levels_on_a_walk():
    """Encoder noise 1e-4 rad; a constant F/T offset per run; IMU tilt offset 0.5 deg class; yaw not the world's."""
    rec = record_walk()
    ideal, icub = rec.observations["ideal"], rec.observations["icub"]
    dq = np.array([o.q - i.q for o, i in zip(icub, ideal)])
    assert np.std(dq) == pytest.approx(1e-4, rel=0.05)
    ft = np.array([o.lfoot_wrench - i.lfoot_wrench for o, i in zip(icub, ideal)])
    assert np.all(np.std(ft[:, :3], axis=0) == pytest.approx(0.25, rel=0.1))
    assert np.linalg.norm(np.mean(ft[:, :3], axis=0)) > 0.5  # the offset, drawn once
    tilt, yaw = [], []
    for o, i in zip(icub, ideal):
        Ro, Ri = (pin.Quaternion(*x.imu_quat_wxyz).toRotationMatrix() for x in (o, i))
        tilt.append(math.acos(np.clip((Ro.T @ [0, 0, 1]) @ (Ri.T @ [0, 0, 1]), -1, 1)))
        E = Ro @ Ri.T
        yaw.append(math.atan2(E[1, 0], E[0, 0]))
    assert 0.0 < np.mean(tilt) < math.radians(2.0)
    assert abs(np.mean(yaw) - SensorParams().imu_yaw_offset) < 0.05


def test_sample_and_hold(walking_plant):
    plant, j = walking_plant
    params = dataclasses.replace(sensor_params("ideal"), imu_period=0.02, ft_period=0.03)
    model = _model(plant, params)
    readings = []
    for k in range(141, 153):
        readings.append(model.observe())
        plant.step_position(j.q[k - 1], j.q[k])
    gyro = [r.imu_gyro for r in readings]
    ft = [r.lfoot_wrench for r in readings]
    q = [r.q for r in readings]
    for i in range(0, 12, 2):
        np.testing.assert_array_equal(gyro[i], gyro[i + 1])
        assert not np.array_equal(gyro[i + 1], gyro[(i + 2) % 12])
    for i in range(0, 12, 3):
        np.testing.assert_array_equal(ft[i], ft[i + 2])
    assert all(not np.array_equal(q[i], q[i + 1]) for i in range(11))  # encoders: every read
