"""daqp (dual active set, dense; Arnström, Bemporad and Axehill 2022), called on the dense data every tick.

The bounds are daqp's simple bounds (the first entries of ``bupper`` / ``blower``, one per
variable up to the last bounded one), the equalities rows of sense 5 (``blower = bupper``),
then ``A_in``. Each solve starts cold: on the walking QPs the active set changes in 1-6
iterations (p50 1), and ``daqp.Model``'s update costs more in Python than the cold setup
saves (measured on straight_torque: 0.063 against 0.039 ms p50). The arrays are allocated
once per structure and only overwritten.

``primal_tol`` is 1e-9 (daqp's default 1e-6): a torque bound may then be exceeded by at most
that, far inside the 1e-6 N m :data:`~wpgen.control.torque_qp.TORQUE_LIMIT_TOLERANCE` that
counts a solve as clipped.
"""

from __future__ import annotations

import time

import daqp
import numpy as np

from wpgen.control.qp.base import DenseQp, QpResult

SENSE_EQUALITY = 5
"""daqp's sense of an equality row."""

PRIMAL_TOLERANCE = 1e-9
"""Largest violation of a constraint daqp accepts at its solution (in the rows' units: N m for torques)."""

STATUSES = {1: "Solved", 2: "SoftOptimal", -1: "PrimalInfeasible", -2: "Cycling", -3: "Unbounded",
            -4: "MaxIterations", -5: "NonConvex", -6: "OverdeterminedInitialActiveSet"}
"""daqp exit flag -> status name (clarabel's where it has one); only "Solved" is used (no soft constraints here)."""


class DaqpQp(DenseQp):
    """One QP structure solved by daqp."""

    name = "daqp"

    def __init__(self, n: int, eq_mask: np.ndarray, in_mask: np.ndarray, bounded: np.ndarray, *,
                 rebuild: bool = False) -> None:
        super().__init__(n, eq_mask, in_mask, bounded, rebuild=rebuild)
        self.n_bounds = int(self.bounded[-1]) + 1 if len(self.bounded) else 0
        """Simple bounds given to daqp: variables 0 .. n_bounds - 1 (unbounded ones among them at +-inf)."""
        m = self.n_bounds + self.m_eq + self.m_in
        self._A = np.zeros((self.m_eq + self.m_in, n))
        self._upper = np.full(m, np.inf)
        self._lower = np.full(m, -np.inf)
        self._sense = np.zeros(m, dtype=np.int32)
        self._sense[self.n_bounds : self.n_bounds + self.m_eq] = SENSE_EQUALITY

    def solve(self, P: np.ndarray, g: np.ndarray, A_eq: np.ndarray, b_eq: np.ndarray, A_in: np.ndarray,
              b_in: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> QpResult:
        A, up, low, nb, m_eq = self._A, self._upper, self._lower, self.n_bounds, self.m_eq
        A[:m_eq], A[m_eq:] = A_eq, A_in
        up[self.bounded], low[self.bounded] = upper[self.bounded], lower[self.bounded]
        up[nb : nb + m_eq] = low[nb : nb + m_eq] = b_eq
        up[nb + m_eq :] = b_in
        start = time.perf_counter()
        x, _, flag, info = daqp.solve(P, g, A, up, low, self._sense, primal_tol=PRIMAL_TOLERANCE)
        elapsed = time.perf_counter() - start
        return QpResult(x=np.asarray(x), status=STATUSES.get(int(flag), f"daqp exit {int(flag)}"),
                        iterations=int(info["iterations"]), solve_time=elapsed)


__all__ = ["DaqpQp", "PRIMAL_TOLERANCE", "STATUSES"]
