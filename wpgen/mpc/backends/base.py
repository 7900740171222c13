"""The QP of eq. 19 at one tick, and the interface every solver backend implements.

Discretised on the control grid (samples k = 1..N of the preview window,
jerk held constant over each period, the polygon slack s_k >= 0 shared by
the edges of sample k), the problem every backend solves is

    min   dt sum_k [ Q |z_k - z*_k|^2 + w_s s_k^2 + w_l s_k ] + dt sum_k R |u_{k-1}|^2
    s.t.  chi_{k+1} = A chi_k + B u_k,  chi_0 = current state        (eq. 8-10, 19)
          n_ki . z_k <= b_ki + s_k,  z_k = C chi_k,  s_k >= 0         (eq. 18)

with Q = ``zmp_weight``, R = ``jerk_weight``, w_s = ``slack_weight`` and
w_l = ``slack_linear_weight``. The linear slack term makes the penalty exact:
with the cost scaled by 1 / (2 dt), the slack of sample k stays exactly zero
while the multipliers of its edges sum to less than w_l / 2.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from wpgen.mpc.lip import TableCart, table_cart
from wpgen.mpc.polygon import SupportPolygons
from wpgen.params import GRAVITY, MpcParams


@dataclass(frozen=True)
class MpcProblem:
    """The fixed part of eq. 19: horizon, model and weights.

    Attributes:
        horizon: N, preview samples.
        dt: Sampling period [s].
        com_height: Constant CoM height [m].
        zmp_weight: Q [1/m^2].
        jerk_weight: R [s^6/m^2].
        slack_weight: w_s [1/m^2].
        slack_linear_weight: w_l [1/m].
        gravity: [m/s^2].
    """

    horizon: int
    dt: float
    com_height: float
    zmp_weight: float
    jerk_weight: float
    slack_weight: float
    slack_linear_weight: float
    gravity: float = GRAVITY

    @classmethod
    def from_params(cls, params: MpcParams, dt: float) -> "MpcProblem":
        return cls(
            horizon=params.horizon_samples,
            dt=dt,
            com_height=params.com_height,
            zmp_weight=params.zmp_weight,
            jerk_weight=params.jerk_weight,
            slack_weight=params.slack_weight,
            slack_linear_weight=params.slack_linear_weight,
        )

    @property
    def model(self) -> TableCart:
        return table_cart(self.dt, self.com_height, self.gravity)


@dataclass(frozen=True, eq=False)
class TickData:
    """The part of eq. 19 that changes at every tick.

    Attributes:
        chi0: (3, 2) current state [c; c'; c''] of the x and y axes (eq. 9).
        zmp_ref: (N, 2) ZMP reference at preview samples 1..N, world [m].
        polygons: Support polygons of preview samples 1..N (eq. 18).
    """

    chi0: np.ndarray
    zmp_ref: np.ndarray
    polygons: SupportPolygons


@dataclass(frozen=True, eq=False)
class QpSolution:
    """What a backend returns for one tick.

    Attributes:
        solved: The solver reported success.
        jerk: (2,) first input u_0, the one applied [m/s^3].
        zmp: (N, 2) predicted ZMP at samples 1..N [m].
        slack: (N,) polygon slack at samples 1..N [m].
        status: The solver's own status text.
        iterations: Solver iterations (active-set steps, IPM iterations); -1 where the solver does not report them.
    """

    solved: bool
    jerk: np.ndarray
    zmp: np.ndarray
    slack: np.ndarray
    status: str
    iterations: int


class Backend(abc.ABC):
    """A QP solver for eq. 19, built once for a problem and called at every tick.

    Backends keep whatever they can reuse between ticks (factorisations,
    sparsity, the previous solution as a warm start); ``reset`` forgets the
    warm start.
    """

    name: ClassVar[str]

    def __init__(self, problem: MpcProblem) -> None:
        self.problem = problem

    @abc.abstractmethod
    def solve(self, tick: TickData) -> QpSolution:
        """Solve eq. 19 for one tick."""

    def reset(self) -> None:  # noqa: B027 (an optional hook: backends without a warm start keep this no-op)
        """Forget the warm start (the next solve starts cold)."""


__all__ = ["Backend", "MpcProblem", "QpSolution", "TickData"]
