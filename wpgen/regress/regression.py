"""``wpgen regress``: run the scenarios, compare their metrics with the baselines, or rewrite the baselines.

Everything that can be bad input (scenario files, the baselines folder, each baseline file) is checked
before anything runs (:class:`~wpgen.errors.InputError`, exit code 2). Then every stage of every
scenario runs (:func:`~wpgen.regress.runner.run_tasks`) and :class:`RegressionReport` holds the
verdicts: exit code 1 when any metric regressed, a stage failed or fell, or a stage the baseline
has did not run to completion.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from wpgen.errors import InputError
from wpgen.regress.baseline import (
    Baseline,
    BaselineError,
    Check,
    StageDiff,
    baseline_path,
    compare_stage,
    diff_stage,
    read_baseline,
    write_baselines,
)
from wpgen.regress.metrics import SIM_MODES, STAGES
from wpgen.regress.runner import DoneCallback, StageOutcome, Task, run_tasks

DEFAULT_BASELINES = Path("tests/baselines")
DEFAULT_SCENARIOS = Path("scenarios")


@dataclass
class ScenarioReport:
    """One scenario: its stages' outcomes, the metric checks, and the problems that fail the run."""

    name: str
    path: Path
    baseline_file: Path
    outcomes: dict[str, StageOutcome] = field(default_factory=dict)
    checks: list[Check] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)  # each names the stage (and metric)
    notes: list[str] = field(default_factory=list)  # neither pass nor fail: new stages, improvements, ...
    diffs: list[StageDiff] = field(default_factory=list)  # --update
    written: bool = False  # --update

    @property
    def failed(self) -> bool:
        return bool(self.problems)

    def regressions(self) -> list[Check]:
        return [c for c in self.checks if c.verdict in ("regressed", "missing")]

    def improvements(self) -> list[Check]:
        return [c for c in self.checks if c.verdict == "improved"]


@dataclass
class RegressionReport:
    """The whole run."""

    scenarios: list[ScenarioReport]
    stages: tuple[str, ...]
    update: bool
    baselines: Path
    jobs: int
    wall_time: float = 0.0

    @property
    def exit_code(self) -> int:
        return 1 if any(s.failed for s in self.scenarios) else 0

    def problems(self) -> list[str]:
        return [f"{s.name}: {p}" for s in self.scenarios for p in s.problems]


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@dataclass(frozen=True)
class Prepared:
    """One scenario ready to run: the scenario (``--sensors`` applied), its file, its world and its baseline."""

    scenario: Any
    path: Path
    sensors: str
    baseline: Baseline | None


def prepare(paths: list[Path], baselines: Path, update: bool, sensors: str | None = None) -> list[Prepared]:
    """Load every scenario and its baseline, before anything runs.

    Args:
        sensors: ``plant.sensors`` for every scenario (None: each scenario's own, or its robot's default).

    Returns:
        One :class:`Prepared` per scenario. Without ``update`` every baseline must exist, made in the same world.

    Raises:
        InputError: A bad scenario file, two scenarios with one name, a missing baselines folder, a missing or
            unreadable baseline, a baseline measured in another world (the message says how to create or fix it).
    """
    from wpgen.scenario import load_scenario
    from wpgen.scenario.sensing import with_sensing
    from wpgen.scenario.validation import scenario_sensors

    loaded = []
    names: dict[str, Path] = {}
    if not paths:
        raise InputError("no scenario files to run")
    for path in paths:
        scenario = with_sensing(load_scenario(path), sensors=sensors)
        if scenario.name in names:
            raise InputError(f"{path}: scenario name '{scenario.name}' is also the name of {names[scenario.name]}; "
                             "each baseline is named after its scenario")
        names[scenario.name] = path
        loaded.append((scenario, path))
    if baselines.exists() and not baselines.is_dir():
        raise InputError(f"--baselines {baselines}: not a folder")
    if not update and not baselines.is_dir():
        raise InputError(f"--baselines {baselines}: no such folder; create the baselines with `wpgen regress --update`")
    out = []
    for scenario, path in loaded:
        file = baseline_path(baselines, scenario.name)
        world = scenario_sensors(scenario)
        baseline = None
        if file.exists():
            baseline = read_baseline(file)
            if baseline.scenario != scenario.name:
                raise BaselineError(f"{file}: holds the baseline of scenario '{baseline.scenario}', "
                                    f"not '{scenario.name}'")
            if baseline.sensors is not None and baseline.sensors != world and not update:
                raise BaselineError(f"{file}: measured with plant.sensors {baseline.sensors}, but {path} runs with "
                                    f"{world}; compare it in its own world (--sensors {baseline.sensors}) or with "
                                    f"a baseline of this one (--baselines DIR; `wpgen regress --update` rewrites)")
        elif not update:
            raise BaselineError(f"{file}: no baseline for scenario '{scenario.name}' ({path}); "
                                f"create it with `wpgen regress --update {path}`")
        out.append(Prepared(scenario, path, world, baseline))
    return out


