"""The torque QP's backends (wpgen/control/qp/): the same solution as clarabel, the same failures, one parameter."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from wpgen.cli import app
from wpgen.control.dynamics import FEET
from wpgen.control.qp import REGISTRY, available_backends, make_qp
from wpgen.control.torque_qp import TorqueQp
from wpgen.control.torque_types import FootReference, TorqueReference
from wpgen.errors import InputError
from wpgen.params import GRAVITY, ControllerParams, build_params
from wpgen.robot import load_robot

BACKENDS = available_backends()
LOADED = {"left": 160.0, "right": 160.0}
"""Measured normal forces of a robot standing on both feet [N]."""

TORQUE_TOLERANCE = 1e-5
"""Agreement of a backend's torques with clarabel's [N m] here (measured: 5e-7); clarabel stops at its interior-point
tolerance (on the 3050 QPs of straight_torque its torques differed from daqp's and quadprog's by up to 4.2e-4 N m)."""

WRENCH_TOLERANCE = 1e-4
"""Same, contact wrenches [N, N m] (measured: 7e-7)."""


def small_qp() -> tuple[np.ndarray, ...]:
    """min 1/2 |x - c|^2, c = (1, 2, 3, -4): x0 + x1 = 1, x2 <= 2, x0 and x3 in [-3, 3] (x1, x2 unbounded).

    The solution is (0, 1, 2, -3): the projection of (1, 2) on the line, the row and the lower bound active."""
    P, g = np.eye(4), -np.array([1.0, 2.0, 3.0, -4.0])
    A_eq, b_eq = np.array([[1.0, 1.0, 0.0, 0.0]]), np.array([1.0])
    A_in, b_in = np.array([[0.0, 0.0, 1.0, 0.0]]), np.array([2.0])
    lower, upper = np.array([-3.0, -np.inf, -np.inf, -3.0]), np.array([3.0, np.inf, np.inf, 3.0])
    return P, g, A_eq, b_eq, A_in, b_in, lower, upper


def build(name: str, P: np.ndarray, A_eq: np.ndarray, A_in: np.ndarray, upper: np.ndarray):
    return make_qp(name, P.shape[0], A_eq != 0.0, A_in != 0.0, np.isfinite(upper))


def test_the_parameters_choices_are_the_registered_backends() -> None:
    field = next(f for f in dataclasses.fields(ControllerParams) if f.name == "torque_qp_backend")
    assert field.metadata["choices"] == tuple(REGISTRY)
    assert set(BACKENDS) == set(REGISTRY)  # every backend's package is a dependency (pyproject.toml)


@pytest.mark.parametrize("name", BACKENDS)
def test_every_backend_solves_a_small_qp_as_clarabel(name: str) -> None:
    P, g, A_eq, b_eq, A_in, b_in, lower, upper = data = small_qp()
    reference = build("clarabel", P, A_eq, A_in, upper).solve(*data)
    qp = build(name, P, A_eq, A_in, upper)
    for _ in range(2):  # a second solve of the same structure (an updated clarabel, reused arrays)
        result = qp.solve(*data)
        assert result.ok and result.status == "Solved" and result.solve_time > 0.0
        np.testing.assert_allclose(result.x, [0.0, 1.0, 2.0, -3.0], atol=1e-7)
        np.testing.assert_allclose(result.x, reference.x, atol=1e-7)


@pytest.mark.parametrize("name", BACKENDS)
def test_every_backend_reports_an_infeasible_qp(name: str) -> None:
    P, g, A_eq, b_eq, A_in, b_in, lower, upper = small_qp()
    b_eq = np.array([10.0])  # x0 + x1 = 10 with x0 <= 3 ...
    A_in, b_in = np.array([[0.0, 1.0, 0.0, 0.0]]), np.array([2.0])  # ... and x1 <= 2
    result = build(name, P, A_eq, A_in, upper).solve(P, g, A_eq, b_eq, A_in, b_in, lower, upper)
    assert not result.ok and result.status == "PrimalInfeasible"


def test_an_unknown_backend_is_refused_with_the_available_ones() -> None:
    with pytest.raises(InputError, match="'cplex' is not a torque QP backend; available: clarabel, daqp, quadprog"):
        make_qp("cplex", 2, np.ones((0, 2), bool), np.ones((0, 2), bool), np.zeros(2, bool))


def test_a_bad_backend_in_a_scenario_exits_2_with_the_choices(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nrobot: icub\nduration: 3\nreference: {kind: joystick, keyframes: [{t: 0, x: 0, y: 0}]}\n"
                   "controller:\n  torque_qp_backend: cplex\n")
    result = CliRunner().invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2, result.output
    assert "controller.torque_qp_backend" in result.output and "cplex" in result.output
    assert all(name in result.output for name in REGISTRY)
    assert "Traceback" not in result.output


# ----------------------------------------------------------------- the torque QP with each backend


@pytest.fixture(scope="module")
def robot():
    return load_robot("icub")


@pytest.fixture(scope="module")
def params(robot):
    return build_params(ControllerParams, robot.defaults["controller"])


@pytest.fixture(scope="module")
def standing(robot):
    """(q, v) of the robot in its nominal posture, both soles flat at z = 0 (no MuJoCo: Pinocchio only)."""
    import pinocchio as pin

    q = pin.neutral(robot.model)
    q[7:] = robot.nominal_posture
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    sole = data.oMf[robot.model.getFrameId(robot.frames.left_sole)].translation
    q[2] -= sole[2]
    return q, np.zeros(robot.model.nv)


def reference(qp: TorqueQp, q: np.ndarray, v: np.ndarray, **changes) -> TorqueReference:
    """The measured CoM and soles as references, nominal posture; ``changes`` replace fields."""
    terms = qp.dynamics.compute(q, v)
    depth = np.array([0.0, 0.0, qp.dynamics.depth])
    feet = {}
    for foot in FEET:
        frame = terms.feet[foot]
        yaw = np.arctan2(frame.rotation[1, 0], frame.rotation[0, 0])
        feet[foot] = FootReference(pose=np.array([*(frame.position - depth), yaw]))
    fields = dict(com=terms.com, com_vel=np.zeros(3), com_acc=np.zeros(3), left=feet["left"], right=feet["right"],
                  left_load=0.5, posture=q[7:].copy(), torso_yaw=0.0)
    fields.update(changes)
    return TorqueReference(**fields)


def situations(qp: TorqueQp, q: np.ndarray, v: np.ndarray) -> list[tuple[TorqueReference, dict[str, float]]]:
    """Double support at rest and accelerating, a swinging left foot, a foot touching down early."""
    base = reference(qp, q, v)
    lift = FootReference(pose=base.left.pose, acceleration=np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]), contact=False)
    terms = qp.dynamics.compute(q, v)
    zmp = terms.feet["right"].position[:2] + [0.0265, 0.0]  # over the right sole: c'' = g / z (c - p)
    over_right = np.r_[GRAVITY / terms.com[2] * (terms.com[:2] - zmp), 0.0]
    return [(base, LOADED), (reference(qp, q, v, com_acc=np.array([0.2, -0.1, 0.05])), LOADED),
            (reference(qp, q, v, left=lift, left_load=0.0, com_acc=over_right), {"left": 0.0, "right": 320.0}),
            (reference(qp, q, v, right=FootReference(pose=base.right.pose, contact=False)), LOADED)]


@pytest.mark.parametrize("name", BACKENDS)
def test_a_torque_step_gives_clarabels_torques(robot, params, standing, name: str) -> None:
    q, v = standing
    clarabel = TorqueQp(robot, dataclasses.replace(params, torque_qp_backend="clarabel"))
    other = TorqueQp(robot, dataclasses.replace(params, torque_qp_backend=name))
    for ref, fz in situations(clarabel, q, v):
        expected, command = clarabel.solve(q, v, ref, fz), other.solve(q, v, ref, fz)
        assert command.status == expected.status == "solved" and command.contacts == expected.contacts
        np.testing.assert_allclose(command.tau, expected.tau, atol=TORQUE_TOLERANCE)
        for foot in FEET:
            np.testing.assert_allclose(command.wrenches[foot], expected.wrenches[foot], atol=WRENCH_TOLERANCE)
    total = command.wrenches["left"] + command.wrenches["right"]
    assert total[2] > 0.5 * robot.mass * GRAVITY
    assert other.statistics()["counts"] == {"solved": 4}


@pytest.mark.parametrize("name", BACKENDS)
def test_an_infeasible_stack_is_relaxed_with_every_backend(robot, params, standing, name: str) -> None:
    q, v = standing
    qp = TorqueQp(robot, dataclasses.replace(params, torque_qp_backend=name))
    command = qp.solve(q, v, reference(qp, q, v, com_acc=np.array([30.0, 0.0, 0.0])), LOADED)  # beyond friction
    assert command.status == "relaxed" and command.fallback
    assert np.all(np.isfinite(command.tau)) and np.all(np.abs(command.tau) <= qp.tau_max + 1e-9)
    assert qp.statistics()["counts"] == {"failed:PrimalInfeasible": 1, "relaxed": 1}
