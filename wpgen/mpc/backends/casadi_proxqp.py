"""ProxQP through casadi: a proximal augmented Lagrangian on the multiple-shooting QP."""

from __future__ import annotations

from typing import Any

from wpgen.mpc.backends.casadi_conic import CasadiConicBackend


class ProxqpBackend(CasadiConicBackend):
    """ProxQP (sparse backend), primal-dual warm start."""

    name = "casadi-proxqp"
    plugin = "proxqp"

    def plugin_options(self) -> dict[str, Any]:
        return {"proxqp": {"verbose": False}}


__all__ = ["ProxqpBackend"]
