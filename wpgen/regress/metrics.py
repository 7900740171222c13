"""The figures `wpgen regress` checks for one scenario, and the tolerance of each (one table, :data:`METRICS`).

A scenario runs in stages: ``plan`` (planner, MPC and IK, as ``wpgen plan``) and one closed-loop
simulation per mode (``position``, ``torque``, as ``wpgen simulate``). Each stage yields a flat dict
of numbers (:func:`plan_metrics`, :func:`sim_metrics`); the baseline stores them per stage.

A metric regresses when it moves beyond its tolerance in its bad direction:

- ``lower`` (errors, residuals, slack, time): regression when now > baseline + allowed;
- ``higher`` (margins, real-time factor): regression when now < baseline - allowed;
- ``equal`` (counts, durations, lengths, where the robot ends): regression when |now - baseline| > allowed;
- a metric the baseline does not hold yet (e.g. added since it was written) is reported as new, never as a
  regression; one the baseline holds that is no longer in the table is ignored (``--update`` drops it);
- ``true`` / ``false`` (completed, fell): the value is required whatever the baseline says.

allowed = max(abs, rel · |baseline|). A move beyond the tolerance in the good direction is not a
regression; it is reported as an improvement, to be recorded with ``--update``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Iterable

PLAN_STAGE = "plan"
SIM_MODES = ("position", "torque")
STAGES = (PLAN_STAGE, *SIM_MODES)
"""The stages of one scenario, in the order they are shown."""

DIRECTIONS = ("lower", "higher", "equal", "true", "false")


@dataclass(frozen=True)
class Metric:
    """One checked figure and its tolerance.

    Attributes:
        name: Key in the stage's metrics (``com_rms``).
        unit: ``m``, ``s``, ``rad``, ``N m``, ``count``, ``1`` (a ratio), ``x`` (a factor) or ``bool``.
        better: One of :data:`DIRECTIONS` (see the module docstring).
        abs_tol: Absolute tolerance, in the metric's unit.
        rel_tol: Relative tolerance, a share of |baseline|.
        timing: Depends on the machine's speed (wide bounds; shown apart).
        description: What it measures (the README's table).
    """

    name: str
    unit: str
    better: str
    abs_tol: float = 0.0
    rel_tol: float = 0.0
    timing: bool = False
    description: str = ""

    def __post_init__(self) -> None:
        if self.better not in DIRECTIONS:
            raise ValueError(f"metric {self.name}: better must be one of {DIRECTIONS}, got {self.better!r}")

    def allowed(self, baseline: float) -> float:
        """The deviation tolerated from `baseline`, in the metric's unit."""
        return max(self.abs_tol, self.rel_tol * abs(baseline))

    def tolerance_text(self) -> str:
        """The tolerance as the README's table writes it."""
        if self.better in ("true", "false"):
            return f"must be {self.better}"
        parts = []
        if self.abs_tol or not self.rel_tol:
            parts.append(f"{format_value(self.abs_tol, self.unit)}")
        if self.rel_tol:
            parts.append(f"{100 * self.rel_tol:g} %")
        sign = {"lower": "+", "higher": "-", "equal": "±"}[self.better]
        return sign + " or ".join(parts) if len(parts) == 1 else f"{sign}max({', '.join(parts)})"


PLAN_METRICS = (
    Metric("steps", "count", "equal", description="steps taken (footholds after the two initial feet)"),
    Metric("pauses", "count", "equal", description="impact-to-impact intervals that contain a stop"),
    Metric("replans", "count", "equal", description="replans at merge points"),
    Metric("step_duration_min", "s", "equal", 0.02, description="shortest step, impact to impact"),
    Metric("step_duration_max", "s", "equal", 0.02, description="longest step, impact to impact"),
    Metric("swing_length_mean", "m", "equal", 0.002, description="mean distance a swing foot travels (from its previous foothold to its landing)"),
    Metric("swing_length_max", "m", "equal", 0.002, description="largest distance a swing foot travels (from its previous foothold to its landing)"),
    Metric("walk_end", "s", "equal", 0.05, description="time of the last impact"),
    Metric("final_x", "m", "equal", 0.01, description="where the walk ends: midpoint of the last two footholds, x"),
    Metric("final_y", "m", "equal", 0.01, description="same, y"),
    Metric("final_yaw", "rad", "equal", 0.01, description="same, mean yaw of the last two footholds"),
    Metric("lag_saturated_share", "1", "lower", 0.02,
           description="share of the walk with the unicycle saturated (reference faster than the limits)"),
    Metric("zmp_margin_min", "m", "higher", 0.0005,
           description="planned ZMP inside the physical soles, worst sample (meta.json solver.mpc.support_margin.min)"),
    Metric("zmp_samples_outside", "count", "lower", description="samples with the planned ZMP outside the soles"),
    Metric("zmp_tracking_rms", "m", "lower", 0.0005, 0.2, description="planned ZMP vs its reference, RMS"),
    Metric("mpc_slack_max", "m", "lower", 0.0005, description="largest ZMP polygon slack the MPC used"),
    Metric("mpc_slack_samples", "count", "lower", 5, description="samples that used slack"),
    Metric("mpc_fallbacks", "count", "lower", description="MPC ticks handed to a fallback QP backend"),
    Metric("ik_com_residual_max", "m", "lower", 1e-5, description="IK CoM task residual, worst sample"),
    Metric("ik_foot_residual_max", "m", "lower", 1e-5, description="IK sole position residual, worst sample and foot"),
    Metric("ik_foot_orientation_residual_max", "rad", "lower", 1e-4, description="IK sole orientation residual"),
    Metric("ik_chest_residual_max", "rad", "lower", 0.005, 0.25, description="IK chest (soft task) orientation residual"),
    Metric("ik_joint_limit_margin_min", "rad", "higher", 0.01, description="closest approach of a joint to its limit"),
    Metric("ik_joint_speed_limit_ratio_max", "1", "lower", 0.05, description="largest joint speed over its URDF limit"),
    Metric("wall_time", "s", "lower", 0.5, 9.0, timing=True, description="planning wall time (fails beyond 10x)"),
)
"""Metrics of the ``plan`` stage."""

SIM_METRICS = (
    Metric("completed", "bool", "true", description="the simulation ran to the scenario's end"),
    Metric("fell", "bool", "false", description="a body other than the feet touched the ground, or the base dropped"),
    Metric("lost", "bool", "false", description="the robot stood, but its CoM stayed off its plan (controller.lost_com_error "
           "for controller.lost_time)"),
    Metric("com_rms", "m", "lower", 0.0002, 0.25, description="measured CoM vs desired (MPC output), 3D RMS"),
    Metric("com_max", "m", "lower", 0.0005, 0.25, description="same, worst sample"),
    Metric("com_rms_xy", "m", "lower", 0.0002, 0.25, description="same, horizontal RMS"),
    Metric("foot_landing_error_max", "m", "lower", 0.001, 0.25, description="landed sole vs planned foothold, worst"),
    Metric("foot_landing_error_mean", "m", "lower", 0.0005, 0.25, description="same, mean"),
    Metric("foot_landing_yaw_error_max", "rad", "lower", 0.005, 0.25, description="landed sole yaw error, worst"),
    Metric("landings", "count", "equal", description="footholds landed (compared 0.1 s after impact)"),
    Metric("foot_tilt_max", "rad", "lower", 0.002, 0.5,
           description="measured sole roll or pitch while that foot carries weight, worst sample (a foot on its edge)"),
    Metric("cop_edge_fraction", "1", "lower", 0.03,
           description="share of the loaded-foot samples with the foot's CoP within 5 mm of its sole's edge"),
    Metric("cop_zmp_rms", "m", "lower", 0.002, 0.2, description="measured CoP vs the planned ZMP (MPC), RMS"),
    Metric("cop_zmp_max", "m", "lower", 0.01, 0.15, description="same, worst sample (the impacts)"),
    Metric("samples_without_support", "count", "lower", 5, description="samples with no foot carrying weight"),
    Metric("commands_not_ok", "count", "lower", 5, 0.25,
           description="ticks whose command was not the controller's first choice (position: IK retried or held; "
                       "torque: QP relaxed or held)"),
    Metric("torque_clipped_ticks", "count", "lower",
           description="torque: QP solves whose own solution exceeded a torque limit (before clipping)"),
    Metric("torque_excess_max", "N m", "lower", 1e-6, description="torque: largest excess over a torque limit"),
    Metric("self_collisions", "count", "equal",
           description="collisions between the legs (plant.params.self_collision; 0 when the legs pass through)"),
    Metric("real_time_factor", "x", "higher", 0.0, 0.9, timing=True,
           description="simulated seconds per wall second (fails below a tenth)"),
)
"""Metrics of each simulation stage (``position``, ``torque``)."""

METRICS: dict[str, dict[str, Metric]] = {
    PLAN_STAGE: {m.name: m for m in PLAN_METRICS},
    **{mode: {m.name: m for m in SIM_METRICS} for mode in SIM_MODES},
}
"""The tolerance table: stage -> metric name -> :class:`Metric` (the README's "Regression" table)."""


def format_value(value: Any, unit: str) -> str:
    """A metric value for a table: lengths in mm, the others in their unit."""
    if value is None:
        return "-"
    if isinstance(value, bool) or unit == "bool":
        return str(bool(value)).lower()
    if unit == "count":
        return f"{value:g}"
    if unit == "m":
        return f"{1e3 * value:.4g} mm"
    if unit == "1":
        return f"{value:.4g}"
    return f"{value:.4g} {unit}"


def _number(value: Any) -> float | None:
    if value is None:
        return None
    number = float(value)
    return number if math.isfinite(number) else None


def _max(values: Iterable[Any]) -> float | None:
    numbers = [v for v in (_number(x) for x in values) if v is not None]
    return max(numbers) if numbers else None


def plan_metrics(result: Any, wall_time: float) -> dict[str, Any]:
    """The ``plan`` stage's metrics of a :class:`~wpgen.pipeline.PlanResult` planned in `wall_time` [s]."""
    import numpy as np

    plan, com, joints = result.plan, result.com, result.joints
    stats = plan.stats or {}
    mpc = com.stats if isinstance(com.stats, dict) else {}
    ik = joints.stats if isinstance(joints.stats, dict) else {}
    impacts = [f for f in plan.footholds if f.impact_time > 0.0]
    last = {f.foot: f for f in plan.footholds}  # the last foothold of each foot
    left, right = last["left"], last["right"]
    zmp_error = np.asarray(com.zmp)[:, :2] - np.asarray(plan.schedule.zmp_ref)[: len(com.zmp), :2]
    residual_max = ik.get("max", {})
    return {
        "steps": len(impacts),
        "pauses": stats.get("pauses"),
        "replans": stats.get("replans"),
        "step_duration_min": stats.get("step_duration_min"),
        "step_duration_max": stats.get("step_duration_max"),
        "swing_length_mean": stats.get("swing_length_mean"),
        "swing_length_max": stats.get("swing_length_max"),
        "walk_end": max((f.impact_time for f in impacts), default=0.0),
        "final_x": 0.5 * (left.x + right.x),
        "final_y": 0.5 * (left.y + right.y),
        "final_yaw": 0.5 * (left.yaw + right.yaw),
        "lag_saturated_share": (plan.lag or {}).get("saturated_share"),
        "zmp_margin_min": mpc.get("support_margin", {}).get("min"),
        "zmp_samples_outside": mpc.get("support_margin", {}).get("samples_outside"),
        "zmp_tracking_rms": float(np.sqrt(np.mean(np.sum(zmp_error ** 2, axis=1)))) if len(zmp_error) else None,
        "mpc_slack_max": mpc.get("slack", {}).get("max"),
        "mpc_slack_samples": mpc.get("slack", {}).get("samples"),
        "mpc_fallbacks": mpc.get("fallbacks", {}).get("count"),
        "ik_com_residual_max": _number(residual_max.get("com")),
        "ik_foot_residual_max": _max([residual_max.get("lfoot"), residual_max.get("rfoot")]),
        "ik_foot_orientation_residual_max": _max([residual_max.get("lfoot_orientation"),
                                                  residual_max.get("rfoot_orientation")]),
        "ik_chest_residual_max": _number(residual_max.get("chest")),
        "ik_joint_limit_margin_min": _number(ik.get("joint_limit_margin_min")),
        "ik_joint_speed_limit_ratio_max": _number(ik.get("joint_speed_limit_ratio_max")),
        "wall_time": wall_time,
    }


def sim_metrics(info: dict[str, Any]) -> dict[str, Any]:
    """A simulation stage's metrics from its ``sim_<mode>.json`` content (:class:`~wpgen.loop.closed_loop.SimResult` info)."""
    metrics = info.get("metrics") or {}
    controller = info.get("controller") or {}
    if isinstance(controller.get("ticks"), dict):  # position: "ok" is the first choice
        not_ok: int | None = sum(n for status, n in controller["ticks"].items() if status != "ok")
    elif isinstance(controller.get("qp", {}).get("counts"), dict):  # torque: "solved" is; "relaxed" and "held" not
        not_ok = sum(n for status, n in controller["qp"]["counts"].items() if status in ("relaxed", "held"))
    else:
        not_ok = None
    return {
        "completed": bool(info.get("completed")),
        "fell": bool(info.get("fell")),
        "lost": bool(info.get("lost")),
        **{name: metrics.get(name) for name in (
            "com_rms", "com_max", "com_rms_xy", "foot_landing_error_max", "foot_landing_error_mean",
            "foot_landing_yaw_error_max", "landings", "foot_tilt_max", "cop_edge_fraction", "cop_zmp_rms",
            "cop_zmp_max", "samples_without_support", "torque_clipped_ticks", "torque_excess_max",
            "self_collisions")},
        "commands_not_ok": not_ok,
        "real_time_factor": info.get("real_time_factor"),
    }


def tolerance_table() -> str:
    """The README's tolerance table (Markdown), from :data:`METRICS`; a test keeps the two the same."""
    lines = ["| stage | metric | unit | regression when | tolerance | what |", "|---|---|---|---|---|---|"]
    when = {"lower": "higher", "higher": "lower", "equal": "different", "true": "false", "false": "true"}
    for stage, metrics in (("plan", PLAN_METRICS), ("position, torque", SIM_METRICS)):
        for m in metrics:
            lines.append(f"| {stage} | `{m.name}` | {m.unit} | {when[m.better]} | {m.tolerance_text()} | {m.description} |")
    return "\n".join(lines)


__all__ = ["DIRECTIONS", "METRICS", "Metric", "PLAN_METRICS", "PLAN_STAGE", "SIM_METRICS", "SIM_MODES", "STAGES",
           "format_value", "plan_metrics", "sim_metrics", "tolerance_table"]
