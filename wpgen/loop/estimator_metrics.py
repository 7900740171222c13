"""The floating-base estimator's error in a simulation (``sim_<mode>.json`` ``estimator``): ``est_*`` against the truth.

Distances walked are the path length of the truth soles' midpoint in the floor plane (the steps, without the
CoM's sway); drifts are the errors at the last sample over that length (issue 17's goals: <= 1 cm/m, 1 deg/m).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from wpgen.loop.metrics import loaded
from wpgen.planner.angles import yaw_difference

MIN_DISTANCE = 0.05
"""Below this walked distance [m] the per-metre drifts are None (standing)."""


def quat_yaw(frame: pd.DataFrame, prefix: str) -> np.ndarray:
    """(N,) yaw [rad] of the quaternion columns ``<prefix>qw|qx|qy|qz`` (rotation about world z of the x axis)."""
    w, x, y, z = (frame[f"{prefix}q{c}"].to_numpy() for c in "wxyz")
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _rms(error: np.ndarray) -> float:
    return float(math.sqrt(np.mean(np.sum(error * error, axis=1)))) if len(error) else math.nan


def estimator_metrics(frame: pd.DataFrame) -> dict[str, Any]:
    """The estimate's error over a simulation table.

    Returns:
        ``distance`` [m] walked; ``base_drift`` [m] horizontal base position error at the end and
        ``base_drift_per_m`` [m/m]; ``yaw_drift`` [deg] base yaw error at the end and ``yaw_drift_per_m`` [deg/m]
        (None below MIN_DISTANCE); ``base_error_max`` [m] (3D, over the run); ``com_rms`` [m] and
        ``com_vel_rms`` [m/s], 3D RMS of the CoM position and velocity errors; ``contact_agreement`` [-], the share
        of samples whose Schmitt-trigger contacts equal MuJoCo's (:func:`~wpgen.loop.metrics.loaded`) on both feet.
    """
    if len(frame) == 0:
        return {}
    mid = 0.5 * (frame[["lfoot_x", "lfoot_y"]].to_numpy() + frame[["rfoot_x", "rfoot_y"]].to_numpy())
    distance = float(np.sum(np.linalg.norm(np.diff(mid, axis=0), axis=1)))
    base = frame[["base_x", "base_y", "base_z"]].to_numpy()
    est_base = frame[["est_base_x", "est_base_y", "est_base_z"]].to_numpy()
    drift = float(np.linalg.norm(est_base[-1, :2] - base[-1, :2]))
    yaw = math.degrees(abs(yaw_difference(float(quat_yaw(frame, "est_base_")[-1]), float(quat_yaw(frame, "base_")[-1]))))
    com = frame[["com_x", "com_y", "com_z"]].to_numpy() - frame[["est_com_x", "est_com_y", "est_com_z"]].to_numpy()
    com_vel = frame[["com_vx", "com_vy", "com_vz"]].to_numpy() - frame[["est_com_vx", "est_com_vy", "est_com_vz"]].to_numpy()
    contacts = np.logical_and.reduce([loaded(frame, foot) == frame[f"est_{foot}_contact"].to_numpy().astype(bool)
                                      for foot in ("lfoot", "rfoot")])
    walked = distance >= MIN_DISTANCE
    return {
        "distance": distance,
        "base_drift": drift,
        "base_drift_per_m": drift / distance if walked else None,
        "yaw_drift": yaw,
        "yaw_drift_per_m": yaw / distance if walked else None,
        "base_error_max": float(np.max(np.linalg.norm(est_base - base, axis=1))),
        "com_rms": _rms(com),
        "com_vel_rms": _rms(com_vel),
        "contact_agreement": float(np.mean(contacts)),
    }


__all__ = ["MIN_DISTANCE", "estimator_metrics", "quat_yaw"]
