"""The unicycle model and its point-following feedback law (paper II-B, eq. 1-6).

The unicycle (eq. 1) has position ``x`` (world, [m]) and heading ``theta``
([rad]); its inputs are the rolling velocity ``v`` [m/s] and the turn rate
``omega`` [rad/s]. The controlled point F sits at ``d = (reference_offset, 0)``
in the unicycle frame (Fig. 1), ``x_F = x + R(theta) d`` (eq. 3), and the law of
eq. 5, ``u = B(theta)^-1 (x_F*' - K x~)``, drives F towards the desired point F*.

With ``d = (d_1, 0)``, ``B(theta) = R(theta) diag(1, d_1)`` (eq. 4), so in the
unicycle frame ``v`` moves F forward and ``d_1 omega`` moves it sideways. The
inputs are saturated component-wise at the planner's speed limits
(reference_impl.md section 3): ``v_max = v_max_factor sqrt(d_max^2 - w^2) / t_min``
(the longest step of eq. 17c taken in the shortest time of eq. 16) and
``omega_max = omega_max_factor theta_max / t_min`` (eq. 17d).

K is the positive-definite gain matrix of eq. 5, written in the unicycle frame as
``diag(k, k_lateral)`` with ``k = unicycle_gain``. The lateral gain is scaled by
the ratio of the two saturations, ``k_lateral = k d_1 omega_max / v_max``, so that
an error of the same size along either axis saturates ``v`` and ``omega`` at the
same time. For the joystick this makes both the speed and the turn rate grow in
proportion to the press over the whole range of the stick.

Everything is integrated by forward Euler on the control grid (10 ms), as the
reference implementation does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wpgen.params import PlannerParams
from wpgen.planner.foot_offset import foot_offset, lateral_offset
from wpgen.planner.types import Foot


@dataclass(frozen=True)
class UnicycleState:
    """Pose of the unicycle frame in the world.

    Attributes:
        x, y: Position of the unicycle origin (middle of the wheel axis) [m].
        theta: Heading about world z [rad], continuous (not wrapped).
    """

    x: float
    y: float
    theta: float


@dataclass(frozen=True, eq=False)
class UnicycleTrajectory:
    """The closed-loop unicycle sampled every dt from sample ``k0``.

    Attributes:
        k0: Global sample index of the first row (t = k0 dt).
        position: (n, 2) unicycle origin, world [m].
        theta: (n,) heading [rad].
        saturated: (n,) True where eq. 5 asked for more than v_max or omega_max.
        point_ref: (n, 2) desired point F*, world [m], for world-frame references; None for the joystick,
            whose F* is defined relative to F itself.
    """

    k0: int
    position: np.ndarray
    theta: np.ndarray
    saturated: np.ndarray
    point_ref: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.theta.shape[0])

    def state(self, k: int) -> UnicycleState:
        """The unicycle at global sample k."""
        i = k - self.k0
        return UnicycleState(float(self.position[i, 0]), float(self.position[i, 1]), float(self.theta[i]))

    def control_point(self, params: PlannerParams) -> np.ndarray:
        """(n, 2) position of F, x_F = x + R(theta) d (eq. 3) [m]."""
        d1 = params.reference_offset
        return self.position + d1 * np.column_stack((np.cos(self.theta), np.sin(self.theta)))


def velocity_limits(params: PlannerParams) -> tuple[float, float]:
    """Saturations (v_max [m/s], omega_max [rad/s]) of the unicycle inputs (reference_impl.md section 3)."""
    reach = math.sqrt(max(params.d_max**2 - params.nominal_width**2, 0.0))
    v_max = params.v_max_factor * reach / params.t_min
    omega_max = params.omega_max_factor * params.theta_max / params.t_min
    return v_max, omega_max


def joystick_reach(params: PlannerParams) -> float:
    """Distance [m] of F* from F at a full joystick press: ``joystick_reach``, or v_max / unicycle_gain when unset.

    Derived, a full press asks eq. 5 for exactly v_max (and, by the lateral gain, omega_max): the fastest walk
    the step limits allow, whatever t_min, t_max or d_max are, with speed proportional to the press.
    """
    if params.joystick_reach is not None:
        return params.joystick_reach
    return velocity_limits(params)[0] / params.unicycle_gain


def feedback_gains(params: PlannerParams) -> tuple[float, float]:
    """Diagonal of K in the unicycle frame (eq. 5): (forward [1/s], lateral [1/s]).

    The lateral gain is the forward one scaled by ``d_1 omega_max / v_max`` (module docstring).
    """
    v_max, omega_max = velocity_limits(params)
    k = params.unicycle_gain
    return k, k * params.reference_offset * omega_max / v_max


def state_from_sole(x: float, y: float, yaw: float, foot: Foot, params: PlannerParams) -> UnicycleState:
    """The unicycle a sole was placed from, inverting eq. 14 (:mod:`wpgen.planner.foot_offset`)."""
    dx, dy = foot_offset(yaw, lateral_offset(foot, params.nominal_width))
    return UnicycleState(x - dx, y - dy, yaw)


def integrate_carrot(
    start: UnicycleState, k0: int, n: int, axes: tuple[float, float], params: PlannerParams, dt: float
) -> UnicycleTrajectory:
    """Integrate eq. 1 under eq. 5 when F* = F + R(theta) a joystick_reach (the joystick, CONTRACT.md).

    F* moves with F, so x~ = -R(theta) a reach is constant in the unicycle frame; with x_F*' = 0 eq. 5
    gives constant inputs ``v = k reach a_x``, ``omega = k_lateral reach a_y / d_1``, saturated at the
    limits. The Euler integration of eq. 1 is then exact arithmetic on cumulative sums.

    Args:
        start: Unicycle at sample k0.
        k0: Global index of the first sample.
        n: Number of samples (>= 1).
        axes: Joystick axes (x, y) in [-1, 1], held over the whole horizon.
        params: Planner parameters.
        dt: Integration step [s].
    """
    v_max, omega_max = velocity_limits(params)
    k_fwd, k_lat = feedback_gains(params)
    reach = joystick_reach(params)
    v_cmd = k_fwd * reach * axes[0]
    omega_cmd = k_lat * reach * axes[1] / params.reference_offset
    v = min(max(v_cmd, -v_max), v_max)
    omega = min(max(omega_cmd, -omega_max), omega_max)
    saturated = abs(v_cmd) > v_max + 1e-12 or abs(omega_cmd) > omega_max + 1e-12
    theta = start.theta + omega * dt * np.arange(n)
    step = v * dt * np.column_stack((np.cos(theta[:-1]), np.sin(theta[:-1])))
    position = np.empty((n, 2))
    position[0] = (start.x, start.y)
    position[1:] = position[0] + np.cumsum(step, axis=0)
    return UnicycleTrajectory(k0, position, theta, np.full(n, saturated))


def integrate_tracking(
    start: UnicycleState, k0: int, point_ref: np.ndarray, point_ref_rate: np.ndarray, params: PlannerParams, dt: float
) -> UnicycleTrajectory:
    """Integrate eq. 1 under the feedback law of eq. 5 tracking a world-frame F* trajectory.

    Args:
        start: Unicycle at sample k0.
        k0: Global index of the first sample.
        point_ref: (n, 2) F* at every sample [m].
        point_ref_rate: (n, 2) its time derivative x_F*' [m/s] (the feed-forward term of eq. 5).
        params: Planner parameters.
        dt: Integration step [s].
    """
    v_max, omega_max = velocity_limits(params)
    k_fwd, k_lat = feedback_gains(params)
    d1 = params.reference_offset
    n = point_ref.shape[0]
    position = np.empty((n, 2))
    theta = np.empty(n)
    saturated = np.zeros(n, dtype=bool)
    x, y, th = start.x, start.y, start.theta
    ref, rate = point_ref.tolist(), point_ref_rate.tolist()
    for i in range(n):
        position[i, 0], position[i, 1], theta[i] = x, y, th
        c, s = math.cos(th), math.sin(th)
        ex = x + d1 * c - ref[i][0]  # x~ = x_F - x_F* (eq. 2), world
        ey = y + d1 * s - ref[i][1]
        # eq. 5 in the unicycle frame: u = diag(1, 1/d_1) (R^T x_F*' - K R^T x~)
        v_cmd = c * rate[i][0] + s * rate[i][1] - k_fwd * (c * ex + s * ey)
        omega_cmd = (-s * rate[i][0] + c * rate[i][1] - k_lat * (-s * ex + c * ey)) / d1
        v = min(max(v_cmd, -v_max), v_max)
        omega = min(max(omega_cmd, -omega_max), omega_max)
        saturated[i] = v != v_cmd or omega != omega_cmd
        x, y, th = x + dt * v * c, y + dt * v * s, th + dt * omega  # eq. 1, forward Euler
    return UnicycleTrajectory(k0, position, theta, saturated, point_ref.copy())


__all__ = [
    "UnicycleState",
    "UnicycleTrajectory",
    "feedback_gains",
    "integrate_carrot",
    "integrate_tracking",
    "joystick_reach",
    "state_from_sole",
    "velocity_limits",
]
