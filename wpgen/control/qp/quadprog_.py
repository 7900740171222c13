"""quadprog (Goldfarb-Idnani dual active set, dense), a second active-set solver to check daqp against.

quadprog solves ``min 1/2 x'Gx - a'x  s.t.  C'x >= b`` (the first ``meq`` columns equalities)
from scratch at each call and needs G positive definite: the torque QP's is (``torque_weight``
on the torques, ``force_weight`` plus 1e-9 on the wrenches). Its errors are messages: an
inconsistent constraint set becomes "PrimalInfeasible", a G that is not positive definite
"NonConvex".
"""

from __future__ import annotations

import time

import numpy as np
import quadprog

from wpgen.control.qp.base import DenseQp, QpResult

ERRORS = {"constraints are inconsistent": "PrimalInfeasible", "not positive definite": "NonConvex"}
"""Part of a quadprog ValueError message -> status name."""


class QuadprogQp(DenseQp):
    """One QP structure solved by quadprog."""

    name = "quadprog"

    def __init__(self, n: int, eq_mask: np.ndarray, in_mask: np.ndarray, bounded: np.ndarray, *,
                 rebuild: bool = False) -> None:
        super().__init__(n, eq_mask, in_mask, bounded, rebuild=rebuild)
        nb = len(self.bounded)
        m = self.m_eq + self.m_in + 2 * nb
        self._C = np.zeros((m, n))  # rows of C' x >= b: A_eq, -A_in, -x (upper bounds), x (lower bounds)
        first = self.m_eq + self.m_in
        self._C[first + np.arange(nb), self.bounded] = -1.0
        self._C[first + nb + np.arange(nb), self.bounded] = 1.0
        self._b = np.zeros(m)

    def solve(self, P: np.ndarray, g: np.ndarray, A_eq: np.ndarray, b_eq: np.ndarray, A_in: np.ndarray,
              b_in: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> QpResult:
        C, b, m_eq, nb = self._C, self._b, self.m_eq, len(self.bounded)
        m_rows = m_eq + self.m_in
        C[:m_eq], C[m_eq:m_rows] = A_eq, -A_in
        b[:m_eq], b[m_eq:m_rows] = b_eq, -b_in
        b[m_rows : m_rows + nb], b[m_rows + nb :] = -upper[self.bounded], lower[self.bounded]
        start = time.perf_counter()
        try:
            x, _, _, iterations, _, _ = quadprog.solve_qp(P, -g, C.T, b, m_eq)
            status = "Solved"
        except ValueError as exc:
            x, iterations = np.full(self.n, np.nan), np.zeros(1, dtype=int)
            status = next((name for text, name in ERRORS.items() if text in str(exc)), f"quadprog: {exc}")
        elapsed = time.perf_counter() - start
        return QpResult(x=np.asarray(x), status=status, iterations=int(iterations[0]), solve_time=elapsed)


__all__ = ["ERRORS", "QuadprogQp"]
