"""The sweep file (YAML): a base scenario, the parameters to vary, the modes, the metrics, an optional bisection.

    name: speed_position            # [a-z0-9_-]+; default output folder sweeps/<name>/
    base: ../brisk_straight.yaml    # a scenario file (relative to this file) or an inline scenario mapping
    modes: [position]               # any of plan, position, torque; every variant runs in each
    set: {planner.t_min: 0.5}       # overrides applied to every variant
    vary:                           # the grid: every combination of these values
      reference.duration: [0.6, 0.7]
      reference.length: {start: 0.18, stop: 0.24, step: 0.03}   # or {start, stop, num}
    metrics: [speed, com_rms]       # optional; default: every metric of the modes
    require: {com_rms: {max: 0.01}} # optional: a variant "meets" when it ran, did not fall, and is within these
    search: {kind: bisect, parameter: pushes[0].force[1], low: 0, high: 300, tolerance: 5}   # optional
    stop_after_push: 2.5            # optional: simulate only until this long after the last push [s]

A robustness matrix (``scenarios/sweeps/robustness_*.yaml``) adds three keys:

    scenarios: {straight: ../straight.yaml, turn_right: ../turn_right.yaml}   # instead of base: an axis "scenario"
    cases:                          # an axis "case": one knob at a time, each case its own overrides
      - {knob: ideal, level: ideal}
      - {knob: delay, level: 10, set: {controller.delay: 10}, seeded: false}
    seeds: 10                       # plant.seed = 0 .. 9 for every case whose randomness enters (seeded, default)

A push campaign (``scenarios/sweeps/push_campaign*.yaml``, issue 19) adds ``random_pushes`` (an axis "push"; see
:mod:`wpgen.sweep.campaign`):

    random_pushes: {count: 50, seed: 0, t: [2.0, 9.0], force: [0, 100], direction: [-180, 180], duration: 0.1}

A case's label (the ``case`` column) is ``<knob>=<level>``; the levels of one knob are listed from the mildest.
A case that is ``seeded: false`` (nothing random: ideal sensors and no drawn plant quantity) runs seed 0 only; a
case with ``modes: [torque]`` (a knob of one mode's drives, e.g. the torque bandwidth) runs in those modes only.

Validated like a scenario: a file that breaks a rule is refused with :class:`~wpgen.errors.ScenarioError` naming
the file, the field and its line (exit 2); :mod:`wpgen.sweep.variants` then checks that every variant is a valid
scenario before anything runs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from wpgen.errors import ScenarioError
from wpgen.scenario.messages import describe
from wpgen.scenario.yaml_lines import Lines, dotted, nearest_line, read_yaml
from wpgen.sweep.metrics import METRICS
from wpgen.sweep.paths import PathError, parse_path

MAX_VARIANTS = 10_000
"""A grid larger than this is refused (a typo in a range, most likely)."""

Scalar = Union[float, int, bool, str]


class FieldProblem(ValueError):
    """A rule across fields, pointed at `field` (dotted) of the sweep file."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(message)
        self.field = field
        self.message = message


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Range(_Model):
    """Values from `start` to `stop` inclusive, every `step`, or `num` values evenly spaced."""

    start: float = Field(allow_inf_nan=False)
    stop: float = Field(allow_inf_nan=False)
    step: float | None = Field(None, gt=0, allow_inf_nan=False)
    num: int | None = Field(None, ge=1, le=MAX_VARIANTS)

    @model_validator(mode="after")
    def _one_of(self) -> "Range":
        if (self.step is None) == (self.num is None):
            raise ValueError("a range gives exactly one of step or num")
        if self.stop < self.start:
            raise ValueError(f"stop ({self.stop}) is below start ({self.start})")
        if self.step is not None and (self.stop - self.start) / self.step > MAX_VARIANTS:
            raise ValueError(f"more than {MAX_VARIANTS} values")
        return self

    def values(self) -> list[float]:
        """The values, rounded to 10 decimals so that 0.1 + 0.2 is 0.3 (times must sit on the 10 ms grid)."""
        if self.num is not None:
            if self.num == 1:
                return [self.start]
            return [round(self.start + i * (self.stop - self.start) / (self.num - 1), 10) for i in range(self.num)]
        step = self.step
        assert step is not None  # _one_of: exactly one of step and num
        count = math.floor((self.stop - self.start) / step + 1e-9) + 1
        return [round(self.start + i * step, 10) for i in range(count)]


class Bisect(_Model):
    """Bisection of one parameter between `low` (expected to meet the requirements) and `high` (expected not to)."""

    kind: Literal["bisect"]
    parameter: str
    low: float = Field(allow_inf_nan=False)
    high: float = Field(allow_inf_nan=False)
    tolerance: float = Field(gt=0, allow_inf_nan=False)

    @field_validator("parameter")
    @classmethod
    def _path(cls, value: str) -> str:
        parse_path(value)
        return value

    @model_validator(mode="after")
    def _bracket(self) -> "Bisect":
        if self.low == self.high:
            raise ValueError("low and high must differ")
        if abs(self.high - self.low) / self.tolerance > 2 ** 20:
            raise ValueError("the tolerance is too small for the interval (more than 20 halvings)")
        return self


