"""HPIPM through casadi: a Riccati-structured interior point on the multiple-shooting QP."""

from __future__ import annotations

from typing import Any

from wpgen.mpc.backends.casadi_conic import CasadiConicBackend
from wpgen.mpc.backends.multiple_shooting import NU, NX
from wpgen.mpc.polygon import MAX_EDGES


class HpipmBackend(CasadiConicBackend):
    """HPIPM on the stage-wise ``[x0 u0 x1 ... xN]`` layout (no warm start: interior point).

    Residual tolerances are 1e-6: at HPIPM's default 1e-8 it stops at its
    iteration limit on turning walks (the slack penalty makes the KKT system
    badly scaled); 1e-6 keeps the ZMP within micrometres of the exact optimum.
    """

    name = "casadi-hpipm"
    plugin = "hpipm"
    warm_start = False
    status_text = {0: "solved", 1: "maximum iterations", 2: "minimum step length", 3: "NaN in the iterates"}

    def plugin_options(self) -> dict[str, Any]:
        n = self.problem.horizon
        return {"N": n, "nx": [NX] * (n + 1), "nu": [NU] * n + [0], "ng": [0] + [MAX_EDGES] * n,
                "hpipm": {"iter_max": 100, **{f"res_{r}_max": 1e-6 for r in "gbdm"}}}


__all__ = ["HpipmBackend"]
