"""A QP of fixed size and sparsity solved by clarabel, built once and updated every tick.

    min_x  1/2 x^T P x + g^T x   s.t.   A_eq x = b_eq,   A_in x <= b_in

The caller assembles dense blocks; :class:`FixedQp` keeps the CSC pattern of the first
call (P: the whole upper triangle; A: the rows' masks), so every later tick only copies
values into clarabel with ``DefaultSolver.update`` (``presolve_enable`` and
``chordal_decomposition_enable`` off, structural zeros kept, as clarabel requires for data
updates). Equilibration is computed once, on the first tick's data, and reused.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import clarabel
import numpy as np
from scipy import sparse

ACCEPTED = ("Solved", "AlmostSolved")
"""clarabel statuses whose solution is used."""


@dataclass(frozen=True)
class QpResult:
    """Outcome of one solve.

    Attributes:
        x: (n,) solution (NaN-free only when ``ok``).
        status: clarabel's status name ("Solved", "PrimalInfeasible", ...).
        iterations: Interior-point iterations.
        solve_time: Wall time of the update and the solve [s].
    """

    x: np.ndarray
    status: str
    iterations: int
    solve_time: float

    @property
    def ok(self) -> bool:
        return self.status in ACCEPTED and bool(np.all(np.isfinite(self.x)))


def solver_settings(**overrides: float | int | bool | str) -> clarabel.DefaultSettings:
    """clarabel settings allowing data updates, single-threaded, no iterative refinement; ``overrides`` by name."""
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.presolve_enable = False
    settings.chordal_decomposition_enable = False
    settings.input_sparse_dropzeros = False
    settings.max_threads = 1
    # Measured on the walking QPs of straight.yaml: 0.59 -> 0.41 ms p50, torques within 1e-3 N m.
    settings.iterative_refinement_enable = False
    for key, value in overrides.items():
        setattr(settings, key, value)
    return settings


class CscPattern:
    """A fixed CSC sparsity pattern over a dense (m, n) block and the gather of its values."""

    def __init__(self, mask: np.ndarray) -> None:
        self.shape = mask.shape
        cols, rows = np.nonzero(mask.T)  # column-major order = CSC order
        self.rows, self.cols = rows, cols
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(cols, minlength=mask.shape[1]))])

    def values(self, dense: np.ndarray) -> np.ndarray:
        """The pattern's entries of ``dense``, in CSC order."""
        return dense[self.rows, self.cols]

    def matrix(self, dense: np.ndarray) -> sparse.csc_matrix:
        """A CSC matrix with this pattern (explicit zeros kept) and the values of ``dense``."""
        return sparse.csc_matrix((self.values(dense), self.rows.copy(), self.indptr.copy()), shape=self.shape)


class FixedQp:
    """One QP structure; clarabel built on the first :meth:`solve`, updated afterwards.

    Args:
        n: Number of variables.
        eq_mask: (m_eq, n) where A_eq may be non-zero.
        in_mask: (m_in, n) where A_in may be non-zero.
        rebuild: Build a new clarabel solver every tick instead of updating (to measure what updating buys).
        settings: clarabel settings overrides.
    """

    def __init__(self, n: int, eq_mask: np.ndarray, in_mask: np.ndarray, *, rebuild: bool = False,
                 **settings: float | int | bool | str) -> None:
        self.n = n
        self.m_eq = eq_mask.shape[0]
        self.P_pattern = CscPattern(np.triu(np.ones((n, n), dtype=bool)))
        self.A_pattern = CscPattern(np.vstack([eq_mask, in_mask]))
        self.cones = [clarabel.ZeroConeT(self.m_eq), clarabel.NonnegativeConeT(in_mask.shape[0])]
        self.settings = solver_settings(**settings)
        self.rebuild = rebuild
        self._solver: clarabel.DefaultSolver | None = None
        self._A = np.zeros(self.A_pattern.shape)
        self._b = np.zeros(self.A_pattern.shape[0])

    def solve(self, P: np.ndarray, g: np.ndarray, A_eq: np.ndarray, b_eq: np.ndarray, A_in: np.ndarray,
              b_in: np.ndarray) -> QpResult:
        """Solve with the given dense data (P symmetric, only its upper triangle is read)."""
        A, b = self._A, self._b
        A[: self.m_eq], A[self.m_eq :] = A_eq, A_in
        b[: self.m_eq], b[self.m_eq :] = b_eq, b_in
        start = time.perf_counter()
        if self._solver is None or self.rebuild:
            self._solver = clarabel.DefaultSolver(
                self.P_pattern.matrix(P), g, self.A_pattern.matrix(A), b, self.cones, self.settings
            )
        else:
            self._solver.update(P=self.P_pattern.values(P), q=g, A=self.A_pattern.values(A), b=b)
        solution = self._solver.solve()
        elapsed = time.perf_counter() - start
        return QpResult(x=np.asarray(solution.x), status=str(solution.status), iterations=int(solution.iterations),
                        solve_time=elapsed)


__all__ = ["ACCEPTED", "CscPattern", "FixedQp", "QpResult", "solver_settings"]
