"""The report's section "ideal vs iCub-like sensing" (issue 17): each run's walk beside the same walk simulated
in the other world, the ideal one (exact state, no delay) or the iCub's (iCub-like sensors, the floating-base
estimator, a 10 ms delay: the iCub's default since issue 17).

For every run of the report with a position or torque simulation, the same scenario in the other world of
:data:`WORLDS` (``ideal``: ``plant.sensors ideal``, no delay, ground truth; ``icub``: ``plant.sensors icub``,
``plant.seed 0``, ``controller.delay 10``, ``controller.state_estimation estimated``; a run in neither is compared
with icub) is planned and simulated in the sibling ``<runs>/<label>-ideal/`` or ``<runs>/<label>-icub/``
(reused while current: the same scenario, this wpgen version, and a simulation made in that world).
The section's tables: tracking, landing, outcome and the estimator's error side by side; the push thresholds and
the fastest step duration of both worlds when the studies of :mod:`wpgen.report.sensing_study` wrote their JSON
(``reports/sensing/``), else a note naming the command.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

from wpgen.errors import RunFolderError, WpgenError
from wpgen.params import DELAY_BY_SENSORS
from wpgen.report.html import Section
from wpgen.report.runs import Progress, Run, Simulation, _ensure_plan, _load_sim, _sim_state, wanted_feedback
from wpgen.report.tables import Table, mm, sim_outcome

WORLDS: dict[str, dict[str, Any]] = {
    "ideal": {"sensors": "ideal", "seed": 0, "delay": DELAY_BY_SENSORS["ideal"], "estimation": "ground_truth"},
    "icub": {"sensors": "icub", "seed": 0, "delay": DELAY_BY_SENSORS["icub"], "estimation": "estimated"},
}
"""The two worlds compared: the keyword arguments of :func:`wpgen.scenario.sensing.with_sensing`."""

PUSH_FILE = "push_thresholds.json"
STEP_FILE = "step_time.json"
SEED_FILE = "seed_study.json"
FRONTIER_FILE = "speed_frontier.json"

TWIN_SUFFIX = {"ideal": "-ideal", "icub": "-icub"}
"""Run folder of a run's twin simulations in the other world: ``<runs>/<label><suffix>/``."""

SENSING_MODES = ("position", "torque")
"""The simulations a run gets a twin of (open loop has none: it is the ideal world's ablation)."""


@dataclasses.dataclass(frozen=True)
class SensingRuns:
    """The twins of a report's runs in the other world: simulations by run label and mode, and why any is missing."""

    sims: dict[str, dict[str, Simulation]]
    missing: dict[str, dict[str, str]]


def world_scenario(scenario: Any, world: str) -> Any:
    """`scenario` in one of :data:`WORLDS`."""
    from wpgen.scenario.sensing import with_sensing

    return with_sensing(scenario, **WORLDS[world])


def _preset(info: dict[str, Any]) -> Any:
    """``plant.sensors`` of a ``sim_<mode>.json``: ``sensors.preset`` (or ``sensors`` itself in older files)."""
    sensors = info.get("sensors")
    return sensors.get("preset") if isinstance(sensors, dict) else sensors


def world_of(info: dict[str, Any]) -> str | None:
    """Which of :data:`WORLDS` a simulation ran in (``sim_<mode>.json``: preset, delay, estimation, and the noise seed
    for icub); None: neither (other sensing settings)."""
    preset = _preset(info)
    for name, world in WORLDS.items():
        if (preset == world["sensors"] and float(info.get("delay") or 0.0) == world["delay"]
                and info.get("state_estimation") == world["estimation"]
                and (name == "ideal" or info.get("seed") == world["seed"])):
            return name
    return None


def twin_world(sim: Simulation) -> str:
    """The world a run's simulation is compared in: ideal for a simulation in the icub world, else icub."""
    return "ideal" if world_of(sim.info) == "icub" else "icub"


