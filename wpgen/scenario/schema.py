"""The scenario file's schema (CONTRACT.md "Scenario file"): typed, bounded, strict pydantic models.

Field bounds of the stage parameters come from their declarations in :mod:`wpgen.params`
(one source). Rules between fields and across stages are not here but in
:mod:`wpgen.scenario.validation`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, create_model, model_validator

from wpgen.params import ControllerParams, IkParams, MpcParams, PlannerParams, PlantParams

MAX_DURATION = 3600.0
"""Longest scenario [s] (one hour of walking; longer is surely a typo)."""

_STRICT = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)

Coordinate = Annotated[float, Field(ge=-1.0e4, le=1.0e4, description="world coordinate [m]")]
"""A world coordinate [m] (|x| <= 10 km)."""
Time = Annotated[float, Field(ge=0.0, le=MAX_DURATION, description="time in the scenario [s]")]
"""A time in the scenario [s]."""
Axis = Annotated[float, Field(ge=-1.0, le=1.0, description="joystick axis [-]")]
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


class JoystickReference(_Model):
    """The paper's teleoperation: F* = F + R(theta) (x, y) joystick_reach."""

    kind: Literal["joystick"]
    keyframes: list[JoystickKeyframe] = Field(min_length=1, max_length=10_000)


class WaypointsReference(_Model):
    """A world-frame trajectory of F*, linear between points, held after the last."""

    kind: Literal["waypoints"]
    points: list[Waypoint] = Field(min_length=1, max_length=10_000)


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


def _override_model(cls: type, name: str) -> type[BaseModel]:
    """A pydantic model accepting any subset of the fields of parameter dataclass `cls`, each bounded."""
    fields: dict[str, Any] = {}
    for f in dataclasses.fields(cls):
        meta = f.metadata
        bounds = meta.get("bounds")
        constraint: dict[str, Any] = {}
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
            choices = meta.get("choices")
            annotation = Literal[choices] if choices else Annotated[str, Field(pattern=r"^[a-z0-9_-]+$", max_length=32)]
        elif isinstance(default, tuple):
            item = Annotated[float, Field(**constraint)]
            annotation = Annotated[list[item], Field(min_length=len(default), max_length=len(default))]
        else:  # pragma: no cover - a new parameter type must be added here
            raise TypeError(f"unsupported parameter type for {cls.__name__}.{f.name}")
        description = f"{meta['description']} [{meta['unit']}]" if "unit" in meta else None
        # omitted: robot default; an explicit null is refused
        fields[f.name] = (annotation, Field(default=None, description=description))
    return create_model(name, __config__=_STRICT, **fields)


PlannerOverrides = _override_model(PlannerParams, "PlannerOverrides")
MpcOverrides = _override_model(MpcParams, "MpcOverrides")
IkOverrides = _override_model(IkParams, "IkOverrides")
ESTIMATOR_PARAMS = "estimator"
"""Key of ``controller:`` holding per-field overrides of the floating-base estimator
(``wpgen/estimation/params.py``: names, types and bounds are checked with the stage rules, which list the valid
names)."""

ControllerOverrides = create_model(  # type: ignore[call-overload]
    "ControllerOverrides", __base__=_override_model(ControllerParams, "ControllerBase"),
    **{ESTIMATOR_PARAMS: (dict[Annotated[str, Field(max_length=64)], Union[bool, float]],
                          Field(default_factory=dict, max_length=100))})

SENSOR_PARAMS = "sensor_params"
"""Key of ``plant:`` holding per-field overrides of the sensor preset (``wpgen/sim/sensor_params.py``: names and
bounds are checked with the stage rules, which list the valid names)."""

PLANT_PARAMS = "params"
"""Key of ``plant:`` holding per-field overrides of the plant preset (``wpgen/sim/plant_params.py``: names, types and
bounds are checked with the stage rules, which list the valid names)."""

PlantOverrides = create_model(  # type: ignore[call-overload]
    "PlantOverrides", __base__=_override_model(PlantParams, "PlantBase"),
    **{SENSOR_PARAMS: (dict[Annotated[str, Field(max_length=64)], float], Field(default_factory=dict, max_length=100)),
       PLANT_PARAMS: (dict[Annotated[str, Field(max_length=64)], Union[bool, float, str]],
                      Field(default_factory=dict, max_length=100))})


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
    plant: PlantOverrides = Field(default_factory=PlantOverrides)  # type: ignore[valid-type]
    pushes: list[Push] = Field(default_factory=list, max_length=1000)

    @model_validator(mode="after")
    def _times_within_duration(self) -> "Scenario":
        ref = self.reference
        items: Sequence[JoystickKeyframe | Waypoint] = (
            ref.keyframes if isinstance(ref, JoystickReference) else ref.points if isinstance(ref, WaypointsReference)
            else [])
        what = "keyframes" if isinstance(ref, JoystickReference) else "points"
        for i in range(1, len(items)):
            if not items[i].t > items[i - 1].t:
                raise _FieldError(f"reference.{what}.{i}.t", f"{what} must be strictly increasing in t: item {i} has "
                                                             f"t={items[i].t} s after t={items[i - 1].t} s")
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
        """The parameters this scenario sets for `stage` ("planner", "mpc", "ik", "controller", "plant"; the plant's
        sensor overrides are :meth:`sensor_overrides`)."""
        model = getattr(self, stage)
        return {k: v for k, v in model.model_dump().items() if v is not None and k not in (SENSOR_PARAMS, PLANT_PARAMS, ESTIMATOR_PARAMS)}

    def sensor_overrides(self) -> dict[str, float]:
        """``plant.sensor_params``: the sensor fields this scenario sets over its preset."""
        return dict(getattr(self.plant, SENSOR_PARAMS))

    def estimator_overrides(self) -> dict[str, Any]:
        """``controller.estimator``: the floating-base estimator's fields this scenario sets."""
        return dict(getattr(self.controller, ESTIMATOR_PARAMS))

    def plant_overrides(self) -> dict[str, Any]:
        """``plant.params``: the plant fields this scenario sets over its preset."""
        return dict(getattr(self.plant, PLANT_PARAMS))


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


__all__ = [
    "ESTIMATOR_PARAMS",
    "MAX_DURATION",
    "PLANT_PARAMS",
    "SENSOR_PARAMS",
    "JoystickKeyframe",
    "JoystickReference",
    "Push",
    "Scenario",
    "StepsReference",
    "Waypoint",
    "WaypointsReference",
    "scenario_json_schema",
]
