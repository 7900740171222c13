"""Scenario files (CONTRACT.md "Scenario file"): schema, YAML loading, clear errors.

A scenario is refused before anything runs when it breaks any rule: the
message names the file, the field, the YAML line where known and what is
expected, and the CLI exits with code 2 (:class:`wpgen.errors.ScenarioError`).

    scenario = load_scenario("scenarios/turn_right.yaml")
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, create_model, field_validator, model_validator

from wpgen.errors import InputError, ScenarioError, UnknownRobotError
from wpgen.params import DT, ControllerParams, IkParams, MpcParams, PlannerParams, build_params
from wpgen.robot import read_robot_yaml
from wpgen.yaml12 import SafeLoader12

MAX_DURATION = 3600.0
"""Longest scenario [s] (one hour of walking; longer is surely a typo)."""

MAX_FILE_BYTES = 1_000_000
MAX_YAML_NODES = 200_000
"""YAML node budget: refuses alias bombs before they expand."""

_STRICT = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)

Coordinate = Annotated[float, Field(ge=-1.0e4, le=1.0e4)]
"""A world coordinate [m] (|x| <= 10 km)."""
Time = Annotated[float, Field(ge=0.0, le=MAX_DURATION)]
"""A time in the scenario [s]."""
Axis = Annotated[float, Field(ge=-1.0, le=1.0)]
"""A joystick axis in [-1, 1]."""


class _Model(BaseModel):
    model_config = _STRICT


class JoystickKeyframe(_Model):
    """Joystick axes at time t; linear between keyframes, held after the last."""

    t: Time
    x: Axis
    y: Axis


class Waypoint(_Model):
    """A point of the world-frame F* trajectory [m] at time t [s]."""

    t: Time
    x: Coordinate
    y: Coordinate


def _strictly_increasing(items: list[Any], what: str) -> list[Any]:
    for i in range(1, len(items)):
        if not items[i].t > items[i - 1].t:
            raise ValueError(
                f"{what} must be strictly increasing in t: item {i} has t={items[i].t} after t={items[i - 1].t}"
            )
    return items


class JoystickReference(_Model):
    """The paper's teleoperation: F* = F + R(theta) (x, y) joystick_reach."""

    kind: Literal["joystick"]
    keyframes: list[JoystickKeyframe] = Field(min_length=1, max_length=10_000)

    @field_validator("keyframes")
    @classmethod
    def _increasing(cls, v: list[JoystickKeyframe]) -> list[JoystickKeyframe]:
        return _strictly_increasing(v, "keyframes")


class WaypointsReference(_Model):
    """A world-frame trajectory of F*, linear between points, held after the last."""

    kind: Literal["waypoints"]
    points: list[Waypoint] = Field(min_length=1, max_length=10_000)

    @field_validator("points")
    @classmethod
    def _increasing(cls, v: list[Waypoint]) -> list[Waypoint]:
        return _strictly_increasing(v, "points")


class StepsReference(_Model):
    """A fixed footstep sequence (the paper's first experiment, IV-A)."""

    kind: Literal["steps"]
    count: Annotated[int, Field(ge=1, le=1000)]
    length: Annotated[float, Field(ge=-0.5, le=0.5)]  # [m] between consecutive footholds, along the walk
    duration: Annotated[float, Field(gt=0.2, le=30.0)]  # [s] impact to impact
    double_support: Annotated[float, Field(gt=0.0, le=30.0)]  # [s] (phase rules: wpgen.planner.rules)
    turn: Annotated[float, Field(ge=-math.pi / 4, le=math.pi / 4)] = 0.0  # [rad] yaw change per step


Reference = Annotated[Union[JoystickReference, WaypointsReference, StepsReference], Field(discriminator="kind")]


class Push(_Model):
    """An external force on a body during simulation [N], world frame."""

    t: Time
    body: Annotated[str, Field(pattern=r"^[A-Za-z0-9_]+$", max_length=64)]
    force: Annotated[list[Annotated[float, Field(ge=-2000.0, le=2000.0)]], Field(min_length=3, max_length=3)]
    duration: Annotated[float, Field(gt=0.0, le=10.0)]