def gather_twins(run: Run, runs_dir: Path, modes: tuple[str, ...] = SENSING_MODES,
                 progress: Progress = lambda _line: None) -> tuple[dict[str, Simulation], dict[str, str]]:
    """Simulate (unless current) `run`'s walk in the other world (:func:`twin_world`) in
    ``<runs>/<label><TWIN_SUFFIX>/``, for each of `modes` the run has a simulation of; (simulations by mode, why
    a mode is missing)."""
    from wpgen.loop.session import simulate_into

    sims: dict[str, Simulation] = {}
    missing: dict[str, str] = {}
    wanted = [m for m in modes if m in run.sims]
    planned: dict[str, str | None] = {}  # twin world -> why its plan is not available (None: planned)
    for mode in wanted:
        world = twin_world(run.sims[mode])
        scenario = world_scenario(run.scenario, world)
        folder = Path(runs_dir) / f"{run.label}{TWIN_SUFFIX[world]}"
        if world not in planned:
            try:
                _ensure_plan(scenario, folder, progress, f"{run.label} ({world}-sensing copy)",
                             run.meta.get("scenario_file"))
                planned[world] = None
            except WpgenError as exc:
                planned[world] = f"{world}-sensing plan not available: {exc}"
        if planned[world] is not None:
            missing[mode] = str(planned[world])
            continue
        state, why = _sim_state(folder, mode, wanted_feedback(scenario, mode, None))
        if state == "current":
            try:
                sim = _load_sim(folder, mode, mode)
                if world_of(sim.info) == world:
                    sims[mode] = sim
                    continue
            except (RunFolderError, OSError, ValueError):
                pass
        progress(f"simulate {run.label} ({mode}, {world} sensing)")
        try:
            simulate_into(scenario, folder, mode)
            sims[mode] = _load_sim(folder, mode, mode)
        except WpgenError as exc:
            if exc.exit_code == 2:
                raise
            missing[mode] = f"{mode} {world}-sensing simulation not available: {exc}"
        except (OSError, ValueError) as exc:
            missing[mode] = f"{mode} {world}-sensing simulation not readable: {exc}"
    return sims, missing


def gather_sensing(runs: list[Run], runs_dir: Path, modes: tuple[str, ...] = SENSING_MODES,
                   progress: Progress = lambda _line: None) -> SensingRuns:
    sims, missing = {}, {}
    for run in runs:
        sims[run.label], missing[run.label] = gather_twins(run, runs_dir, modes, progress)
    return SensingRuns(sims, missing)


WORLD_TITLES = {"ideal": "in the ideal world (exact state, no delay)",
                "icub": "under iCub-like sensing (the estimator, 10 ms; the iCub's default)"}
"""How a table names the world its simulations ran in."""


def runs_world(runs: list[Run]) -> str | None:
    """The world every closed-loop simulation of `runs` ran in, when they share one of :data:`WORLDS`."""
    worlds = {world_of(sim.info) for run in runs for mode, sim in run.sims.items() if mode in SENSING_MODES}
    return next(iter(worlds)) if len(worlds) == 1 and None not in worlds else None


def twin_runs(runs: list[Run], sensing: SensingRuns) -> list[Run]:
    """`runs` with their twins' simulations in place of their own (the same plans; a mode without a twin is
    missing, with the reason)."""
    out = []
    for run in runs:
        sims = dict(sensing.sims.get(run.label, {}))
        missing = {m: "no twin in the other world" for m in run.sims if m not in sims}
        out.append(dataclasses.replace(run, sims=sims, missing={**missing, **sensing.missing.get(run.label, {})}))
    return out


def _world_label(sim: Simulation) -> str:
    world = world_of(sim.info)
    if world is not None:
        return world
    return f"as simulated ({_preset(sim.info)}, {float(sim.info.get('delay') or 0.0):g} ms, {sim.info.get('state_estimation')})"


