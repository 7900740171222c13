"""The whole-body ZMP against the support polygon, with and without the momentum correction (issue 13).

The scenario is planned twice (``mpc.momentum_correction`` off and on); each plan's table-cart ZMP
(``zmp_x|y``, what the MPC plans) and whole-body ZMP (``mbzmp_x|y``, from the centroidal momentum of every
link) are drawn against the extent of the planned support polygon, with their distance to its edge.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from wpgen.mpc.polygon import support_polygons
from wpgen.report.figure import COLORS, Figure, legend_above, new_figure, save
from wpgen.report.support import planned_support
from wpgen.robot import Robot, load_robot

WHOLE_BODY = "#9467bd"
"""Colour of the whole-body ZMP."""


def point_margins(trajectory: pd.DataFrame, robot: Robot, points: np.ndarray) -> np.ndarray:
    """Signed distance [m] of `points` (L, 2) to the planned support polygon of each sample, positive inside."""
    poses = {side: trajectory[[f"{p}_x", f"{p}_y", f"{p}_z", f"{p}_yaw"]].to_numpy()
             for side, p in (("left", "lfoot"), ("right", "rfoot"))}
    polygons = support_polygons(trajectory["t"].to_numpy(), poses["left"], poses["right"],
                                trajectory["lfoot_contact"].to_numpy() > 0, trajectory["rfoot_contact"].to_numpy() > 0,
                                robot.soles, 0.0)
    return np.min(polygons.offsets - np.einsum("kej,kj->ke", polygons.normals, points), axis=1)


def plan_both(scenario: Any) -> dict[str, pd.DataFrame]:
    """trajectory.parquet columns of the scenario planned without and with the momentum correction."""
    from wpgen.pipeline import plan_scenario, trajectory_frame

    out = {}
    for label, on in (("without correction", False), ("with correction", True)):
        mpc = scenario.mpc.model_copy(update={"momentum_correction": on})
        out[label] = trajectory_frame(plan_scenario(scenario.model_copy(update={"mpc": mpc})))
    return out


def momentum_figure(name: str, robot_name: str, plans: dict[str, pd.DataFrame], folder: Path) -> Figure:
    """Lateral ZMP and the margins of the table-cart and whole-body ZMPs, one column per plan."""
    robot = load_robot(robot_name)
    fig, axes = new_figure(2, 2.4, columns=len(plans))
    worst = {}
    for column, (label, frame) in enumerate(plans.items()):
        t = frame["t"].to_numpy()
        support = planned_support(frame, robot)
        top, bottom = axes[0, column], axes[1, column]
        top.fill_between(t, support.y_min, support.y_max, color=COLORS["polygon"], alpha=0.5, lw=0,
                         label="planned support polygon (y extent)", rasterized=True)
        top.plot(t, frame["zmp_y"], color=COLORS["planned"], lw=1.0, label="table-cart ZMP (planned)")
        top.plot(t, frame["mbzmp_y"], color=WHOLE_BODY, lw=0.8, label="whole-body ZMP")
        top.set_title(label, fontsize=9)
        top.set_ylabel("y, world [m]")
        table_cart = point_margins(frame, robot, frame[["zmp_x", "zmp_y"]].to_numpy())
        whole_body = point_margins(frame, robot, frame[["mbzmp_x", "mbzmp_y"]].to_numpy())
        bottom.plot(t, 1e3 * table_cart, color=COLORS["planned"], lw=1.0)
        bottom.plot(t, 1e3 * whole_body, color=WHOLE_BODY, lw=0.8)
        bottom.axhline(0.0, color="black", lw=0.8)
        bottom.set_ylabel("margin to the edge [mm]")
        bottom.set_xlabel("time [s]")
        worst[label] = float(np.nanmin(whole_body[2:-2]))
    legend_above(fig, axes)
    summary = "; ".join(f"{label}: {1e3 * value:+.1f} mm" for label, value in worst.items())
    return save(fig, folder, f"wbzmp_{name}", f"Whole-body vs table-cart ZMP: {name}",
                f"The swinging legs' momentum moves the whole-body ZMP off the planned one; the correction keeps it "
                f"inside the soles (smallest whole-body margin {summary}).")


__all__ = ["WHOLE_BODY", "momentum_figure", "plan_both", "point_margins"]
