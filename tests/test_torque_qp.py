"""The torque QP (paper III-C) and the state -> Pinocchio conversion it runs on, checked against MuJoCo."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from torque_fixtures import reference_at

from wpgen.bench.torque import play_run
from wpgen.control.contacts import contact_rows
from wpgen.control.dynamics import FEET
from wpgen.control.qp import QpResult
from wpgen.control.state import pinocchio_state
from wpgen.control.torque_qp import TorqueQp
from wpgen.control.torque_types import FootReference
from wpgen.params import GRAVITY, ControllerParams, build_params
from wpgen.pipeline import plan_to_folder
from wpgen.robot import load_robot
from wpgen.scenario import load_scenario
from wpgen.sim.measure import Sensors
from wpgen.sim.mujoco_model import load_scene, mujoco_index, standing_state, use_actuators

LOADED = {"left": 160.0, "right": 160.0}
"""Measured normal forces of a robot standing on both feet [N]."""


@pytest.fixture(scope="module")
def robot():
    return load_robot("icub")


@pytest.fixture(scope="module")
def mj_model(robot):
    model = load_scene(robot)
    use_actuators(model, "torque")
    return model


@pytest.fixture(scope="module")
def index(robot, mj_model):
    return mujoco_index(robot, mj_model)


@pytest.fixture(scope="module")
def params(robot):
    return build_params(ControllerParams, robot.defaults["controller"])


@pytest.fixture()
def controller(robot, params):
    return TorqueQp(robot, params)


def measure(mj_model, data, index):
    """The sensors' reading of ``data`` (kinematics recomputed)."""
    return Sensors(mj_model, data, index).read()


@pytest.fixture(scope="module")
def standing(robot, mj_model, index):
    """(q, v) of the robot standing still in MuJoCo, Pinocchio conventions."""
    data = mujoco.MjData(mj_model)
    data.qpos[:] = standing_state(robot, mj_model)
    mujoco.mj_forward(mj_model, data)
    return pinocchio_state(measure(mj_model, data, index))


def forward_accelerations(controller: TorqueQp, q: np.ndarray, v: np.ndarray, command) -> np.ndarray:
    """nu_dot from the command by Pinocchio's ABA (armature in the model, damping as a force), not from the QP."""
    model, data = controller.dynamics.model, controller.dynamics.model.createData()
    terms = controller.dynamics.compute(q, v)
    force = np.zeros(model.nv)
    force[6:] = command.tau
    for foot in FEET:  # world wrench at the contact point = world-aligned Jacobian transpose
        force += terms.feet[foot].jacobian.T @ command.wrenches[foot]
    return pin.aba(model, data, q, v, force - controller.dynamics.damping * v)


# ----------------------------------------------------------------- state conversion


def random_mujoco_state(robot, mj_model, index, rng) -> mujoco.MjData:
    data = mujoco.MjData(mj_model)
    data.qpos[:] = standing_state(robot, mj_model)
    data.qpos[index.qpos] += rng.normal(0.0, 0.3, len(robot.joints))
    quat = rng.normal(size=4)
    data.qpos[index.base_qpos : index.base_qpos + 3] = rng.normal(size=3)
    data.qpos[index.base_qpos + 3 : index.base_qpos + 7] = quat / np.linalg.norm(quat)
    data.qvel[:] = rng.normal(size=mj_model.nv)
    mujoco.mj_forward(mj_model, data)
    return data


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_state_conversion_matches_mujoco_mass_matrix_bias_and_com(robot, mj_model, index, controller, seed):
    data = random_mujoco_state(robot, mj_model, index, np.random.default_rng(seed))
    q, v = pinocchio_state(measure(mj_model, data, index))
    terms = controller.dynamics.compute(q, v)
    order = np.r_[index.base_qvel + np.arange(6), index.qvel]  # MuJoCo dofs in Pinocchio's order
    M_mj = np.zeros((mj_model.nv, mj_model.nv))
    mujoco.mj_fullM(mj_model, data, M_mj)
    M_mj = M_mj[np.ix_(order, order)]
    R = pin.Quaternion(q[3:7]).toRotationMatrix()
    T = np.eye(mj_model.nv)  # qvel = T v
    T[:3, :3] = R
    T_dot_v = np.zeros(mj_model.nv)
    T_dot_v[:3] = R @ np.cross(v[3:6], v[:3])
    np.testing.assert_allclose(T.T @ M_mj @ T, terms.mass_matrix, atol=1e-5)
    # h_pin = T^T (h_mj + M_mj T' v); MuJoCo's damping is a passive force, Pinocchio's h here includes it.
    h_mj = data.qfrc_bias[order] - data.qfrc_passive[order]
    np.testing.assert_allclose(T.T @ (h_mj + M_mj @ T_dot_v), terms.bias, atol=2e-4)
    np.testing.assert_allclose(terms.com, data.subtree_com[index.base_body], atol=1e-6)
    np.testing.assert_allclose(T.T @ data.qvel[order], v, atol=1e-12)


