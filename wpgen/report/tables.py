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


def sim_outcome(sim: Any) -> tuple[bool, str]:
    """(walked, what happened) of a simulation (``sim_<mode>.json``): walked only when it ran to the scenario's end
    (``completed``), neither fell nor got lost (stood with its CoM off the plan) and had no failure; otherwise the
    text names what ended it."""
    info = sim.info
    if info.get("fell"):
        t_fall = info.get("t_fall")
        return False, f"fell at {float(t_fall):.2f} s" if t_fall is not None else "fell"
    if info.get("lost"):
        t_lost, error = info.get("t_lost"), info.get("lost_com_error")
        return False, ("lost" + (f" at {float(t_lost):.2f} s" if t_lost is not None else "")
                       + (f", CoM {float(error):.2f} m off its plan" if error is not None else ""))
    if info.get("failure"):
        failure = " ".join(str(info["failure"]).split())
        return False, f"failure: {failure if len(failure) <= 90 else failure[:89] + '…'}"
    ended = info.get("simulated_time")
    at = f" at {float(ended):.2f} s" if ended is not None else ""
    if info.get("interrupted"):
        return False, f"interrupted{at}"
    if not info.get("completed"):
        return False, f"stopped{at} before the end"
    return True, "walked to the end"


def _push_outcome(run: Run, sim: Any) -> str:
    """"yes" only for a run that walked to its end after the pushes; otherwise what happened."""
    if not run.scenario.pushes:
        return "—"
    walked, what = sim_outcome(sim)
    return "yes" if walked else f"no ({what})" if sim.fell or sim.lost or sim.info.get("failure") else f"unknown ({what})"


def _speed(sim: Any) -> str:
    """The walk's speed [m/s] as a sweep measures it (:func:`wpgen.sweep.metrics.walking_speed`), or a dash."""
    from wpgen.sweep.metrics import walking_speed

    frame = sim.frame
    if "lfoot_contact_ref" not in frame or "rfoot_contact_ref" not in frame:
        return "—"
    speed = walking_speed(frame, "lfoot_contact_ref", "rfoot_contact_ref")
    return "—" if speed is None else f"{speed:.3f}"


def comparison_table(runs: Iterable[Run]) -> Table:
    """Position vs torque vs open loop: tracking, landing, CoP margin, speed and falls of every simulation."""
    runs = list(runs)
    pushes = any(run.scenario.pushes for run in runs)
    header: tuple[str, ...] = ("run", "simulation", "CoM feedback", "CoM RMS [mm]", "CoM max [mm]", "landing error max [mm]",
              "landing error mean [mm]", "CoP vs ZMP RMS / max [mm]", "CoP at the sole edge [%]",
              "loaded foot tilt max [mrad]", "speed [m/s]", "real-time factor", "outcome")
    header += ("push survived",) if pushes else ()
    rows = []
    for run in runs:
        for mode in MODES:
            sim = run.sims.get(mode)
            if sim is None:
                if mode in run.missing:
                    rows.append((run.label, mode, "—", *("—",) * 8, "—", "not simulated") + (("—",) if pushes else ()))
                continue
            m = sim.metrics
            edge, tilt = m.get("cop_edge_fraction"), m.get("foot_tilt_max")
            row = (run.label, mode, str(sim.info.get("feedback", "—")) if mode != "torque" else "QP",
                   mm(m.get("com_rms"), 2), mm(m.get("com_max"), 2), mm(m.get("foot_landing_error_max")),
                   mm(m.get("foot_landing_error_mean")), f"{mm(m.get('cop_zmp_rms'))} / {mm(m.get('cop_zmp_max'))}",
                   f"{100 * edge:.1f}" if edge is not None else "—", mm(tilt, 2), _speed(sim),
                   f"{float(sim.info.get('real_time_factor', math.nan)):.1f}", sim_outcome(sim)[1])
            rows.append(row + ((_push_outcome(run, sim),) if pushes else ()))
    return Table("Position vs torque vs open loop",
                 "Measured against desired in MuJoCo; open loop is position control without the CoM feedback. "
                 "CoP vs ZMP: measured centre of pressure against the planned ZMP of the same sample; CoP at the "
                 "sole edge: share of the loaded-foot samples with the foot's CoP within 5 mm of its sole's edge; "
                 "tilt: measured sole roll or pitch while the foot carries weight; speed: the base's horizontal "
                 "displacement from the first lift-off to the last touchdown of the plan over that time (a sweep's "
                 "speed).",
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
                 "control loop: the controller's modules (planner, momentum preview, MPC, IK, posture IK, QP dynamics terms, "
                 "QP) summed per 10 ms tick, without the physics steps and the simulated sensors.", header, tuple(rows))


def steps_table(runs: Iterable[Run]) -> Table:
    """Step statistics of every plan against its limits (eq. 16-17)."""
    header = ("run", "steps", "duration min..max [s]", "double support min..max [s]", "t_min..t_max [s]",
              "advance max [m]", "landing from stance max [m]", "d_max [m]")
    rows = []
    for run in runs:
        p = run.meta["planner"]
        steps = step_table(run.footsteps, run.scenario, float(p["t_max"]))
        ok = timed(steps)
        span = (lambda c, ok=ok: f"{ok[c].min():.2f}..{ok[c].max():.2f}" if len(ok) else "—")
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


__all__ = ["Table", "comparison_table", "differences_table", "mm", "sim_outcome", "steps_table", "timing_table"]
