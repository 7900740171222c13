"""The runs a report shows: plan and simulate what is missing or stale, reuse what is up to date, load it all.

A report target is a scenario file (planned into ``<runs>/<name>/``) or a run folder (simulated in place).
Each run is simulated in up to three ways, the rows of the report's comparison table:

- ``position``: joint-position control, the CoM loop closed as the scenario's controller says (paper Fig. 2, 4);
- ``open-loop``: the same without CoM feedback (``--feedback none``), in the sibling ``<runs>/<label>-open-loop/``;
- ``torque``: the stack-of-tasks torque QP (paper Fig. 6). Where the torque simulation is not available (not
  built in this version, or it failed), the run records why and the report shows the sections it can.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import pandas as pd

from wpgen.errors import WpgenError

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


def _sim_is_current(folder: Path, sim_mode: str, feedback_none: bool) -> bool:
    """``sim_<mode>.*`` are there, ran to the end (or fell) and, for open loop, without CoM feedback."""
    path = folder / f"sim_{sim_mode}.json"
    if not path.is_file() or not (folder / f"sim_{sim_mode}.parquet").is_file():
        return False
    try:
        info = json.loads(path.read_text())
    except (OSError, ValueError):
        return False
    if not (info.get("completed") or info.get("fell")):
        return False
    return (info.get("feedback") == "none") == feedback_none or sim_mode == "torque"


def _ensure_plan(scenario: Any, folder: Path, progress: Progress, what: str) -> None:
    """Plan `scenario` into `folder` unless the folder already holds its current plan."""
    from wpgen.io import check_replaceable
    from wpgen.pipeline import plan_to_folder
    from wpgen.sim.session import run_is_current

    if run_is_current(folder, scenario):
        return
    check_replaceable(folder)
    progress(f"plan {what}")
    plan_to_folder(scenario, folder)


def _simulate(scenario: Any, folder: Path, sim_mode: str, feedback: str | None, progress: Progress, label: str,
              mode: str) -> None:
    from wpgen.sim.session import simulate_into

    if _sim_is_current(folder, sim_mode, feedback == "none"):
        return
    progress(f"simulate {label} ({mode})")
    simulate_into(scenario, folder, sim_mode, feedback=feedback)


def _load_sim(folder: Path, sim_mode: str, mode: str) -> Simulation:
    info = json.loads((folder / f"sim_{sim_mode}.json").read_text())
    return Simulation(mode, pd.read_parquet(folder / f"sim_{sim_mode}.parquet"), info, folder)


def gather_run(target: Path, runs_dir: Path, modes: tuple[str, ...] = MODES,
               progress: Progress = lambda _line: None) -> Run:
    """Plan (unless current) and simulate (unless current) one target in `modes`; load everything.

    A simulation that cannot run (the stage is not built, or it failed) is recorded in ``Run.missing`` with
    its reason; bad input (scenario, run folder) is raised.

    Raises:
        InputError: The target is neither a scenario file nor a run folder, or a run folder cannot be written.
    """
    from wpgen.scenario import load_scenario
    from wpgen.sim.session import scenario_of_run

    target = Path(target)
    if target.is_dir():
        scenario, folder = scenario_of_run(target), target
    else:
        scenario = load_scenario(target)
        folder = Path(runs_dir) / scenario.name
        _ensure_plan(scenario, folder, progress, scenario.name)
    label = folder.name
    sims: dict[str, Simulation] = {}
    missing: dict[str, str] = {}
    for mode in modes:
        sim_folder, sim_mode, feedback = folder, mode, None
        if mode == "open-loop":
            sim_folder, sim_mode, feedback = Path(runs_dir) / f"{label}{OPEN_LOOP_SUFFIX}", "position", "none"
            _ensure_plan(scenario, sim_folder, progress, f"{label} (open-loop copy)")
        try:
            _simulate(scenario, sim_folder, sim_mode, feedback, progress, label, mode)
        except WpgenError as exc:
            if exc.exit_code == 2:
                raise
            missing[mode] = f"{mode} simulation not available: {exc}"
            continue
        sims[mode] = _load_sim(sim_folder, sim_mode, mode)
    return Run(
        label=label,
        folder=folder,
        scenario=scenario,
        meta=json.loads((folder / "meta.json").read_text()),
        footsteps=pd.read_csv(folder / "footsteps.csv"),
        trajectory=pd.read_parquet(folder / "trajectory.parquet"),
        sims=sims,
        missing=missing,
    )


__all__ = ["MODES", "OPEN_LOOP_SUFFIX", "Progress", "Run", "Simulation", "gather_run"]