def _per_m(value: Any, scale: float, digits: int) -> str:
    return "—" if value is None else f"{scale * float(value):.{digits}f}"


def sensing_table(runs: list[Run], sensing: SensingRuns) -> Table:
    """Each run and mode: ideal then icub, tracking (vs MuJoCo's truth), landing, outcome, the estimator's error."""
    rows = []
    for run in runs:
        for mode in SENSING_MODES:
            own = run.sims.get(mode)
            if own is None:
                continue
            twin, own_world = sensing.sims.get(run.label, {}).get(mode), _world_label(own)
            pairs = ((("ideal", twin), (own_world, own)) if twin_world(own) == "ideal"
                     else ((own_world, own), ("icub", twin)))
            for world, sim in pairs:
                if sim is None:
                    why = sensing.missing.get(run.label, {}).get(mode, "not simulated")
                    rows.append((run.label, mode, world, "—", "—", "—", why, "—", "—", "—"))
                    continue
                m, est = sim.metrics, sim.info.get("estimator") or {}
                rows.append((run.label, mode, world, mm(m.get("com_rms"), 2), mm(m.get("foot_landing_error_max")),
                             "no" if sim_outcome(sim)[0] else "yes", sim_outcome(sim)[1],
                             _per_m(est.get("base_drift_per_m"), 1e3, 1), _per_m(est.get("yaw_drift_per_m"), 1.0, 2),
                             mm(est.get("com_rms"), 2)))
    return Table("Ideal vs iCub-like sensing", "The same walk in the ideal world (exact state, no delay) and with "
                 "iCub-like sensors (IMU, F/T and encoder noise and biases, 100 Hz IMU and F/T, noise seed 0), the "
                 "floating-base estimator and a 10 ms delay. CoM RMS and landing error against MuJoCo's ground truth; "
                 "estimator columns: base drift [mm per m walked], yaw drift [deg per m], CoM estimate RMS [mm] "
                 "(— on ground truth).",
                 ("run", "simulation", "sensing", "CoM RMS [mm]", "landing error max [mm]", "fell", "outcome",
                  "base drift [mm/m]", "yaw drift [deg/m]", "CoM estimate RMS [mm]"), tuple(rows))


def _read(path: Path, key: str = "results") -> dict[str, Any] | None:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) and isinstance(data.get(key), list) else None


def seed_table(data: dict[str, Any]) -> Table:
    """The seed study (``seed_study.json``): falls and errors over the noise seeds, per scenario and mode."""
    f = lambda v, scale=1e3, d=1: "—" if v is None else f"{scale * float(v):.{d}f}"  # noqa: E731
    rows = tuple((r["scenario"], r["mode"], f"{r['falls']} / {r['runs']}" + (f" ({r['failed']} failed)" if r["failed"] else "")
                  + (f" ({r['lost']} lost)" if r.get("lost") else ""),
                  f"{f(r['com_rms_mean'], d=2)} / {f(r['com_rms_max'], d=2)}", f(r["landing_max"]),
                  f"{f(r['drift_per_m_mean'])} / {f(r['drift_per_m_max'])}", f(r["yaw_per_m_max"], 1.0, 2),
                  f"{f(r['est_com_rms_mean'], d=2)} / {f(r['est_com_rms_max'], d=2)}") for r in data["rows"])
    return Table("Seed study: iCub-like sensing, estimator, 10 ms delay",
                 "Over the noise seeds (plant.seed) of scenarios/sweeps/sensing_icub_*.yaml (wpgen sweep; "
                 "python -m wpgen.report.sensing_study seeds): falls, CoM RMS against the desired CoM measured on "
                 "MuJoCo's truth, landing error, the estimator's base drift per metre walked, yaw drift per metre and "
                 f"CoM estimate RMS. Summed {data.get('started', '?')}.",
                 ("scenario", "mode", "falls / runs", "CoM RMS mean / worst [mm]", "landing worst [mm]",
                  "drift mean / worst [mm/m]", "yaw drift worst [deg/m]", "CoM estimate RMS mean / worst [mm]"), rows)