class Bound(_Model):
    min: float | None = Field(None, allow_inf_nan=False)
    max: float | None = Field(None, allow_inf_nan=False)


class Case(_Model):
    """One cell of a robustness matrix's knob axis: a knob at one level, as overrides of the scenario."""

    knob: str = Field(pattern=r"^[a-z0-9_]+$", max_length=64)
    level: Union[float, int, str]
    set: dict[str, Any] = Field(default_factory=dict)
    seeded: bool = True
    modes: list[Literal["plan", "position", "torque"]] | None = None

    @field_validator("set")
    @classmethod
    def _paths(cls, value: dict[str, Any]) -> dict[str, Any]:
        for path in value:
            parse_path(path)
        return value

    @property
    def label(self) -> str:
        return f"{self.knob}={self.level}"


class RandomPushes(_Model):
    """A push campaign: `count` pushes drawn from ``numpy.random.default_rng(seed)``, uniform in each range."""

    count: int = Field(ge=1, le=MAX_VARIANTS)
    seed: int = Field(0, ge=0)
    t: tuple[float, float] = Field(description="[s] push start time range")
    force: tuple[float, float] = Field(description="[N] magnitude range")
    direction: tuple[float, float] = (-180.0, 180.0)
    duration: float = Field(0.1, gt=0, le=10, allow_inf_nan=False)
    body: str = Field("chest", pattern=r"^[A-Za-z0-9_]+$", max_length=64)

    @model_validator(mode="after")
    def _ranges(self) -> "RandomPushes":
        for name, (low, high), floor in (("t", self.t, 0.0), ("force", self.force, 0.0),
                                         ("direction", self.direction, -360.0)):
            if not (math.isfinite(low) and math.isfinite(high)) or high < low or low < floor:
                raise FieldProblem(f"random_pushes.{name}", f"give [low, high] with {floor:g} <= low <= high "
                                                            f"(got [{low}, {high}])")
        return self

    def draws(self) -> list[dict[str, Any]]:
        from wpgen.sweep.campaign import draw_pushes

        return draw_pushes(self.count, self.seed, self.t, self.force, self.direction, self.duration, self.body)


SCENARIO_AXIS, CASE_AXIS, SEED_AXIS, PUSH_AXIS = "scenario", "case", "plant.seed", "push"
"""The axes ``scenarios``, ``cases``, ``seeds`` and ``random_pushes`` add (values' keys and results' columns)."""


