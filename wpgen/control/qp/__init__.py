"""Dense QP backends of the torque QP (:mod:`wpgen.control.torque_qp`): one file per solver, imported when used.

As the MPC's (:mod:`wpgen.mpc.backends`) and qpsolvers': every backend solves the same QP
(:mod:`wpgen.control.qp.base`), a backend whose package is not installed is not available
(``available_backends()``), and ``controller.torque_qp_backend`` picks one. ``daqp`` is the
default: on the QPs of the first 30 s of straight_torque (3050 solves, 29-35 variables, 9-15
equalities, 11-22 contact rows, 23 bounded torques) a call took 0.074 ms p50 (1 iteration)
against clarabel's 0.79 and quadprog's 0.17, with the same solution (torques within 4.2e-4 N m
of clarabel's, 8.5e-4 on talos_straight's QPs; daqp's cost never higher than clarabel's by more
than 1e-10: clarabel's own tolerance) and the same infeasible solves.

Not registered, by measurement on those QPs: proxsuite's dense solver, warm started (0.14 ms
p50, but 3 solves left unsolved at ``eps_abs`` 1e-9, 849 when started cold), and piqp's dense
interior point (0.27 ms p50).
"""

from __future__ import annotations

import importlib
import importlib.util

import numpy as np

from wpgen.control.qp.base import ACCEPTED, DenseQp, QpResult
from wpgen.errors import InputError

REGISTRY: dict[str, tuple[str, str, str]] = {
    "clarabel": ("clarabel", "wpgen.control.qp.clarabel_", "FixedQp"),
    "daqp": ("daqp", "wpgen.control.qp.daqp_", "DaqpQp"),
    "quadprog": ("quadprog", "wpgen.control.qp.quadprog_", "QuadprogQp"),
}
"""Backend name -> (package it needs, module, class); ``controller.torque_qp_backend``'s choices."""

DEFAULT_BACKEND = "daqp"


def available_backends() -> list[str]:
    """Names of the backends whose package is installed, sorted."""
    return sorted(name for name, (package, _, _) in REGISTRY.items() if importlib.util.find_spec(package))


def backend_class(name: str) -> type[DenseQp]:
    """The class of backend `name`.

    Raises:
        InputError: Unknown backend, or its package is not installed (the message lists the available ones).
    """
    if name not in available_backends():
        what = "is not installed" if name in REGISTRY else "is not a torque QP backend"
        raise InputError(f"controller.torque_qp_backend: '{name}' {what}; available: {', '.join(available_backends())}")
    _, module, cls = REGISTRY[name]
    backend: type[DenseQp] = getattr(importlib.import_module(module), cls)
    return backend


def make_qp(name: str, n: int, eq_mask: np.ndarray, in_mask: np.ndarray, bounded: np.ndarray, *,
            rebuild: bool = False) -> DenseQp:
    """Backend `name` built for one structure (:class:`~wpgen.control.qp.base.DenseQp`'s arguments).

    Raises:
        InputError: Unknown or unavailable backend.
    """
    return backend_class(name)(n, eq_mask, in_mask, bounded, rebuild=rebuild)


__all__ = ["ACCEPTED", "DEFAULT_BACKEND", "REGISTRY", "DenseQp", "QpResult", "available_backends", "backend_class",
           "make_qp"]
