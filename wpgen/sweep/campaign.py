"""A random-push campaign (issue 19): pushes drawn once from a seeded generator, each a variant of the sweep.

    random_pushes:              # an axis "push": push 0 .. count-1, the same draws for every scenario, case and mode
      count: 50
      seed: 0                   # numpy's default_rng(seed): the same file draws the same pushes
      t: [2.0, 9.0]             # [s] start time, uniform, on the 10 ms control grid
      force: [0.0, 100.0]       # [N] magnitude, uniform
      direction: [-180, 180]    # [deg] from world x in the ground plane, uniform (90: +y)
      duration: 0.1             # [s]
      body: chest               # the pushed link

Each variant's ``pushes`` is its one drawn push; ``push_t`` [s], ``push_force`` [N] and ``push_direction`` [deg]
are written beside the ``push`` index in its values (the results' columns). :func:`survival` counts, per
scenario, mode and case, the pushes survived (status ``ok``: neither fallen nor lost ``stop_after_push`` seconds
later; lost: standing with the CoM off its plan, :mod:`wpgen.loop.lost`); :func:`scatter` draws every push as its
force vector, survived, fallen or lost.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from wpgen.params import DT

if TYPE_CHECKING:
    from wpgen.report.figure import Figure

PUSH_AXIS = "push"
"""The campaign's axis: the index of the drawn push."""

DRAWN = ("push_t", "push_force", "push_direction")
"""The drawn values written beside the index [s, N, deg]; not override paths."""


def draw_pushes(count: int, seed: int, t: tuple[float, float], force: tuple[float, float],
                direction: tuple[float, float], duration: float, body: str) -> list[dict[str, Any]]:
    """`count` pushes (the scenario's ``pushes`` items plus the drawn values of :data:`DRAWN`), uniform in each range.

    Times are rounded to the control grid (DT), forces to 1 mN, directions to 0.01 deg.
    """
    rng = np.random.default_rng(seed)
    times = rng.uniform(t[0], t[1], count)
    magnitudes = rng.uniform(force[0], force[1], count)
    angles = rng.uniform(direction[0], direction[1], count)
    pushes = []
    for time, magnitude, angle in zip(times, magnitudes, angles):
        time = round(round(float(time) / DT) * DT, 6)
        magnitude, angle = round(float(magnitude), 3), round(float(angle), 2)
        rad = math.radians(angle)
        vector = [round(magnitude * math.cos(rad), 3), round(magnitude * math.sin(rad), 3), 0.0]
        pushes.append({"t": time, "body": body, "force": vector, "duration": duration,
                       "push_t": time, "push_force": magnitude, "push_direction": angle})
    return pushes


def scenario_push(drawn: dict[str, Any]) -> dict[str, Any]:
    """The scenario's push (``t``, ``body``, ``force``, ``duration``) of a drawn push."""
    return {k: drawn[k] for k in ("t", "body", "force", "duration")}


def survival(frame: pd.DataFrame) -> pd.DataFrame:
    """One row per (scenario, mode, case): ``pushes``, ``survived`` (status ok), ``fell``, ``lost``, ``failed``,
    ``survival`` [-], the survival of the pushes up to and above half the largest magnitude (``survival_low``,
    ``survival_high``) and ``smallest_fall`` [N], the smallest push not survived (fell, lost or failed)."""
    keys = [k for k in ("scenario", "mode", "case") if k in frame]
    half = float(frame["push_force"].max()) / 2 if len(frame) else 0.0
    rows = []
    for key, cell in frame.groupby(keys, sort=True):
        key = key if isinstance(key, tuple) else (key,)
        ok = cell["status"] == "ok"
        low = cell["push_force"] <= half
        row: dict[str, Any] = dict(zip(keys, key))
        row.update(pushes=len(cell), survived=int(ok.sum()), fell=int((cell["status"] == "fell").sum()),
                   lost=int((cell["status"] == "lost").sum()), failed=int((cell["status"] == "failed").sum()), survival=float(ok.mean()),
                   survival_low=float(ok[low].mean()) if low.any() else math.nan,
                   survival_high=float(ok[~low].mean()) if (~low).any() else math.nan,
                   smallest_fall=float(cell.loc[~ok, "push_force"].min()) if (~ok).any() else math.nan)
        rows.append(row)
    return pd.DataFrame(rows)


