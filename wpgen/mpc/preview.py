"""LQ preview control of the ZMP (Kajita et al. 2003; paper II-C): the unconstrained baseline.

The paper derives its MPC from Kajita's preview control: a linear-quadratic
controller that minimises eq. 11 for the table-cart model (eq. 8-10) with
the ZMP reference known N samples ahead. Here it minimises exactly the cost
of the MPC, per axis and over an infinite horizon,

    sum_k  Q (C chi_k - z*_k)^2 + R u_k^2,

with the reference held after the last previewed sample. With P the
solution of the discrete algebraic Riccati equation for (A, B, Q C'C, R),
K = (R + B'PB)^-1 B'PA and A_c = A - BK, the optimal input is

    u_k = -K chi_k + sum_{j=1..N} f_j z*_{k+j},
    f_j = (R + B'PB)^-1 B' (A_c')^(j-1) C' Q         (j < N)
    f_N = (R + B'PB)^-1 B' (A_c')^(N-1) (I - A_c')^-1 C' Q   (the held tail).

The gains are computed once; a tick is two dot products. Unlike Kajita's
servo form (which weights jerk increments and adds an integrator), this
keeps the weights of eq. 11, so the only differences to the MPC are the
support-polygon constraints of eq. 18 and the finite horizon: nothing keeps
this ZMP inside the feet (``mpc.kind: preview``, for comparison figures).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg

from wpgen.mpc.backends.base import MpcProblem, TickData
from wpgen.mpc.lip import TableCart


@dataclass(frozen=True, eq=False)
class PreviewGains:
    """Gains of the LQ preview controller of one axis.

    Attributes:
        state: (3,) K, feedback on [c, c', c''] [1/s^3, 1/s^2, 1/s].
        preview: (N,) f_j, feedforward of the reference j samples ahead [1/s^3].
    """

    state: np.ndarray
    preview: np.ndarray


def preview_gains(model: TableCart, horizon: int, zmp_weight: float, jerk_weight: float) -> PreviewGains:
    """LQ preview gains minimising eq. 11 (see the module docstring)."""
    A, B, C = model.A, model.B, model.C
    P = scipy.linalg.solve_discrete_are(A, B[:, None], zmp_weight * np.outer(C, C), np.array([[jerk_weight]]))
    W = 1.0 / (jerk_weight + B @ P @ B)
    K = W * (B @ P @ A)
    A_closed_t = (A - np.outer(B, K)).T
    column = zmp_weight * C  # (A_c')^(j-1) C' Q
    preview = np.empty(horizon)
    for j in range(horizon - 1):
        preview[j] = W * (B @ column)
        column = A_closed_t @ column
    preview[-1] = W * (B @ np.linalg.solve(np.eye(3) - A_closed_t, column))
    return PreviewGains(state=K, preview=preview)


class PreviewController:
    """The LQ preview law as a receding-horizon controller (same tick interface as the MPC)."""

    def __init__(self, problem: MpcProblem) -> None:
        self.gains = preview_gains(problem.model, problem.horizon, problem.zmp_weight, problem.jerk_weight)

    def control(self, tick: TickData, t: float) -> tuple[np.ndarray, float]:
        """(jerk (2,) [m/s^3], polygon slack 0.0) at time t [s]."""
        return (-self.gains.state).dot(tick.chi0) + self.gains.preview.dot(tick.zmp_ref), 0.0

    def stats(self) -> dict[str, Any]:
        """meta.json ``solver`` figures: the feedback gains (no solver runs)."""
        return {"kind": "preview", "state_gain": self.gains.state.tolist()}


__all__ = ["PreviewController", "PreviewGains", "preview_gains"]
