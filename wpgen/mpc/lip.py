"""Table-cart model of the CoM (paper II-C, eq. 7-10), discretised at the control period.

The state of eq. 9 splits into two identical, decoupled 3-state systems, one
per horizontal axis: chi = [c, c', c''] with the CoM jerk as input and the ZMP
``c - z/g c''`` (eq. 7) as output. Every array in this package stores the
state of both axes as a (3, 2) array: rows position [m], velocity [m/s],
acceleration [m/s^2]; columns x, y (world).

Holding the jerk constant over each period gives the exact discretisation

    chi[k+1] = A chi[k] + B u[k],   z[k] = C chi[k]

with A = expm(A_ZMP dt) and B = int_0^dt expm(A_ZMP s) B_ZMP ds (eq. 10).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wpgen.params import GRAVITY


@dataclass(frozen=True, eq=False)
class TableCart:
    """Discrete table-cart model of one horizontal axis (eq. 8-10).

    Attributes:
        dt: Sampling period [s].
        com_height: Constant CoM height z above the ground [m].
        A: (3, 3) state transition over one period.
        B: (3,) effect of one period of constant jerk.
        C: (3,) ZMP output row [1, 0, -z/g] (eq. 7).
    """

    dt: float
    com_height: float
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray

    def step(self, chi: np.ndarray, jerk: np.ndarray) -> np.ndarray:
        """State after one period of constant jerk.

        Args:
            chi: (3, 2) state [c; c'; c''] of the x and y axes.
            jerk: (2,) CoM jerk [m/s^3].

        Returns:
            (3, 2) next state.
        """
        return self.A.dot(chi) + np.outer(self.B, jerk)

    def zmp(self, chi: np.ndarray) -> np.ndarray:
        """ZMP C chi (eq. 7) of a (3, 2) state, or of a (..., 3, 2) stack [m]."""
        return np.einsum("i,...ij->...j", self.C, chi)


def table_cart(dt: float, com_height: float, gravity: float = GRAVITY) -> TableCart:
    """Exact zero-order-hold discretisation of the table-cart model (eq. 8-10).

    Args:
        dt: Sampling period [s].
        com_height: Constant CoM height [m].
        gravity: Gravity [m/s^2].
    """
    A = np.array([[1.0, dt, dt**2 / 2.0], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    B = np.array([dt**3 / 6.0, dt**2 / 2.0, dt])
    C = np.array([1.0, 0.0, -com_height / gravity])
    for array in (A, B, C):
        array.setflags(write=False)
    return TableCart(dt=dt, com_height=com_height, A=A, B=B, C=C)


@dataclass(frozen=True, eq=False)
class ZmpPrediction:
    """ZMP over a horizon as an affine function of the initial state and the jerks.

    ``z[1..N] = Px @ chi0 + Pu @ u[0..N-1]`` per axis, where ``z[k]`` is the ZMP
    k periods ahead.

    Attributes:
        Px: (N, 3) effect of the initial state.
        Pu: (N, N) lower-triangular Toeplitz effect of the jerks.
    """

    Px: np.ndarray
    Pu: np.ndarray


def zmp_prediction(model: TableCart, horizon: int) -> ZmpPrediction:
    """Condensed prediction matrices of the ZMP over `horizon` samples (eq. 8 unrolled)."""
    powers = [np.eye(3)]
    for _ in range(horizon):
        powers.append(model.A @ powers[-1])
    Px = np.array([model.C @ powers[k] for k in range(1, horizon + 1)])
    impulse = np.array([model.C @ powers[k] @ model.B for k in range(horizon)])  # z[k+1] per u[0]
    Pu = np.zeros((horizon, horizon))
    for k in range(horizon):
        Pu[k, : k + 1] = impulse[k::-1]
    return ZmpPrediction(Px=Px, Pu=Pu)


__all__ = ["TableCart", "ZmpPrediction", "table_cart", "zmp_prediction"]
