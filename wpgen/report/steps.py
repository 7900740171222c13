"""The steps of a walk, from its footsteps.csv: timing, lengths and the joystick press behind them.

A step runs from the other foot's previous impact to its own impact (eq. 16, as the planner's
``planner_stats`` count it); its double support runs from that impact to its lift-off. A step taken
from the initial stance (the other foot's foothold is the initial one) has no duration; neither does an
interval longer than ``t_max``, a pause (the robot stood still in between).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

STEP_COLUMNS = ("foot", "impact_time", "lift_time", "duration", "double_support", "advance", "distance_from_stance",
                "turn", "press_x", "press_y")
"""Columns of :func:`step_table`: times [s], lengths [m], turn [rad], joystick axes [-] at lift-off."""


def _press(scenario: Any, t: float) -> tuple[float, float]:
    reference = scenario.reference
    if getattr(reference, "kind", None) != "joystick":
        return math.nan, math.nan
    from wpgen.planner.references import joystick_axes

    return joystick_axes(reference, t)


def step_table(footsteps: pd.DataFrame, scenario: Any, t_max: float) -> pd.DataFrame:
    """One row per step (footholds with a lift-off), in time order; see STEP_COLUMNS and the module docstring."""
    last: dict[str, Any] = {}
    rows = []
    for f in footsteps.itertuples(index=False):
        stance = last.get("right" if f.foot == "left" else "left")
        if not pd.isna(f.lift_time) and stance is not None:
            interval = f.impact_time - stance.impact_time
            timed = stance.impact_time > 0 and interval <= t_max + 1e-6
            c, s = math.cos(stance.yaw), math.sin(stance.yaw)
            dx, dy = f.x - stance.x, f.y - stance.y
            rows.append({
                "foot": f.foot,
                "impact_time": f.impact_time,
                "lift_time": f.lift_time,
                "duration": interval if timed else math.nan,
                "double_support": f.lift_time - stance.impact_time if timed else math.nan,
                "advance": c * dx + s * dy,
                "distance_from_stance": math.hypot(dx, dy),
                "turn": math.remainder(f.yaw - stance.yaw, 2 * math.pi),
                **dict(zip(("press_x", "press_y"), _press(scenario, f.lift_time))),
            })
        last[f.foot] = f
    return pd.DataFrame(rows, columns=list(STEP_COLUMNS))


def timed(steps: pd.DataFrame) -> pd.DataFrame:
    """The steps with a duration (neither from the initial stance nor after a pause)."""
    return steps[np.isfinite(steps["duration"].to_numpy(dtype=float))]


__all__ = ["STEP_COLUMNS", "step_table", "timed"]