def push_table(data: dict[str, Any]) -> Table:
    """The largest push survived [N] per mode and case, ideal beside icub."""
    cases = [("double", 1), ("double", -1), ("single", 1), ("single", -1)]
    found = {(r["world"], r["mode"], r["phase"], int(r["direction"])): r for r in data["results"]}
    rows = []
    for mode in dict.fromkeys(r["mode"] for r in data["results"]):
        for world in WORLDS:
            cells = []
            for phase, direction in cases:
                r = found.get((world, mode, phase, direction))
                cells.append("—" if r is None else f"{r['survived']:.0f}" + ("" if r.get("fell") is not None else "+"))
            rows.append((mode, world, *cells))
    return Table("Push thresholds, ideal vs iCub-like sensing",
                 f"Largest lateral chest push survived (0.1 s) [N]: {data.get('command', '')}; a + means no tried "
                 f"force toppled it. Measured {data.get('started', '?')} (load average "
                 f"{', '.join(f'{x:.1f}' for x in data.get('load_average', []))}).",
                 ("mode", "sensing", "double support, +y", "double, −y", "single support, +y", "single, −y"),
                 tuple(rows))


LOST_COM_RMS = 0.05
"""[m] a CoM RMS above this is a robot that stopped following its walk (it may stand, stepping in place: measured,
0.4 s steps under iCub-like sensing, 0.46 m once the estimate's yaw drifted 35 deg), not a walk that tracked it;
every walk that tracked measured <= 23 mm (README). The step study's own criterion, beside the closed loop's
``lost`` (:mod:`wpgen.loop.lost`, which ends such a run) and for its rows recorded before it."""


TRACKED_COM_RMS = 0.01
"""[m] the sensing issue's CoM acceptance (1 cm): the step table also gives the fastest step within it."""


def walked(row: dict[str, Any]) -> bool:
    """A step study's row walked: neither fell nor got lost (``lost``: the closed loop's detector), no failure, and
    the CoM RMS within :data:`LOST_COM_RMS`."""
    return (not row["fell"] and not row.get("lost") and not row.get("failure")
            and (row.get("com_rms") is None or row["com_rms"] <= LOST_COM_RMS))


def step_table(data: dict[str, Any]) -> Table:
    """The fastest step duration that walked, per mode and world, and the last that fell."""
    rows = []
    results = data["results"]
    for mode in dict.fromkeys(r["mode"] for r in results):
        for world in data.get("worlds") or WORLDS:
            mine = [r for r in results if r["mode"] == mode and r["world"] == world]
            walks = [r for r in mine if walked(r)]
            fell = [r for r in mine if not walked(r)]
            best = min(walks, key=lambda r: r["duration"]) if walks else None
            close = [r for r in walks if r.get("com_rms") is not None and r["com_rms"] <= TRACKED_COM_RMS]
            if not mine:
                rows.append((mode, world, "not measured", "—", "—", "—", "—", "—"))
                continue
            rows.append((mode, world, f"{best['duration']:.1f}" if best else "none",
                         mm(best["com_rms"], 2) if best else "—", mm(best["landing_max"]) if best else "—",
                         f"{min(r['duration'] for r in close):.1f}" if close else "none",
                         f"{fell[0]['duration']:.1f}" if fell else "none",
                         ", ".join(f"{r['duration']:.1f}" for r in mine)))
    return Table("Fastest step duration, ideal vs iCub-like sensing",
                 f"Fixed 0.10 m straight steps, 30 % double support, descending from 1.3 s until the first that did not walk "
                 f"(fell, got lost, failed, or CoM RMS above {LOST_COM_RMS * 1e3:.0f} mm: stopped following the walk): "
                 f"{data.get('command', '')}. Measured {data.get('started', '?')}.",
                 ("mode", "sensing", "fastest step that walked [s]", "its CoM RMS [mm]", "its landing max [mm]",
                  f"fastest within {TRACKED_COM_RMS * 1e3:.0f} mm CoM RMS [s]", "first that did not walk [s]",
                  "durations tried [s]"), tuple(rows))


