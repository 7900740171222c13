"""The dense QP every torque-QP backend solves, and what a solve returns.

    min_x  1/2 x^T P x + g^T x   s.t.   A_eq x = b_eq,   A_in x <= b_in,   lower <= x <= upper

A backend is built for one structure (the number of variables, the rows' sparsity, which
variables are bounded) and then called with the dense data of every tick. The bounds are
separate from ``A_in`` so that an active-set solver can treat them as simple bounds; a solver
without them (clarabel) writes them as the rows ``x <= upper`` then ``-x <= -lower``.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

ACCEPTED = ("Solved", "AlmostSolved")
"""Statuses whose solution is used (clarabel's names; every backend maps its own onto them)."""


@dataclass(frozen=True)
class QpResult:
    """Outcome of one solve.

    Attributes:
        x: (n,) solution (NaN-free only when ``ok``).
        status: The status name, clarabel's vocabulary ("Solved", "PrimalInfeasible", ...; a backend maps its own
            codes onto these names where they mean the same, and keeps its own name otherwise).
        iterations: Solver iterations (interior-point iterations, active-set changes).
        solve_time: Wall time of the update and the solve [s].
    """

    x: np.ndarray
    status: str
    iterations: int
    solve_time: float

    @property
    def ok(self) -> bool:
        return self.status in ACCEPTED and bool(np.all(np.isfinite(self.x)))


class DenseQp(abc.ABC):
    """One QP structure, solved at every tick with new values.

    Args:
        n: Number of variables.
        eq_mask: (m_eq, n) where A_eq may be non-zero.
        in_mask: (m_in, n) where A_in may be non-zero.
        bounded: (n,) variables with finite bounds (both sides); the others' ``lower`` / ``upper`` are ignored.
        rebuild: Build the solver anew at every solve instead of updating it (where the backend keeps one).
    """

    name: ClassVar[str]

    def __init__(self, n: int, eq_mask: np.ndarray, in_mask: np.ndarray, bounded: np.ndarray, *,
                 rebuild: bool = False) -> None:
        self.n = n
        self.m_eq = eq_mask.shape[0]
        self.m_in = in_mask.shape[0]
        self.bounded = np.flatnonzero(bounded)
        """Indices of the bounded variables."""
        self.rebuild = rebuild

    @abc.abstractmethod
    def solve(self, P: np.ndarray, g: np.ndarray, A_eq: np.ndarray, b_eq: np.ndarray, A_in: np.ndarray,
              b_in: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> QpResult:
        """Solve with the given dense data (P symmetric; lower, upper (n,), read at the bounded variables)."""


__all__ = ["ACCEPTED", "DenseQp", "QpResult"]
