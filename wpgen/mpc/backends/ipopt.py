"""IPOPT through casadi on the multiple-shooting QP: the solver of the paper (III-B)."""

from __future__ import annotations

from typing import Any

from wpgen.mpc.backends.casadi_conic import CasadiConicBackend


class IpoptBackend(CasadiConicBackend):
    """IPOPT (MUMPS) told that the problem is a QP (constant Hessian and Jacobians)."""

    name = "ipopt"
    plugin = "nlpsol"
    warm_start = False

    def plugin_options(self) -> dict[str, Any]:
        return {
            "nlpsol": "ipopt",
            "nlpsol_options": {
                "print_time": False,
                "ipopt.print_level": 0,
                "ipopt.sb": "yes",
                "ipopt.tol": 1e-8,
                "ipopt.hessian_constant": "yes",
                "ipopt.jac_c_constant": "yes",
                "ipopt.jac_d_constant": "yes",
            },
        }


__all__ = ["IpoptBackend"]
