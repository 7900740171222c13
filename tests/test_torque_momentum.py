"""The torque QP's optional centroidal angular momentum task (controller.torque_momentum_weight)."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from torque_fixtures import reference_at

from wpgen.control.dynamics import FEET
from wpgen.control.state import pinocchio_state
from wpgen.control.torque_qp import MOMENTUM_ROWS, POSTURE_ROW, TorqueQp
from wpgen.control.torque_types import TorqueReference
from wpgen.params import ControllerParams, build_params
from wpgen.robot import load_robot
from wpgen.sim.measure import Sensors
from wpgen.sim.mujoco_model import load_scene, mujoco_index, standing_state, use_actuators

LOADED = {"left": 160.0, "right": 160.0}
ARMS = ("l_shoulder_pitch", "r_shoulder_pitch", "l_elbow", "r_elbow")


@pytest.fixture(scope="module")
def robot():
    return load_robot("icub")


@pytest.fixture(scope="module")
def params(robot):
    return build_params(ControllerParams, robot.defaults["controller"])


@pytest.fixture(scope="module")
def standing(robot):
    """(q, v) of the robot standing still in MuJoCo, Pinocchio conventions."""
    model = load_scene(robot)
    use_actuators(model, "torque")
    data = mujoco.MjData(model)
    data.qpos[:] = standing_state(robot, model)
    mujoco.mj_forward(model, data)
    return pinocchio_state(Sensors(model, data, mujoco_index(robot, model)).read())


def swinging_arms(robot, q: np.ndarray) -> np.ndarray:
    """A velocity with the arms swinging (the base and the legs still: the feet do not move), so L != 0."""
    v = np.zeros(robot.model.nv)
    for name, rate in zip(ARMS, (1.5, 1.0, -0.8, 0.6), strict=True):
        v[6 + robot.joints.index(name)] = rate
    return v


def reference(qp: TorqueQp, q: np.ndarray, v: np.ndarray) -> TorqueReference:
    """The measured CoM (and its velocity) and soles as the reference, the current posture."""
    return reference_at(qp, q, v, com_vel=qp.dynamics.compute(q, v).com_vel)


def problem(qp: TorqueQp, q: np.ndarray, v: np.ndarray):
    """The QP of (q, v) standing on both feet, and its terms."""
    terms = qp.dynamics.compute(q, v, centroidal=qp.momentum)
    active = dict.fromkeys(FEET, True)
    tasks = qp.task_rows(terms, reference(qp, q, v), active, q[7:], v[6:])
    strict = {"com": True, "left": True, "right": True}
    return qp.build(terms, tasks, 0.5, active, strict), terms


def test_the_centroidal_terms_are_pinocchios_momentum_and_its_rate(robot, params, standing):
    q, _ = standing
    qp = TorqueQp(robot, params)
    v = swinging_arms(robot, q)
    a = np.random.default_rng(0).normal(size=qp.nv)
    centroidal = qp.dynamics.compute(q, v, centroidal=True).centroidal
    assert qp.dynamics.compute(q, v).centroidal is None  # only on request
    model, data = qp.dynamics.model, qp.dynamics.model.createData()
    pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
    np.testing.assert_allclose(centroidal.momentum, data.hg.angular, atol=1e-12)
    np.testing.assert_allclose(centroidal.jacobian @ a + centroidal.drift, data.dhg.angular, atol=1e-9)
    assert np.linalg.norm(centroidal.momentum) > 0.01


def test_weight_zero_is_the_qp_without_the_task(robot, params, standing):
    q, _ = standing
    v = swinging_arms(robot, q)
    assert params.torque_momentum_weight == 0.0  # off by default
    default = TorqueQp(robot, params)
    zero = TorqueQp(robot, dataclasses.replace(params, torque_momentum_weight=0.0, torque_momentum_kd=50.0))
    assert not zero.momentum and len(zero._task_r) == POSTURE_ROW + zero.nj
    (a, terms), (b, _) = problem(default, q, v), problem(zero, q, v)
    assert terms.centroidal is None
    for field in ("P", "g", "A_eq", "b_eq", "A_in", "b_in", "lower", "upper"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
    assert a.key == b.key
    x_a, x_b = default.solve(q, v, reference(default, q, v), LOADED), zero.solve(q, v, reference(zero, q, v), LOADED)
    np.testing.assert_array_equal(x_a.tau, x_b.tau)
    np.testing.assert_array_equal(x_a.nu_dot, x_b.nu_dot)


def test_the_task_adds_its_weighted_rows_to_the_cost(robot, params, standing):
    q, _ = standing
    v = swinging_arms(robot, q)
    weight, kd = 3.0, 12.0
    off = TorqueQp(robot, params)
    on = TorqueQp(robot, dataclasses.replace(params, torque_momentum_weight=weight, torque_momentum_kd=kd))
    (p_off, _), (p_on, terms) = problem(off, q, v), problem(on, q, v)
    layout = next(iter(on._layouts.values()))
    rows = np.arange(POSTURE_ROW + on.nj, POSTURE_ROW + on.nj + MOMENTUM_ROWS)
    assert np.isin(rows, layout.soft).all()
    np.testing.assert_allclose(layout.root[np.isin(layout.soft, rows)], np.sqrt(weight))
    # 1/2 w ||A (N x + n0) - r||^2 with r = -K_L L - A' nu: P and g grow by exactly that term
    N, n0 = p_on.nu_dot_map
    c = terms.centroidal
    G = c.jacobian @ N
    target = -kd * c.momentum - c.drift - c.jacobian @ n0
    np.testing.assert_allclose(p_on.P - p_off.P, weight * G.T @ G, rtol=1e-9, atol=1e-9 * np.abs(p_on.P).max())
    np.testing.assert_allclose(p_on.g - p_off.g, -weight * G.T @ target, rtol=1e-9, atol=1e-9 * np.abs(p_on.g).max())
    for field in ("A_eq", "b_eq", "A_in", "b_in"):  # constraints unchanged
        np.testing.assert_array_equal(getattr(p_on, field), getattr(p_off, field))


def test_the_task_drives_the_angular_momentum_down(robot, params, standing):
    """L_dot opposes L; the larger the weight, the closer L_dot to -K_L L (the posture's damping, off here, would
    otherwise brake the arms at its own rate)."""
    q, _ = standing
    v = swinging_arms(robot, q)
    still = dataclasses.replace(params, torque_posture_kp=0.0, torque_posture_kd=0.0)
    rates = {}
    for weight in (0.0, 1.0, 1e4):
        qp = TorqueQp(robot, dataclasses.replace(still, torque_momentum_weight=weight, torque_momentum_kd=10.0))
        command = qp.solve(q, v, reference(qp, q, v), LOADED)
        assert command.status == "solved"
        c = qp.dynamics.compute(q, v, centroidal=True).centroidal
        L_dot = c.jacobian @ command.nu_dot + c.drift
        rates[weight] = float(L_dot @ c.momentum) / float(c.momentum @ c.momentum)  # [1/s]
    assert rates[1.0] < 0.0  # L_dot opposes L
    assert rates[1e4] < rates[1.0] < rates[0.0]
    assert rates[1e4] == pytest.approx(-10.0, rel=0.05)
