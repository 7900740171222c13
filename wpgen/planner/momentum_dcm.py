"""The DCM of the whole body: the CoM's DCM plus the angular momentum the body must shed (push recovery, issue 19).

The centroidal dynamics on flat ground (Orin, Goswami & Lee 2013), CoM ``c`` at height ``z`` above the CoP ``p``,
mass ``m``, vertical force ``m g``, angular momentum about the CoM ``L`` (world axes):

    m c_ddot = f,   L_dot = (p - c) x f   =>   c_ddot_xy = omega^2 (c - p)_xy + (e_z x L_dot)_xy / (m z),

with ``omega^2 = g / z`` and ``e_z x L = (-L_y, L_x, 0)``: a rate of angular momentum moves the CoM as a CoP
offset of ``-(e_z x L_dot) / (m g)`` would (the centroidal moment pivot, Popovic, Goswami & Herr 2005; Lee &
Goswami 2012). The DCM ``xi = c + c_dot / omega`` then obeys ``xi_dot = omega (xi - p) + (e_z x L_dot) / (m z
omega)``: momentum the body holds must be shed before its joints reach their limits, and shedding ``L`` to 0
(``Delta L = -L``) moves the DCM by ``-(e_z x L) / (m z omega)``. The DCM of the body once its momentum is gone
(a shedding fast against ``1 / omega``) is

    xi_L = c + (c_dot - k (e_z x L) / (m z)) / omega  [m],   k: the share of L counted
                                                           (``planner.step_adjustment_momentum_gain``).

Sign, on issue 19's push 20 (62.9 N at -56 deg, mostly -y, on the chest above the CoM): the push and the floor's
reaction that holds the CoM both turn the body about +x (L_x from -0.2 to 3.3 kg m^2/s), and shedding +L_x
needs a floor force towards -y, so xi_L moves towards -y, the push's side, by L_x / (m z omega) (44 mm at 3.3 kg
m^2/s, m = 33.06 kg, z = 0.52 m); c + c_dot / omega alone moved 18 mm.
"""

from __future__ import annotations

import numpy as np


def momentum_velocity(momentum: np.ndarray, mass: float, height: float) -> np.ndarray:
    """(2,) the CoM velocity [m/s] that shedding the angular momentum L (3,) [kg m^2/s] adds: -(e_z x L)_xy / (m z).

    Args:
        momentum: Angular momentum about the CoM, world axes [kg m^2/s].
        mass: Robot mass m [kg].
        height: CoM height z above the ground [m].
    """
    L = np.asarray(momentum, float)
    return np.array([L[1], -L[0]]) / (mass * height)


def momentum_dcm(com: np.ndarray, com_vel: np.ndarray, momentum: np.ndarray, mass: float, height: float,
                 omega: float, gain: float = 1.0) -> np.ndarray:
    """(2,) xi_L = c + (c_dot - gain (e_z x L) / (m z)) / omega [m] (module docstring).

    Args:
        com, com_vel: CoM position [m] and velocity [m/s] (x, y used).
        momentum: (3,) angular momentum about the CoM, world axes [kg m^2/s].
        mass: m [kg]. height: z [m]. omega: sqrt(g / z) [1/s].
        gain: Share of L counted [-] (0: the CoM's DCM).
    """
    velocity = np.asarray(com_vel, float)[:2] + gain * momentum_velocity(momentum, mass, height)
    return np.asarray(com, float)[:2] + velocity / omega


__all__ = ["momentum_dcm", "momentum_velocity"]
