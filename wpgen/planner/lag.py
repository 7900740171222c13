"""How far the robot lagged its reference (meta.json ``planner_lag``).

The executed unicycle is the stitched one: each replan's unicycle on the interval where
that replan was active. Its inputs saturate when the reference asks for more than the
speed limits allow (eq. 5); a world-frame reference (waypoints) is then followed as closely
as the constraints allow and the distance between F and F* measures the lag.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from wpgen.params import PlannerParams
from wpgen.planner.timeline import SolePose
from wpgen.planner.unicycle import UnicycleTrajectory, state_from_sole


def stitch_unicycles(pieces: list[tuple[UnicycleTrajectory, int, int]]) -> UnicycleTrajectory:
    """One unicycle from (trajectory, first sample, stop sample) pieces covering consecutive intervals."""
    parts = [(u, slice(first - u.k0, stop - u.k0)) for u, first, stop in pieces]
    refs = [u.point_ref[rows] for u, rows in parts if u.point_ref is not None]
    return UnicycleTrajectory(
        k0=pieces[0][1],
        position=np.concatenate([u.position[rows] for u, rows in parts]),
        theta=np.concatenate([u.theta[rows] for u, rows in parts]),
        saturated=np.concatenate([u.saturated[rows] for u, rows in parts]),
        point_ref=np.concatenate(refs) if len(refs) == len(parts) else None,
    )


def lag_metrics(unicycle: UnicycleTrajectory, final_left: SolePose, params: PlannerParams, dt: float) -> dict[str, Any]:
    """Lag figures of a stitched unicycle.

    Returns:
        ``saturated_time`` [s] and ``saturated_share`` [-]: how long eq. 5 asked for more than v_max or
        omega_max. For a world-frame reference also ``error_max``, ``error_rms``, ``error_final`` [m]
        (distance between F and F*) and ``feet_error_final`` [m] (between F* at the end and the point F
        of the unicycle the final left foothold stands on, i.e. where the robot actually stopped).
    """
    out: dict[str, Any] = {
        "saturated_time": float(unicycle.saturated.sum() * dt),
        "saturated_share": float(unicycle.saturated.mean()) if len(unicycle) else 0.0,
    }
    if unicycle.point_ref is None:
        return out
    error = np.linalg.norm(unicycle.control_point(params) - unicycle.point_ref, axis=1)
    final = state_from_sole(final_left.x, final_left.y, final_left.yaw, "left", params)
    heading = np.array([np.cos(final.theta), np.sin(final.theta)])
    final_point = np.array([final.x, final.y]) + params.reference_offset * heading
    out.update(
        error_max=float(error.max()),
        error_rms=float(np.sqrt(np.mean(error**2))),
        error_final=float(error[-1]),
        feet_error_final=float(np.linalg.norm(final_point - unicycle.point_ref[-1])),
    )
    return out


__all__ = ["lag_metrics", "stitch_unicycles"]
