"""The MPC's rules: what its parameters must satisfy (paper III-B, eq. 19), in one place.

Bounds, types and choices of each field are declared once with the field (``wpgen/params.py``);
the rules between fields, or with the control period and the robot, are here. Each function
returns ``(field, message)`` problems (empty when fine): the scenario validation reports the
first with its YAML line, :func:`check_mpc_params` raises them for a direct caller.
"""

from __future__ import annotations

import dataclasses

from wpgen.errors import InputError
from wpgen.params import DT, MpcParams, field_problems

KINDS: tuple[str, ...] = dict((f.name, f.metadata["choices"]) for f in dataclasses.fields(MpcParams))["kind"]
"""Values of ``mpc.kind`` (declared with the field)."""

MIN_HORIZON = 1.0
"""Shortest preview N dt [s] accepted (issue 4). Eq. 19 has no terminal cost, so a short window lets
the unstable table-cart diverge: with iCub's weights the CoM runs away for N dt <= 0.6 s."""


def mpc_param_problems(params: MpcParams, dt: float = DT, sole_size: float | None = None) -> list[tuple[str, str]]:
    """Every MPC parameter problem: declared bounds, the preview length, the margin against the sole.

    Args:
        params: The parameters.
        dt: Control period [s].
        sole_size: Smallest side of the robot's sole rectangles [m], when known (the margin must leave an area).
    """
    problems = field_problems(params, "mpc")
    n = params.horizon_samples
    if not problems and n * dt < MIN_HORIZON - 1e-9:
        problems.append(("mpc.horizon_samples", f"expected an integer of at least {MIN_HORIZON / dt:.0f} "
                                                f"({MIN_HORIZON} s at {dt} s), got {n!r}"))
    if not problems and sole_size is not None and 2 * params.zmp_margin >= sole_size:
        problems.append(("mpc.zmp_margin", f"{params.zmp_margin} m leaves no sole area (the sole is "
                                           f"{sole_size:.3f} m wide)"))
    return problems


def check_mpc_params(params: MpcParams, dt: float = DT) -> None:
    """Refuse MPC parameters that cannot work, naming the field (:class:`InputError`)."""
    problems = mpc_param_problems(params, dt)
    if problems:
        field, message = problems[0]
        raise InputError(f"{field}: {message}")


__all__ = ["KINDS", "MIN_HORIZON", "check_mpc_params", "mpc_param_problems"]