# Bounds of every overridable parameter: (lower, upper, lower inclusive). Values outside are absurd for a humanoid.
_BOUNDS: dict[type, dict[str, tuple[float, float, bool]]] = {
    PlannerParams: {
        "t_min": (0.2, 30.0, True), "t_max": (0.2, 60.0, True), "d_max": (0.0, 1.0, False),
        "theta_max": (0.0, math.pi / 2, False), "w_min": (0.0, 0.5, True), "k_t": (0.0, 1e6, True),
        "k_x": (0.0, 1e6, True), "nominal_width": (0.0, 0.5, False), "step_height": (0.0, 0.2, True),
        "switch_ratio": (0.0, 0.95, False), "horizon": (1.0, 60.0, True), "joystick_reach": (0.0, 10.0, False),
        "unicycle_gain": (0.0, 100.0, False), "reference_offset": (0.0, 1.0, False),
        "min_step_length": (0.0, 0.5, True), "min_step_turn": (0.0, 1.0, True), "v_max_factor": (0.0, 1.0, False),
        "omega_max_factor": (0.0, 1.0, False), "last_switch_time": (0.0, 10.0, False),
        "swing_apex_ratio": (0.05, 0.95, True), "merge_point_ratio": (0.05, 0.95, True),
        "zmp_offset_x": (-0.2, 0.2, True), "zmp_offset_y": (-0.1, 0.1, True),
        "rest_time": (0.0, 30.0, True), "standing_replan_period": (0.01, 10.0, True),
        "steps_lead_in": (0.0, 30.0, True),
    },
    MpcParams: {
        "horizon_samples": (100, 1000, True), "com_height": (0.1, 2.0, True), "zmp_weight": (0.0, 1e9, False),
        "jerk_weight": (0.0, 1e9, False), "zmp_margin": (0.0, 0.05, True), "slack_weight": (0.0, 1e12, False),
        "slack_linear_weight": (0.0, 1e12, True),
    },
    IkParams: {
        "max_iterations": (1, 1000, True), "tolerance": (0.0, 0.01, False), "torso_weight": (0.0, 1e6, True),
        "posture_weight": (0.0, 1e6, True), "com_tolerance": (0.0, 0.1, False), "foot_tolerance": (0.0, 0.1, False),
        "yaw_tolerance": (0.0, 1.0, False),
    },
    ControllerParams: {
        "position_kp": (0.0, 1e5, False), "position_kv": (0.0, 1e4, True), "com_kp": (0.0, 1e4, False),
        "feet_kp": (0.0, 1e5, False), "torso_weight": (0.0, 1e6, True), "torque_weight": (0.0, 1e6, True),
        "force_weight": (0.0, 1e6, True), "friction": (0.0, 2.0, False), "torsional_friction": (0.0, 1.0, True),
        "fz_min": (0.0, 1000.0, True), "torque_max": (0.0, 1000.0, False),
    },
}
_CHOICES: dict[tuple[type, str], tuple[str, ...]] = {(MpcParams, "kind"): ("mpc", "preview"), (IkParams, "backend"): ("placo",)}


def _override_model(cls: type, name: str) -> type[BaseModel]:
    """A pydantic model accepting any subset of the fields of parameter dataclass `cls`, each bounded."""
    fields: dict[str, Any] = {}
    for f in dataclasses.fields(cls):
        bounds = _BOUNDS.get(cls, {}).get(f.name)
        constraint: dict[str, float] = {}
        if bounds is not None:
            lo, hi, inclusive = bounds
            constraint = {"ge" if inclusive else "gt": lo, "le": hi}
        default = 0.0 if f.default is None else f.default  # an optional number (None: derived) is a float
        if isinstance(default, bool):
            annotation: Any = bool
        elif isinstance(default, int):
            annotation = Annotated[int, Field(**constraint)]
        elif isinstance(default, float):
            annotation = Annotated[float, Field(**constraint)]
        elif isinstance(default, str):
            choices = _CHOICES.get((cls, f.name))
            annotation = Literal[choices] if choices else Annotated[str, Field(pattern=r"^[a-z0-9_-]+$", max_length=32)]  # type: ignore[valid-type]
        elif isinstance(default, tuple):
            item = Annotated[float, Field(**constraint)]
            annotation = Annotated[list[item], Field(min_length=len(default), max_length=len(default))]  # type: ignore[valid-type]
        else:  # pragma: no cover - a new parameter type must be added here
            raise TypeError(f"unsupported parameter type for {cls.__name__}.{f.name}")
        fields[f.name] = (annotation, Field(default=None))  # omitted: robot default; an explicit null is refused
    return create_model(name, __config__=_STRICT, **fields)  # type: ignore[call-overload]


