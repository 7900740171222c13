"""The whole-body ZMP of a joint trajectory: the centroidal momentum of every link, not the CoM alone.

The table-cart model (eq. 7) puts the ZMP at p = c - z/g c'' (c at a constant height z). The
robot's real ZMP follows from the rate of its centroidal momentum: with the linear part
m c'' and the angular part L' (about the CoM, world axes), the ground reaction's vertical
force is f_z = m (c''_z + g), and its moment about the ground point p vanishes in x and y:

    p_x = c_x - (m c_z c''_x + L'_y) / f_z
    p_y = c_y - (m c_z c''_y - L'_x) / f_z

(ground at z = 0). The swinging legs' angular momentum makes L' large on brisk walks,
so the whole-body ZMP leaves the planned one by centimetres (README, "Whole-body ZMP").

Velocities and accelerations come from the joint trajectory by central differences on
the configuration manifold (``pinocchio.difference``: the base's twist in its own frame),
and Pinocchio's ``computeCentroidalMomentumTimeVariation`` sums the momentum of every link.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wpgen.ik.types import JointTrajectory
from wpgen.params import GRAVITY
from wpgen.robot import Robot


@dataclass(frozen=True, eq=False)
class CentroidalMotion:
    """Centroidal quantities at every sample of a joint trajectory (world axes).

    Attributes:
        t: (N,) [s].
        com: (N, 3) CoM [m].
        com_acc: (N, 3) CoM acceleration [m/s^2] (the linear momentum rate over the mass).
        momentum_rate: (N, 3) rate of the angular momentum about the CoM, L' [N m].
        mass: Total mass [kg].
    """

    t: np.ndarray
    com: np.ndarray
    com_acc: np.ndarray
    momentum_rate: np.ndarray
    mass: float


def configurations(robot: Robot, joints: JointTrajectory) -> np.ndarray:
    """(N, nq) Pinocchio configurations of a joint trajectory (joints in the robot's order)."""
    n = len(joints.t)
    base_quat_xyzw = joints.base_quat_wxyz[:, [1, 2, 3, 0]]
    base_quat_xyzw = base_quat_xyzw / np.linalg.norm(base_quat_xyzw, axis=1)[:, None]
    return np.hstack([joints.base_position, base_quat_xyzw, joints.q]).reshape(n, robot.model.nq)


def joint_motion(model: pin.Model, q: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Velocities and accelerations (N, nv) of configurations q (N, nq) sampled every dt [s].

    Central differences on the manifold: v_k = (q_{k+1} - q_{k-1}) / (2 dt), then
    a_k = (v_{k+1} - v_{k-1}) / (2 dt), the derivative of that velocity (a velocity kink,
    e.g. a joint stopping on its limit, spreads over +-20 ms instead of one 10 ms spike).
    The first and last samples take their neighbour's velocity and acceleration (the walks
    start and end standing).
    """
    n = q.shape[0]
    v = np.zeros((n, model.nv))
    a = np.zeros((n, model.nv))
    if n < 3:
        return v, a
    for k in range(1, n - 1):
        v[k] = pin.difference(model, q[k - 1], q[k + 1]) / (2.0 * dt)
    v[0], v[-1] = v[1], v[-2]
    a[1:-1] = (v[2:] - v[:-2]) / (2.0 * dt)
    a[0], a[-1] = a[1], a[-2]
    return v, a


def centroidal_motion(robot: Robot, joints: JointTrajectory) -> CentroidalMotion:
    """CoM, CoM acceleration and angular momentum rate of every link of a joint trajectory."""
    model = robot.model
    data = model.createData()
    n = len(joints.t)
    dt = float(joints.t[1] - joints.t[0]) if n > 1 else 1.0
    q = configurations(robot, joints)
    v, a = joint_motion(model, q, dt)
    com = np.empty((n, 3))
    rate = np.empty((n, 6))
    for k in range(n):
        rate[k] = pin.computeCentroidalMomentumTimeVariation(model, data, q[k], v[k], a[k]).vector
        com[k] = data.com[0]
    mass = float(data.mass[0])
    return CentroidalMotion(np.asarray(joints.t, float).copy(), com, rate[:, :3] / mass, rate[:, 3:], mass)


def zmp_of_motion(motion: CentroidalMotion, gravity: float = GRAVITY) -> np.ndarray:
    """(N, 2) whole-body ZMP on the ground plane z = 0 [m] (module docstring)."""
    c, acc, rate, m = motion.com, motion.com_acc, motion.momentum_rate, motion.mass
    fz = m * (acc[:, 2] + gravity)
    px = c[:, 0] - (m * c[:, 2] * acc[:, 0] + rate[:, 1]) / fz
    py = c[:, 1] - (m * c[:, 2] * acc[:, 1] - rate[:, 0]) / fz
    return np.column_stack([px, py])


def whole_body_zmp(robot: Robot, joints: JointTrajectory) -> np.ndarray:
    """(N, 2) whole-body ZMP of a joint trajectory [m]."""
    return zmp_of_motion(centroidal_motion(robot, joints))


__all__ = ["CentroidalMotion", "centroidal_motion", "configurations", "joint_motion", "whole_body_zmp", "zmp_of_motion"]