def frontier_table(data: dict[str, Any]) -> Table:
    """The fastest walk within 1 cm CoM RMS per mode, the ideal world beside the full icub world (issue 18)."""
    rows = []
    for r in sorted(data["rows"], key=lambda r: (r["mode"], r["world"] != "ideal")):
        step = r.get("step") or {}
        shape = (f"{step.get('length', float('nan')):.2f} m in {step.get('duration', float('nan')):.1f} s"
                 + (f", {step['double_support']:.2f} s double support" if "double_support" in step else ""))
        rows.append((r["mode"], r["world"], "none" if r["speed"] is None else f"{r['speed']:.3f}",
                     shape if r["speed"] is not None else "—", mm(r["com_rms"], 1) if r["com_rms"] is not None else "—",
                     mm(r["landing_max"], 1) if r["landing_max"] is not None else "—",
                     f"{r['met']} / {r['variants']} (fell {r['fell']}"
                     + (f", lost {r['lost']}" if r.get("lost") else "") + f", failed {r['failed']})"))
    return Table("Speed frontier, ideal vs the full icub world",
                 "Fixed straight steps of scenarios/sweeps/speed_{position,torque}[_icub].yaml (wpgen sweep; python -m "
                 "wpgen.report.sensing_study frontier): the fastest variant that walked with CoM RMS <= 1 cm; icub: "
                 f"plant.preset icub, iCub-like sensors, the estimator, 10 ms. Summed {data.get('started', '?')}.",
                 ("mode", "world", "fastest [m/s]", "its steps", "its CoM RMS [mm]", "its landing max [mm]",
                  "variants met"), tuple(rows))


def studies_dir() -> Path:
    from wpgen.provenance import SOURCE_ROOT

    return SOURCE_ROOT / "reports" / "sensing"


def sensing_section(runs: list[Run], sensing: SensingRuns, studies: Path | None = None) -> Section:
    """The section: the side-by-side table of the runs, then the studies' tables when their JSON exists."""
    folder = studies_dir() if studies is None else Path(studies)
    tables = [sensing_table(runs, sensing)]
    notes = []
    for name, draw, command in ((SEED_FILE, seed_table, "seeds"), (PUSH_FILE, push_table, "push"),
                                (STEP_FILE, step_table, "steps"), (FRONTIER_FILE, frontier_table, "frontier")):
        data = _read(folder / name, "rows" if name in (SEED_FILE, FRONTIER_FILE) else "results")
        if data is None:
            notes.append(f"{folder / name} not found: `python -m wpgen.report.sensing_study {command}` measures it "
                         "(not run by the report: it takes tens of minutes).")
        else:
            tables.append(draw(data))
    notes += [f"{label}: {why}" for label, whys in sensing.missing.items() for why in whys.values()]
    return Section("sensing", "Ideal vs iCub-like sensing",
                   "What the ideal world flatters: the same walks run on sensor readings through the estimator with "
                   "a 10 ms delay (issue 17; README \"Ideal vs iCub-like sensing\"). Ground truth is kept for the "
                   "metrics alone.", tables=tuple(tables), notes=tuple(notes))


__all__ = ["SENSING_MODES", "TWIN_SUFFIX", "SensingRuns", "gather_sensing", "gather_twins", "runs_world", "twin_runs", "twin_world", "world_of", "world_scenario", "WORLD_TITLES",
           "frontier_table", "push_table", "seed_table", "sensing_section", "sensing_table", "step_table", "FRONTIER_FILE", "PUSH_FILE", "SEED_FILE",
           "STEP_FILE", "WORLDS"]
