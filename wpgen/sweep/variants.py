"""Variants of a sweep: the base scenario with each combination of the varied values, each checked as a scenario.

Every variant is a :class:`Job`: the exact scenario (its JSON form), the mode, and a stable id, the hash of both,
so a rerun finds what is already done whatever the order of the grid. A variant that is not a valid scenario
refuses the whole sweep before it starts (:class:`~wpgen.errors.ScenarioError` naming the sweep file and the line
of the varied parameter).
"""

from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from wpgen.errors import ScenarioError
from wpgen.scenario import load_scenario, parse_scenario
from wpgen.scenario.yaml_lines import Lines, nearest_line
from wpgen.sweep.campaign import DRAWN, scenario_push
from wpgen.sweep.paths import PathError, apply_override, parse_path
from wpgen.sweep.spec import CASE_AXIS, PUSH_AXIS, SCENARIO_AXIS, SEED_AXIS, SweepSpec


@dataclass(frozen=True)
class Job:
    """One run of a sweep: `scenario` (JSON form, validated) in `mode`; `values` are the swept paths' values."""

    id: str
    mode: str
    values: dict[str, Any]
    scenario: dict[str, Any]
    stop_after_push: float | None = None
    group: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        return {"id": self.id, "mode": self.mode, "values": self.values, "scenario": self.scenario,
                "stop_after_push": self.stop_after_push}


