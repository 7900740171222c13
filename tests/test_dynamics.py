"""Whole-body ZMP of joint trajectories (wpgen.dynamics) and the momentum correction of the MPC."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wpgen.dynamics.whole_body_zmp import centroidal_motion, whole_body_zmp
from wpgen.ik.types import JointTrajectory
from wpgen.mpc.polygon import SupportPolygons, polygon_halfplanes
from wpgen.params import GRAVITY
from wpgen.robot import load_robot

BRISK = """
name: brisk_short
robot: icub
duration: 6.4
reference: {{kind: steps, count: 4, length: 0.21, duration: 0.7, double_support: 0.2}}
planner: {{t_min: 0.7, d_max: 0.3}}
mpc: {{momentum_correction: {correction}}}
"""


@pytest.fixture(scope="module")
def robot():
    return load_robot("icub")


def trajectory(robot, base_position: np.ndarray, base_quat_xyzw: np.ndarray, q: np.ndarray, dt: float = 0.01):
    n = len(base_position)
    return JointTrajectory(t=np.arange(n) * dt, base_position=base_position, base_quat_wxyz=base_quat_xyzw[:, [3, 0, 1, 2]],
                           q=q, joints=robot.joints)


def test_a_standing_robot_has_its_zmp_under_its_com(robot) -> None:
    n = 7
    q0 = robot.nominal_posture
    traj = trajectory(robot, np.tile([0.01, -0.02, 0.6], (n, 1)), np.tile([0.0, 0.0, 0.1, 0.995], (n, 1)),
                      np.tile(q0, (n, 1)))
    motion = centroidal_motion(robot, traj)
    zmp = whole_body_zmp(robot, traj)
    assert np.abs(motion.momentum_rate).max() < 1e-9 and np.abs(motion.com_acc).max() < 1e-9
    np.testing.assert_allclose(zmp, motion.com[:, :2], atol=1e-12)


def test_a_known_angular_momentum_rate_gives_the_known_zmp_shift(robot) -> None:
    """The whole robot pitches about a horizontal axis through its fixed CoM with angular acceleration alpha:
    c'' = 0 and L' = I_G alpha at the instant of zero speed, so p - c = (-L'_y, L'_x) / (m g)."""
    model, data = robot.model, robot.model.createData()
    q0 = robot.q_from_joints(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), robot.nominal_posture)
    com_local = pin.centerOfMass(model, data, q0).copy()
    alpha = np.array([0.3, 2.0, 0.0])  # [rad/s^2], world axes
    dt, n = 0.01, 9
    t = (np.arange(n) - n // 2) * dt
    base, quats = np.empty((n, 3)), np.empty((n, 4))
    for k, tk in enumerate(t):
        rotation = pin.exp3(0.5 * alpha * tk**2)
        base[k] = com_local - rotation @ com_local + [0.0, 0.0, 0.1]  # the CoM stays at com_local + 0.1 z
        quats[k] = pin.Quaternion(rotation).coeffs()
    traj = trajectory(robot, base, quats, np.tile(robot.nominal_posture, (n, 1)), dt)
    middle = n // 2
    pin.ccrba(model, data, q0, np.zeros(model.nv))
    rate = data.Ig.inertia @ alpha  # L' = I_G alpha (omega = 0 at t = 0)
    motion = centroidal_motion(robot, traj)
    np.testing.assert_allclose(motion.momentum_rate[middle], rate, rtol=1e-3, atol=1e-4)
    expected = com_local[:2] + np.array([-rate[1], rate[0]]) / (robot.mass * GRAVITY)
    np.testing.assert_allclose(whole_body_zmp(robot, traj)[middle], expected, atol=1e-5)
    assert np.linalg.norm(expected - com_local[:2]) > 0.005  # a shift of centimetres, not noise


def test_polygons_holding_a_shift_keep_both_points_inside() -> None:
    square = np.array([[0.0, 0.0], [0.1, 0.0], [0.1, 0.05], [0.0, 0.05]])
    normals, offsets = polygon_halfplanes(square)
    polygons = SupportPolygons(normals[None], offsets[None])
    shift = np.array([[0.03, -0.01]])
    both = polygons.holding_shifted(shift)
    rng = np.random.default_rng(1)
    for p in rng.uniform(-0.05, 0.15, (200, 2)):
        inside = polygons.margin(p[None])[0] >= 0 and polygons.margin(p[None] + shift)[0] >= 0
        assert (both.margin(p[None])[0] >= 0) == inside
    assert np.array_equal(both.offsets[0, 4:], offsets[4:])  # padding rows stay inert


@pytest.mark.parametrize("correction", [False, True])
def test_brisk_walk_whole_body_zmp_needs_the_correction(correction: bool) -> None:
    """0.30 m/s (0.21 m in 0.7 s): the plain table-cart plan's whole-body ZMP leaves the sole, the corrected stays in."""
    from wpgen.pipeline import plan_scenario, trajectory_frame
    from wpgen.scenario import parse_scenario

    result = plan_scenario(parse_scenario(BRISK.format(correction=str(correction).lower())))
    stats = result.multibody_stats
    assert stats["momentum_correction"] is correction
    table_cart = result.com.stats["support_margin"]["min"]
    assert table_cart > 0.005  # the table-cart ZMP is inside either way
    frame = trajectory_frame(result)
    np.testing.assert_array_equal(frame[["mbzmp_x", "mbzmp_y"]].to_numpy(), result.multibody.zmp)
    if correction:
        assert stats["margin_min"] >= 0.0 and stats["passes"] >= 2 and stats["pass_margin_min"][0] < 0.0
        assert np.abs(frame[["zmp_shift_x", "zmp_shift_y"]].to_numpy()).max() > 0.03
    else:
        assert stats["passes"] == 1 and stats["margin_min"] < -0.005 and stats["shift_max"] > 0.05
        assert not frame[["zmp_shift_x", "zmp_shift_y"]].to_numpy().any()
