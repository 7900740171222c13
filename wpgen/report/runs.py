"""The runs a report shows: plan and simulate what is missing or stale, reuse what is up to date, load it all.

A report target is a scenario file (planned into ``<runs>/<name>/``) or a run folder (simulated in place).
Each run is simulated in up to three ways, the rows of the report's comparison table:

- ``position``: joint-position control, the CoM loop closed as the scenario's controller says (paper Fig. 2, 4);
- ``open-loop``: the same without CoM feedback (``--feedback none``), in the sibling ``<runs>/<label>-open-loop/``;
- ``torque``: the stack-of-tasks torque QP (paper Fig. 6). Where the torque simulation is not available (not
  built in this version, or it failed), the run records why and the report shows the sections it can.

A simulation the user made in the run folder with other settings (``wpgen simulate --feedback none``) is never
replaced: the report simulates in its own sibling ``<runs>/<label>-<mode>-<feedback>/``. A simulation that
cannot be read is reported as missing, with the reason.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import pandas as pd
import pyarrow as pa

from wpgen.errors import RunFolderError, WpgenError
from wpgen.io import short_reason

MODES = ("position", "open-loop", "torque")
"""Simulations a report can show, in the order of its tables."""

OPEN_LOOP_SUFFIX = "-open-loop"
"""Run folder of a run's open-loop simulation: ``<runs>/<label><suffix>/``."""


@dataclass(frozen=True)
class Simulation:
    """One simulation of a run: its table (``sim_<mode>.parquet``) and its JSON, as written by ``wpgen simulate``."""

    mode: str
    frame: pd.DataFrame
    info: dict[str, Any]
    folder: Path

    @property
    def metrics(self) -> dict[str, Any]:
        return self.info.get("metrics", {})

    @property
    def fell(self) -> bool:
        return bool(self.info.get("fell"))

    @property
    def lost(self) -> bool:
        """The walk stood but stopped following its plan (``lost``, :mod:`wpgen.loop.lost`)."""
        return bool(self.info.get("lost"))


@dataclass(frozen=True)
class Run:
    """What a report knows of one target: its plan, its simulations and why any simulation is missing.

    Attributes:
        label: Name shown in the report (the run folder's name).
        folder: The run folder.
        scenario: The scenario that produced the plan.
        meta: ``meta.json``.
        footsteps: ``footsteps.csv``.
        trajectory: ``trajectory.parquet``.
        sims: Simulations by mode.
        missing: Why a mode has no simulation, by mode (one line each).
    """

    label: str
    folder: Path
    scenario: Any
    meta: dict[str, Any]
    footsteps: pd.DataFrame
    trajectory: pd.DataFrame
    sims: dict[str, Simulation] = field(default_factory=dict)
    missing: dict[str, str] = field(default_factory=dict)

    @property
    def name(self) -> str:
        return str(self.meta["scenario"])


Progress = Callable[[str], None]
"""Called with a one-line description of each step as it starts."""


def wanted_feedback(scenario: Any, sim_mode: str, feedback: str | None) -> str:
    """The CoM loop a simulation of the report runs with: `feedback`, else the mode's default (``wpgen simulate``'s)."""
    if feedback is not None:
        return feedback
    if sim_mode == "torque":
        return "none"
    from wpgen.robot import load_robot
    from wpgen.scenario import stage_params

    return str(stage_params(scenario, load_robot(scenario.robot).defaults)["controller"].feedback)


def _sim_state(folder: Path, sim_mode: str, feedback: str) -> tuple[str, str]:
    """What ``sim_<mode>.*`` of `folder` is, for a simulation with CoM loop `feedback`, and why.

    ``absent``; ``current`` (ran to the end, fell or got lost, with that loop); ``stale`` (the same settings, stopped by a
    failure or older: re-simulating it loses nothing); ``other`` (a complete simulation made with other
    settings: someone's, not to replace); ``unreadable`` (the reason names the file).
    """
    from wpgen.io import check_format_version

    path = folder / f"sim_{sim_mode}.json"
    table = folder / f"sim_{sim_mode}.parquet"
    if not path.exists() and not table.exists():
        return "absent", ""
    if not path.exists() or not table.exists():  # half of one (a killed run between its two files): nothing to keep
        return "stale", ""
    try:
        info = json.loads(path.read_text())
        if not isinstance(info, dict):
            raise ValueError(f"expected a JSON object, got {type(info).__name__}")
        check_format_version(path, info)
    except RunFolderError as exc:
        return "unreadable", str(exc)
    except (OSError, ValueError) as exc:
        return "unreadable", f"{path}: cannot be read ({short_reason(exc)})"
    if info.get("feedback") is not None and info.get("feedback") != feedback:
        return "other", f"{path} was made with --feedback {info.get('feedback')}"
    if not (info.get("completed") or info.get("fell") or info.get("lost")):
        return "stale", ""
    return "current", ""


