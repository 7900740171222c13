"""Condensed dense QP solved by a warm-started dual active set (Goldfarb-Idnani): the fast path.

Eliminating the states (eq. 8 unrolled, ``z = Px chi0 + Pu u`` per axis)
leaves N jerks per axis with a Hessian ``H = Q Pu'Pu + R I`` that never
changes (same Q and R on x and y, no constraint other than eq. 18), plus one
slack per sample with the diagonal Hessian w_s. Everything that does not
depend on the tick is precomputed once:

* the unconstrained optimum is linear in the state and the reference,
  ``z_free = Fz chi0 + Gz z*`` and ``u_free_0 = ku chi0 + kr z*`` (with s = 0,
  the slack bounds s_k >= 0 active with multiplier w_l / 2);
* a multiplier lambda_i on an edge of sample k moves the predicted ZMP by
  ``-M[:, k] lambda_i n_i`` with ``M = Pu H^-1 Pu'`` (N x N), and the slack of
  sample k by ``lambda_i / w_s``.

Each row (an edge ``n . z_k - s_k <= b`` or a slack bound ``-s_k <= 0``)
touches one sample, so for a set W of active rows the KKT system reduces to
|W| unknowns: ``S_ij = (n_i . n_j) M[k_i, k_j] + [k_i = k_j] / w_s``. When
the unconstrained optimum satisfies every edge it *is* the QP optimum
(convexity) and the solve costs two matrix-vector products; this is most
ticks of a walk.

Otherwise the dual active-set method of Goldfarb and Idnani (1983) adds the
most violated row, taking partial steps that drop the rows whose multipliers
reach zero (a dropped slack bound switches that sample's slack on), so the
dual objective grows at every step and the method cannot cycle. It starts
from the previous tick's active set shifted by one sample (rows with a
negative multiplier removed first), so a walking tick with active edges
typically takes a few steps; a cold start begins from the most violated
edge of each sample. A solve that has not converged after ``MAX_STEPS``
steps is reported unsolved and the caller hands the tick to its fallback.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from wpgen.mpc.backends.base import Backend, MpcProblem, QpSolution, TickData
from wpgen.mpc.lip import zmp_prediction

MAX_STEPS = 40
"""Active-set steps (additions and drops) before the tick is handed to the fallback. Each step
re-solves the |W| x |W| system (about 0.1-0.3 ms at 20-100 active edges), so past ~40 steps (a
state far off the plan with 50+ active edges) HPIPM's sparse Riccati factorisation (~5 ms) is
faster; warm-started walking ticks take 0-30 steps."""

PRIMAL_TOLERANCE = 1e-9
"""Accepted violation of a row [m]: the solution is optimal up to it."""

UNCONSTRAINED = "unconstrained optimum"
"""Status of a tick solved by the precomputed unconstrained optimum (no active edge)."""

ACTIVE_SET = "active set"
"""Status of a tick solved by the dual active set."""


class CondensedBackend(Backend):
    """Dense condensed QP with precomputed factorisation and a warm-started dual active set."""

    name = "condensed"

    def __init__(self, problem: MpcProblem) -> None:
        super().__init__(problem)
        pred = zmp_prediction(problem.model, problem.horizon)
        q, r = problem.zmp_weight, problem.jerk_weight
        hessian = q * pred.Pu.T @ pred.Pu + r * np.eye(problem.horizon)
        hinv_put = scipy.linalg.cho_solve(scipy.linalg.cho_factor(hessian), pred.Pu.T)  # H^-1 Pu'
        self._M = pred.Pu @ hinv_put
        self._Fz = pred.Px - q * self._M @ pred.Px
        self._Gz = q * self._M
        self._ku = -q * hinv_put[0] @ pred.Px
        self._kr = q * hinv_put[0]
        self._u0_per_lambda = hinv_put[0]
        self._inv_ws = 1.0 / problem.slack_weight
        self._bound_lambda = 0.5 * problem.slack_linear_weight  # multiplier of s_k >= 0 when s_k = 0 alone
        self._warm: np.ndarray | None = None

    def reset(self) -> None:
        self._warm = None

    def solve(self, tick: TickData) -> QpSolution:
        z_free = self._Fz.dot(tick.chi0) + self._Gz.dot(tick.zmp_ref)
        normals, offsets = tick.polygons.normals, tick.polygons.offsets
        violation = normals[:, :, 0] * z_free[:, :1] + normals[:, :, 1] * z_free[:, 1:] - offsets
        if violation.max() <= PRIMAL_TOLERANCE:  # the unconstrained optimum is feasible, hence optimal
            self._warm = None
            u0 = self._ku.dot(tick.chi0) + self._kr.dot(tick.zmp_ref)
            return QpSolution(True, u0, z_free, np.zeros(len(z_free)), UNCONSTRAINED, 0)
        rows = _RowSet(tick, z_free, self._M, self._inv_ws, self._bound_lambda)
        warm = self._warm if self._warm is not None and len(self._warm) == rows.size else rows.guess(violation)
        steps = rows.solve(warm)
        if steps is None:
            self._warm = None
            nan = np.full(2, np.nan)
            n = len(tick.zmp_ref)
            return QpSolution(False, nan, np.full((n, 2), np.nan), np.full(n, np.nan),
                              f"{MAX_STEPS} active-set steps spent", MAX_STEPS)
        zmp, slack = rows.primal()
        edges = rows.active_edges()
        u0 = (self._ku.dot(tick.chi0) + self._kr.dot(tick.zmp_ref)
              - self._u0_per_lambda[rows.k[edges]].dot(rows.lam[edges, None] * rows.n[edges]))
        self._warm = rows.shifted_active()
        return QpSolution(True, u0, zmp, np.maximum(slack, 0.0), ACTIVE_SET, steps)


class _RowSet:
    """Rows of one tick (every edge, then one slack bound per sample) and the dual active-set state.

    Slack bounds of samples without an active edge are active with the
    multiplier w_l / 2 and decoupled from everything else, so only the
    active rows of samples that hold an active edge enter the linear systems.
    """

    def __init__(self, tick: TickData, z_free: np.ndarray, M: np.ndarray, inv_ws: float, bound_lambda: float) -> None:
        """Rows of `tick` around the unconstrained optimum `z_free` (N, 2) [m].

        Args:
            tick: The QP data.
            z_free: Unconstrained optimal ZMP [m].
            M: ZMP response to a unit multiplier, ``Pu H^-1 Pu'`` (N, N).
            inv_ws: 1 / w_s [m^2].
            bound_lambda: Multiplier of a slack bound alone at its sample, w_l / 2.
        """
        normals, offsets = tick.polygons.normals, tick.polygons.offsets
        self.samples, self.edges_per_sample = offsets.shape
        self.n_edges = offsets.size
        self.size = self.n_edges + self.samples
        self.k = np.concatenate([np.arange(self.n_edges) // self.edges_per_sample, np.arange(self.samples)])
        self.n = np.vstack([normals.reshape(-1, 2), np.zeros((self.samples, 2))])
        self.b = np.concatenate([offsets.ravel(), np.zeros(self.samples)])
        self.z_free = z_free
        self.M = M
        self.inv_ws = inv_ws
        self.bound_lambda = bound_lambda
        self.active = np.zeros(self.size, bool)
        self.active[self.n_edges:] = True
        self.lam = np.zeros(self.size)
        self.lam[self.n_edges:] = self.bound_lambda

    def active_edges(self) -> np.ndarray:
        return np.flatnonzero(self.active[: self.n_edges])

    def explicit(self, extra_sample: int | None = None) -> np.ndarray:
        """Active rows that enter the linear system: active edges and the active bounds of their samples."""
        edges = self.active_edges()
        samples = self.k[edges]
        if extra_sample is not None:
            samples = np.append(samples, extra_sample)
        bounds = self.n_edges + np.unique(samples)
        return np.concatenate([edges, bounds[self.active[bounds]]])

    def schur(self, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        """S[i, j] = (n_i . n_j) M[k_i, k_j] + [k_i = k_j] / w_s."""
        ki, kj = self.k[i], self.k[j]
        return (self.n[i].dot(self.n[j].T)) * self.M[np.ix_(ki, kj)] + (ki[:, None] == kj[None, :]) * self.inv_ws

    def primal(self) -> tuple[np.ndarray, np.ndarray]:
        """ZMP (N, 2) and slack (N,) of the current multipliers."""
        edges = self.active_edges()
        zmp = self.z_free - self.M[:, self.k[edges]].dot(self.lam[edges, None] * self.n[edges])
        lam_sum = np.bincount(self.k[edges], weights=self.lam[edges], minlength=self.samples)
        bounds = np.where(self.active[self.n_edges:], self.lam[self.n_edges:], 0.0)
        return zmp, (lam_sum + bounds - self.bound_lambda) * self.inv_ws

    def violation(self) -> np.ndarray:
        """Violation of every inactive row [m] (-inf for active rows)."""
        zmp, slack = self.primal()
        v_edges = np.einsum("wi,wi->w", self.n[: self.n_edges], zmp[self.k[: self.n_edges]])
        v = np.concatenate([v_edges - slack[self.k[: self.n_edges]] - self.b[: self.n_edges], -slack])
        v[self.active] = -np.inf
        return v

    def guess(self, violation: np.ndarray) -> np.ndarray:
        """A cold-start active set: the most violated edge of each sample at the unconstrained optimum.

        Args:
            violation: (N, MAX_EDGES) edge violations at the unconstrained optimum [m].
        """
        edges = np.zeros(violation.shape, bool)
        worst = np.argmax(violation, axis=1)
        rows = np.arange(self.samples)
        edges[rows, worst] = violation[rows, worst] > PRIMAL_TOLERANCE
        return np.concatenate([edges.ravel(), np.ones(self.samples, bool)])

    def solve(self, warm: np.ndarray | None) -> int | None:
        """Run the dual active set; returns the number of steps, None if it did not converge."""
        if warm is not None:
            self.start_from(warm)
        steps = 0
        while steps < MAX_STEPS:
            v = self.violation()
            p = int(np.argmax(v))
            if v[p] <= PRIMAL_TOLERANCE:
                return steps
            taken = self.add(p, float(v[p]), MAX_STEPS - steps)
            if taken is None:
                return None
            steps += taken
        return None

    def start_from(self, warm: np.ndarray) -> None:
        """Adopt a guessed active set, then drop rows until every multiplier is >= 0 (dual feasible)."""
        self.active = warm.copy()
        self.lam[:] = 0.0
        self.lam[self.n_edges:] = np.where(self.active[self.n_edges:], self.bound_lambda, 0.0)
        while True:
            rows = self.explicit()
            if rows.size == 0:
                return
            try:
                lam = np.linalg.solve(self.schur(rows, rows), self.free_violation(rows))
            except np.linalg.LinAlgError:
                lam = -np.ones(rows.size)
            negative = lam < 0.0
            if not negative.any():
                self.lam[rows] = lam
                return
            self.active[rows[negative]] = False
            self.lam[rows[negative]] = 0.0

    def free_violation(self, rows: np.ndarray) -> np.ndarray:
        """Violation of `rows` at the unconstrained optimum (s = -w_l / (2 w_s))."""
        v = np.einsum("wi,wi->w", self.n[rows], self.z_free[self.k[rows]])
        return v + self.bound_lambda * self.inv_ws - self.b[rows]

    def add(self, p: int, violation: float, budget: int) -> int | None:
        """Goldfarb-Idnani: raise the multiplier of row p until p is satisfied, dropping blocking rows.

        Returns:
            Steps taken (one per drop, one for the addition), None if p cannot be satisfied.
        """
        extra = int(self.k[p]) if p < self.n_edges else None
        for step in range(1, budget + 1):
            rows = self.explicit(extra)
            s_pp = self.schur(np.array([p]), np.array([p]))[0, 0]
            if rows.size:
                s_wp = self.schur(rows, np.array([p]))[:, 0]
                try:
                    d = -np.linalg.solve(self.schur(rows, rows), s_wp)
                except np.linalg.LinAlgError:
                    return None
                curvature = s_pp + s_wp.dot(d)
            else:
                d, curvature = np.zeros(0), s_pp
            blocking = d < -1e-15
            ratios = self.lam[rows[blocking]] / -d[blocking]
            t_drop = float(ratios.min()) if ratios.size else np.inf
            t_full = violation / curvature if curvature > 1e-15 else np.inf
            if not np.isfinite(min(t_drop, t_full)):
                return None
            t = min(t_drop, t_full)
            self.lam[rows] += t * d
            self.lam[p] += t
            violation -= t * curvature
            if t_full <= t_drop:
                self.active[p] = True
                return step
            j = rows[blocking][int(np.argmin(ratios))]
            self.active[j] = False
            self.lam[j] = 0.0
        return None

    def shifted_active(self) -> np.ndarray:
        """The active set one tick later: sample k+1 becomes sample k; the last sample keeps its own rows too.

        The edges active at the end of the window (where the free final state
        lets the ZMP drift) usually stay active there.
        """
        edges = self.active[: self.n_edges].reshape(self.samples, self.edges_per_sample)
        bounds = self.active[self.n_edges:]
        out_edges, out_bounds = edges.copy(), bounds.copy()
        out_edges[:-1], out_bounds[:-1] = edges[1:], bounds[1:]
        return np.concatenate([out_edges.ravel(), out_bounds])


__all__ = ["ACTIVE_SET", "UNCONSTRAINED", "CondensedBackend"]
