"""Shortcuts taken for the closed loop's speed give what the general code gives."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wpgen.architecture import sole_derivatives, sole_motion
from wpgen.control.dynamics import FEET, WholeBodyDynamics
from wpgen.control.model import control_model
from wpgen.robot import load_robot


@pytest.mark.parametrize("jump", [0.0, 2.0 * np.pi])
def test_sole_motion_is_the_row_of_sole_derivatives(jump: float) -> None:
    rng = np.random.default_rng(0)
    poses = np.cumsum(rng.normal(0.0, 0.01, (60, 4)), axis=0)
    poses[30:, 3] += jump  # a yaw that needs unwrapping takes the general path
    for i in range(len(poses)):
        lo, hi = max(i - 1, 0), min(i + 1, len(poses) - 1)
        velocity, acceleration = sole_derivatives(poses[lo : hi + 1], 0.01)
        fast = sole_motion(poses, i, 0.01)
        np.testing.assert_array_equal(fast[0], velocity[i - lo])
        np.testing.assert_array_equal(fast[1], acceleration[i - lo])


@pytest.mark.parametrize("robot_name", ["icub", "talos"])
def test_dynamics_terms_are_pinocchios(robot_name: str) -> None:
    """The full mass matrix from CRBA's upper triangle, the world-aligned Jacobians from the local ones."""
    robot = load_robot(robot_name)
    dynamics = WholeBodyDynamics(robot, control_model(robot))
    model = dynamics.model
    rng = np.random.default_rng(1)
    q = pin.integrate(model, pin.neutral(model), rng.normal(0.0, 0.3, model.nv))
    v = rng.normal(size=model.nv)
    terms = dynamics.compute(q, v)
    data = model.createData()
    M = pin.crba(model, data, q)
    np.testing.assert_array_equal(terms.mass_matrix, np.triu(M) + np.triu(M, 1).T)
    for frame in (*(terms.feet[foot] for foot in FEET), terms.chest):
        R, J = frame.rotation, frame.jacobian_local
        np.testing.assert_allclose(frame.jacobian, np.vstack([R @ J[:3], R @ J[3:]]), atol=1e-12)
