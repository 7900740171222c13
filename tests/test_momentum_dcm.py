"""The momentum DCM of push recovery (issue 19, ``planner.step_adjustment_momentum``): its sign and magnitude on a
hand case, the DCM it predicts once the body has shed its angular momentum, and an unpushed walk it leaves alone."""

from __future__ import annotations

import math

import numpy as np

from wpgen.params import GRAVITY
from wpgen.planner.momentum_dcm import momentum_dcm, momentum_velocity

MASS, HEIGHT = 33.06, 0.52
"""[kg, m] iCub's mass and the MPC's CoM height."""
OMEGA = math.sqrt(GRAVITY / HEIGHT)


def test_momentum_dcm_by_hand() -> None:
    """Issue 19's push 20: L_x = 3.3 kg m^2/s (the body rolling about +x after a push towards -y) puts the momentum
    DCM 3.3 / (33.06 * 0.52 * 4.34) = 44 mm towards -y of the CoM's DCM; L_y > 0 (pitching forward) towards +x;
    L_z and gain 0 change nothing."""
    c, v = np.array([0.1, -0.02, HEIGHT]), np.array([0.05, 0.01, 0.0])
    base = c[:2] + v[:2] / OMEGA
    roll = momentum_dcm(c, v, np.array([3.3, 0.0, 0.0]), MASS, HEIGHT, OMEGA)
    np.testing.assert_allclose(roll - base, [0.0, -3.3 / (MASS * HEIGHT * OMEGA)], atol=1e-12)
    assert 0.0439 < base[1] - roll[1] < 0.0445
    pitch = momentum_dcm(c, v, np.array([0.0, 1.0, 0.0]), MASS, HEIGHT, OMEGA)
    np.testing.assert_allclose(pitch - base, [1.0 / (MASS * HEIGHT * OMEGA), 0.0], atol=1e-12)
    np.testing.assert_allclose(momentum_dcm(c, v, np.array([0.0, 0.0, 5.0]), MASS, HEIGHT, OMEGA), base, atol=1e-15)
    np.testing.assert_allclose(momentum_dcm(c, v, np.array([3.3, 1.0, 0.0]), MASS, HEIGHT, OMEGA, gain=0.0), base)
    half = momentum_dcm(c, v, np.array([3.3, 0.0, 0.0]), MASS, HEIGHT, OMEGA, gain=0.5)
    np.testing.assert_allclose(half - base, (roll - base) / 2, atol=1e-12)


def test_momentum_dcm_is_the_dcm_after_the_momentum_is_shed() -> None:
    """The centroidal dynamics c_ddot = omega^2 (c - p) + (e_z x L_dot) / (m z) on a fixed CoP p, with L shed from
    L_0 to 0 in ~10 ms: the CoM's DCM 0.2 s later is the momentum DCM of the start diverged from p,
    p + (xi_L(0) - p) exp(omega T), not the CoM's DCM of the start (which is off by centimetres, on the other side)."""
    p = np.array([0.0, -0.07])
    c, v = np.array([0.0, -0.05]), np.array([0.02, -0.03])
    L0 = np.array([3.3, -0.8, 0.4])
    decay, dt, T = 0.002, 1e-5, 0.2
    xi_L0 = momentum_dcm(c, v, L0, MASS, HEIGHT, OMEGA)
    xi_0 = c + v / OMEGA
    for i in range(round(T / dt)):
        L_dot = -L0 * math.exp(-(i + 0.5) * dt / decay) / decay
        acc = OMEGA**2 * (c - p) + np.array([-L_dot[1], L_dot[0]]) / (MASS * HEIGHT)  # e_z x L_dot
        v = v + acc * dt
        c = c + v * dt
    grow = math.exp(OMEGA * T)
    np.testing.assert_allclose(c + v / OMEGA, p + (xi_L0 - p) * grow, atol=2e-3)
    assert np.linalg.norm(c + v / OMEGA - (p + (xi_0 - p) * grow)) > 0.05
    np.testing.assert_allclose(momentum_velocity(L0, MASS, HEIGHT), [L0[1], -L0[0]] / np.float64(MASS * HEIGHT))


def test_unpushed_walk_is_identical_with_the_momentum_dcm_on() -> None:
    """Unpushed, the body's angular momentum keeps the momentum DCM below the threshold: no step moves and the first
    swing of the walk with the edge recovery is the same bytes with the momentum DCM on."""
    from test_step_adjustment import EDGE_RECOVERY, walk

    off = walk(None, True, 1.6, **EDGE_RECOVERY)
    planner = {**EDGE_RECOVERY["planner"], "step_adjustment_momentum": True}
    on = walk(None, True, 1.6, planner=planner, controller=EDGE_RECOVERY["controller"])
    assert off.frame.equals(on.frame) and on.info["adjustments"] == []


def test_reference_momentum_of_the_ik_motion() -> None:
    """The reference motion's L (finite differences of configurations): 0 at the first and for a standing robot,
    0 for a translation of the whole body (momentum about the CoM), about +z for a turn to the left, and the
    measured L of a state moving the same way."""
    from types import SimpleNamespace

    from wpgen.control.centroidal_momentum import CentroidalMomentum
    from wpgen.params import DT
    from wpgen.robot import load_robot

    robot = load_robot("icub")
    momentum = CentroidalMomentum(robot, DT)
    upright, joints = np.array([1.0, 0.0, 0.0, 0.0]), robot.nominal_posture
    base = np.array([0.0, 0.0, 0.6])
    np.testing.assert_array_equal(momentum.reference(base, upright, joints), np.zeros(3))
    np.testing.assert_allclose(momentum.reference(base, upright, joints), np.zeros(3), atol=1e-12)
    np.testing.assert_allclose(momentum.reference(base + [0.003, -0.002, 0.0], upright, joints), np.zeros(3),
                               atol=1e-9)
    yaw = 0.01  # [rad] in one period: 1 rad/s about +z
    turned = np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
    L = momentum.reference(base + [0.003, -0.002, 0.0], turned, joints)
    assert L[2] > 0.1 and L[2] > 3 * np.abs(L[:2]).max(), L  # (the bent arms: a product of inertia I_xz)
    state = SimpleNamespace(base_position=base, base_quat_wxyz=upright, q=joints, v=np.zeros(len(joints)),
                            base_velocity=np.array([0.3, -0.2, 0.0, 0.0, 0.0, yaw / DT]))
    np.testing.assert_allclose(momentum.angular(state), L, rtol=0.02, atol=2e-3)  # (the twist of a finite step)
