"""QP backends of the ZMP MPC: one file per solver, imported only when used.

As in qpsolvers, a backend whose package is not installed is simply not
available; ``available_backends()`` lists the ones this installation can
use. Backends are imported on first use, so importing :mod:`wpgen.mpc` does
not load casadi or clarabel. Every backend solves the same QP
(:mod:`wpgen.mpc.backends.base`); ``condensed`` is the fast path and the
default (``auto``), the others are fallbacks and benchmark references.

Not registered, by measurement on the walking problem: casadi's qrqp
(reports success with ZMP predictions up to 9 cm off), daqp (needs a
strictly convex Hessian, which the multiple-shooting form is not) and HiGHS
(failed on a fifth of the ticks).
"""

from __future__ import annotations

import importlib
import importlib.util

from wpgen.errors import InputError
from wpgen.mpc.backends.base import Backend, MpcProblem, QpSolution, TickData

REGISTRY: dict[str, tuple[str, str, str]] = {
    "condensed": ("numpy", "wpgen.mpc.backends.condensed", "CondensedBackend"),
    "casadi-hpipm": ("casadi", "wpgen.mpc.backends.casadi_hpipm", "HpipmBackend"),
    "casadi-osqp": ("casadi", "wpgen.mpc.backends.casadi_osqp", "OsqpBackend"),
    "casadi-piqp": ("casadi", "wpgen.mpc.backends.casadi_piqp", "PiqpBackend"),
    "casadi-proxqp": ("casadi", "wpgen.mpc.backends.casadi_proxqp", "ProxqpBackend"),
    "casadi-qpoases": ("casadi", "wpgen.mpc.backends.casadi_qpoases", "QpoasesBackend"),
    "clarabel": ("clarabel", "wpgen.mpc.backends.clarabel_", "ClarabelBackend"),
    "ipopt": ("casadi", "wpgen.mpc.backends.ipopt", "IpoptBackend"),
}
"""Backend name -> (package it needs, module, class)."""

AUTO_CHAIN = ("condensed", "casadi-hpipm", "clarabel")
"""``backend: auto``: the fast path, then the fallbacks tried when a solve fails."""


def available_backends() -> list[str]:
    """Names of the backends whose package is installed, sorted."""
    return sorted(name for name, (package, _, _) in REGISTRY.items() if importlib.util.find_spec(package))


def backend_chain(name: str) -> list[str]:
    """Backends tried in turn at each tick: `name` (or the fast path for ``auto``), then the fallbacks.

    Raises:
        InputError: Unknown or unavailable backend (the message lists the available ones).
    """
    available = available_backends()
    if name != "auto" and name not in available:
        raise InputError(f"mpc.backend: unknown QP backend '{name}'; available: auto, {', '.join(available)}")
    first = [] if name == "auto" else [name]
    return first + [n for n in AUTO_CHAIN if n in available and n not in first]


def make_backend(name: str, problem: MpcProblem) -> Backend:
    """The backend `name`, built for `problem`.

    Raises:
        InputError: Unknown or unavailable backend.
    """
    backend_chain(name)
    _, module, cls = REGISTRY[name]
    return getattr(importlib.import_module(module), cls)(problem)


__all__ = [
    "AUTO_CHAIN",
    "REGISTRY",
    "Backend",
    "MpcProblem",
    "QpSolution",
    "TickData",
    "available_backends",
    "backend_chain",
    "make_backend",
]
