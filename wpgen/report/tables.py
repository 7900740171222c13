"""The report's tables, as header and formatted rows: position vs torque vs open loop, computation time,
steps, and the parameters that differ between the runs compared."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Iterable

from wpgen.report.figures_tracking import PAPER_LOOP_MS, TIMED_MODULES, loop_ms
from wpgen.report.runs import MODES, Run
from wpgen.report.steps import step_table, timed


@dataclass(frozen=True)
class Table:
    """A table of the report: a title, a one-line caption, the header and rows of text."""

    title: str
    caption: str
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    status_column: int | None = field(default=None)


def mm(value: Any, digits: int = 1) -> str:
    """A length [m] in millimetres, or an em dash when unknown."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "—"
    return f"{1e3 * float(value):.{digits}f}"


def _push_outcome(run: Run, sim: Any) -> str:
    if not run.scenario.pushes:
        return "—"
    return "no (fell)" if sim.fell else "yes"


def comparison_table(runs: Iterable[Run]) -> Table:
    """Position vs torque vs open loop: tracking, landing, CoP margin, speed and falls of every simulation."""
    runs = list(runs)
    pushes = any(run.scenario.pushes for run in runs)
    header = ("run", "simulation", "CoM feedback", "CoM RMS [mm]", "CoM max [mm]", "landing error max [mm]",
              "landing error mean [mm]", "CoP margin min [mm]", "real-time factor", "fell")
    header += ("push survived",) if pushes else ()
    rows = []
    for run in runs:
        for mode in MODES:
            sim = run.sims.get(mode)
            if sim is None:
                if mode in run.missing:
                    rows.append((run.label, mode, "—", *("—",) * 5, "—", "not simulated") + (("—",) if pushes else ()))
                continue
            m = sim.metrics
            fell = f"yes, at {sim.info['t_fall']:.2f} s" if sim.fell else ("no" if sim.info.get("completed") else "stopped")
            row = (run.label, mode, str(sim.info.get("feedback", "—")) if mode != "torque" else "QP",
                   mm(m.get("com_rms"), 2), mm(m.get("com_max"), 2), mm(m.get("foot_landing_error_max")),
                   mm(m.get("foot_landing_error_mean")), mm(m.get("zmp_margin_min")),
                   f"{float(sim.info.get('real_time_factor', math.nan)):.1f}", fell)
            rows.append(row + ((_push_outcome(run, sim),) if pushes else ()))
    return Table("Position vs torque vs open loop",
                 "Measured against desired in MuJoCo; open loop is position control without the CoM feedback. "
                 "CoP margin: distance of the measured CoP inside the measured support polygon.",
                 header, tuple(rows))


def timing_table(runs: Iterable[Run]) -> Table:
    """p50 / p95 / max per call of each module and the average loop, per simulation."""
    header = ("run", "simulation") + tuple(f"{label} p50 / p95 / max [ms]" for _, label in TIMED_MODULES) + (
        "control loop, average [ms]", "paper [ms]")
    rows = []
    for run in runs:
        for mode, sim in run.sims.items():
            timings = sim.info.get("timings", {})
            cells = []
            for key, _ in TIMED_MODULES:
                t = timings.get(key)
                cells.append(f"{t['p50']:.2f} / {t['p95']:.2f} / {t['max']:.2f}" if t and t.get("count") else "—")
            loop = loop_ms(sim)
            rows.append((run.label, mode, *cells, f"{loop:.2f}" if loop is not None else "—", f"< {PAPER_LOOP_MS:g}"))
    return Table("Computation time", "Per call of each module in the simulation loop (planner: per replan), and the "
                 "whole loop without the physics step, per 10 ms tick.", header, tuple(rows))


def steps_table(runs: Iterable[Run]) -> Table:
    """Step statistics of every plan against its limits (eq. 16-17)."""
    header = ("run", "steps", "duration min..max [s]", "double support min..max [s]", "t_min..t_max [s]",
              "advance max [m]", "landing from stance max [m]", "d_max [m]")
    rows = []
    for run in runs:
        p = run.meta["planner"]
        steps = step_table(run.footsteps, run.scenario, float(p["t_max"]))
        ok = timed(steps)
        span = (lambda c: f"{ok[c].min():.2f}..{ok[c].max():.2f}" if len(ok) else "—")
        rows.append((run.label, str(len(steps)), span("duration"), span("double_support"),
                     f"{p['t_min']:g}..{p['t_max']:g}", f"{steps['advance'].max():.3f}" if len(steps) else "—",
                     f"{steps['distance_from_stance'].max():.3f}" if len(steps) else "—", f"{p['d_max']:g}"))
    return Table("Steps", "Impact-to-impact durations and landing distances of the planned walks against the "
                 "planner's limits.", header, tuple(rows))


def _flat(prefix: str, value: Any) -> dict[str, Any]:
    if isinstance(value, dict):
        out: dict[str, Any] = {}
        for key, item in value.items():
            out.update(_flat(f"{prefix}.{key}" if prefix else str(key), item))
        return out
    return {prefix: value}


def differences_table(runs: Iterable[Run]) -> Table | None:
    """The scenario fields that differ between the runs (None for a single run or identical ones)."""
    runs = list(runs)
    if len(runs) < 2:
        return None
    specs = [_flat("", {k: v for k, v in run.meta.get("scenario_spec", {}).items() if k not in ("name", "description")})
             for run in runs]
    specs = [{**s, **_flat("", {"planner": r.meta["planner"], "mpc": r.meta["mpc"]})} for s, r in zip(specs, runs)]
    keys = sorted({k for s in specs for k in s if len({repr(x.get(k)) for x in specs}) > 1})
    if not keys:
        return None
    rows = tuple((key, *(str(s.get(key, "—")) for s in specs)) for key in keys)
    return Table("What differs between the runs", "Scenario fields and parameters actually used that are not the same "
                 "in every run.", ("field", *(run.label for run in runs)), rows)


__all__ = ["Table", "comparison_table", "differences_table", "mm", "steps_table", "timing_table"]
