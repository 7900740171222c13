"""PIQP through casadi: a proximal interior point on the multiple-shooting QP."""

from __future__ import annotations

from typing import Any

from wpgen.mpc.backends.casadi_conic import CasadiConicBackend


class PiqpBackend(CasadiConicBackend):
    """PIQP (sparse), no warm start (interior point)."""

    name = "casadi-piqp"
    plugin = "piqp"
    warm_start = False

    def plugin_options(self) -> dict[str, Any]:
        return {"piqp": {"verbose": False}}


__all__ = ["PiqpBackend"]