def variant_id(scenario: dict[str, Any], mode: str, stop_after_push: float | None) -> str:
    """16 hex digits of the SHA-256 of the scenario, the mode and the run options (canonical JSON)."""
    text = json.dumps({"scenario": scenario, "mode": mode, "stop_after_push": stop_after_push},
                      sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class Variants:
    """Builds and checks the jobs of a validated sweep read from `source` (its YAML `lines` for messages)."""

    def __init__(self, spec: SweepSpec, source: str | Path, lines: Lines) -> None:
        self.spec = spec
        self.source = str(source)
        self.lines = lines
        self.cases = {c.label: c for c in spec.cases}
        if spec.scenarios is not None:
            self.bases = {name: self._base(file, ("scenarios", name)) for name, file in spec.scenarios.items()}
        else:
            self.bases = {"": self._base(spec.base, ("base",))}
        self.fixed_of = {name: self._apply(base, spec.set, "set") for name, base in self.bases.items()}
        self.base = next(iter(self.bases.values()))
        self.fixed = next(iter(self.fixed_of.values()))
        self.pushes = spec.random_pushes.draws() if spec.random_pushes is not None else []

    def _line(self, *path: Any) -> int | None:
        return nearest_line(self.lines, path)

    def _base(self, base: Any, where: tuple[str, ...]) -> dict[str, Any]:
        if isinstance(base, str):
            path = Path(base)
            if not path.is_absolute():
                path = Path(self.source).parent / path
            if not path.is_file():
                raise ScenarioError(self.source, ".".join(where), f"no scenario file {path}", self._line(*where))
            return load_scenario(path).model_dump(mode="json", exclude_none=True)
        try:
            return parse_scenario(yaml.safe_dump(base, sort_keys=False), f"{self.source} (base)").model_dump(
                mode="json", exclude_none=True)
        except ScenarioError as exc:
            inner = tuple(int(p) if p.isdigit() else p for p in exc.field.split(".")) if exc.field else ()
            raise ScenarioError(self.source, ".".join(["base", exc.field]) if exc.field else "base", exc.message,
                                self._line("base", *inner)) from None

    def _apply(self, data: dict[str, Any], values: dict[str, Any], section: str) -> dict[str, Any]:
        for path, value in values.items():
            try:
                data = apply_override(data, path, value)
            except PathError as exc:
                raise ScenarioError(self.source, f"{section}.{path}", str(exc), self._line(section, path)) from None
        return data

    def check(self, values: dict[str, Any], sections: dict[str, str]) -> dict[str, Any]:
        """The scenario (JSON form) of the fixed overrides plus `values`, validated; refused naming the sweep file.

        `sections` tells, for each path of `values`, the sweep field it comes from (``vary`` or ``search``).
        """
        data = self.fixed_of[values.get(SCENARIO_AXIS, "")]
        case = self.cases.get(values.get(CASE_AXIS, ""))
        if case is not None:
            index = self.spec.cases.index(case)
            for path, value in case.set.items():
                try:
                    data = apply_override(data, path, value)
                except PathError as exc:
                    raise ScenarioError(self.source, f"cases.{index}.set.{path}", str(exc),
                                        self._line("cases", index, "set", path)) from None
        sections = {SEED_AXIS: "seeds", SCENARIO_AXIS: "scenarios", CASE_AXIS: "cases", PUSH_AXIS: "random_pushes",
                    **{k: "random_pushes" for k in DRAWN}, **sections}
        if PUSH_AXIS in values:
            data = apply_override(data, "pushes", [scenario_push(self.pushes[values[PUSH_AXIS]])])
        for path, value in values.items():
            if path in (SCENARIO_AXIS, CASE_AXIS, PUSH_AXIS, *DRAWN):
                continue
            try:
                data = apply_override(data, path, value)
            except PathError as exc:
                raise ScenarioError(self.source, f"{sections[path]}.{path}", str(exc),
                                    self._line(sections[path], path)) from None
        shown = ", ".join(f"{p}={v}" for p, v in values.items()) or "the base with set"
        try:
            scenario = parse_scenario(yaml.safe_dump(data, sort_keys=False), "variant")
        except ScenarioError as exc:
            culprit = _culprit(exc.field, exc.message, values, sections, self.spec.set)
            section, path = culprit if culprit else ("base", "")
            line = self._line(section, path) if path else self._line("base")
            raise ScenarioError(self.source, f"{section}.{path}" if path else section,
                                f"variant {shown} is not a valid scenario: {exc.field or 'the scenario'}: {exc.message}",
                                line) from None
        return scenario.model_dump(mode="json", exclude_none=True)

    def job(self, values: dict[str, Any], mode: str, sections: dict[str, str], group: str = "") -> Job:
        scenario = self.check(values, sections)
        return Job(variant_id(scenario, mode, self.spec.stop_after_push), mode, dict(values), scenario,
                   self.spec.stop_after_push, group)

    def grid(self) -> list[dict[str, Any]]:
        """Every combination of the varied values (file order, the last path varying fastest); an unseeded case
        runs seed 0 only; a campaign's push index comes with its drawn values (:data:`~wpgen.sweep.campaign.DRAWN`)."""
        axes = self.spec.axes()
        combos = [dict(zip(axes, combo)) for combo in itertools.product(*axes.values())]
        combos = [c for c in combos if not (CASE_AXIS in c and SEED_AXIS in c and c[SEED_AXIS] != 0
                                            and not self.cases[c[CASE_AXIS]].seeded)]
        if self.pushes:
            combos = [{**c, **{k: self.pushes[c[PUSH_AXIS]][k] for k in DRAWN}} for c in combos]
        return combos

    def grid_jobs(self) -> list[Job]:
        sections = {path: "vary" for path in self.spec.vary}
        return [self.job(values, mode, sections) for values in self.grid() for mode in self.spec.modes
                if self.runs_in(values, mode)]

    def runs_in(self, values: dict[str, Any], mode: str) -> bool:
        """The grid point runs in `mode` (a case may name its modes)."""
        case = self.cases.get(values.get(CASE_AXIS, ""))
        return case is None or case.modes is None or mode in case.modes


def _culprit(field: str, message: str, values: dict[str, Any], sections: dict[str, str],
             fixed: dict[str, Any]) -> tuple[str, str] | None:
    """The sweep entry (section, path) the scenario error names (its field, or in its message), else the first varied."""
    named = tuple(int(p) if p.isdigit() else p for p in field.split(".")) if field else ()
    for path in values:
        keys = parse_path(path)
        if named[:len(keys)] == keys or keys[:len(named)] == named and named:
            return sections[path], path
    for path in fixed:
        keys = parse_path(path)
        if named[:len(keys)] == keys:
            return "set", path
    for path in values:
        if path in message:
            return sections[path], path
    for path in fixed:
        if path in message:
            return "set", path
    first = next(iter(values), None)
    return (sections[first], first) if first else None


__all__ = ["Job", "Variants", "variant_id"]
