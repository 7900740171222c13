"""Figures of merit of a simulation (``sim_<mode>.json`` ``metrics``), from its table and its plan.

- ``com_rms`` / ``com_max`` [m]: measured CoM vs the architecture's desired CoM (``com_ref``, the
  MPC's output), 3D, over every sample.
- ``foot_landing_error_max`` / ``_mean`` [m], ``foot_landing_yaw_error_max`` [rad]: measured sole
  vs the planned foothold, LANDING_DELAY after each planned impact (the foot has settled).
- ``zmp_margin_min`` [m]: measured centre of pressure vs the support polygon of the measured feet
  that carry weight (sole rectangles at their measured poses), positive inside; ``zmp_margin_p05``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from wpgen.mpc.polygon import convex_hull, polygon_halfplanes
from wpgen.planner.angles import yaw_difference
from wpgen.robot import Robot
from wpgen.sim.measure import CONTACT_FORCE_MIN

LANDING_DELAY = 0.1
"""Time after a planned impact at which the landed sole is compared with its foothold [s]."""


def landing_errors(frame: pd.DataFrame, footholds: Any) -> tuple[list[float], list[float]]:
    """Position [m] and yaw [rad] errors of every foothold landed at least LANDING_DELAY before the end."""
    t = frame["t"].to_numpy()
    if not len(t):
        return [], []
    positions, yaws = [], []
    for f in footholds:
        if f.impact_time <= 0.0 or f.impact_time + LANDING_DELAY > t[-1] + 1e-9:
            continue
        k = min(int(np.searchsorted(t, f.impact_time + LANDING_DELAY - 1e-9)), len(t) - 1)
        prefix = "lfoot" if f.foot == "left" else "rfoot"
        positions.append(math.hypot(frame[f"{prefix}_x"].iat[k] - f.x, frame[f"{prefix}_y"].iat[k] - f.y))
        yaws.append(abs(yaw_difference(float(frame[f"{prefix}_yaw"].iat[k]), f.yaw)))
    return positions, yaws


def cop_margins(frame: pd.DataFrame, robot: Robot) -> np.ndarray:
    """Signed distance [m] of the measured CoP to the measured support polygon at each sample (NaN: no support)."""
    out = np.full(len(frame), np.nan)
    cols = {p: frame[[f"{p}_x", f"{p}_y", f"{p}_yaw"]].to_numpy() for p in ("lfoot", "rfoot")}
    fz = {p: frame[f"{p}_fz"].to_numpy() for p in ("lfoot", "rfoot")}
    cop = frame[["cop_x", "cop_y"]].to_numpy()
    for k in range(len(frame)):
        corners = [robot.soles[side].corners_world(*cols[p][k]) for side, p in (("left", "lfoot"), ("right", "rfoot"))
                   if fz[p][k] > CONTACT_FORCE_MIN]
        if not corners or not np.all(np.isfinite(cop[k])):
            continue
        normals, offsets = polygon_halfplanes(convex_hull(np.vstack(corners)))
        out[k] = float(np.min(offsets - normals @ cop[k]))
    return out


def sim_metrics(frame: pd.DataFrame, plan: Any, robot: Robot) -> dict[str, Any]:
    """The ``metrics`` block of ``sim_<mode>.json`` (see the module docstring)."""
    if not len(frame):
        return {}
    error = frame[["com_x", "com_y", "com_z"]].to_numpy() - frame[["com_ref_x", "com_ref_y", "com_ref_z"]].to_numpy()
    norm = np.linalg.norm(error, axis=1)
    positions, yaws = landing_errors(frame, plan.footholds if plan is not None else [])
    margins = cop_margins(frame, robot)
    finite = margins[np.isfinite(margins)]
    return {
        "com_rms": float(np.sqrt(np.mean(norm ** 2))),
        "com_max": float(norm.max()),
        "com_rms_xy": float(np.sqrt(np.mean(np.sum(error[:, :2] ** 2, axis=1)))),
        "foot_landing_error_max": float(max(positions)) if positions else None,
        "foot_landing_error_mean": float(np.mean(positions)) if positions else None,
        "foot_landing_yaw_error_max": float(max(yaws)) if yaws else None,
        "landings": len(positions),
        "zmp_margin_min": float(finite.min()) if finite.size else None,
        "zmp_margin_p05": float(np.percentile(finite, 5)) if finite.size else None,
        "samples_without_support": int(np.isnan(margins).sum()),
    }


__all__ = ["LANDING_DELAY", "cop_margins", "landing_errors", "sim_metrics"]
