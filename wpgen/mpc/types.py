"""Typed output of the ZMP MPC (paper III-B)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass(frozen=True, eq=False)
class ComTrajectory:
    """Planned CoM motion at every control sample.

    Attributes:
        t: (N,) sample times [s].
        com: (N, 3) CoM position, world [m] (z constant at the table-cart height).
        com_vel: (N, 3) [m/s].
        com_acc: (N, 3) [m/s^2].
        zmp: (N, 2) ZMP of the planned motion, C chi of eq. 8 [m].
        slack: (N,) support-polygon slack the solver needed at each applied sample [m] (0 when feasible).
        stats: Solver statuses, iterations, slack summary for meta.json ``solver``.
        jerk: (N, 2) CoM jerk applied from each sample to the next, the input of eq. 9 [m/s^3]
            (the last row is zero); with the state it gives the exact motion between samples.
        zmp_shift: (N, 2) whole-body minus table-cart ZMP the MPC was given at each sample [m]
            (None: the plain table-cart MPC).
    """

    t: np.ndarray
    com: np.ndarray
    com_vel: np.ndarray
    com_acc: np.ndarray
    zmp: np.ndarray
    slack: np.ndarray
    stats: dict[str, Any] = field(default_factory=dict)
    jerk: np.ndarray | None = None
    zmp_shift: np.ndarray | None = None
