"""Base of the backends that hand the multiple-shooting QP to a casadi ``conic`` plugin.

The sparsity of H and A is given to casadi once, when the solver is built;
each tick passes new numeric values, and the previous solution shifted by one
stage as the primal-dual warm start (used by the plugins that can).
"""

from __future__ import annotations

from typing import Any, ClassVar

import casadi as ca
import numpy as np

from wpgen.mpc.backends.base import Backend, MpcProblem, QpSolution, TickData
from wpgen.mpc.backends.multiple_shooting import MultipleShootingQp
from wpgen.mpc.polygon import MAX_EDGES, SupportPolygons


def casadi_sparsity(matrix: Any) -> ca.Sparsity:
    """casadi sparsity of a scipy CSC matrix (explicit zeros kept as structural nonzeros)."""
    return ca.Sparsity(matrix.shape[0], matrix.shape[1], matrix.indptr.tolist(), matrix.indices.tolist())


class CasadiConicBackend(Backend):
    """Multiple-shooting QP solved by the casadi conic plugin ``plugin``."""

    plugin: ClassVar[str]
    warm_start: ClassVar[bool] = True
    status_text: ClassVar[dict[Any, str]] = {}
    """Readable names of the plugin's numeric return statuses."""

    def __init__(self, problem: MpcProblem) -> None:
        super().__init__(problem)
        self.qp = MultipleShootingQp(problem)
        first = self.qp.build(_zero_tick(problem))
        self._h_sparsity = casadi_sparsity(first.H)
        self._a_sparsity = casadi_sparsity(first.A)
        self._h = ca.DM(self._h_sparsity, first.H.data)
        options = {"error_on_fail": False, **self.plugin_options()}
        self._solver = ca.conic(f"mpc_{self.plugin}", self.plugin, {"h": self._h_sparsity, "a": self._a_sparsity}, options)
        self._warm: dict[str, np.ndarray] | None = None

    def plugin_options(self) -> dict[str, Any]:
        """Options of the casadi plugin (silent by default)."""
        return {}

    def reset(self) -> None:
        self._warm = None

    def solve(self, tick: TickData) -> QpSolution:
        qp = self.qp.build(tick)
        args: dict[str, Any] = {
            "h": self._h,
            "g": qp.g,
            "a": ca.DM(self._a_sparsity, qp.A.data),
            "lba": qp.lba,
            "uba": qp.uba,
            "lbx": qp.lbx,
            "ubx": qp.ubx,
        }
        if self.warm_start and self._warm is not None:
            args.update(self._warm)
        result = self._solver(**args)
        stats = self._solver.stats()
        solved = bool(stats.get("success", False))
        x = np.asarray(result["x"]).ravel()
        jerk, zmp, slack = self.qp.unpack(x)
        if solved and self.warm_start:
            self._warm = {
                "x0": self.qp.shift_primal(x),
                "lam_x0": self.qp.shift_primal(np.asarray(result["lam_x"]).ravel()),
                "lam_a0": self.qp.shift_constraint_duals(np.asarray(result["lam_a"]).ravel()),
            }
        else:
            self._warm = None
        status = stats.get("return_status", "")
        return QpSolution(solved, jerk, zmp, slack, self.status_text.get(status, str(status)), _iterations(stats))


def _iterations(stats: dict[str, Any]) -> int:
    """Iterations of the plugin (IPOPT's nested in ``solver_stats``); -1 where casadi does not report them."""
    count = int(stats.get("iter_count", -1))
    if count < 0 and "solver_stats" in stats:
        count = int(stats["solver_stats"].get("iter_count", -1))
    return count


def _zero_tick(problem: MpcProblem) -> TickData:
    """A tick with every polygon row set (for the sparsity of A)."""
    n = problem.horizon
    normals = np.ones((n, MAX_EDGES, 2))
    return TickData(np.zeros((3, 2)), np.zeros((n, 2)), SupportPolygons(normals, np.ones((n, MAX_EDGES))))


__all__ = ["CasadiConicBackend", "casadi_sparsity"]
