"""Baseline files (``tests/baselines/<scenario>.json``): read, write, compare with a new run.

A baseline holds, per stage, its status (``ok``, or ``unavailable`` for a stage this version does
not build) and its metrics::

    {"format_version": 1, "scenario": "turn_right", "scenario_file": "scenarios/turn_right.yaml",
     "scenario_sha256": "...", "wpgen_version": "0.1.0", "git_commit": "...", "sensors": "icub",
     "stages": {"plan": {"status": "ok", "metrics": {"steps": 15, ...}},
                "position": {"status": "ok", "metrics": {...}},
                "torque": {"status": "unavailable", "reason": "..."}}}

``sensors`` is the world the metrics were measured in (``plant.sensors`` of the runs: the scenario's, its robot's
default, or ``wpgen regress --sensors``); a run in another world is not compared with it (exit 2).
The tolerances are not in the file: they are code (:data:`wpgen.regress.metrics.METRICS`).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from wpgen.errors import InputError
from wpgen.regress.metrics import METRICS, STAGES, Metric, format_value

FORMAT_VERSION = 1
SENSOR_PRESETS = ("ideal", "icub")
"""The worlds a baseline may record (``plant.sensors``)."""
STATUSES = ("ok", "unavailable")
"""Stage statuses a baseline records (a failed stage is never recorded)."""

VERDICTS = ("ok", "regressed", "improved", "new", "missing")
"""ok: within tolerance; regressed: beyond it in the bad direction (or a required value is wrong, or the
value is gone); improved: beyond it in the good direction; new: no baseline value yet."""


class BaselineError(InputError):
    """A baseline file that cannot be read or does not hold a baseline (exit code 2)."""


@dataclass(frozen=True)
class Baseline:
    """The content of one baseline file."""

    scenario: str
    stages: dict[str, dict[str, Any]]
    scenario_file: str | None = None
    scenario_sha256: str | None = None
    wpgen_version: str | None = None
    git_commit: str | None = None
    sensors: str | None = None
    """The world the metrics were measured in (``plant.sensors`` of the runs; None: not recorded)."""

    def stage(self, stage: str) -> dict[str, Any] | None:
        return self.stages.get(stage)

    def to_dict(self) -> dict[str, Any]:
        return {
            "format_version": FORMAT_VERSION,
            "scenario": self.scenario,
            "scenario_file": self.scenario_file,
            "scenario_sha256": self.scenario_sha256,
            "wpgen_version": self.wpgen_version,
            "git_commit": self.git_commit,
            **({"sensors": self.sensors} if self.sensors is not None else {}),
            "stages": {s: self.stages[s] for s in STAGES if s in self.stages},
        }


def baseline_path(folder: Path, scenario: str) -> Path:
    """Where the baseline of `scenario` lives in `folder`."""
    return Path(folder) / f"{scenario}.json"


def read_baseline(path: Path) -> Baseline:
    """Read and check one baseline file.

    Raises:
        BaselineError: Missing, unreadable, not JSON, or not a baseline (names the file and what is wrong).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise BaselineError(f"{path}: no such baseline") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise BaselineError(f"{path}: cannot be read ({exc})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise BaselineError(f"{path}:{exc.lineno}: not valid JSON ({exc.msg}); rewrite it with `wpgen regress --update`") from None
    if not isinstance(data, dict) or not isinstance(data.get("stages"), dict) or not isinstance(data.get("scenario"), str):
        raise BaselineError(f"{path}: not a wpgen regress baseline (expected an object with 'scenario' and 'stages')")
    if data.get("format_version") != FORMAT_VERSION:
        raise BaselineError(f"{path}: baseline format_version {data.get('format_version')!r} is not {FORMAT_VERSION}; "
                            "rewrite it with `wpgen regress --update`")
    if data.get("sensors") not in (None, *SENSOR_PRESETS):
        raise BaselineError(f"{path}: sensors must be one of {', '.join(SENSOR_PRESETS)}, got {data.get('sensors')!r}")
    for stage, entry in data["stages"].items():
        if stage not in STAGES:
            raise BaselineError(f"{path}: unknown stage '{stage}' (stages: {', '.join(STAGES)})")
        if not isinstance(entry, dict) or entry.get("status") not in STATUSES:
            raise BaselineError(f"{path}: stages.{stage}.status must be one of {', '.join(STATUSES)}")
        metrics = entry.get("metrics", {})
        if not isinstance(metrics, dict):
            raise BaselineError(f"{path}: stages.{stage}.metrics must be an object")
        for name, value in metrics.items():
            if value is not None and not isinstance(value, (int, float, bool)):
                raise BaselineError(f"{path}: stages.{stage}.metrics.{name} must be a number, true/false or null")
    return Baseline(
        scenario=data["scenario"], stages=data["stages"], scenario_file=data.get("scenario_file"),
        scenario_sha256=data.get("scenario_sha256"), wpgen_version=data.get("wpgen_version"),
        git_commit=data.get("git_commit"), sensors=data.get("sensors"),
    )


def baseline_bytes(baseline: Baseline) -> bytes:
    """The file content: indented JSON, floats to 12 significant digits (as meta.json)."""
    from wpgen.io import dumps_json

    return dumps_json(baseline.to_dict()).encode()


def write_baselines(baselines: dict[Path, Baseline]) -> None:
    """Write each file atomically (a flushed temporary sibling, then a rename): a file is old or new, never half.

    Called once every scenario has run, so an interrupted run replaces nothing.

    Raises:
        InputError: A file cannot be written (names it and why: permission denied, read-only file system, ...).
    """
    from wpgen.io import describe_os_error, write_file_atomically

    for path, baseline in baselines.items():
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            write_file_atomically(path, baseline_bytes(baseline))
        except OSError as exc:
            raise InputError(f"{path}: cannot be written ({describe_os_error(exc)})") from None


@dataclass(frozen=True)
class Check:
    """One metric of one stage compared with its baseline."""

    stage: str
    metric: str
    baseline: Any
    now: Any
    verdict: str
    allowed: float | None = None
    unit: str = ""
    timing: bool = False

    @property
    def key(self) -> str:
        return f"{self.stage}.{self.metric}"

    def describe(self) -> str:
        """One line: what moved, by how much, and the tolerance."""
        now, base = format_value(self.now, self.unit), format_value(self.baseline, self.unit)
        if self.verdict == "missing":
            return f"{self.key}: no value now (baseline {base})"
        if self.verdict == "new":
            return f"{self.key}: {now} (not in the baseline)"
        if self.unit == "bool":
            return f"{self.key} is {now}"
        sign = {"lower": "+", "higher": "-"}.get(METRICS[self.stage][self.metric].better, "±")
        allowed = sign + format_value(self.allowed, self.unit) if self.allowed is not None else "-"
        return f"{self.key}: {now}, baseline {base} (allowed {allowed})"


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def compare_value(stage: str, metric: Metric, baseline: Any, now: Any) -> Check:
    """The verdict on one metric (see :mod:`wpgen.regress.metrics` for the rules)."""
    def check(verdict: str, allowed: float | None = None) -> Check:
        return Check(stage, metric.name, baseline, now, verdict, allowed, metric.unit, metric.timing)

    if metric.better in ("true", "false"):
        return check("ok" if bool(now) == (metric.better == "true") else "regressed")
    if now is None:
        return check("ok" if baseline is None else "missing")
    if baseline is None or not _is_number(baseline):
        return check("new")
    allowed = metric.allowed(float(baseline))
    slack = allowed + 1e-9 * max(1.0, abs(float(baseline)))  # the baseline is stored to 12 significant digits
    diff = float(now) - float(baseline)
    if metric.better == "equal":
        return check("regressed" if abs(diff) > slack else "ok", allowed)
    worse = diff if metric.better == "lower" else -diff
    if worse > slack:
        return check("regressed", allowed)
    if -worse > slack and not metric.timing:  # a faster machine is not an improvement of wpgen
        return check("improved", allowed)
    return check("ok", allowed)


def compare_stage(stage: str, baseline_metrics: dict[str, Any], metrics: dict[str, Any]) -> list[Check]:
    """Every metric of the tolerance table for `stage`, now vs baseline."""
    return [compare_value(stage, m, baseline_metrics.get(name), metrics.get(name)) for name, m in METRICS[stage].items()]


@dataclass(frozen=True)
class Change:
    """One metric rewritten by ``--update``."""

    stage: str
    metric: str
    old: Any
    new: Any
    unit: str = ""
    timing: bool = False

    @property
    def key(self) -> str:
        return f"{self.stage}.{self.metric}"


@dataclass
class StageDiff:
    """What ``--update`` changed in one stage: status and metrics."""

    stage: str
    old_status: str | None
    new_status: str | None
    changes: list[Change] = field(default_factory=list)


def _same(old: Any, new: Any) -> bool:
    if _is_number(old) and _is_number(new):
        return math.isclose(float(old), float(new), rel_tol=1e-11, abs_tol=1e-15)
    return old == new


def diff_stage(stage: str, old: dict[str, Any] | None, new: dict[str, Any]) -> StageDiff:
    """The metrics of `stage` that differ between the old baseline entry and the new one."""
    old = old or {}
    old_metrics, new_metrics = old.get("metrics", {}), new.get("metrics", {})
    table = METRICS[stage]
    changes = []
    for name in list(table) + [n for n in old_metrics if n not in table]:
        before, after = old_metrics.get(name), new_metrics.get(name)
        if not _same(before, after):
            m = table.get(name)
            changes.append(Change(stage, name, before, after, m.unit if m else "", m.timing if m else False))
    return StageDiff(stage, old.get("status"), new.get("status"), changes)


__all__ = ["Baseline", "BaselineError", "Change", "Check", "FORMAT_VERSION", "STATUSES", "StageDiff", "VERDICTS",
           "baseline_bytes", "baseline_path", "compare_stage", "compare_value", "diff_stage", "read_baseline",
           "write_baselines"]
