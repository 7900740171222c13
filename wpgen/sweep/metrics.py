"""What a sweep collects from each variant: the metrics of a plan and of a simulation, and the walking speed.

Plan metrics include the waypoint tracking of meta.json ``planner_lag``: ``path_error_max|rms`` [m] (the
unicycle's point F to the path's F*) and ``saturated_share``. ``speed`` [m/s] is the base's horizontal displacement over the walking part (first lift-off to last touchdown of
the planned contacts) divided by its duration, for every mode; a walk that fell is measured up to its fall.
``commands_not_ok`` counts the controller's ticks not solved as asked (position: the IK's status not ``ok``;
torque: QP solves relaxed or held: the robustness matrix's "QP failures"); ``self_collisions`` the collisions
between the legs.
``est_*`` are the estimator's errors of sim_<mode>.json ``estimator`` (None on ground truth): base drift per metre
[m/m], yaw drift per metre [deg/m], CoM estimate RMS [m], distance walked [m].
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

MODES = ("plan", "position", "torque")

PLAN_METRICS = ("speed", "steps", "step_duration_min", "swing_length_max", "zmp_slack_max", "support_margin_min",
                "wbzmp_margin_min", "plan_passes", "path_error_max", "path_error_rms", "saturated_share")
SIM_METRICS = ("speed", "com_rms", "com_max", "com_rms_xy", "foot_landing_error_max", "foot_landing_error_mean",
               "foot_landing_yaw_error_max", "foot_tilt_max", "cop_edge_fraction", "cop_zmp_rms", "cop_zmp_max",
               "torque_clipped_ticks", "torque_excess_max", "real_time_factor", "t_fall", "t_lost",
               "simulated_time", "self_collisions", "commands_not_ok", "est_base_drift_per_m", "est_yaw_drift_per_m",
               "est_com_rms", "est_distance")
METRICS = {"plan": PLAN_METRICS, "position": SIM_METRICS, "torque": SIM_METRICS}
"""Metric names each mode can report (a metric a run does not produce is None, e.g. t_fall of a walk that stood, t_lost [s] of a walk
that followed its plan)."""


def walking_speed(frame: pd.DataFrame, left: str, right: str) -> float | None:
    """Average horizontal base speed [m/s] between the first and last sample with a foot off the ground."""
    if frame.empty or "base_x" not in frame:
        return None
    swing = ~(frame[left].to_numpy().astype(bool) & frame[right].to_numpy().astype(bool))
    if not swing.any():
        return 0.0
    index = np.flatnonzero(swing)
    k0, k1 = index[0], index[-1]
    t = frame["t"].to_numpy()
    if t[k1] <= t[k0]:
        return None
    xy = frame[["base_x", "base_y"]].to_numpy()
    return float(np.linalg.norm(xy[k1] - xy[k0]) / (t[k1] - t[k0]))


def plan_metrics(result: Any) -> dict[str, Any]:
    """The plan metrics of a :class:`wpgen.pipeline.PlanResult`."""
    from wpgen.pipeline import trajectory_frame

    plan_stats = getattr(result.plan, "stats", {}) or {}
    com = result.com.stats if isinstance(result.com.stats, dict) else {}
    body = result.multibody_stats or {}
    return {
        "speed": walking_speed(trajectory_frame(result), "lfoot_contact", "rfoot_contact"),
        "steps": plan_stats.get("steps"),
        "step_duration_min": plan_stats.get("step_duration_min"),
        "swing_length_max": plan_stats.get("swing_length_max"),
        "zmp_slack_max": (com.get("slack") or {}).get("max"),
        "support_margin_min": (com.get("support_margin") or {}).get("min"),
        "wbzmp_margin_min": body.get("margin_min"),
        "plan_passes": body.get("passes"),
        # how far the unicycle's point F lagged a waypoints path F* [m] (None for other references), and how long
        # eq. 5 was saturated [-] (meta.json planner_lag)
        "path_error_max": (result.plan.lag or {}).get("error_max"),
        "path_error_rms": (result.plan.lag or {}).get("error_rms"),
        "saturated_share": (result.plan.lag or {}).get("saturated_share"),
    }


def sim_metrics(frame: pd.DataFrame, info: dict[str, Any]) -> dict[str, Any]:
    """The simulation metrics of a :class:`wpgen.loop.closed_loop.SimResult` (its table and JSON)."""
    metrics = dict(info.get("metrics") or {})
    values = {name: metrics.get(name) for name in SIM_METRICS}
    values["speed"] = walking_speed(frame, "lfoot_contact_ref", "rfoot_contact_ref")
    values["real_time_factor"] = info.get("real_time_factor")
    values["t_fall"] = info.get("t_fall")
    values["t_lost"] = info.get("t_lost")
    values["simulated_time"] = info.get("simulated_time")
    from wpgen.regress.metrics import sim_metrics as regress_metrics

    # ticks the controller did not solve as asked (position: IK not "ok"; torque: QP relaxed or held)
    values["commands_not_ok"] = regress_metrics(info)["commands_not_ok"]
    estimator = info.get("estimator") or {}  # None on ground truth: the estimator's error [m/m, deg/m, m, m]
    for name in ("base_drift_per_m", "yaw_drift_per_m", "com_rms", "distance"):
        values[f"est_{name}"] = estimator.get(name)
    return values


__all__ = ["METRICS", "MODES", "PLAN_METRICS", "SIM_METRICS", "plan_metrics", "sim_metrics", "walking_speed"]