def run_regression(
    paths: list[Path],
    *,
    baselines: Path = DEFAULT_BASELINES,
    update: bool = False,
    jobs: int = 1,
    stages: tuple[str, ...] = STAGES,
    on_done: DoneCallback | None = None,
    sensors: str | None = None,
) -> RegressionReport:
    """Run `stages` of every scenario and compare with (or, with `update`, rewrite) the baselines.

    `sensors`: ``plant.sensors`` of every run (None: each scenario's own, or its robot's default); a baseline
    records its world and is compared only with runs in that world.

    Raises:
        InputError: Bad input, before anything runs (see :func:`prepare`), or a baseline that cannot be written.
    """
    import time

    started = time.perf_counter()
    stages = tuple(s for s in STAGES if s in stages)
    prepared = prepare(paths, baselines, update, sensors)
    tasks = [Task(p.scenario.name, p.path, stage, p.scenario.duration, sensors) for p in prepared for stage in stages]
    outcomes = run_tasks(tasks, jobs, on_done)
    by_scenario: dict[str, dict[str, StageOutcome]] = {}
    for outcome in outcomes:
        by_scenario.setdefault(outcome.scenario, {})[outcome.stage] = outcome
    reports = []
    to_write: dict[Path, Baseline] = {}
    for p in prepared:
        name = p.scenario.name
        report = ScenarioReport(name, p.path, baseline_path(baselines, name), by_scenario[name])
        _judge(report, p.baseline, stages, update)
        if update:
            new = _updated_baseline(report, name, p.path, p.baseline, stages, p.sensors)
            if new is not None:
                to_write[report.baseline_file] = new
                report.written = True
        reports.append(report)
    if to_write:
        write_baselines(to_write)
    return RegressionReport(reports, stages, update, baselines, jobs, time.perf_counter() - started)


def _judge(report: ScenarioReport, baseline: Baseline | None, stages: tuple[str, ...], update: bool) -> None:
    """Fill the checks, problems and notes of one scenario."""
    if baseline is not None and baseline.scenario_sha256 and baseline.scenario_sha256 != _sha256(report.path):
        report.notes.append(f"{report.path} changed since the baseline was written")
    for stage in stages:
        outcome = report.outcomes[stage]
        recorded = baseline.stage(stage) if baseline is not None else None
        if outcome.status == "failed":
            report.problems.append(f"{stage} failed: {outcome.message}")
            continue
        if outcome.status == "unavailable":
            if recorded is not None and recorded.get("status") == "ok" and not update:
                report.problems.append(f"{stage} is not available in this version, but the baseline has it "
                                       f"({outcome.message})")
            continue
        if outcome.metrics.get("fell"):
            report.problems.append(f"{stage}.fell: {outcome.message or 'the robot fell'}")
        elif outcome.metrics.get("lost"):
            report.problems.append(f"{stage}.lost: {outcome.message or 'the robot stood but stopped following its plan'}")
        elif stage in SIM_MODES and not outcome.metrics.get("completed"):
            report.problems.append(f"{stage}.completed: the simulation stopped before the scenario's end")
        if update:
            continue
        if recorded is None or recorded.get("status") != "ok":
            report.notes.append(f"{stage}: ran, but the baseline has no {stage} metrics; record them with --update")
            continue
        checks = compare_stage(stage, recorded.get("metrics", {}), outcome.metrics)
        report.checks.extend(checks)
        for check in checks:
            if check.verdict in ("regressed", "missing") and check.metric not in ("fell", "lost", "completed"):
                report.problems.append(f"regression {check.describe()}")


def _updated_baseline(report: ScenarioReport, name: str, path: Path, old: Baseline | None,
                      stages: tuple[str, ...], sensors: str) -> Baseline | None:
    """The new baseline: the stages that ran replace theirs, the others (not run, or failed) are kept; a baseline
    of another world (`sensors`) is replaced whole."""
    import wpgen
    from wpgen.provenance import source_commit

    entries = dict(old.stages) if old is not None and old.sensors in (None, sensors) else {}
    for stage in stages:
        outcome = report.outcomes[stage]
        if outcome.status == "ok":
            new: dict[str, Any] = {"status": "ok", "metrics": outcome.metrics}
        elif outcome.status == "unavailable":
            new = {"status": "unavailable", "reason": outcome.message}
        else:
            continue  # failed: keep what the baseline had
        report.diffs.append(diff_stage(stage, entries.get(stage), new))
        entries[stage] = new
    if not entries:
        return None
    return Baseline(name, entries, str(path), _sha256(path), wpgen.__version__, source_commit(), sensors)


__all__ = ["DEFAULT_BASELINES", "DEFAULT_SCENARIOS", "Prepared", "RegressionReport", "ScenarioReport", "prepare", "run_regression"]
