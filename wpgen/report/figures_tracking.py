"""Figures of the simulations: CoM tracking (paper Fig. 7), left-foot tracking with the desired foothold
updated from the measured one (Fig. 8), and the computation time per control loop."""

from __future__ import annotations

from pathlib import Path
from typing import Iterable

import numpy as np

from wpgen.report.figure import COLORS, Figure, legend_above, new_figure, save
from wpgen.report.runs import Run, Simulation
from wpgen.timing import loop_per_tick

PAPER_LOOP_MS = 8.0
"""The paper's "less than 8 ms" per control loop, on average (IV-A) [ms]."""

TIMED_MODULES = (("planner", "planner (per replan)"), ("momentum", "momentum preview (per replan)"), ("mpc", "MPC"),
                 ("ik", "IK"), ("ik_posture", "posture IK"), ("qp_model", "QP dynamics terms"), ("qp", "torque QP"))
"""Modules of ``sim_<mode>.json`` ``timings`` shown, with their labels."""


def com_figure(run: Run, sim: Simulation, folder: Path) -> Figure:
    """Desired (MPC output) vs measured CoM, x, y and z, world frame (Fig. 7 in torque control)."""
    frame = sim.frame
    fig, axes = new_figure(3, 1.7)
    for ax, axis in zip(axes[:, 0], "xyz"):
        ax.plot(frame["t"], frame[f"com_ref_{axis}"], color=COLORS["planned"], lw=1.2, label="desired CoM")
        ax.plot(frame["t"], frame[f"com_{axis}"], "--", color=COLORS[sim.mode], lw=1.0, label=f"measured CoM ({sim.mode})")
        ax.set_ylabel(f"{axis}, inertial frame [m]")
    axes[-1, 0].set_xlabel("time [s]")
    legend_above(fig, axes)
    error = 1e3 * np.linalg.norm(frame[["com_x", "com_y", "com_z"]].to_numpy()
                                 - frame[["com_ref_x", "com_ref_y", "com_ref_z"]].to_numpy(), axis=1)
    stem = f"fig7_{run.label}_{sim.mode}" if sim.mode == "torque" else f"com_{run.label}_{sim.mode}"
    return save(fig, folder, stem, f"CoM tracking, {sim.mode} control: {run.label}",
                f"The measured CoM stays on the desired one: {error.mean():.2f} mm on average, "
                f"{error.max():.2f} mm at worst (3D).")


def _corrections(sim: Simulation) -> list[tuple[float, float, float, float, float]]:
    """(t, planned x, planned y, measured x, measured y) of the left foot at every replan from measured feet."""
    out = []
    for c in sim.info.get("feet_corrections", []) or []:
        planned, measured = c.get("planned", {}).get("left"), c.get("measured", {}).get("left")
        if planned is not None and measured is not None:
            out.append((float(c["t"]), planned[0], planned[1], measured[0], measured[1]))
    return out


def left_foot_figure(run: Run, sim: Simulation, folder: Path) -> Figure:
    """Left sole position, desired vs measured, with the replans that reset the desired from the measured (Fig. 8)."""
    frame = sim.frame
    corrections = _corrections(sim)
    fig, axes = new_figure(3, 1.7)
    for i, (ax, axis) in enumerate(zip(axes[:, 0], "xyz")):
        ax.plot(frame["t"], frame[f"lfoot_ref_{axis}"], color=COLORS["planned"], lw=1.2, label="desired left foot")
        ax.plot(frame["t"], frame[f"lfoot_{axis}"], "--", color=COLORS[sim.mode], lw=1.0,
                label=f"measured left foot ({sim.mode})")
        if axis != "z" and corrections:
            t = [c[0] for c in corrections]
            ax.plot(t, [c[1 + i] for c in corrections], "x", color=COLORS["right"], ms=5, label="desired before the update")
            ax.plot(t, [c[3 + i] for c in corrections], "o", mfc="none", color=COLORS["right"], ms=5,
                    label="measured (the new desired)")
        ax.set_ylabel(f"{axis}, inertial frame [m]")
    axes[-1, 0].set_xlabel("time [s]")
    legend_above(fig, axes)
    if corrections:
        shift = max(np.hypot(c[1] - c[3], c[2] - c[4]) for c in corrections)
        caption = (f"After each step the desired foot is reset to the measured one ({len(corrections)} updates, "
                   f"at most {1e3 * shift:.1f} mm), so the next footholds start from where the foot really is.")
    else:
        caption = "The measured left foot follows the desired one (this run recorded no feet corrections)."
    stem = f"fig8_{run.label}_{sim.mode}" if sim.mode == "torque" else f"lfoot_{run.label}_{sim.mode}"
    return save(fig, folder, stem, f"Left foot tracking, {sim.mode} control: {run.label}", caption)


def loop_ms(sim: Simulation) -> float | None:
    """Average control-loop time [ms]: the controller's modules (planner, MPC, IK, posture IK, QP dynamics
    terms and QP; :data:`wpgen.timing.CONTROLLER_MODULES`) summed, per 10 ms tick."""
    return loop_per_tick(sim.info.get("timings", {}))


def timing_figure(sims: Iterable[tuple[str, Simulation]], folder: Path) -> Figure:
    """p50, p95 and max time per call of each module, and the average control loop, against the paper's 8 ms."""
    sims = list(sims)
    labels = [label for _, label in TIMED_MODULES] + ["control loop (average)"]
    fig, axes = new_figure(1, 3.4)
    ax = axes[0, 0]
    width = 0.8 / max(1, len(sims))
    palette = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22"]
    for j, (name, sim) in enumerate(sims):
        timings = sim.info.get("timings", {})
        x = np.arange(len(labels)) + (j - (len(sims) - 1) / 2) * width
        p95 = [float(timings.get(key, {}).get("p95", np.nan)) for key, _ in TIMED_MODULES] + [np.nan]
        p50 = [float(timings.get(key, {}).get("p50", np.nan)) for key, _ in TIMED_MODULES] + [loop_ms(sim) or np.nan]
        peak = [float(timings.get(key, {}).get("max", np.nan)) for key, _ in TIMED_MODULES] + [np.nan]
        color = palette[j % len(palette)]
        ax.bar(x, p95, width * 0.9, color=color, alpha=0.45, label=f"{name}: p95")
        ax.plot(x, p50, "o", color=color, ms=4, label=f"{name}: p50 (loop: mean)")
        ax.plot(x, peak, "_", color=color, ms=9, mew=2, label=f"{name}: max")
    ax.axhline(PAPER_LOOP_MS, color="black", ls="--", lw=1.0, label="paper: < 8 ms per control loop")
    ax.set_yscale("log")
    ax.set_xticks(np.arange(len(labels)), labels)
    ax.set_ylabel("time per call [ms]")
    ax.set_xlabel("module (planner: per replan; the others: per 10 ms tick)")
    legend_above(fig, axes)
    loops = [ms for _, sim in sims if (ms := loop_ms(sim)) is not None]
    worst = max((float(sim.info.get("timings", {}).get("tick", {}).get("max", np.nan)) for _, sim in sims), default=np.nan)
    caption = (f"The average control loop takes {min(loops):.2f}-{max(loops):.2f} ms against the paper's 8 ms; "
               f"the slowest single tick took {worst:.1f} ms (physics included)." if loops else
               "Times per call; the dashed line is the paper's 8 ms per control loop.")
    return save(fig, folder, "timing", "Computation time per control loop", caption)


__all__ = ["PAPER_LOOP_MS", "TIMED_MODULES", "com_figure", "left_foot_figure", "loop_ms", "timing_figure"]
