"""Eq. 19 as a sparse multiple-shooting QP with a fixed sparsity (the paper's transcription).

Decision variables, stage by stage (the ``[x0 u0 x1 u1 ... xN]`` layout HPIPM
requires and every other solver accepts):

* x_k = [c_x, c'_x, c''_x, c_y, c'_y, c''_y, s_k] (7): the state of eq. 9 and
  the polygon slack of sample k;
* u_k = [jerk_x, jerk_y, sigma_k] (3): the input of eq. 9 and the next slack.

Constraints, in the order ``[gap0 lincon0 gap1 lincon1 ... lincon_N]``:

* gap_k: x_{k+1} = A7 x_k + B7 u_k, the exact discretisation of eq. 8-10
  with s_{k+1} = sigma_k;
* lincon_k (k >= 1): n_ki . (c_k - z/g c''_k) - s_k <= b_ki, eq. 18 with
  ``polygon.MAX_EDGES`` rows per sample (padding rows have zero normals, so
  the sparsity never changes).

chi_0 is fixed through equal bounds, s_k >= 0 through a lower bound. The
objective is the one of :mod:`wpgen.mpc.backends.base` as ``1/2 x'Hx + g'x``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse

from wpgen.mpc.backends.base import MpcProblem, TickData
from wpgen.mpc.polygon import MAX_EDGES

NX = 7
"""State size per stage: chi (6) + slack (1)."""

NU = 3
"""Input size per stage: jerk (2) + next slack (1)."""

_C, _A, _S = (0, 3), (2, 5), 6  # positions of c and c'' (x, y) and of the slack in x_k
_JERK, _SIGMA = (0, 1), 2


def var_x(k: int, i: int) -> int:
    """Index of component i of x_k."""
    return k * (NX + NU) + i


def var_u(k: int, j: int) -> int:
    """Index of component j of u_k."""
    return k * (NX + NU) + NX + j


@dataclass(frozen=True, eq=False)
class SparseQp:
    """Eq. 19 for one tick: ``min 1/2 x'Hx + g'x, lba <= A x <= uba, lbx <= x <= ubx``.

    Attributes:
        H: Constant Hessian (CSC).
        A: Constraint matrix (CSC, the fixed sparsity of :class:`MultipleShootingQp`).
        g, lba, uba, lbx, ubx: Vectors of the tick.
    """

    H: scipy.sparse.csc_matrix
    A: scipy.sparse.csc_matrix
    g: np.ndarray
    lba: np.ndarray
    uba: np.ndarray
    lbx: np.ndarray
    ubx: np.ndarray


class _Triplets:
    """(row, column, value) lists of a sparse matrix being assembled."""

    def __init__(self) -> None:
        self.rows: list[int] = []
        self.cols: list[int] = []
        self.vals: list[float] = []

    def add(self, row: int, col: int, value: float) -> None:
        self.rows.append(int(row))
        self.cols.append(int(col))
        self.vals.append(float(value))


class MultipleShootingQp:
    """Builds the sparse QP of every tick in one fixed sparsity (see the module docstring)."""

    def __init__(self, problem: MpcProblem) -> None:
        self.problem = problem
        n = problem.horizon
        self.hg = problem.com_height / problem.gravity  # z/g of eq. 7 [s^2]
        self.n_var = n * (NX + NU) + NX
        self.gap_rows = np.array([self._gap_start(k) + np.arange(NX) for k in range(n)])  # (N, NX)
        self.poly_rows = np.array([self._lincon_start(k) + np.arange(MAX_EDGES) for k in range(1, n + 1)])
        self.n_con = int(self.poly_rows[-1, -1]) + 1
        self.slack_vars = np.array([var_x(k, _S) for k in range(1, n + 1)])
        self._idx_c = np.array([[var_x(k, _C[axis]) for k in range(1, n + 1)] for axis in range(2)])
        self._idx_a = np.array([[var_x(k, _A[axis]) for k in range(1, n + 1)] for axis in range(2)])
        dynamics = self._dynamics()
        self._const_values = np.array(dynamics.vals)
        # Polygon entries of sample k, edge r: coefficients of c_x, c''_x, c_y, c''_y and s_k.
        poly_cols = np.column_stack([self._idx_c[0], self._idx_a[0], self._idx_c[1], self._idx_a[1], self.slack_vars])
        rows = np.concatenate([dynamics.rows, np.repeat(self.poly_rows[:, :, None], 5, axis=2).ravel()])
        cols = np.concatenate([dynamics.cols, np.repeat(poly_cols[:, None, :], MAX_EDGES, axis=1).ravel()])
        ids = np.arange(1, len(rows) + 1, dtype=float)  # entry ids, to find each entry's CSC position
        pattern = scipy.sparse.csc_matrix((ids, (rows, cols)), shape=(self.n_con, self.n_var))
        pattern.sort_indices()
        self._csc_order = pattern.data.astype(int) - 1
        self.a_indices, self.a_indptr = pattern.indices.copy(), pattern.indptr.copy()
        self.a_nnz = len(pattern.data)
        self.H = self._hessian()
        self._lba = np.zeros(self.n_con)
        self._lba[self.poly_rows.ravel()] = -np.inf
        self._uba = np.zeros(self.n_con)
        self._lbx = np.full(self.n_var, -np.inf)
        self._lbx[self.slack_vars] = 0.0
        self._ubx = np.full(self.n_var, np.inf)

    def _gap_start(self, k: int) -> int:
        """First row of gap_k: gap0, then (gap_k, lincon_k) pairs."""
        return 0 if k == 0 else NX + (k - 1) * (NX + MAX_EDGES)

    def _lincon_start(self, k: int) -> int:
        """First row of lincon_k, k = 1..N (lincon_N follows lincon_{N-1})."""
        n = self.problem.horizon
        return self._gap_start(k) + NX if k < n else self._gap_start(n - 1) + NX + (MAX_EDGES if n > 1 else 0)

    def _dynamics(self) -> _Triplets:
        """Entries of the gap constraints ``A7 x_k + B7 u_k - x_{k+1} = 0`` (eq. 8-10)."""
        model = self.problem.model
        out = _Triplets()
        for k in range(self.problem.horizon):
            gap = self.gap_rows[k]
            for axis, base in enumerate((0, 3)):
                for i in range(3):
                    for j in np.flatnonzero(model.A[i]):
                        out.add(gap[base + i], var_x(k, base + j), model.A[i, j])
                    out.add(gap[base + i], var_u(k, _JERK[axis]), model.B[i])
            out.add(gap[_S], var_u(k, _SIGMA), 1.0)
            for i in range(NX):
                out.add(gap[i], var_x(k + 1, i), -1.0)
        return out

    def _hessian(self) -> scipy.sparse.csc_matrix:
        """``2 dt (Q C'C, w_s, R)`` on (c, c'') of x_1..x_N, their slack, and the jerks."""
        p, hg = self.problem, self.hg
        out = _Triplets()
        for axis in range(2):
            for c, a in zip(self._idx_c[axis], self._idx_a[axis]):
                for i, j, v in ((c, c, 1.0), (c, a, -hg), (a, c, -hg), (a, a, hg * hg)):
                    out.add(i, j, 2 * p.dt * p.zmp_weight * v)
            for k in range(p.horizon):
                out.add(var_u(k, _JERK[axis]), var_u(k, _JERK[axis]), 2 * p.dt * p.jerk_weight)
        for s in self.slack_vars:
            out.add(s, s, 2 * p.dt * p.slack_weight)
        hessian = scipy.sparse.csc_matrix((out.vals, (out.rows, out.cols)), shape=(self.n_var, self.n_var))
        hessian.sort_indices()
        return hessian

    def a_values(self, tick: TickData) -> np.ndarray:
        """Nonzeros of A in CSC order for a tick (the sparsity never changes)."""
        n = tick.polygons.normals
        nx, ny = n[:, :, 0], n[:, :, 1]
        poly = np.stack([nx, -self.hg * nx, ny, -self.hg * ny, -np.ones_like(nx)], axis=2)
        return np.concatenate([self._const_values, poly.ravel()])[self._csc_order]

    def build(self, tick: TickData) -> SparseQp:
        """The QP of one tick."""
        p, hg = self.problem, self.hg
        A = scipy.sparse.csc_matrix((self.a_values(tick), self.a_indices, self.a_indptr), shape=(self.n_con, self.n_var))
        g = np.zeros(self.n_var)
        w_z = 2 * p.dt * p.zmp_weight
        g[self._idx_c] = -w_z * tick.zmp_ref.T
        g[self._idx_a] = w_z * hg * tick.zmp_ref.T
        g[self.slack_vars] = p.dt * p.slack_linear_weight
        uba = self._uba.copy()
        uba[self.poly_rows] = tick.polygons.offsets
        lbx, ubx = self._lbx.copy(), self._ubx.copy()
        chi0 = np.append(np.concatenate([tick.chi0[:, 0], tick.chi0[:, 1]]), 0.0)
        lbx[:NX] = ubx[:NX] = chi0
        return SparseQp(H=self.H, A=A, g=g, lba=self._lba, uba=uba, lbx=lbx, ubx=ubx)

    def unpack(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(first jerk (2,), ZMP (N, 2), slack (N,)) of a primal solution."""
        n = self.problem.horizon
        stages = x[: n * (NX + NU)].reshape(n, NX + NU)
        states = np.vstack([stages[1:, :NX], x[n * (NX + NU):][None]])  # x_1 .. x_N
        zmp = states[:, list(_C)] - self.hg * states[:, list(_A)]
        return stages[0, NX + np.array(_JERK)], zmp, states[:, _S]

    def shift_primal(self, x: np.ndarray) -> np.ndarray:
        """The primal solution moved one stage earlier (the last stage repeated): a warm start."""
        return np.concatenate([x[NX + NU:], x[-(NX + NU):]])

    def shift_constraint_duals(self, lam: np.ndarray) -> np.ndarray:
        """Constraint multipliers moved one stage earlier (the last stage repeated)."""
        gaps = lam[self.gap_rows]
        polys = lam[self.poly_rows]
        out = np.empty_like(lam)
        out[self.gap_rows] = np.vstack([gaps[1:], gaps[-1:]])
        out[self.poly_rows] = np.vstack([polys[1:], polys[-1:]])
        return out


__all__ = ["NU", "NX", "MultipleShootingQp", "SparseQp", "var_u", "var_x"]
