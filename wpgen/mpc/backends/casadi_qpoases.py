"""qpOASES through casadi: a dense online active set on the multiple-shooting QP.

casadi re-initialises qpOASES at every call and qpOASES is dense, so on the
1007-variable multiple-shooting problem it is by far the slowest backend
(seconds per tick); it is kept for the benchmark, as the solver the paper's
torque QP uses.
"""

from __future__ import annotations

import contextlib
import os
import sys
from typing import Any, Iterator

from wpgen.mpc.backends.base import MpcProblem
from wpgen.mpc.backends.casadi_conic import CasadiConicBackend


@contextlib.contextmanager
def _silent_stdout() -> Iterator[None]:
    """Send the process's file descriptor 1 to /dev/null (qpOASES prints its licence banner there on load)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


class QpoasesBackend(CasadiConicBackend):
    """qpOASES with its sparse (Schur complement) linear algebra."""

    name = "casadi-qpoases"
    plugin = "qpoases"

    def __init__(self, problem: MpcProblem) -> None:
        with _silent_stdout():  # keeps `wpgen bench mpc --json` parseable
            super().__init__(problem)

    def plugin_options(self) -> dict[str, Any]:
        return {"printLevel": "none", "sparse": True}


__all__ = ["QpoasesBackend"]
