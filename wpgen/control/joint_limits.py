"""Joint position limits as acceleration bounds of the torque QP (``controller.torque_joint_limits``, issue 19).

An acceleration-level controller cannot bound a joint's position directly: it bounds its acceleration ``a`` over
the next period ``dt`` so that the joint neither passes its limit within the period nor leaves the states from
which it can still stop before the limit. With ``d = q_max - q`` [rad] the room left and ``v`` [rad/s] the velocity,
following A. Del Prete, "Joint position and velocity bounds in discrete-time acceleration/torque control of robot
manipulators", IEEE RA-L 3(1), 2018 (sec. III-A and III-C):

- position bound (the limit is not passed at the end of the period, q + v dt + a dt^2 / 2 <= q_max)::

      a <= 2 (d - v dt) / dt^2

- viability bound (at the end of the period the joint can still stop before the limit decelerating by at most
  ``A``, ``torque_joint_braking``: v_1^2 <= 2 A (q_max - q_1), with v_1 = v + a dt, q_1 = q + v dt + a dt^2 / 2),
  the larger root of that quadratic in ``a``::

      a <= (-(2 v + A dt) + sqrt(A^2 dt^2 - 4 A v dt + 8 A d)) / (2 dt)

The upper bound is the smaller of the two, but never below ``-A`` (a state already beyond them brakes at ``A``, so the
QP stays feasible wherever the motors can give that deceleration); the lower bound is its mirror image. Without the
bounds a chest push in torque control drove ``torso_roll`` into its +-0.524 rad stop at 5 rad/s (the CoM task, a
strict equality, took the angular momentum it needed from the torso; straight.yaml, 76 N -y mid single support).
"""

from __future__ import annotations

import numpy as np


def upper_acceleration_bound(room: np.ndarray, v: np.ndarray, dt: float, braking: float) -> np.ndarray:
    """The largest joint acceleration [rad/s^2] that keeps each joint `room` [rad] below its limit (module docstring).

    Args:
        room: (n,) q_max - q [rad] (negative: beyond the limit).
        v: (n,) joint velocities [rad/s].
        dt: The period the acceleration is held [s].
        braking: A, the deceleration the joint can be assumed to have [rad/s^2].
    """
    position = 2.0 * (room - v * dt) / dt**2
    discriminant = braking**2 * dt**2 - 4.0 * braking * v * dt + 8.0 * braking * room
    viability = np.where(discriminant >= 0.0,
                         (-(2.0 * v + braking * dt) + np.sqrt(np.maximum(discriminant, 0.0))) / (2.0 * dt), -braking)
    return np.maximum(np.minimum(position, viability), -braking)


def acceleration_bounds(q: np.ndarray, v: np.ndarray, lower: np.ndarray, upper: np.ndarray, dt: float,
                        braking: float, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """(a_min, a_max) (n,) [rad/s^2] keeping each joint inside [lower + margin, upper - margin] [rad].

    Joints without a finite range get +-inf. Where the two bounds would cross (a range narrower than the margins)
    both are their mean.
    """
    q, v = np.asarray(q, float), np.asarray(v, float)
    finite = np.isfinite(lower) & np.isfinite(upper)
    lo_lim, hi_lim = np.where(finite, lower, 0.0), np.where(finite, upper, 0.0)
    a_max = upper_acceleration_bound(hi_lim - margin - q, v, dt, braking)
    a_min = -upper_acceleration_bound(q - (lo_lim + margin), -v, dt, braking)
    crossed = a_min > a_max
    mean = 0.5 * (a_min + a_max)
    a_min, a_max = np.where(crossed, mean, a_min), np.where(crossed, mean, a_max)
    return np.where(finite, a_min, -np.inf), np.where(finite, a_max, np.inf)


__all__ = ["acceleration_bounds", "upper_acceleration_bound"]