PlannerOverrides = _override_model(PlannerParams, "PlannerOverrides")
MpcOverrides = _override_model(MpcParams, "MpcOverrides")
IkOverrides = _override_model(IkParams, "IkOverrides")
ControllerOverrides = _override_model(ControllerParams, "ControllerOverrides")


class Scenario(_Model):
    """A walking scenario (CONTRACT.md): who walks, for how long, following what."""

    name: Annotated[str, Field(pattern=r"^[a-z0-9_-]+$", min_length=1, max_length=64)]
    description: Annotated[str, Field(max_length=2000)] = ""
    robot: Annotated[str, Field(pattern=r"^[a-z0-9_-]+$", min_length=1, max_length=64)]
    duration: Annotated[float, Field(gt=0.0, le=MAX_DURATION)]
    reference: Reference
    planner: PlannerOverrides = Field(default_factory=PlannerOverrides)  # type: ignore[valid-type]
    mpc: MpcOverrides = Field(default_factory=MpcOverrides)  # type: ignore[valid-type]
    ik: IkOverrides = Field(default_factory=IkOverrides)  # type: ignore[valid-type]
    controller: ControllerOverrides = Field(default_factory=ControllerOverrides)  # type: ignore[valid-type]
    pushes: list[Push] = Field(default_factory=list, max_length=1000)

    @model_validator(mode="after")
    def _times_within_duration(self) -> "Scenario":
        ref = self.reference
        items = ref.keyframes if isinstance(ref, JoystickReference) else ref.points if isinstance(ref, WaypointsReference) else []
        for i, item in enumerate(items):
            if item.t > self.duration:
                raise _FieldError(
                    f"reference.{'keyframes' if isinstance(ref, JoystickReference) else 'points'}.{i}.t",
                    f"time {item.t} s is after the scenario's end (duration {self.duration} s)",
                )
        for i, push in enumerate(self.pushes):
            if push.t > self.duration:
                raise _FieldError(f"pushes.{i}.t", f"push at {push.t} s is after the scenario's end ({self.duration} s)")
        return self

    def overrides(self, stage: str) -> dict[str, Any]:
        """The parameters this scenario sets for `stage` ("planner", "mpc", "ik", "controller")."""
        model = getattr(self, stage)
        return {k: v for k, v in model.model_dump().items() if v is not None}


