"""OSQP through casadi: ADMM on the multiple-shooting QP, warm-started with the shifted solution."""

from __future__ import annotations

from typing import Any

from wpgen.mpc.backends.casadi_conic import CasadiConicBackend


class OsqpBackend(CasadiConicBackend):
    """OSQP, tolerances 1e-6 (a micrometre on the ZMP), primal and dual warm start."""

    name = "casadi-osqp"
    plugin = "osqp"

    def plugin_options(self) -> dict[str, Any]:
        return {"warm_start_primal": True, "warm_start_dual": True,
                "osqp": {"verbose": False, "eps_abs": 1e-6, "eps_rel": 1e-6, "max_iter": 20000}}


__all__ = ["OsqpBackend"]