def totals(frame: pd.DataFrame) -> pd.DataFrame:
    """:func:`survival` over every scenario: one row per (mode, case)."""
    return survival(frame.drop(columns=["scenario"], errors="ignore"))


def scatter(frame: pd.DataFrame, folder: Path, name: str) -> list[Figure]:
    """Per mode: every push as its force vector [N] (x, y world), survived (o), lost (the sweep figures' orange
    diamond, :data:`wpgen.sweep.figures.LOST`: standing off its plan) or fallen (x; a failure too), one panel per
    case."""
    from wpgen.report.figure import new_figure, save
    from wpgen.sweep.figures import LOST

    figures = []
    cases = list(dict.fromkeys(frame["case"])) if "case" in frame else [""]
    reach = float(frame["push_force"].max()) * 1.1 or 1.0
    for mode, rows in frame.groupby("mode", sort=False):
        fig, axes = new_figure(1, 3.6, sharex=False, columns=len(cases))
        for ax, case in zip(axes[0], cases):
            cell = rows[rows["case"] == case] if case else rows
            rad = np.radians(cell["push_direction"].to_numpy(float))
            fx, fy = cell["push_force"].to_numpy(float) * np.cos(rad), cell["push_force"].to_numpy(float) * np.sin(rad)
            ok = (cell["status"] == "ok").to_numpy()
            lost = (cell["status"] == "lost").to_numpy()
            ax.scatter(fx[ok], fy[ok], s=18, facecolors="none", edgecolors="#2ca02c", label="survived")
            ax.scatter(fx[~ok & ~lost], fy[~ok & ~lost], s=22, marker="x", color="#d62728", label="fell")
            if lost.any():
                ax.scatter(fx[lost], fy[lost], label="lost (off its plan)", **{**LOST, "s": 20})
            ax.set_xlim(-reach, reach)
            ax.set_ylim(-reach, reach)
            ax.set_aspect("equal")
            ax.axhline(0, color="0.8", lw=0.5)
            ax.axvline(0, color="0.8", lw=0.5)
            ax.set_xlabel("push force x [N] (world; the walk goes +x)")
            ax.set_ylabel("push force y [N]")
            ax.set_title(f"{mode}, {case}: {int(ok.sum())}/{len(ok)} survived" if case
                         else f"{mode}: {int(ok.sum())}/{len(ok)} survived", fontsize=9)
            ax.legend(loc="upper right", fontsize=7)
        figures.append(save(fig, folder, f"{name}_campaign_{mode}", f"random pushes, {mode}",
                            "each push of the campaign as its force vector (every scenario), survived, fallen or lost"))
    return figures


def markdown(rows: pd.DataFrame) -> str:
    """The survival table (the README's): per row the pushes survived and the rate, by magnitude half."""
    from wpgen.sweep.robustness import markdown as table

    keys = [k for k in ("scenario", "mode", "case") if k in rows]
    header = [*keys, "survived", "survival", "up to half the largest", "above half", "smallest that fell or got lost [N]"]
    return table(header, [tuple([str(r[k]) for k in keys] + [
        f"{r['survived']}/{r['pushes']}", f"{r['survival']:.0%}", _pct(r["survival_low"]), _pct(r["survival_high"]),
        "—" if math.isnan(r["smallest_fall"]) else f"{r['smallest_fall']:.0f}"]) for _, r in rows.iterrows()])


def _pct(value: float) -> str:
    return "—" if math.isnan(value) else f"{value:.0%}"


__all__ = ["DRAWN", "PUSH_AXIS", "draw_pushes", "markdown", "scatter", "scenario_push", "survival", "totals"]
