"""Whole-body IK: checked by an independent forward kinematics of the full URDF (as check_run.py does)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest
from ik_fixtures import synthetic_walk

from wpgen.errors import InfeasibleError, InputError, WpgenError
from wpgen.ik import UnreachableTargetError, solve_trajectory, standing_configuration
from wpgen.params import IkParams, build_params
from wpgen.planner.types import ContactSchedule
from wpgen.robot import load_robot
from wpgen.timing import Timings

FK_TOL = 1e-3  # [m] the accuracy goal
ANGLE_TOL = 0.01  # [rad]


@pytest.fixture(scope="module")
def robot():
    return load_robot("icub")


@pytest.fixture(scope="module")
def params(robot):
    return build_params(IkParams, robot.defaults["ik"])


@pytest.fixture(scope="module")
def urdf_model(robot):
    """The full URDF (every joint, unlisted ones at 0 rad), loaded by plain Pinocchio, not by wpgen."""
    return pin.buildModelFromUrdf(str(robot.urdf_path), pin.JointModelFreeFlyer())


def wrap(angle):
    return (np.asarray(angle) + math.pi) % (2 * math.pi) - math.pi


def forward_kinematics(model, trajectory):
    """(CoM (N, 3), {frame: (N, 4, 4)}) of every sample of `trajectory`, by independent FK."""
    data = model.createData()
    index = [model.joints[model.getJointId(name)].idx_q for name in trajectory.joints]
    frames = {name: model.getFrameId(name) for name in ("l_sole", "r_sole", "chest")}
    com = np.empty((len(trajectory.t), 3))
    poses = {name: np.empty((len(trajectory.t), 4, 4)) for name in frames}
    for k in range(len(trajectory.t)):
        q = pin.neutral(model)
        q[:3] = trajectory.base_position[k]
        w, x, y, z = trajectory.base_quat_wxyz[k]
        q[3:7] = [x, y, z, w]
        q[index] = trajectory.q[k]
        com[k] = pin.centerOfMass(model, data, q)
        pin.updateFramePlacements(model, data)
        for name, fid in frames.items():
            poses[name][k] = data.oMf[fid].homogeneous
    return com, poses


def sole_errors(poses, planned):
    """(position error (N,) [m], orientation angle error (N,) [rad]) of sole poses vs planned (x, y, z, yaw)."""
    position = np.linalg.norm(poses[:, :3, 3] - planned[:, :3], axis=1)
    angle = np.empty(len(planned))
    for k, (T, pose) in enumerate(zip(poses, planned)):
        R_target = pin.rpy.rpyToMatrix(0.0, 0.0, float(pose[3]))
        angle[k] = np.linalg.norm(pin.log3(R_target.T @ T[:3, :3]))
    return position, angle


def joint_bounds(model, joints):
    ids = [model.getJointId(name) for name in joints]
    lower = np.array([model.lowerPositionLimit[model.joints[j].idx_q] for j in ids])
    upper = np.array([model.upperPositionLimit[model.joints[j].idx_q] for j in ids])
    speed = np.array([model.velocityLimit[model.joints[j].idx_v] for j in ids])
    return lower, upper, speed


@pytest.fixture(scope="module")
def turning_walk(robot, params):
    schedule, com = synthetic_walk(6, step_length=0.1, turn=0.15)
    timings = Timings()
    progress = []
    trajectory = solve_trajectory(
        robot, schedule, com, params, timings=timings, on_progress=lambda done, total: progress.append((done, total))
    )
    return schedule, com, trajectory, timings, progress


def test_fk_reproduces_planned_com_and_soles(turning_walk, urdf_model):
    schedule, com, trajectory, _, _ = turning_walk
    fk_com, poses = forward_kinematics(urdf_model, trajectory)
    com_error = np.linalg.norm(fk_com - com.com, axis=1)
    left, left_angle = sole_errors(poses["l_sole"], schedule.lfoot)
    right, right_angle = sole_errors(poses["r_sole"], schedule.rfoot)
    assert com_error.max() <= FK_TOL and left.max() <= FK_TOL and right.max() <= FK_TOL
    assert left_angle.max() <= ANGLE_TOL and right_angle.max() <= ANGLE_TOL
    # The reported residuals are what the independent FK measures (no silently bad trajectory).
    for key, measured in (("com", com_error), ("lfoot", left), ("rfoot", right), ("lfoot_orientation", left_angle)):
        np.testing.assert_allclose(trajectory.residuals[key], measured, atol=1e-9)
        assert trajectory.stats["max"][key] == pytest.approx(measured.max(), abs=1e-9)


def test_feet_stay_flat_and_chest_upright_facing_the_feet(turning_walk, urdf_model):
    schedule, _, trajectory, _, _ = turning_walk
    _, poses = forward_kinematics(urdf_model, trajectory)
    for frame in ("l_sole", "r_sole"):
        assert np.abs(poses[frame][:, 2, :3] - [0.0, 0.0, 1.0]).max() < 1e-4  # sole z axis vertical
    chest = poses["chest"][:, :3, :3]
    # iCub's chest frame: y axis up, z axis forward (the robot's +x at yaw 0).
    up_tilt = np.arccos(np.clip(chest[:, 2, 1], -1.0, 1.0))
    heading = np.arctan2(chest[:, 1, 2], chest[:, 0, 2])
    feet_yaw = schedule.lfoot[:, 3] + 0.5 * wrap(schedule.rfoot[:, 3] - schedule.lfoot[:, 3])
    assert up_tilt.max() < math.radians(3.0)
    assert np.abs(wrap(heading - feet_yaw)).max() < math.radians(3.0)
    assert schedule.lfoot[-1, 3] > 0.8  # the walk did turn (6 x 0.15 rad)


def test_joint_position_and_speed_limits_hold(turning_walk, urdf_model):
    _, _, trajectory, _, _ = turning_walk
    lower, upper, speed = joint_bounds(urdf_model, trajectory.joints)
    assert (trajectory.q >= lower - 1e-9).all() and (trajectory.q <= upper + 1e-9).all()
    q_speed = np.abs(np.diff(trajectory.q, axis=0)) / 0.01
    assert (q_speed <= speed + 1e-6).all()


def test_active_joint_limit_is_respected_while_tasks_are_met(robot, params, urdf_model):
    """Long steps at a low CoM drive an ankle onto its limit; the IK holds it there and still meets the tasks."""
    schedule, com = synthetic_walk(3, step_length=0.17, com_height=0.48)
    trajectory = solve_trajectory(robot, schedule, com, params)
    lower, upper, _ = joint_bounds(urdf_model, trajectory.joints)
    margin = np.minimum(trajectory.q - lower, upper - trajectory.q)
    assert margin.min() >= -1e-9
    assert margin.min() < 1e-6  # a limit was active, so the constraint mattered
    fk_com, poses = forward_kinematics(urdf_model, trajectory)
    assert np.linalg.norm(fk_com - com.com, axis=1).max() <= FK_TOL
    assert sole_errors(poses["l_sole"], schedule.lfoot)[0].max() <= FK_TOL


def test_same_input_gives_byte_identical_output(robot, params, turning_walk):
    schedule, com, first, _, _ = turning_walk
    second = solve_trajectory(robot, schedule, com, params)
    for name in ("base_position", "base_quat_wxyz", "q"):
        assert getattr(first, name).tobytes() == getattr(second, name).tobytes()


def test_unreachable_com_height_is_reported_at_start(robot, params):
    schedule, com = synthetic_walk(1, com_height=0.60)  # straight legs reach 0.546 m
    with pytest.raises(UnreachableTargetError) as info:
        solve_trajectory(robot, schedule, com, params)
    error = info.value
    assert isinstance(error, InfeasibleError) and error.stage == "ik" and error.t == 0.0
    assert error.task == "com" and "CoM position error" in str(error) and "target unreachable" in str(error)
    assert str(error).startswith("ik at t=0.00 s")


@pytest.mark.parametrize(("foot", "side", "outwards"), [("lfoot", "left", 1.0), ("rfoot", "right", -1.0)])
def test_unreachable_foot_mid_walk_names_time_and_foot(robot, params, foot, side, outwards):
    schedule, com = synthetic_walk(2)
    poses = getattr(schedule, foot).copy()
    poses[150:, 1] += outwards * 0.4  # the foot jumps 40 cm outwards at t = 1.50 s
    with pytest.raises(UnreachableTargetError) as info:
        solve_trajectory(robot, dataclasses.replace(schedule, **{foot: poses}), com, params)
    assert info.value.t == pytest.approx(1.50) and str(info.value).startswith("ik at t=1.50 s")
    assert info.value.task == foot and f"{side} sole position error" in str(info.value)
    assert getattr(info.value.errors, foot) > 0.3  # how far out of reach, with the other tasks met


def test_unknown_backend_is_an_input_error(robot):
    lfoot, rfoot, com_world = np.array([0, 0.07, 0, 0]), np.array([0, -0.07, 0, 0]), np.array([0.03, 0, 0.52])
    with pytest.raises(InputError, match="unknown backend 'ipopt'; available: placo"):
        standing_configuration(robot, lfoot, rfoot, com_world, IkParams(backend="ipopt"))


def test_standing_configuration_is_the_first_sample(robot, params, turning_walk, urdf_model):
    schedule, com, trajectory, _, _ = turning_walk
    base, quat, q = standing_configuration(robot, schedule.lfoot[0], schedule.rfoot[0], com.com[0], params)
    assert base.tobytes() == trajectory.base_position[0].tobytes()
    assert quat.tobytes() == trajectory.base_quat_wxyz[0].tobytes()
    assert q.tobytes() == trajectory.q[0].tobytes()


def test_standing_configuration_on_rotated_feet(robot, urdf_model):
    yaw = 0.6
    c, s = math.cos(yaw), math.sin(yaw)
    centre = np.array([1.0, -0.5])
    lfoot = np.array([*(centre + 0.07 * np.array([-s, c])), 0.0, yaw])
    rfoot = np.array([*(centre - 0.07 * np.array([-s, c])), 0.0, yaw])
    com_world = np.array([*(centre + 0.02 * np.array([c, s])), 0.5])
    base, quat, q = standing_configuration(robot, lfoot, rfoot, com_world)
    data = urdf_model.createData()
    config = pin.neutral(urdf_model)
    config[:3], config[3:7] = base, [quat[1], quat[2], quat[3], quat[0]]
    for name, value in zip(robot.joints, q):
        config[urdf_model.joints[urdf_model.getJointId(name)].idx_q] = value
    assert np.linalg.norm(pin.centerOfMass(urdf_model, data, config) - com_world) <= FK_TOL
    pin.updateFramePlacements(urdf_model, data)
    for frame, pose in (("l_sole", lfoot), ("r_sole", rfoot)):
        T = data.oMf[urdf_model.getFrameId(frame)]
        assert np.linalg.norm(T.translation - pose[:3]) <= FK_TOL
        assert np.linalg.norm(pin.log3(pin.rpy.rpyToMatrix(0, 0, yaw).T @ T.rotation)) <= ANGLE_TOL
    base_yaw = pin.rpy.matrixToRpy(pin.Quaternion(*quat).toRotationMatrix())[2]  # root_link faces -x: yaw + pi
    assert abs(wrap(base_yaw - (yaw + math.pi))) < 0.05


def test_timings_progress_and_stats(robot, turning_walk):
    schedule, _, trajectory, timings, progress = turning_walk
    n = len(schedule)
    assert timings.summary()["ik"]["count"] == n
    assert progress[-1] == (n, n) and all(total == n for _, total in progress)
    assert trajectory.q.shape == (n, 23) and trajectory.joints == robot.joints
    assert trajectory.stats["iterations"]["max"] <= IkParams().max_iterations
    assert trajectory.stats["joint_speed_limit_ratio_max"] <= 1.0 + 1e-9
    assert np.allclose(np.linalg.norm(trajectory.base_quat_wxyz, axis=1), 1.0)


def test_mismatched_inputs_are_refused(robot, params):
    schedule, com = synthetic_walk(1)
    shorter = ContactSchedule(
        t=schedule.t[:-5],
        lfoot=schedule.lfoot[:-5],
        rfoot=schedule.rfoot[:-5],
        lfoot_contact=schedule.lfoot_contact[:-5],
        rfoot_contact=schedule.rfoot_contact[:-5],
        left_load=schedule.left_load[:-5],
        zmp_ref=schedule.zmp_ref[:-5],
    )
    with pytest.raises(WpgenError, match="does not match the contact schedule"):
        solve_trajectory(robot, shorter, com, params)
