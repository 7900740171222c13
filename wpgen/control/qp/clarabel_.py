"""clarabel (interior point, sparse), built once per structure and updated every tick.

:class:`FixedQp` keeps the CSC pattern of the first call (P: the whole upper triangle; A:
the rows' masks), so every later tick only copies values into clarabel with
``DefaultSolver.update`` (``presolve_enable`` and ``chordal_decomposition_enable`` off,
structural zeros kept, as clarabel requires for data updates). Equilibration is computed
once, on the first tick's data, and reused. The bounds are the last rows of the cone's
orthant: ``x_i <= upper_i`` for each bounded variable, then ``-x_i <= -lower_i``.
"""

from __future__ import annotations

import time

import clarabel
import numpy as np
from scipy import sparse

from wpgen.control.qp.base import DenseQp, QpResult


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


class FixedQp(DenseQp):
    """One QP structure; clarabel built on the first :meth:`solve`, updated afterwards.

    Args:
        n, eq_mask, in_mask, bounded, rebuild: As :class:`~wpgen.control.qp.base.DenseQp` (``rebuild``: a new
            clarabel solver every tick instead of updating, to measure what updating buys).
        settings: clarabel settings overrides.
    """

    name = "clarabel"

    def __init__(self, n: int, eq_mask: np.ndarray, in_mask: np.ndarray, bounded: np.ndarray | None = None, *,
                 rebuild: bool = False, **settings: float | int | bool | str) -> None:
        bounded = np.zeros(n, dtype=bool) if bounded is None else np.asarray(bounded, dtype=bool)
        super().__init__(n, eq_mask, in_mask, bounded, rebuild=rebuild)
        bound_rows = np.eye(n, dtype=bool)[self.bounded]
        self.P_pattern = CscPattern(np.triu(np.ones((n, n), dtype=bool)))
        self.A_pattern = CscPattern(np.vstack([eq_mask, in_mask, bound_rows, bound_rows]))
        m_orthant = self.m_in + 2 * len(self.bounded)
        self.cones = [clarabel.ZeroConeT(self.m_eq), clarabel.NonnegativeConeT(m_orthant)]
        self.settings = solver_settings(**settings)
        self._solver: clarabel.DefaultSolver | None = None
        self._A = np.zeros(self.A_pattern.shape)
        self._b = np.zeros(self.A_pattern.shape[0])
        first_bound = self.m_eq + self.m_in
        self._upper_rows = slice(first_bound, first_bound + len(self.bounded))
        self._lower_rows = slice(first_bound + len(self.bounded), None)
        rows = np.arange(len(self.bounded))
        self._A[first_bound + rows, self.bounded] = 1.0
        self._A[first_bound + len(self.bounded) + rows, self.bounded] = -1.0

    def solve(self, P: np.ndarray, g: np.ndarray, A_eq: np.ndarray, b_eq: np.ndarray, A_in: np.ndarray,
              b_in: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> QpResult:
        """Solve with the given dense data (P symmetric, only its upper triangle is read)."""
        A, b = self._A, self._b
        m_eq, m_rows = self.m_eq, self.m_eq + self.m_in
        A[:m_eq], A[m_eq:m_rows] = A_eq, A_in
        b[:m_eq], b[m_eq:m_rows] = b_eq, b_in
        if len(self.bounded):
            b[self._upper_rows] = upper[self.bounded]
            b[self._lower_rows] = -lower[self.bounded]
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


__all__ = ["CscPattern", "FixedQp", "solver_settings"]