def test_state_conversion_gives_mujocos_base_pose_and_twist(robot, mj_model, index):
    data = random_mujoco_state(robot, mj_model, index, np.random.default_rng(3))
    q, v = pinocchio_state(measure(mj_model, data, index))
    b, bv = index.base_qpos, index.base_qvel
    np.testing.assert_array_equal(q[3:7], np.r_[data.qpos[b + 4 : b + 7], data.qpos[b + 3]])  # (x, y, z, w)
    np.testing.assert_array_equal(q[7:], data.qpos[index.qpos])
    model = robot.model
    pin_data = model.createData()
    pin.forwardKinematics(model, pin_data, q, v)
    np.testing.assert_allclose(pin_data.oMi[1].translation, data.xpos[index.base_body], atol=1e-12)
    np.testing.assert_allclose(pin_data.oMi[1].rotation, data.xmat[index.base_body].reshape(3, 3), atol=1e-12)
    world = pin.getVelocity(model, pin_data, 1, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    np.testing.assert_allclose(world.linear, data.qvel[bv : bv + 3], atol=1e-12)  # world linear velocity
    np.testing.assert_allclose(v[3:6], data.qvel[bv + 3 : bv + 6], atol=0.0)  # base-frame angular velocity
    np.testing.assert_array_equal(v[6:], data.qvel[index.qvel])


def test_drifts_are_the_derivatives_of_the_task_velocities(controller, standing):
    q0, _ = standing
    rng = np.random.default_rng(4)
    q = pin.integrate(controller.dynamics.model, q0, rng.normal(0.0, 0.2, controller.nv))
    v = rng.normal(size=controller.nv)
    eps = 1e-6
    now = controller.dynamics.compute(q, v)
    later = controller.dynamics.compute(pin.integrate(controller.dynamics.model, q, eps * v), v)
    np.testing.assert_allclose((later.com_vel - now.com_vel) / eps, now.com_drift, atol=1e-4)
    for foot in FEET:
        np.testing.assert_allclose((later.feet[foot].velocity - now.feet[foot].velocity) / eps,
                                   now.feet[foot].drift, atol=1e-4)


def test_contact_frames_are_at_the_bottom_of_the_foot_boxes(controller, standing):
    terms = controller.dynamics.compute(*standing)
    assert controller.dynamics.depth == pytest.approx(-0.0105, abs=1e-6)
    for foot in FEET:
        assert terms.feet[foot].position[2] == pytest.approx(-0.0105, abs=1e-4)  # the floor of scene.xml


# ----------------------------------------------------------------- the QP at one state


def test_standing_forces_carry_the_weight_within_the_cone_and_the_cop_bounds(robot, params, controller, standing):
    q, v = standing
    command = controller.solve(q, v, reference_at(controller, q, v), LOADED)
    assert command.status == "solved" and not command.fallback
    assert command.contacts == {"left": True, "right": True}
    total = command.wrenches["left"] + command.wrenches["right"]
    assert total[2] == pytest.approx(robot.mass * GRAVITY, abs=1e-2)
    np.testing.assert_allclose(total[:2], 0.0, atol=1e-2)
    terms = controller.dynamics.compute(q, v)
    for foot in FEET:
        R = terms.feet[foot].rotation
        local = np.concatenate([R.T @ command.wrenches[foot][:3], R.T @ command.wrenches[foot][3:]])
        rows = contact_rows(robot.soles[foot], params.friction, params.torsional_friction, params.fz_min,
                            params.torque_cop_margin)
        assert rows.slack(local).min() > -1e-6
        fx, fy, fz, mx, my, _ = local
        assert fz >= params.fz_min - 1e-6 and np.hypot(fx, fy) <= np.sqrt(2) * params.friction * fz
        sole = robot.soles[foot].shrunk(params.torque_cop_margin)
        assert sole.x_min - 1e-9 <= -my / fz <= sole.x_max + 1e-9 and sole.y_min - 1e-9 <= mx / fz <= sole.y_max + 1e-9
    assert np.all(np.abs(command.tau) <= controller.tau_max + 1e-9)


def test_task_equalities_hold_at_the_solution(controller, standing):
    q, v = standing
    rng = np.random.default_rng(5)
    v = v + np.r_[np.zeros(6), rng.normal(0.0, 0.05, controller.nj)]
    ref = reference_at(controller, q, np.zeros_like(v), com=reference_at(controller, q, v).com + [0.002, -0.001, 0.0],
                       com_acc=np.array([0.1, -0.2, 0.05]))
    command = controller.solve(q, v, ref, LOADED)
    assert command.status == "solved"
    nu_dot = forward_accelerations(controller, q, v, command)
    np.testing.assert_allclose(nu_dot, command.nu_dot, atol=1e-6)
    terms = controller.dynamics.compute(q, v)
    p = controller.params
    com_ref = ref.com_acc + p.torque_com_kd * (ref.com_vel - terms.com_vel) + p.torque_com_kp * (ref.com - terms.com)
    np.testing.assert_allclose(terms.com_jacobian @ nu_dot + terms.com_drift, com_ref, atol=1e-6)
    tasks = controller.task_rows(terms, ref, command.contacts, q[7:], v[6:])
    for foot in FEET:  # contact: small PD towards the plan (the reference is the measured pose: damping only)
        frame = terms.feet[foot]
        acc = frame.jacobian @ nu_dot + frame.drift
        np.testing.assert_allclose(acc, -p.torque_contact_kd * frame.velocity, atol=1e-6)
        np.testing.assert_allclose(frame.jacobian @ nu_dot, tasks[foot].r, atol=1e-6)


def test_a_swinging_foot_carries_no_force_and_follows_its_acceleration(robot, controller, standing):
    q, v = standing
    terms = controller.dynamics.compute(q, v)
    # ZMP over the right sole: c_ddot = g / z (c - p) puts the table-cart ZMP at p.
    zmp = terms.feet["right"].position[:2] + [0.0265, 0.0]
    com_acc = np.r_[GRAVITY / terms.com[2] * (terms.com[:2] - zmp), 0.0]
    base = reference_at(controller, q, v)
    lift = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    ref = reference_at(controller, q, v, com_acc=com_acc, left_load=0.0,
                       left=FootReference(pose=base.left.pose, acceleration=lift, contact=False))
    command = controller.solve(q, v, ref, {"left": 0.0, "right": 320.0})
    assert command.status == "solved"
    assert command.contacts == {"left": False, "right": True}
    np.testing.assert_array_equal(command.wrenches["left"], np.zeros(6))
    nu_dot = forward_accelerations(controller, q, v, command)
    left = terms.feet["left"]
    np.testing.assert_allclose(left.jacobian @ nu_dot + left.drift, lift, atol=1e-6)
    assert command.wrenches["right"][2] == pytest.approx(robot.mass * GRAVITY, rel=1e-6)


def test_a_foot_whose_plan_and_force_disagree_is_relaxed_into_the_cost(controller, standing):
    q, v = standing
    base = reference_at(controller, q, v)
    early = reference_at(controller, q, v, right=FootReference(pose=base.right.pose, contact=False))
    command = controller.solve(q, v, early, LOADED)  # planned swing, but the floor pushes: touching down early
    assert command.strict == {"com": True, "left": True, "right": False}
    assert command.contacts == {"left": True, "right": False} and command.status == "solved"
    late = controller.solve(q, v, base, {"left": 160.0, "right": 0.5})  # planned down, not loaded: late
    assert late.strict == {"com": True, "left": True, "right": False}
    assert late.contacts == {"left": True, "right": False}
    rows = controller.task_rows(controller.dynamics.compute(q, v), base, late.contacts, q[7:], v[6:])
    right = controller.dynamics.compute(q, v).feet["right"]
    # aimed touchdown_depth below the floor: the task asks the foot down
    assert (rows["right"].r + right.drift)[2] == pytest.approx(
        -controller.params.torque_feet_kp[2] * controller.params.torque_touchdown_depth, rel=1e-6)


def test_the_contact_force_threshold_is_a_controller_parameter(robot, params, controller, standing):
    q, v = standing
    light = {"left": 160.0, "right": 5.0}  # the right foot touches with 5 N
    assert controller.solve(q, v, reference_at(controller, q, v), light).contacts == {"left": True, "right": True}
    strict = TorqueQp(robot, dataclasses.replace(params, contact_force_min=20.0))
    command = strict.solve(q, v, reference_at(strict, q, v), light)
    assert command.contacts == {"left": True, "right": False} and command.strict["right"] is False


def test_an_infeasible_stack_falls_back_to_relaxed_tasks_then_to_the_last_torque(controller, standing, monkeypatch):
    q, v = standing
    impossible = reference_at(controller, q, v, com_acc=np.array([30.0, 0.0, 0.0]))  # far beyond friction
    command = controller.solve(q, v, impossible, LOADED)
    assert command.status == "relaxed" and command.fallback
    assert command.strict == {"com": False, "left": False, "right": False}
    assert np.all(np.isfinite(command.tau)) and np.all(np.abs(command.tau) <= controller.tau_max + 1e-9)
    good = controller.solve(q, v, reference_at(controller, q, v), LOADED)
    failed = QpResult(x=np.full(controller.nj + 12, np.nan), status="NumericalError", iterations=0, solve_time=0.0)
    monkeypatch.setattr(controller, "_solve", lambda problem: failed)
    held = controller.solve(q, v, reference_at(controller, q, v), LOADED)
    assert held.status == "held" and held.fallback
    np.testing.assert_array_equal(held.tau, good.tau)
    stats = controller.statistics()["counts"]
    assert stats["relaxed"] == 1 and stats["held"] == 1 and stats["failed:NumericalError"] == 2


def test_updating_clarabel_gives_the_solution_of_a_fresh_solver(robot, params, standing):
    q, v = standing
    with_clarabel = dataclasses.replace(params, torque_qp_backend="clarabel")
    controller = TorqueQp(robot, with_clarabel)
    rebuilt = TorqueQp(robot, with_clarabel, rebuild=True)
    for com_acc in ([0.0, 0.0, 0.0], [0.2, -0.1, 0.0], [-0.3, 0.2, 0.1]):
        ref = reference_at(controller, q, v, com_acc=np.array(com_acc))
        np.testing.assert_allclose(controller.solve(q, v, ref, LOADED).tau, rebuilt.solve(q, v, ref, LOADED).tau,
                                   atol=1e-5)
    assert controller.statistics()["structures"] == 1


# ----------------------------------------------------------------- closed loop in MuJoCo


def test_stands_two_seconds_in_mujoco_under_torque_control(robot, mj_model, index, controller):
    data = mujoco.MjData(mj_model)
    data.qpos[:] = standing_state(robot, mj_model)
    mujoco.mj_forward(mj_model, data)
    sensors = Sensors(mj_model, data, index)
    q, v = pinocchio_state(sensors.read())
    ref = reference_at(controller, q, v, posture=robot.nominal_posture.copy())
    motors = index.motor_actuators
    steps_per_tick = round(controller.dt / mj_model.opt.timestep)
    errors = []
    for step in range(round(2.0 / mj_model.opt.timestep)):
        if step % steps_per_tick == 0:  # QP at 100 Hz, torque held between ticks, physics at 1 kHz
            measurement = sensors.read()
            errors.append(np.linalg.norm(measurement.com - ref.com))
            q, v = pinocchio_state(measurement)
            command = controller.solve(q, v, ref, {foot: c.fz for foot, c in measurement.contacts.items()})
            assert np.all(np.isfinite(command.tau))
            data.ctrl[motors] = command.tau
        mujoco.mj_step(mj_model, data)
    assert np.all(np.isfinite(data.qpos))
    assert max(errors) < 1e-3
    assert controller.statistics()["counts"] == {"solved": len(errors)}


def test_walks_the_first_step_of_straight_yaml_in_mujoco(tmp_path):
    run, _ = plan_to_folder(load_scenario(Path(__file__).parent.parent / "scenarios" / "straight.yaml"), tmp_path / "run")
    result = play_run(run, duration=2.0)  # the left foot lifts at 0.82 s and lands at 1.42 s
    assert not result.fell
    assert result.com_rms < 1e-3 and result.landing_max < 2e-3
    assert result.counts == {"solved": 200}


def test_joint_limits_brake_a_joint_heading_for_its_stop(robot, params, standing):
    """``torque_joint_limits``: the torso roll 0.05 rad from its stop and turning towards it at 3 rad/s (as the
    pushed torso of issue 19) is given a joint acceleration within the bounds of wpgen.control.joint_limits, i.e.
    braking; without the option the QP lets it go on."""
    from wpgen.control.joint_limits import acceleration_bounds

    q, v = standing[0].copy(), standing[1].copy()
    j = robot.joints.index("torso_roll")
    q[7 + j] = -0.524 + 0.05
    v[6 + j] = -3.0
    limited = TorqueQp(robot, dataclasses.replace(params, torque_joint_limits=True))
    free = TorqueQp(robot, params)
    ref = reference_at(free, q, v)
    a_min, a_max = acceleration_bounds(q[7:], v[6:], *limited.joint_range, params.torque_qp_period,
                                       params.torque_joint_braking, params.torque_joint_limit_margin)
    assert a_min[j] > 0.0  # it must brake
    braked = limited.solve(q, v, ref, LOADED)
    assert braked.status in ("solved", "relaxed")
    assert a_min[j] - 1e-6 <= braked.nu_dot[6 + j] <= a_max[j] + 1e-6
    assert free.solve(q, v, ref, LOADED).nu_dot[6 + j] < a_min[j]


def test_a_references_cop_margin_replaces_the_controllers(robot, params, controller, standing):
    """``TorqueReference.cop_margin`` (a push recovery's ``step_adjustment_sole_margin``): the contact rows of that
    margin, cached apart from the controller's own."""
    q, v = standing
    A_own, *_ = controller._inequalities(("left", "right"))
    A_edge, *_ = controller._inequalities(("left", "right"), 0.0)
    np.testing.assert_array_equal(A_own != 0.0, A_edge != 0.0)  # one sparsity: the backends' structures hold
    sole = robot.soles["right"]
    fz = 150.0
    on_edge = np.array([0.0, 0.0, fz, sole.y_min * fz, 0.0, 0.0])  # CoP on the sole's -y edge: m_x / f_z = y_min
    own = controller._contact_by_margin[params.torque_cop_margin]["right"]
    edge = controller._contact_by_margin[0.0]["right"]
    assert own.slack(on_edge).min() < -1e-3 and edge.slack(on_edge).min() > -1e-9
    command = controller.solve(q, v, reference_at(controller, q, v, cop_margin=0.0), LOADED)
    assert command.status == "solved"
