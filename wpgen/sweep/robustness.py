"""The robustness matrix of a sweep with ``cases`` (``scenarios/sweeps/robustness_*.yaml``): each knob alone at its
levels, per scenario and mode, over the seeds.

:func:`matrix` aggregates the results (one cell per case x scenario/mode: runs, falls, failures, the mean of each
metric over the runs that walked); :func:`walk_limits` gives, per knob and column, the largest level that still
walks every seed (levels in file order, the mildest first: the last level before the first one where a seed
fell, got lost (stood with its CoM off the plan, :mod:`wpgen.loop.lost`) or failed) and the first level that did not; :func:`markdown` writes that table (the README's);
:func:`heatmaps` draws one heatmap per metric (case x scenario/mode), falls marked.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from wpgen.report.figure import Figure, new_figure, save
from wpgen.sweep.spec import CASE_AXIS, SCENARIO_AXIS

METRICS = {
    "fall_rate": ("fall rate", 1.0, "share of the seeds that fell, got lost or failed [-]"),
    "com_rms": ("CoM RMS [mm]", 1e3, "CoM tracking RMS, mean over the seeds that walked [mm]"),
    "foot_landing_error_max": ("landing error [mm]", 1e3, "largest foot landing error, mean over the seeds that walked [mm]"),
    "commands_not_ok": ("QP/IK failures", 1.0, "ticks not solved as asked (torque: QP relaxed or held; position: "
                                                "IK not ok), mean over the seeds"),
    "self_collisions": ("self-collisions", 1.0, "collisions between the legs, mean over the seeds"),
}
"""Metric -> (label, scale to the shown unit, caption)."""


def column_of(row: pd.Series) -> str:
    """A matrix column: ``<scenario>/<mode>`` (the mode alone without ``scenarios``)."""
    scenario = row.get(SCENARIO_AXIS)
    return f"{scenario}/{row['mode']}" if isinstance(scenario, str) and scenario else str(row["mode"])


def matrix(frame: pd.DataFrame) -> pd.DataFrame:
    """One row per (case, column): ``runs``, ``fell``, ``lost``, ``failed``, ``fall_rate`` (fell, lost or failed)
    and the means of :data:`METRICS`."""
    frame = frame.assign(column=frame.apply(column_of, axis=1))
    rows = []
    for (case, column), cell in frame.groupby([CASE_AXIS, "column"], sort=False):
        walked = cell[cell["status"] == "ok"]
        row: dict[str, Any] = {"case": case, "column": column, "runs": len(cell),
                               "fell": int((cell["status"] == "fell").sum()),
                               "lost": int((cell["status"] == "lost").sum()),
                               "failed": int((cell["status"] == "failed").sum())}
        row["fall_rate"] = broken(row) / len(cell)
        for metric in ("com_rms", "foot_landing_error_max"):
            values = pd.to_numeric(walked.get(metric), errors="coerce").dropna() if metric in walked else []
            row[metric] = float(np.mean(values)) if len(values) else math.nan
        for metric in ("commands_not_ok", "self_collisions"):
            values = pd.to_numeric(cell.get(metric), errors="coerce").dropna() if metric in cell else []
            row[metric] = float(np.mean(values)) if len(values) else math.nan
        rows.append(row)
    return pd.DataFrame(rows)


def broken(cell: Any) -> int:
    """The runs of a :func:`matrix` cell that did not walk: fell, lost or failed."""
    return int(cell["fell"] + cell.get("lost", 0) + cell["failed"])


def walk_limits(cells: pd.DataFrame, cases: list[dict[str, Any]]) -> tuple[list[str], list[tuple[str, ...]]]:
    """(columns, rows): per knob (cases' order) and column, ``<largest level walking every seed>`` and, when a
    level broke, ``(first fall: <level>, n/N)``; "none" when the mildest level already fell, "—" when not run."""
    columns = list(dict.fromkeys(cells["column"]))
    knobs: dict[str, list[dict[str, Any]]] = {}
    for case in cases:
        knobs.setdefault(case["knob"], []).append(case)
    rows = []
    for knob, levels in knobs.items():
        row = [knob]
        for column in columns:
            walked, broke = None, None
            ran = False
            for case in levels:
                cell = cells[(cells["case"] == f"{case['knob']}={case['level']}") & (cells["column"] == column)]
                if cell.empty:
                    continue
                ran = True
                c = cell.iloc[0]
                if broken(c) == 0:
                    walked = case["level"]
                else:
                    broke = (case["level"], broken(c), int(c["runs"]))
                    break
            text = "—" if not ran else ("none" if walked is None else str(walked))
            if broke is not None:
                text += f" (falls or lost at {broke[0]}: {broke[1]}/{broke[2]})"
            elif ran:
                text += " (all walk)"
            row.append(text)
        rows.append(tuple(row))
    return ["knob", *columns], rows


def markdown(header: list[str], rows: list[tuple[str, ...]]) -> str:
    """A Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def heatmaps(cells: pd.DataFrame, cases: list[dict[str, Any]], folder: Path, name: str) -> list[Figure]:
    """One heatmap per metric: the cases (rows, file order) x the scenario/mode columns; red crosses: a seed fell,
    got lost or failed."""
    labels = [f"{c['knob']}={c['level']}" for c in cases if f"{c['knob']}={c['level']}" in set(cells["case"])]
    columns = list(dict.fromkeys(cells["column"]))
    figures = []
    for metric, (label, scale, caption) in METRICS.items():
        grid = np.full((len(labels), len(columns)), np.nan)
        falls = np.zeros_like(grid)
        for _, c in cells.iterrows():
            i, j = labels.index(c["case"]), columns.index(c["column"])
            grid[i, j] = c[metric] * scale if not pd.isna(c[metric]) else np.nan
            falls[i, j] = broken(c) / c["runs"]
        fig, axes = new_figure(1, max(2.5, 0.28 * len(labels) + 1.0))
        ax = axes[0, 0]
        finite = grid[np.isfinite(grid)]
        image = ax.imshow(grid, aspect="auto", cmap="viridis" if metric != "fall_rate" else "Reds",
                          vmin=float(finite.min()) if finite.size else 0.0,
                          vmax=float(finite.max()) if finite.size and finite.max() > finite.min() else None)
        for i in range(len(labels)):
            for j in range(len(columns)):
                if np.isfinite(grid[i, j]):
                    ax.text(j, i, f"{grid[i, j]:.3g}", ha="center", va="center", fontsize=6, color="white"
                            if metric != "fall_rate" else "black")
                if falls[i, j] > 0:
                    ax.scatter([j + 0.35], [i], marker="x", color="#d62728", s=30, linewidths=1.5)
        ax.set_xticks(range(len(columns)), columns, fontsize=7, rotation=20)
        ax.set_yticks(range(len(labels)), labels, fontsize=7)
        ax.grid(False)
        fig.colorbar(image, ax=ax, label=label)
        figures.append(save(fig, folder, f"{name}_robustness_{metric}", label,
                            f"{caption}, per knob level and scenario/mode; red crosses: at least one seed fell"))
    return figures





def robustness_cases() -> list[dict[str, Any]]:
    """The cases of ``scenarios/sweeps/robustness_matrix.yaml``, from the ``icub`` presets (a test keeps the file the
    same): every knob alone at the ``icub`` value and twice as far from ``ideal``, the full ``icub`` plant + sensors.

    Where "twice" has no meaning of its own: the delay 10 and 20 ms (one and two command periods); the torque
    bandwidth 30 Hz (icub) and 15 Hz (twice the lag); the floor friction 0.6 (icub) and 0.2 (twice as far below
    the built 1.0); the position servo kp 10000 to 1000 N m/rad with the icub 2 ms lag, and 4 ms at 10000.
    """
    from wpgen.params import to_dict
    from wpgen.sim.plant_params import ICUB
    from wpgen.sim.sensor_params import IDEAL, SensorParams

    sensors = {k: v for k, v in to_dict(SensorParams()).items() if k in IDEAL and not k.endswith("_period")}
    friction = {k: v for k, v in ICUB.items() if k.startswith("friction_")}
    armature = {k: v for k, v in ICUB.items() if k.startswith("armature_")}
    limits = {k: v for k, v in ICUB.items() if k.startswith("torque_limit_")}
    mismatch = ("mass_scale_sigma", "com_offset_sigma", "inertia_scale_sigma")

    def params(values: dict[str, Any], scale: float = 1.0) -> dict[str, Any]:
        return {f"plant.params.{k}": round(v * scale, 10) for k, v in values.items()}

    cases: list[dict[str, Any]] = [{"knob": "ideal", "level": "ideal", "seeded": False}]
    # the matrix starts from the ideal world (its top-level set: plant.sensors ideal); a sensing case keeps no delay
    cases += [{"knob": "sensor_noise", "level": "icub", "set": {"plant.sensors": "icub", "controller.delay": 0}},
              {"knob": "sensor_noise", "level": "2x", "set": {"plant.sensors": "icub", "controller.delay": 0,
                                                              **{f"plant.sensor_params.{k}": round(2 * v, 10)
                                                                 for k, v in sensors.items()}}}]
    cases += [{"knob": "delay_ms", "level": d, "set": {"controller.delay": d}, "seeded": False} for d in (10, 20)]
    cases += [{"knob": "joint_friction", "level": f"{s:g}x", "set": params(friction, s), "seeded": False} for s in (1, 2)]
    cases += [{"knob": "armature", "level": f"{s:g}x", "set": params(armature, s), "seeded": False} for s in (1, 2)]
    cases += [{"knob": "torque_bandwidth_hz", "level": b, "set": {"plant.params.torque_bandwidth": float(b)},
               "seeded": False, "modes": ["torque"]} for b in (60, 30, 15)]
    cases += [{"knob": "torque_gain_error", "level": e, "set": {"plant.params.torque_gain_error": e},
               "modes": ["torque"]} for e in (0.1, 0.2)]
    cases += [{"knob": "torque_limits", "level": "icub", "set": params(limits), "seeded": False, "modes": ["torque"]}]
    cases += [{"knob": "mass_com_mismatch", "level": f"{s:g}x", "set": params({k: ICUB[k] for k in mismatch}, s)}
              for s in (1, 2)]
    cases += [{"knob": "inertia_preset", "level": "plausible", "set": {"plant.params.inertia_preset": "plausible"},
               "seeded": False}]
    cases += [{"knob": "floor_friction", "level": f, "set": {"plant.params.floor_friction": f}, "seeded": False}
              for f in (0.6, 0.4, 0.2)]
    cases += [{"knob": "foot_sole", "level": "sole", "set": {"plant.params.foot_geometry": "sole"}, "seeded": False}]
    cases += [{"knob": "servo_kp_lag", "level": f"{kp}/{lag * 1e3:g}ms",
               "set": {"plant.params.servo_kp": float(kp), "plant.params.servo_lag": lag}, "seeded": False,
               "modes": ["position"]}
              for kp, lag in ((10000, 0.002), (5000, 0.002), (2000, 0.002), (1000, 0.002), (10000, 0.004))]
    cases += [{"knob": "icub_plant", "level": "icub", "set": {"plant.preset": "icub"}},
              {"knob": "icub_all", "level": "icub", "set": {"plant.preset": "icub", "plant.sensors": "icub",
                                                            "controller.delay": 0}}]
    return cases

__all__ = ["METRICS", "column_of", "heatmaps", "markdown", "matrix", "robustness_cases", "walk_limits"]