class SweepSpec(_Model):
    """A validated sweep file (see the module docstring)."""

    name: str = Field(pattern=r"^[a-z0-9_-]+$", max_length=64)
    description: str | None = None
    base: Union[str, dict[str, Any], None] = None
    scenarios: dict[str, str] | None = Field(None, min_length=1, max_length=100)
    cases: list[Case] = Field(default_factory=list, max_length=1000)
    seeds: int | None = Field(None, ge=1, le=1000)
    random_pushes: RandomPushes | None = None
    modes: list[Literal["plan", "position", "torque"]] = Field(min_length=1)
    set: dict[str, Any] = Field(default_factory=dict)
    vary: dict[str, Union[list[Any], Range]] = Field(default_factory=dict)
    metrics: list[str] | None = None
    require: dict[str, Bound] = Field(default_factory=dict)
    search: Bisect | None = None
    stop_after_push: float | None = Field(None, gt=0, le=3600, allow_inf_nan=False)

    @field_validator("set", "vary")
    @classmethod
    def _paths(cls, value: dict[str, Any]) -> dict[str, Any]:
        for path in value:
            parse_path(path)
        return value

    @field_validator("vary")
    @classmethod
    def _lists(cls, value: dict[str, Any]) -> dict[str, Any]:
        for path, values in value.items():
            if isinstance(values, list) and not values:
                raise ValueError(f"{path}: give at least one value")
        return value

    @field_validator("modes")
    @classmethod
    def _unique(cls, value: list[str]) -> list[str]:
        if len(set(value)) != len(value):
            raise ValueError("a mode is listed twice")
        return value

    @model_validator(mode="after")
    def _consistent(self) -> "SweepSpec":
        if (self.base is None) == (self.scenarios is None):
            raise FieldProblem("base", "give exactly one of base (a scenario) and scenarios (name: file)")
        labels = [c.label for c in self.cases]
        if len(set(labels)) != len(labels):
            raise FieldProblem("cases", f"a case is listed twice: {next(x for x in labels if labels.count(x) > 1)}")
        if self.seeds is not None and (SEED_AXIS in self.vary or SEED_AXIS in self.set
                                       or any(SEED_AXIS in c.set for c in self.cases)):
            raise FieldProblem("seeds", "seeds varies plant.seed, which vary, set or a case also gives")
        known = set().union(*(METRICS[m] for m in self.modes))
        for section, names in (("metrics", self.metrics or []), ("require", list(self.require))):
            for name in names:
                if name not in known:
                    raise FieldProblem(f"{section}.{name}" if section == "require" else section, f"unknown metric '{name}' for modes {', '.join(self.modes)}; "
                                       f"known: {', '.join(sorted(known))}")
        if self.search is not None and self.search.parameter in self.vary:
            raise FieldProblem("search.parameter", f"{self.search.parameter} is both varied and bisected")
        if self.random_pushes is not None:
            if self.modes == ["plan"]:
                raise FieldProblem("random_pushes", "a push campaign needs a simulated mode (position or torque)")
            if any(path == "pushes" or path.startswith("pushes[") for path in [*self.set, *self.vary]):
                raise FieldProblem("random_pushes", "random_pushes draws each variant's pushes, which set or vary also give")
            if self.search is not None:
                raise FieldProblem("random_pushes", "a push campaign cannot also bisect (search)")
        if self.stop_after_push is not None and self.modes == ["plan"]:
            raise FieldProblem("stop_after_push", "stop_after_push needs a simulated mode (position or torque)")
        if self.grid_size() > MAX_VARIANTS:
            raise FieldProblem("vary", f"the grid has {self.grid_size()} variants, more than {MAX_VARIANTS}")
        return self

    def axes(self) -> dict[str, list[Any]]:
        """Each varied path and its values, in file order: ``scenario`` and ``case`` first, then ``vary``'s paths,
        ``push`` (the campaign's), ``plant.seed`` last."""
        axes: dict[str, list[Any]] = {}
        if self.scenarios is not None:
            axes[SCENARIO_AXIS] = list(self.scenarios)
        if self.cases:
            axes[CASE_AXIS] = [c.label for c in self.cases]
        axes.update({path: v.values() if isinstance(v, Range) else list(v) for path, v in self.vary.items()})
        if self.random_pushes is not None:
            axes[PUSH_AXIS] = list(range(self.random_pushes.count))
        if self.seeds is not None:
            axes[SEED_AXIS] = list(range(self.seeds))
        return axes

    def grid_size(self) -> int:
        """Variants per mode (an upper bound with unseeded cases)."""
        return math.prod(len(v) for v in self.axes().values())


_TYPE_ERRORS = {"list_type", "dict_type", "string_type", "model_type", "model_attributes_type", "float_type",
                "float_parsing", "int_type", "bool_type", "bool_parsing", "int_parsing"}
_UNION_TAGS = {"list[any]", "Range", "str", "dict[str,any]", "float", "int", "bool"}


def _chosen(errors: Sequence[Mapping[str, Any]]) -> Mapping[str, Any]:
    """The error to report: for a value that may take several forms, the one of the form it took (not "must be a list")."""
    first = errors[0]
    same = [e for e in errors if e["loc"][:2] == first["loc"][:2]]
    return next((e for e in same if e["type"] not in _TYPE_ERRORS), first)


def _field_of(error: Mapping[str, Any]) -> tuple[Any, ...]:
    return tuple(p for p in error["loc"] if not (isinstance(p, str) and (p in _UNION_TAGS or p.startswith("function-"))))


def parse_sweep(text: str, source: str) -> tuple[SweepSpec, Lines]:
    """The sweep and its YAML line map; :class:`ScenarioError` naming `source`, the field and line."""
    data, lines = read_yaml(text, source)
    if not isinstance(data, dict):
        raise ScenarioError(source, "", "expected a mapping of sweep fields (name, base, modes, vary, ...)", 1)
    try:
        spec = SweepSpec.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors(include_url=False)
        first = _chosen(errors)
        path = _field_of(first)
        cause = (first.get("ctx") or {}).get("error")
        message = str(cause) if isinstance(cause, PathError) else describe(first)
        if isinstance(cause, FieldProblem):
            path = tuple(cause.field.split("."))
            message = cause.message
        raise ScenarioError(source, dotted(path), message, nearest_line(lines, path)) from None
    return spec, lines


def load_sweep(path: str | Path) -> tuple[SweepSpec, Lines]:
    """Read and validate a sweep file (like :func:`wpgen.scenario.load_scenario`)."""
    p = Path(path)
    if not p.is_file():
        raise ScenarioError(str(p), "", "no such file" if not p.exists() else "not a regular file")
    try:
        text = p.read_text(encoding="utf-8")
    except (UnicodeDecodeError, OSError) as exc:
        raise ScenarioError(str(p), "", f"cannot be read: {exc}") from None
    return parse_sweep(text, str(p))


__all__ = ["CASE_AXIS", "MAX_VARIANTS", "PUSH_AXIS", "SCENARIO_AXIS", "SEED_AXIS", "Bisect", "Bound", "Case",
           "RandomPushes", "Range", "SweepSpec", "load_sweep", "parse_sweep"]
