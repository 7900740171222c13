"""Clarabel (sparse interior point, called directly) on the multiple-shooting QP.

The solver object is built once; every tick only overwrites the numeric data
of its fixed sparsity (``update``), so the symbolic factorisation is reused.
Interior-point methods do not warm start, so the iteration count does not
drop from tick to tick.
"""

from __future__ import annotations

import clarabel
import numpy as np
import scipy.sparse

from wpgen.mpc.backends.base import Backend, MpcProblem, QpSolution, TickData
from wpgen.mpc.backends.multiple_shooting import NX, MultipleShootingQp


class ClarabelBackend(Backend):
    """``min 1/2 x'Px + q'x, Ax + s = b``: gaps and chi_0 in the zero cone, eq. 18 and s >= 0 in the orthant."""

    name = "clarabel"

    def __init__(self, problem: MpcProblem) -> None:
        super().__init__(problem)
        self.qp = MultipleShootingQp(problem)
        qp = self.qp
        eq_rows = qp.gap_rows.ravel()
        ineq_rows = qp.poly_rows.ravel()
        ids = scipy.sparse.csc_matrix(
            (np.arange(1, qp.a_nnz + 1, dtype=float), qp.a_indices, qp.a_indptr), shape=(qp.n_con, qp.n_var)
        )
        n = problem.horizon
        fix_x0 = scipy.sparse.csc_matrix((np.ones(NX), (np.arange(NX), np.arange(NX))), shape=(NX, qp.n_var))
        slack_cols = qp.slack_vars
        slack_bound = scipy.sparse.csc_matrix((np.ones(n), (np.arange(n), slack_cols)), shape=(n, qp.n_var))
        # Constant rows carry ids beyond the QP's nonzeros: qp.a_nnz + 1 .. (x0 rows +1, slack rows -1).
        fix_ids = fix_x0 * (qp.a_nnz + 1)
        slack_ids = slack_bound * (qp.a_nnz + 2)
        stacked = scipy.sparse.vstack([ids[eq_rows], fix_ids, ids[ineq_rows], slack_ids]).tocsc()
        stacked.sort_indices()
        source = stacked.data.astype(int)
        self._from_qp = np.flatnonzero(source <= qp.a_nnz)
        self._qp_index = source[self._from_qp] - 1
        self._values = np.where(source == qp.a_nnz + 1, 1.0, np.where(source == qp.a_nnz + 2, -1.0, 0.0))
        self._indices, self._indptr, self._shape = stacked.indices, stacked.indptr, stacked.shape
        self._eq_rows, self._ineq_rows = eq_rows, ineq_rows
        self._n_eq = len(eq_rows) + NX
        self._n_ineq = len(ineq_rows) + n
        self._P = scipy.sparse.triu(qp.H).tocsc()
        self._solver: clarabel.DefaultSolver | None = None

    def _data(self, tick: TickData) -> tuple[np.ndarray, scipy.sparse.csc_matrix, np.ndarray]:
        sparse = self.qp.build(tick)
        values = self._values.copy()
        values[self._from_qp] = sparse.A.data[self._qp_index]
        A = scipy.sparse.csc_matrix((values, self._indices, self._indptr), shape=self._shape)
        b = np.concatenate([np.zeros(len(self._eq_rows)), sparse.lbx[:NX], sparse.uba[self._ineq_rows],
                            np.zeros(self.problem.horizon)])
        return sparse.g, A, b

    def solve(self, tick: TickData) -> QpSolution:
        q, A, b = self._data(tick)
        if self._solver is None:
            settings = clarabel.DefaultSettings()
            settings.verbose = False
            settings.presolve_enable = False
            cones = [clarabel.ZeroConeT(self._n_eq), clarabel.NonnegativeConeT(self._n_ineq)]
            self._solver = clarabel.DefaultSolver(self._P, q, A, b, cones, settings)
        else:
            self._solver.update(q=q, A=A.data, b=b)
        solution = self._solver.solve()
        solved = solution.status == clarabel.SolverStatus.Solved
        jerk, zmp, slack = self.qp.unpack(np.asarray(solution.x))
        return QpSolution(solved, jerk, zmp, slack, str(solution.status), int(solution.iterations))


__all__ = ["ClarabelBackend"]