def _ensure_plan(scenario: Any, folder: Path, progress: Progress, what: str, source: str | None) -> None:
    """Plan `scenario` into `folder` unless the folder already holds its current plan (and it can be read)."""
    from wpgen.io import check_plan_readable
    from wpgen.loop.session import plan_into, run_is_current

    if run_is_current(folder, scenario):
        try:
            check_plan_readable(folder)
            return
        except RunFolderError as exc:
            raise RunFolderError(f"{exc}; re-plan it with `wpgen plan ... --out {folder}` or remove it") from None
    progress(f"plan {what}")
    plan_into(scenario, folder, source, hint=f"choose another --runs folder, or move {folder} away")


def _load_sim(folder: Path, sim_mode: str, mode: str) -> Simulation:
    """The simulation of `folder`; :class:`RunFolderError` naming the file that cannot be read."""
    path = folder / f"sim_{sim_mode}.json"
    info = json.loads(path.read_text())
    table = folder / f"sim_{sim_mode}.parquet"
    try:
        frame = pd.read_parquet(table)
    except (OSError, ValueError, pa.ArrowException) as exc:
        raise RunFolderError(f"{table}: cannot be read ({short_reason(exc)})") from None
    return Simulation(mode, frame, info, folder)


def gather_run(target: Path, runs_dir: Path, modes: tuple[str, ...] = MODES,
               progress: Progress = lambda _line: None) -> Run:
    """Plan (unless current) and simulate (unless current) one target in `modes`; load everything.

    A simulation is made where the report expects it: ``position`` and ``torque`` in the run folder,
    ``open-loop`` in the sibling ``<runs>/<label>-open-loop/``. A simulation already there that was made
    with other settings (``wpgen simulate --feedback ...``) is someone's and is kept: the report simulates in
    the sibling ``<runs>/<label>-<mode>-<feedback>/`` instead. A simulation that cannot run (the stage is not
    built, or it failed) or cannot be read is recorded in ``Run.missing`` with its reason, and the rest is
    reported; bad input (scenario, run folder) is raised.

    Raises:
        InputError: The target is neither a scenario file nor a run folder, a run folder cannot be read or written.
    """
    from wpgen.io import check_plan_readable, read_meta
    from wpgen.loop.session import scenario_of_run, simulate_into
    from wpgen.scenario import load_scenario

    target = Path(target)
    if target.is_dir():
        scenario, folder = scenario_of_run(target), target
        check_plan_readable(folder)
        source = read_meta(folder).get("scenario_file")
    else:
        scenario = load_scenario(target)
        folder = Path(runs_dir) / scenario.name
        source = str(target)
        _ensure_plan(scenario, folder, progress, scenario.name, source)
    label = folder.name
    sims: dict[str, Simulation] = {}
    missing: dict[str, str] = {}
    for mode in modes:
        sim_folder, sim_mode, feedback = folder, mode, None
        if mode == "open-loop":
            sim_folder, sim_mode, feedback = Path(runs_dir) / f"{label}{OPEN_LOOP_SUFFIX}", "position", "none"
            _ensure_plan(scenario, sim_folder, progress, f"{label} (open-loop copy)", source)
        loop = wanted_feedback(scenario, sim_mode, feedback)
        state, why = _sim_state(sim_folder, sim_mode, loop)
        if state == "other" and mode != "open-loop":
            progress(f"{why}: kept; the report simulates {label} ({mode}, {loop}) in {label}-{mode}-{loop}/")
            sim_folder = Path(runs_dir) / f"{label}-{mode}-{loop}"
            _ensure_plan(scenario, sim_folder, progress, f"{label} ({mode} copy)", source)
            state, why = _sim_state(sim_folder, sim_mode, loop)
        if state == "unreadable":
            missing[mode] = f"{mode} simulation not readable: {why}"
            continue
        if state != "current":
            if state == "other":
                progress(f"replacing the report's own {why}")
            progress(f"simulate {label} ({mode})")
            try:
                simulate_into(scenario, sim_folder, sim_mode, feedback=feedback)
            except WpgenError as exc:
                if exc.exit_code == 2:
                    raise
                missing[mode] = f"{mode} simulation not available: {exc}"
                continue
        try:
            sims[mode] = _load_sim(sim_folder, sim_mode, mode)
        except (RunFolderError, OSError, ValueError) as exc:
            missing[mode] = f"{mode} simulation not readable: {exc}"
    from wpgen.io import read_run

    plan = read_run(folder)
    return Run(
        label=label,
        folder=folder,
        scenario=scenario,
        meta=plan.meta,
        footsteps=plan.footsteps,
        trajectory=plan.trajectory,
        sims=sims,
        missing=missing,
    )


__all__ = ["MODES", "OPEN_LOOP_SUFFIX", "Progress", "Run", "Simulation", "gather_run", "wanted_feedback"]