class _FieldError(ValueError):
    """A cross-field error that names its own field path."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(message)
        self.field = field
        self.message = message


def scenario_json_schema() -> dict[str, Any]:
    """JSON Schema of the scenario format (for editors' autocompletion)."""
    schema = Scenario.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "wpgen scenario"
    return schema


# ---------------------------------------------------------------------------------------------------------------------
# YAML loading with line numbers




def _line_map(node: yaml.Node) -> dict[tuple[Any, ...], int]:
    """Map every YAML path (tuple of keys / indices) to its 1-based line; refuses duplicate keys and alias bombs."""
    lines: dict[tuple[Any, ...], int] = {}
    budget = [MAX_YAML_NODES]

    def walk(n: yaml.Node, path: tuple[Any, ...]) -> None:
        budget[0] -= 1
        if budget[0] < 0:
            raise _YamlProblem("the document is too large or uses too many aliases", n.start_mark.line + 1)
        lines[path] = n.start_mark.line + 1
        if isinstance(n, yaml.MappingNode):
            seen: set[Any] = set()
            for key_node, value_node in n.value:
                key = key_node.value if isinstance(key_node, yaml.ScalarNode) else str(key_node.start_mark)
                if key in seen:
                    raise _YamlProblem(f"duplicate key '{key}'", key_node.start_mark.line + 1, path + (key,))
                seen.add(key)
                walk(value_node, path + (key,))
                lines[path + (key,)] = key_node.start_mark.line + 1
        elif isinstance(n, yaml.SequenceNode):
            for i, item in enumerate(n.value):
                walk(item, path + (i,))

    walk(node, ())
    return lines


class _YamlProblem(Exception):
    def __init__(self, message: str, line: int | None, path: tuple[Any, ...] = ()) -> None:
        super().__init__(message)
        self.message = message
        self.line = line
        self.path = path


def _dotted(path: tuple[Any, ...]) -> str:
    return ".".join(str(p) for p in path)


def _nearest_line(lines: dict[tuple[Any, ...], int], path: tuple[Any, ...]) -> int | None:
    for n in range(len(path), -1, -1):
        if path[:n] in lines:
            return lines[path[:n]]
    return None


def _describe(error: dict[str, Any]) -> str:
    """A plain-language rendering of one pydantic error."""
    kind, msg, ctx = error.get("type", ""), error.get("msg", ""), error.get("ctx") or {}
    got = error.get("input")
    shown = repr(got) if not isinstance(got, (dict, list)) else type(got).__name__
    if kind == "extra_forbidden":
        return "unknown key"
    if kind == "missing":
        return "required field is missing"
    if kind == "union_tag_invalid":
        return f"unknown reference kind {ctx.get('tag', shown)!r}; expected one of: joystick, waypoints, steps"
    if kind == "union_tag_not_found":
        return "missing 'kind'; expected one of: joystick, waypoints, steps"
    if kind in {"finite_number"}:
        return f"must be a finite number (got {shown})"
    if kind == "literal_error":
        return f"{msg.replace('Input should be', 'must be')} (got {shown})"
    if kind in {"float_type", "int_type", "float_parsing", "int_parsing", "int_from_float"}:
        want = "a number" if kind.startswith("float") else "a whole number"
        return f"must be {want} (got {shown})"
    if kind in {"string_type", "dict_type", "list_type", "tuple_type", "model_type", "model_attributes_type"}:
        want = {"string_type": "a string", "dict_type": "a mapping", "list_type": "a list", "tuple_type": "a list",
                "model_type": "a mapping", "model_attributes_type": "a mapping"}[kind]
        return f"must be {want} (got {shown})"
    if kind in {"greater_than", "greater_than_equal", "less_than", "less_than_equal"}:
        return f"{msg.replace('Input should be', 'must be')} (got {shown})"
    if kind == "string_pattern_mismatch":
        return f"must match {ctx.get('pattern', '')} (lower-case letters, digits, '_' or '-') (got {shown})"
    if kind in {"string_too_short", "string_too_long"}:
        return f"{msg.replace('String should', 'must')} (got {len(got) if isinstance(got, str) else shown} characters)"
    if kind in {"too_short", "too_long"}:
        return msg.replace("Input should", "must").replace("List should", "must").replace("Tuple should", "must")
    if kind == "value_error":
        return str(ctx.get("error", msg)).removeprefix("Value error, ")
    return f"{msg} (got {shown})"


def _check_robot_and_params(scenario: Scenario, source: str, lines: dict[tuple[Any, ...], int]) -> None:
    """The robot exists and the merged parameters (robot defaults + overrides) are consistent."""
    try:
        spec = read_robot_yaml(scenario.robot)
    except UnknownRobotError as exc:
        raise ScenarioError(source, "robot", str(exc), lines.get(("robot",))) from None
    try:
        planner = build_params(PlannerParams, spec.get("planner") or {}, scenario.overrides("planner"), where="planner")
    except (InputError, TypeError) as exc:
        raise ScenarioError(source, "planner", str(exc), lines.get(("planner",))) from None
    from wpgen.planner.rules import reference_problems

    mpc = build_params(MpcParams, spec.get("mpc") or {}, scenario.overrides("mpc"), where="mpc")
    problems = reference_problems(scenario.reference, scenario.duration, planner, DT)
    if mpc.horizon_samples * DT > planner.horizon:
        problems.append(("planner.horizon", f"the MPC previews {mpc.horizon_samples * DT:.2f} s, more than the "
                                            f"planner horizon ({planner.horizon} s) it previews"))
    if problems:
        field, message = problems[0]
        path = tuple(int(p) if p.isdigit() else p for p in field.split("."))
        if path[0] == "planner":
            message += " (robot defaults merged with the scenario)"
        raise ScenarioError(source, field, message, _nearest_line(lines, path))
    for stage, cls in (("mpc", MpcParams), ("ik", IkParams), ("controller", ControllerParams)):
        try:
            build_params(cls, spec.get(stage) or {}, scenario.overrides(stage), where=stage)
        except (InputError, TypeError) as exc:
            raise ScenarioError(source, stage, str(exc), lines.get((stage,))) from None
    rect = min((r["x_max"] - r["x_min"], r["y_max"] - r["y_min"]) for r in (spec.get("sole_rectangle") or {}).values())
    if rect and 2 * mpc.zmp_margin >= min(rect):
        raise ScenarioError(source, "mpc.zmp_margin",
                            f"{mpc.zmp_margin} m leaves no sole area (the sole is {min(rect):.3f} m wide)",
                            _nearest_line(lines, ("mpc", "zmp_margin")))
    backend = scenario.overrides("mpc").get("backend")
    if backend is not None:
        from wpgen.mpc.backends import backend_chain

        try:
            backend_chain(backend)
        except InputError as exc:
            raise ScenarioError(source, "mpc.backend", str(exc).removeprefix("mpc.backend: "),
                                _nearest_line(lines, ("mpc", "backend"))) from None


def parse_scenario(text: str, source: str = "<string>") -> Scenario:
    """Parse and validate a scenario from YAML text; raises :class:`ScenarioError` naming `source`."""
    if not text.strip():
        raise ScenarioError(source, "", "the file is empty; expected a scenario mapping (see `wpgen validate --schema`)")
    loader = None
    try:
        loader = SafeLoader12(text)
        node = loader.get_single_node()  # one parse: the node tree gives the lines, then the data
        if node is None:
            raise ScenarioError(source, "", "the file is empty (no YAML document); expected a scenario mapping")
        lines = _line_map(node)
        data = loader.construct_document(node)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ScenarioError(source, "", f"not valid YAML: {problem}", mark.line + 1 if mark else None) from None
    except _YamlProblem as exc:
        raise ScenarioError(source, _dotted(exc.path), exc.message, exc.line) from None
    except RecursionError:
        raise ScenarioError(source, "", "the YAML document nests too deeply") from None
    finally:
        if loader is not None:
            loader.dispose()
    if not isinstance(data, dict):
        got = "nothing (null)" if data is None else f"a {type(data).__name__}"
        raise ScenarioError(source, "", f"expected a mapping of scenario fields at the top level, got {got}", 1)
    try:
        scenario = Scenario.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors(include_url=False)
        first = errors[0]
        path = tuple(p for p in first["loc"] if not (isinstance(p, str) and p in {"joystick", "waypoints", "steps"}))
        cause = (first.get("ctx") or {}).get("error")
        if isinstance(cause, _FieldError):
            path = tuple(int(p) if p.isdigit() else p for p in cause.field.split("."))
            message = cause.message
        else:
            message = _describe(first)
        more = f" (and {len(errors) - 1} more problem{'s' if len(errors) > 2 else ''})" if len(errors) > 1 else ""
        raise ScenarioError(source, _dotted(path), message + more, _nearest_line(lines, path)) from None
    _check_robot_and_params(scenario, source, lines)
    return scenario


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file; raises :class:`ScenarioError` with file, field and line."""
    p = Path(path)
    if not p.exists():
        raise ScenarioError(str(p), "", "no such file")
    if not p.is_file():
        raise ScenarioError(str(p), "", "not a regular file")
    if p.stat().st_size > MAX_FILE_BYTES:
        raise ScenarioError(str(p), "", f"file is larger than {MAX_FILE_BYTES // 1000} kB; a scenario is a short YAML file")
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(str(p), "", f"not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise ScenarioError(str(p), "", f"cannot be read: {exc.strerror}") from None
    return parse_scenario(text, str(p))


def stage_params(scenario: Scenario, robot_defaults: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The parameter objects actually used: robot defaults overridden by the scenario."""
    return {
        "planner": build_params(PlannerParams, robot_defaults.get("planner", {}), scenario.overrides("planner"), where="planner"),
        "mpc": build_params(MpcParams, robot_defaults.get("mpc", {}), scenario.overrides("mpc"), where="mpc"),
        "ik": build_params(IkParams, robot_defaults.get("ik", {}), scenario.overrides("ik"), where="ik"),
        "controller": build_params(
            ControllerParams, robot_defaults.get("controller", {}), scenario.overrides("controller"), where="controller"
        ),
    }


__all__ = [
    "MAX_DURATION",
    "JoystickKeyframe",
    "JoystickReference",
    "Push",
    "Scenario",
    "StepsReference",
    "Waypoint",
    "WaypointsReference",
    "load_scenario",
    "parse_scenario",
    "scenario_json_schema",
    "stage_params",
]
