"""Figures of the planned walk and its balance: footsteps from above, ZMP and CoP in the support polygon,
step timing and length against the joystick press."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.patches import Polygon

from wpgen.loop.metrics import cop_margins
from wpgen.planner.foot_offset import foot_offset, lateral_offset
from wpgen.report.figure import COLORS, Figure, legend_above, new_figure, save
from wpgen.report.runs import Run
from wpgen.report.steps import step_table, timed
from wpgen.report.support import planned_support
from wpgen.robot import load_robot


def unicycle_at_footholds(run: Run) -> np.ndarray:
    """(n, 2) unicycle origin under each foothold (eq. 14 inverted: the sole minus its lateral offset) [m]."""
    width = float(run.meta["planner"]["nominal_width"])
    points = []
    for f in run.footsteps.itertuples(index=False):
        dx, dy = foot_offset(f.yaw, lateral_offset(f.foot, width))
        points.append((f.x - dx, f.y - dy))
    return np.array(points)


def footsteps_figure(run: Run, folder: Path) -> Figure:
    """Footholds from above with the unicycle, the double-support polygons, the planned ZMP and the measured CoP."""
    robot = load_robot(run.scenario.robot)
    fig, axes = new_figure(1, 3.6)
    ax = axes[0, 0]
    last: dict[str, np.ndarray] = {}
    for i, f in enumerate(run.footsteps.itertuples(index=False)):
        corners = robot.soles[f.foot].corners_world(f.x, f.y, f.yaw)
        other = last.get("right" if f.foot == "left" else "left")
        if other is not None and i >= 2:
            from wpgen.mpc.polygon import convex_hull

            ax.add_patch(Polygon(convex_hull(np.vstack([corners, other])), closed=True, facecolor=COLORS["polygon"],
                                 edgecolor="none", alpha=0.25, zorder=1,
                                 label="double-support polygon" if i == 2 else None))
        ax.add_patch(Polygon(corners, closed=True, fill=False, edgecolor=COLORS[f.foot], lw=1.2, zorder=3,
                             label=f"{f.foot} foothold" if i < 2 else None))
        last[f.foot] = corners
    uni = unicycle_at_footholds(run)
    ax.plot(uni[:, 0], uni[:, 1], "o-", color=COLORS["limit"], ms=2.5, lw=1.0, zorder=2, label="unicycle (eq. 14, at the footholds)")
    ax.plot(run.trajectory["zmp_x"], run.trajectory["zmp_y"], color=COLORS["planned"], lw=1.0, zorder=4, label="planned ZMP")
    ax.plot(run.trajectory["com_x"], run.trajectory["com_y"], ":", color=COLORS["planned"], lw=1.0, zorder=4, label="planned CoM")
    for mode, sim in run.sims.items():
        ax.plot(sim.frame["cop_x"], sim.frame["cop_y"], color=COLORS[mode], lw=0.5, alpha=0.7, zorder=5,
                label=f"measured CoP ({mode})", rasterized=True)
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.set_xlabel("x, world [m]")
    ax.set_ylabel("y, world [m]")
    steps = len(run.footsteps) - 2
    legend_above(fig, axes)
    return save(fig, folder, f"footsteps_{run.label}", f"Footsteps from above: {run.label}",
                f"{steps} footholds (left blue, right red) on either side of the unicycle; the planned ZMP moves from "
                "sole to sole through the shaded double-support polygons, and the measured CoP follows it.")


def zmp_figure(run: Run, folder: Path) -> Figure:
    """ZMP and measured CoP against the support polygon over time: x, y and the margin to the nearest edge."""
    robot = load_robot(run.scenario.robot)
    support = planned_support(run.trajectory, robot)
    t = run.trajectory["t"].to_numpy()
    fig, axes = new_figure(3, 2.0)
    for ax, axis, lo, hi in ((axes[0, 0], "x", support.x_min, support.x_max), (axes[1, 0], "y", support.y_min, support.y_max)):
        ax.fill_between(t, lo, hi, color=COLORS["polygon"], alpha=0.5, lw=0, label="planned support polygon (extent)",
                        rasterized=True)
        ax.plot(t, run.trajectory[f"zmp_{axis}"], color=COLORS["planned"], lw=1.0, label="planned ZMP")
        for mode, sim in run.sims.items():
            ax.plot(sim.frame["t"], sim.frame[f"cop_{axis}"], color=COLORS[mode], lw=0.4, alpha=0.6, label=f"measured CoP ({mode})", rasterized=True)
        ax.set_ylabel(f"{axis}, world [m]")
    ax = axes[2, 0]
    ax.plot(t, 1e3 * support.margin_zmp, color=COLORS["planned"], lw=1.0, label="planned ZMP in the planned polygon")
    worst = [float(np.nanmin(support.margin_zmp))]
    for mode, sim in run.sims.items():
        margin = cop_margins(sim.frame, robot)
        ax.plot(sim.frame["t"], 1e3 * margin, color=COLORS[mode], lw=0.4, alpha=0.6,
                label=f"measured CoP in the measured polygon ({mode})", rasterized=True)
        if np.isfinite(margin).any():
            worst.append(float(np.nanmin(margin)))
    ax.axhline(0.0, color="black", lw=0.8)
    ax.set_ylabel("margin to the edge [mm]")
    ax.set_xlabel("time [s]")
    legend_above(fig, axes)
    return save(fig, folder, f"zmp_{run.label}", f"ZMP and CoP in the support polygon: {run.label}",
                f"Both stay inside the feet (margin > 0 above the black line); the smallest margin is "
                f"{1e3 * min(worst):.1f} mm.")


def steps_figure(run: Run, folder: Path) -> Figure:
    """Step duration, double support and length at each impact, against the joystick press."""
    planner = run.meta["planner"]
    steps = step_table(run.footsteps, run.scenario, float(planner["t_max"]))
    joystick = getattr(run.scenario.reference, "kind", None) == "joystick"
    fig, axes = new_figure(3 if joystick else 2, 2.0)
    row = 0
    if joystick:
        from wpgen.planner.references import joystick_axes

        ax = axes[0, 0]
        t = run.trajectory["t"].to_numpy()
        press = np.array([joystick_axes(run.scenario.reference, s) for s in t])
        ax.plot(t, press[:, 0], color="#9467bd", label="joystick x (forward)")
        ax.plot(t, press[:, 1], color="#8c564b", label="joystick y (turn)")
        ax.set_ylabel("press [-]")
        ax.set_ylim(-1.1, 1.1)
        row = 1
    ax = axes[row, 0]
    ok = timed(steps)
    ax.axhspan(float(planner["t_min"]), float(planner["t_max"]), color=COLORS["polygon"], alpha=0.3, lw=0,
               label=f"eq. 16: t_min..t_max = {planner['t_min']:g}..{planner['t_max']:g} s")
    ax.plot(ok["impact_time"], ok["duration"], "o-", color=COLORS["position"], ms=4, label="step duration")
    ax.plot(ok["impact_time"], ok["double_support"], "s--", color=COLORS["open-loop"], ms=3, label="double support")
    ax.set_ylabel("time [s]")
    ax.set_ylim(0.0, float(planner["t_max"]) + 0.5)
    ax = axes[row + 1, 0]
    ax.axhline(float(planner["d_max"]), color=COLORS["limit"], ls="--", lw=1.0, label=f"eq. 17c: d_max = {planner['d_max']:g} m")
    ax.plot(steps["impact_time"], steps["distance_from_stance"], "o-", color=COLORS["right"], ms=4,
            label="landing distance from the stance foot")
    ax.plot(steps["impact_time"], steps["advance"], "^-", color=COLORS["torque"], ms=4, label="forward advance")
    ax.set_ylabel("length [m]")
    ax.set_xlabel("impact time [s]")
    if len(ok):
        what = f"step durations from {ok['duration'].min():.2f} to {ok['duration'].max():.2f} s"
    else:
        what = "no timed steps"
    caption = (f"The planner picks each impact time (eq. 15): {what}, every landing within "
               f"{steps['distance_from_stance'].max():.3f} m of the stance foot."
               if len(steps) else "No steps.")
    if joystick:
        caption = caption.replace("(eq. 15): ", "(eq. 15) from the joystick press: ")
    legend_above(fig, axes)
    return save(fig, folder, f"steps_{run.label}", f"Step timing and length: {run.label}", caption)


__all__ = ["footsteps_figure", "steps_figure", "unicycle_at_footholds", "zmp_figure"]
