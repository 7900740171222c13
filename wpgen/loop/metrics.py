"""Figures of merit of a simulation (``sim_<mode>.json`` ``metrics``), from its table and its plan.

Everything here is measured in MuJoCo (world frame) and compared with what the plan asked:

- ``com_rms`` / ``com_max`` [m]: measured CoM vs the architecture's desired CoM (``com_ref``, the
  MPC's output), 3D, over every sample.
- ``foot_landing_error_max`` / ``_mean`` [m], ``foot_landing_yaw_error_max`` [rad]: measured sole
  vs the planned foothold, LANDING_DELAY after each planned impact (the foot has settled).
- ``foot_tilt_max`` [rad]: largest |roll| or |pitch| of a measured sole (``lfoot_roll`` ... columns,
  ZYX Euler angles of the sole frame) while that foot carries weight (normal force > CONTACT_FORCE_MIN):
  a loaded foot rolling on an edge or a heel instead of lying flat.
- ``cop_edge_fraction`` [-]: share of the loaded-foot samples (each foot counted on its own) whose
  per-foot CoP is within COP_EDGE_DISTANCE of that foot's sole rectangle edge (``robot.soles``, at the
  measured sole pose), or outside it: the foot about to tip over that edge. Contact physics keeps the CoP
  inside the foot box, so the distance to the edge, not the sign, is what can tell.
- ``cop_zmp_rms`` / ``cop_zmp_max`` [m]: measured total CoP (both feet) vs the planned ZMP of the same
  sample (``zmp_x|y``: the MPC's table-cart ZMP C chi_k, eq. 7), horizontal distance.
- ``samples_without_support``: samples where no foot carries weight.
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
"""Time after a planned impact at which the landed sole is compared with its foothold [s] (the simulation and
``wpgen.bench.torque`` both use it)."""

COP_EDGE_DISTANCE = 0.005
"""A per-foot CoP this close to its sole's edge [m] (or beyond it) counts in ``cop_edge_fraction``."""

FEET = (("left", "lfoot"), ("right", "rfoot"))
"""(side, column prefix) of each foot."""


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
    """Signed distance [m] of the measured CoP to the measured support polygon at each sample (NaN: no support).

    For the report's figure only: the polygon is the feet's collision boxes, inside which contact physics keeps
    the CoP, so this is ~0 whenever the robot stands on an edge and never negative; the metrics use
    :func:`cop_edge_distances` and :func:`cop_zmp_errors` instead."""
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


def loaded(frame: pd.DataFrame, prefix: str) -> np.ndarray:
    """(n,) the foot ``prefix`` ("lfoot", "rfoot") carries weight: measured normal force > CONTACT_FORCE_MIN."""
    return frame[f"{prefix}_fz"].to_numpy() > CONTACT_FORCE_MIN


def foot_tilts(frame: pd.DataFrame) -> dict[str, np.ndarray]:
    """Per foot prefix, (n,) max(|roll|, |pitch|) of the measured sole [rad] while loaded (NaN when not)."""
    out = {}
    for _, prefix in FEET:
        tilt = np.maximum(np.abs(frame[f"{prefix}_roll"].to_numpy()), np.abs(frame[f"{prefix}_pitch"].to_numpy()))
        out[prefix] = np.where(loaded(frame, prefix), tilt, np.nan)
    return out


def cop_edge_distances(frame: pd.DataFrame, robot: Robot) -> dict[str, np.ndarray]:
    """Per foot prefix, (n,) signed distance [m] of the foot's own CoP to its sole rectangle's nearest edge,
    positive inside, in the measured sole frame (x, y, yaw; the floor-plane CoP rotated by -yaw); NaN when
    the foot carries no weight."""
    out = {}
    for side, prefix in FEET:
        rect = robot.soles[side]
        pose = frame[[f"{prefix}_x", f"{prefix}_y", f"{prefix}_yaw"]].to_numpy()
        d = frame[[f"{prefix}_cop_x", f"{prefix}_cop_y"]].to_numpy() - pose[:, :2]
        c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
        x, y = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
        inside = np.min(np.stack([x - rect.x_min, rect.x_max - x, y - rect.y_min, rect.y_max - y]), axis=0)
        out[prefix] = np.where(loaded(frame, prefix) & np.isfinite(inside), inside, np.nan)
    return out


def cop_zmp_errors(frame: pd.DataFrame) -> np.ndarray:
    """(n,) horizontal distance [m] of the measured CoP to the planned ZMP of the same sample (NaN: no CoP)."""
    if "zmp_x" not in frame:
        return np.full(len(frame), np.nan)
    return np.hypot(frame["cop_x"].to_numpy() - frame["zmp_x"].to_numpy(),
                    frame["cop_y"].to_numpy() - frame["zmp_y"].to_numpy())


def _finite(values: np.ndarray) -> np.ndarray:
    return values[np.isfinite(values)]


def sim_metrics(frame: pd.DataFrame, plan: Any, robot: Robot) -> dict[str, Any]:
    """The ``metrics`` block of ``sim_<mode>.json`` (see the module docstring)."""
    if not len(frame):
        return {}
    error = frame[["com_x", "com_y", "com_z"]].to_numpy() - frame[["com_ref_x", "com_ref_y", "com_ref_z"]].to_numpy()
    norm = np.linalg.norm(error, axis=1)
    positions, yaws = landing_errors(frame, plan.footholds if plan is not None else [])
    tilt = _finite(np.concatenate(list(foot_tilts(frame).values())))
    edge = _finite(np.concatenate(list(cop_edge_distances(frame, robot).values())))
    cop_zmp = _finite(cop_zmp_errors(frame))
    support = loaded(frame, "lfoot") | loaded(frame, "rfoot")
    return {
        "com_rms": float(np.sqrt(np.mean(norm ** 2))),
        "com_max": float(norm.max()),
        "com_rms_xy": float(np.sqrt(np.mean(np.sum(error[:, :2] ** 2, axis=1)))),
        "foot_landing_error_max": float(max(positions)) if positions else None,
        "foot_landing_error_mean": float(np.mean(positions)) if positions else None,
        "foot_landing_yaw_error_max": float(max(yaws)) if yaws else None,
        "landings": len(positions),
        "foot_tilt_max": float(tilt.max()) if tilt.size else None,
        "cop_edge_fraction": float(np.mean(edge < COP_EDGE_DISTANCE)) if edge.size else None,
        "cop_zmp_rms": float(np.sqrt(np.mean(cop_zmp ** 2))) if cop_zmp.size else None,
        "cop_zmp_max": float(cop_zmp.max()) if cop_zmp.size else None,
        "samples_without_support": int((~support).sum()),
    }


__all__ = ["COP_EDGE_DISTANCE", "LANDING_DELAY", "cop_edge_distances", "cop_margins", "cop_zmp_errors", "foot_tilts",
           "landing_errors", "loaded", "sim_metrics"]
