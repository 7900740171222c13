"""Where the ZMP may be: the planned support polygon of each sample, its extent and a point's margin in it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from wpgen.mpc.polygon import support_polygons
from wpgen.robot import Robot


@dataclass(frozen=True)
class PlannedSupport:
    """The planned support polygon (sole rectangles of the feet in contact, their convex hull) per sample.

    Attributes:
        x_min, x_max, y_min, y_max: (L,) extent of the polygon along the world axes [m].
        margin_zmp: (L,) signed distance of the planned ZMP to the polygon's edges, positive inside [m].
    """

    x_min: np.ndarray
    x_max: np.ndarray
    y_min: np.ndarray
    y_max: np.ndarray
    margin_zmp: np.ndarray


def _poses(trajectory: pd.DataFrame, prefix: str) -> np.ndarray:
    return trajectory[[f"{prefix}_x", f"{prefix}_y", f"{prefix}_z", f"{prefix}_yaw"]].to_numpy()


def planned_support(trajectory: pd.DataFrame, robot: Robot) -> PlannedSupport:
    """The planned support polygon of every sample of ``trajectory.parquet`` (physical soles, no margin)."""
    poses = {"left": _poses(trajectory, "lfoot"), "right": _poses(trajectory, "rfoot")}
    contact = {"left": trajectory["lfoot_contact"].to_numpy() > 0, "right": trajectory["rfoot_contact"].to_numpy() > 0}
    corners = {side: np.stack([robot.soles[side].corners_world(x, y, yaw) for x, y, _, yaw in poses[side]])
               for side in poses}
    big = np.inf
    ext = {}
    for axis, name in ((0, "x"), (1, "y")):
        lo = np.full(len(trajectory), big)
        hi = np.full(len(trajectory), -big)
        for side in poses:
            values = corners[side][:, :, axis]
            on = contact[side]
            lo[on] = np.minimum(lo[on], values[on].min(axis=1))
            hi[on] = np.maximum(hi[on], values[on].max(axis=1))
        ext[name] = (np.where(np.isfinite(lo), lo, np.nan), np.where(np.isfinite(hi), hi, np.nan))
    polygons = support_polygons(trajectory["t"].to_numpy(), poses["left"], poses["right"], contact["left"],
                                contact["right"], robot.soles, 0.0)
    zmp = trajectory[["zmp_x", "zmp_y"]].to_numpy()
    margin = np.min(polygons.offsets - np.einsum("kej,kj->ke", polygons.normals, zmp), axis=1)
    return PlannedSupport(ext["x"][0], ext["x"][1], ext["y"][0], ext["y"][1], margin)


__all__ = ["PlannedSupport", "planned_support"]
