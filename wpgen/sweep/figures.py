"""``wpgen report DIR`` of a sweep folder: each metric over the varied parameters, falls marked, and the table.

One varied parameter: a line per mode. Two or more: a heatmap over the last two (one panel per value of the
others, at most :data:`MAX_PANELS`). A bisection: the threshold found (largest value that met the requirements,
with a bar up to the smallest that did not) over the grid, per mode. Falls are red crosses, failures grey
squares. The folder is written like every report: built beside it and swapped in when complete.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from wpgen.errors import InputError
from wpgen.report.build import _check_out, _swap_in
from wpgen.report.figure import COLORS, Figure, new_figure, save
from wpgen.report.html import Group, Section, render_index
from wpgen.report.tables import Table
from wpgen.sweep.store import BISECT_FILE, RESULTS_FILE, SWEEP_FILE

MAX_PANELS = 6
"""Heatmap panels per figure (combinations of the parameters beyond the last two)."""

FALL = {"marker": "x", "color": "#d62728", "s": 60, "linewidths": 2.0}
FAILED = {"marker": "s", "color": "#7f7f7f", "s": 40}
LOST = {"marker": "D", "color": "#ff7f0e", "s": 40}
"""A walk that stood but stopped following its plan (status ``lost``, :mod:`wpgen.loop.lost`): orange diamond."""


def _fmt(value: Any) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "—"
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.4g}"
    return str(value)


def _mode_color(mode: str) -> str:
    return COLORS.get(mode, COLORS["planned"])


def _lines(frame: pd.DataFrame, axis: str, metric: str, folder: Path, name: str) -> Figure:
    fig, axes = new_figure(1, 3.0)
    ax = axes[0, 0]
    for mode, rows in frame.groupby("mode", sort=False):
        rows = rows.sort_values(axis)
        ax.plot(rows[axis], rows[metric], "o-", color=_mode_color(mode), label=mode)
        fell, failed = rows[rows["status"] == "fell"], rows[rows["status"] == "failed"]
        lost = rows[rows["status"] == "lost"]
        ax.scatter(fell[axis], fell[metric].fillna(0.0), label="fell", **FALL)
        if len(lost):
            ax.scatter(lost[axis], lost[metric].fillna(0.0), label="lost", **LOST)
        ax.scatter(failed[axis], np.zeros(len(failed)), label="failed", **FAILED)
    ax.set_xlabel(axis)
    ax.set_ylabel(metric)
    ax.legend()
    stem = f"{name}_{metric}"
    return save(fig, folder, stem, metric, f"{metric} over {axis}; red crosses: fell, orange diamonds: lost "
                "(stood off its plan), grey squares: failed")


def _heatmaps(frame: pd.DataFrame, axes_names: list[str], metric: str, mode: str, folder: Path, name: str) -> Figure:
    x_name, y_name = axes_names[-1], axes_names[-2]
    rest = axes_names[:-2]
    combos = list(itertools.product(*(sorted(frame[a].dropna().unique()) for a in rest)))[:MAX_PANELS] or [()]
    fig, axes = new_figure(len(combos), 2.6, sharex=False)
    finite = frame[metric].dropna()
    vmin, vmax = (float(finite.min()), float(finite.max())) if len(finite) else (0.0, 1.0)
    for ax, combo in zip(axes.flat, combos):
        rows = frame
        for a, v in zip(rest, combo):
            rows = rows[rows[a] == v]
        xs, ys = sorted(frame[x_name].unique()), sorted(frame[y_name].unique())
        grid = np.full((len(ys), len(xs)), np.nan)
        for _, r in rows.iterrows():
            if r[metric] is not None and not pd.isna(r[metric]):
                grid[ys.index(r[y_name]), xs.index(r[x_name])] = r[metric]
        image = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis", vmin=vmin, vmax=vmax)
        for _, r in rows.iterrows():
            i, j = ys.index(r[y_name]), xs.index(r[x_name])
            if not pd.isna(r[metric]):
                ax.text(j, i, _fmt(r[metric]), ha="center", va="center", fontsize=7, color="white")
            if r["status"] == "fell":
                ax.scatter([j], [i], **FALL)
            elif r["status"] == "lost":
                ax.scatter([j], [i], **LOST)
            elif r["status"] == "failed":
                ax.scatter([j], [i], **FAILED)
        ax.set_xticks(range(len(xs)), [_fmt(v) for v in xs])
        ax.set_yticks(range(len(ys)), [_fmt(v) for v in ys])
        ax.set_xlabel(x_name)
        ax.set_ylabel(y_name)
        ax.grid(False)
        if combo:
            ax.set_title(", ".join(f"{a}={_fmt(v)}" for a, v in zip(rest, combo)), fontsize=8)
        fig.colorbar(image, ax=ax, label=metric)
    stem = f"{name}_{mode}_{metric}"
    return save(fig, folder, stem, f"{metric} ({mode})",
                f"{metric} over {y_name} and {x_name} in {mode} mode; red crosses: fell, orange diamonds: lost, "
                "grey squares: failed")


def _label(values: dict[str, Any], sep: str = "\n") -> str:
    """A grid point in short: the last key of each path and its value, one per line."""
    return sep.join(f"{path.rsplit('.', 1)[-1]}={_fmt(v)}" for path, v in values.items()) or "all"


def _thresholds(groups: list[dict[str, Any]], parameter: str, folder: Path, name: str) -> Figure:
    fig, axes = new_figure(1, 3.2)
    ax = axes[0, 0]
    labels = list(dict.fromkeys(_label(g["values"]) for g in groups))
    modes = list(dict.fromkeys(g["mode"] for g in groups))
    width = 0.8 / len(modes)
    for k, mode in enumerate(modes):
        for g in (g for g in groups if g["mode"] == mode):
            x = labels.index(_label(g["values"])) + (k - (len(modes) - 1) / 2) * width
            passed = abs(g["passed"]) if g["passed"] is not None else 0.0
            ax.bar(x, passed, width=width * 0.9, color=_mode_color(mode), label=mode)
            if g["failed"] is not None:
                ax.plot([x, x], [passed, abs(g["failed"])], color="#d62728", lw=2, label="fell / missed between")
    ax.set_xticks(range(len(labels)), labels, fontsize=8)
    ax.set_ylabel(f"|{parameter}| met")
    handles = dict(zip(*reversed(ax.get_legend_handles_labels())))
    ax.legend(list(handles.values()), list(handles.keys()))
    return save(fig, folder, f"{name}_threshold", f"threshold of {parameter}",
                f"largest |{parameter}| that met the requirements (bar) and the smallest that did not (red)")


def _sections(folder: Path, out: Path) -> tuple[str, list[Section]]:
    sweep = json.loads((folder / SWEEP_FILE).read_text())
    if not (folder / RESULTS_FILE).is_file():
        raise InputError(f"{folder}: a sweep folder without {RESULTS_FILE} yet (run `wpgen sweep` first)")
    frame = pd.read_parquet(folder / RESULTS_FILE)
    name = sweep["name"]
    axes_names = [a for a in sweep["axes"] if a in frame]
    metrics = [m for m in sweep["metrics"] if m in frame and pd.to_numeric(frame[m], errors="coerce").notna().any()]
    sections = []
    search = sweep.get("search")
    if search:
        bisect = json.loads((folder / BISECT_FILE).read_text())
        figure = _thresholds(bisect["groups"], bisect["parameter"], out, name)
        rows: tuple[tuple[str, ...], ...] = tuple((g["mode"], ", ".join(f"{k}={_fmt(v)}" for k, v in g["values"].items()) or "—", _fmt(g["passed"]),
                      _fmt(g["failed"]), str(g["trials"]), g["note"] or ("" if g["finished"] else "unfinished"))
                     for g in bisect["groups"])
        table = Table("Thresholds", f"bisection of {search['parameter']} between {search['low']} and "
                      f"{search['high']} to {search['tolerance']}", ("mode", "grid point", "met", "missed", "trials",
                                                                      "note"), rows)
        sections.append(Section("threshold", f"Threshold of {search['parameter']}", sweep["spec"].get("description", ""),
                                (Group(name, (figure,)),), (table,)))
    elif sweep["spec"].get("random_pushes"):
        from wpgen.sweep import campaign

        by_walk, overall = campaign.survival(frame), campaign.totals(frame)
        (out / "campaign.md").write_text(campaign.markdown(overall) + "\n\n" + campaign.markdown(by_walk) + "\n",
                                         encoding="utf-8")
        tables = tuple(Table(title, "pushes survived (not fallen stop_after_push later); by magnitude: up to and above "
                             "half the largest drawn; campaign.md", tuple(rows.columns),
                             tuple(tuple(_fmt(v) for v in r) for r in rows.itertuples(index=False)))
                       for title, rows in (("Survival", overall), ("Survival per walk", by_walk)))
        sections.append(Section("campaign", "Random-push campaign", sweep["spec"].get("description", ""),
                                (Group(name, tuple(campaign.scatter(frame, out, name))),), tables))
    elif sweep["spec"].get("cases"):
        from wpgen.sweep.robustness import heatmaps, markdown, matrix, walk_limits

        cases = sweep["spec"]["cases"]
        cells = matrix(frame)
        header, limits = walk_limits(cells, cases)
        (out / "robustness.md").write_text(markdown(header, limits) + "\n", encoding="utf-8")
        table = Table("Largest level that walks every seed", "per knob (levels from the mildest) and scenario/mode; "
                      "in brackets the first level where a seed fell, got lost or failed (falls/seeds); robustness.md",
                      tuple(header), tuple(limits))
        sections.append(Section("robustness", "Robustness matrix", sweep["spec"].get("description", ""),
                                (Group(name, tuple(heatmaps(cells, cases, out, name))),), (table,)))
    elif axes_names:
        figures = []
        for metric in metrics:
            if len(axes_names) == 1:
                figures.append(_lines(frame, axes_names[0], metric, out, name))
            else:
                figures += [_heatmaps(rows, axes_names, metric, mode, out, name)
                            for mode, rows in frame.groupby("mode", sort=False)]
        sections.append(Section("metrics", "Metrics over the varied parameters", sweep["spec"].get("description", ""),
                                (Group(name, tuple(figures)),)))
    shown = ["mode", *[c for c in frame.columns if c in sweep["axes"] or (search and c == search["parameter"])],
             "status", "meets", *metrics, "seconds", "error"]
    rows = tuple(tuple(_fmt(r[c]) for c in shown) for _, r in frame[shown].iterrows())
    counts = frame["status"].value_counts().to_dict()
    sections.append(Section("variants", "Every variant", f"{len(frame)} variants: "
                            + ", ".join(f"{n} {s}" for s, n in counts.items()) + f"; results in {folder / RESULTS_FILE}",
                            tables=(Table("Variants", "one row per variant (results.parquet)", tuple(shown), rows),)))
    return name, sections


def build_sweep_report(folder: Path, out: Path) -> Path:
    """Write the report of the sweep folder `folder` into `out` (index.html, every figure as PNG and SVG)."""
    from wpgen.provenance import version_text

    folder, out = Path(folder), Path(out)
    _check_out(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.tmp-{os.getpid()}")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir()
    try:
        name, sections = _sections(folder, tmp)
        summary = {"line": f"{version_text()}; sweep {name} ({folder})"}
        (tmp / "index.html").write_text(render_index(f"wpgen sweep: {name}", summary, sections), encoding="utf-8")
        _swap_in(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


__all__ = ["build_sweep_report"]
