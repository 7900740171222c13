"""Scenario validation: schema, then every rule of every stage, before anything runs.

The stages own their rules (:mod:`wpgen.planner.rules`, :mod:`wpgen.mpc.rules`, the field
declarations of :mod:`wpgen.params`); this module sits above them, applies them to the
robot defaults merged with the scenario's overrides, adds the rules across stages (the MPC
previews no further than the planner plans) and points each problem at its YAML line.

    scenario = load_scenario("scenarios/turn_right.yaml")
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from wpgen.errors import InputError, ScenarioError, UnknownRobotError
from wpgen.mpc.backends import backend_chain
from wpgen.mpc.rules import mpc_param_problems
from wpgen.params import (
    DT,
    ControllerParams,
    IkParams,
    MpcParams,
    PlannerParams,
    PlantParams,
    build_params,
    field_problems,
)
from wpgen.planner.rules import Problem, reference_problems
from wpgen.robot import read_robot_yaml, urdf_location
from wpgen.scenario.messages import describe
from wpgen.scenario.schema import ESTIMATOR_PARAMS, PLANT_PARAMS, SENSOR_PARAMS, Scenario, _FieldError
from wpgen.scenario.yaml_lines import Lines, dotted, nearest_line, read_yaml

MAX_FILE_BYTES = 1_000_000

STAGES = {"planner": PlannerParams, "mpc": MpcParams, "ik": IkParams, "controller": ControllerParams,
          "plant": PlantParams}
"""Parameter class of each stage section of a scenario."""


def _defaults(robot_defaults: dict[str, Any], stage: str) -> dict[str, Any]:
    """A stage's robot.yaml section without the nested ``plant.sensor_params``, ``plant.params`` and
    ``controller.estimator``."""
    nested = (SENSOR_PARAMS, PLANT_PARAMS, ESTIMATOR_PARAMS)
    return {k: v for k, v in (robot_defaults.get(stage) or {}).items() if k not in nested}


def sensor_settings(scenario: Scenario, robot_defaults: dict[str, Any]) -> Any:
    """The :class:`~wpgen.sim.sensor_params.SensorParams` of a run: the preset ``plant.sensors``, then robot.yaml's
    ``plant.sensor_params``, then the scenario's.

    Raises:
        InputError: An unknown field (listing the valid names).
    """
    from wpgen.sim.sensor_params import sensor_params

    preset = build_params(PlantParams, _defaults(robot_defaults, "plant"), scenario.overrides("plant"), where="plant").sensors
    robot = dict((robot_defaults.get("plant") or {}).get(SENSOR_PARAMS) or {})
    return sensor_params(preset, {**robot, **scenario.sensor_overrides()})


def estimator_settings(scenario: Scenario, robot_defaults: dict[str, Any]) -> Any:
    """The :class:`~wpgen.estimation.params.EstimatorParams` of a run: its defaults, then robot.yaml's
    ``controller.estimator``, then the scenario's.

    Raises:
        InputError: An unknown field (listing the valid names) or a value of the wrong type.
    """
    from wpgen.estimation.params import EstimatorParams

    robot = dict((robot_defaults.get("controller") or {}).get(ESTIMATOR_PARAMS) or {})
    return build_params(EstimatorParams, robot, scenario.estimator_overrides(), where=f"controller.{ESTIMATOR_PARAMS}")


def plant_settings(scenario: Scenario, robot_defaults: dict[str, Any]) -> Any:
    """The :class:`~wpgen.sim.plant_params.PlantParams` of a run: the preset ``plant.preset``, then robot.yaml's
    ``plant.params``, then the scenario's.

    Raises:
        InputError: An unknown field (listing the valid names) or a value of the wrong type.
    """
    from wpgen.sim.plant_params import plant_params

    preset = build_params(PlantParams, _defaults(robot_defaults, "plant"), scenario.overrides("plant"), where="plant").preset
    robot = dict((robot_defaults.get("plant") or {}).get(PLANT_PARAMS) or {})
    return plant_params(preset, {**robot, **scenario.plant_overrides()})


def _path(field: str) -> tuple[Any, ...]:
    return tuple(int(p) if p.isdigit() else p for p in field.split("."))


@functools.lru_cache(maxsize=8)
def _urdf_bodies(urdf: Path, base: str, joints: tuple[str, ...]) -> tuple[str, ...]:
    import xml.etree.ElementTree as ET

    children: dict[str, str] = {}
    for joint in ET.parse(urdf).getroot().iter("joint"):
        child = joint.find("child")
        if joint.get("name") and child is not None and child.get("link"):
            children[str(joint.get("name"))] = str(child.get("link"))
    return tuple(dict.fromkeys([base] + [children[n] for n in joints if n in children]))


def robot_bodies(spec: dict[str, Any]) -> tuple[str, ...]:
    """The bodies a push can act on: the base link and the child link of each controlled joint (robot.yaml).

    These are the simulated robot's bodies: the MuJoCo model keeps the moving links only and fuses every
    other URDF link (a sensor frame, the head, a hand) into its parent. Read from the URDF text (a few
    tens of ms, cached), without building the Pinocchio or MuJoCo model.
    """
    urdf, _share = urdf_location(spec)
    return _urdf_bodies(urdf, str(spec["frames"]["base"]), tuple(spec.get("joints") or ()))


def push_problems(scenario: Scenario, spec: dict[str, Any]) -> list[Problem]:
    """A push on a body the simulated robot does not have (the message lists the valid names)."""
    if not scenario.pushes:
        return []
    bodies = robot_bodies(spec)
    return [(f"pushes.{i}.body", f"no body '{p.body}' in robot '{scenario.robot}'; valid: {', '.join(bodies)}")
            for i, p in enumerate(scenario.pushes) if p.body not in bodies]


def stage_problems(scenario: Scenario, spec: dict[str, Any]) -> list[Problem]:
    """Every rule the scenario breaks once merged with the robot's defaults `spec` (robot.yaml), in stage order."""
    built: dict[str, Any] = {}
    for stage, cls in STAGES.items():
        try:
            built[stage] = build_params(cls, _defaults(spec, stage), scenario.overrides(stage), where=stage)
        except (InputError, TypeError) as exc:
            return [(stage, str(exc))]
    try:
        sensors = sensor_settings(scenario, spec)
    except (InputError, TypeError) as exc:
        return [(f"plant.{SENSOR_PARAMS}", str(exc))]
    try:
        plant = plant_settings(scenario, spec)
    except (InputError, TypeError) as exc:
        return [(f"plant.{PLANT_PARAMS}", str(exc))]
    try:
        estimator = estimator_settings(scenario, spec)
    except (InputError, TypeError) as exc:
        return [(f"controller.{ESTIMATOR_PARAMS}", str(exc))]
    planner, mpc = built["planner"], built["mpc"]
    rect = [min(r["x_max"] - r["x_min"], r["y_max"] - r["y_min"]) for r in (spec.get("sole_rectangle") or {}).values()]
    problems = reference_problems(scenario.reference, scenario.duration, planner, DT)
    problems += mpc_param_problems(mpc, DT, min(rect) if rect else None) + field_problems(built["ik"], "ik")
    problems += field_problems(sensors, f"plant.{SENSOR_PARAMS}") + field_problems(plant, f"plant.{PLANT_PARAMS}")
    problems += field_problems(estimator, f"controller.{ESTIMATOR_PARAMS}")
    if mpc.horizon_samples * DT > planner.horizon:
        problems.append(("planner.horizon", f"the MPC previews {mpc.horizon_samples * DT:.2f} s, more than the "
                                            f"planner horizon ({planner.horizon} s) it previews"))
    backend = scenario.overrides("mpc").get("backend")
    if backend is not None:
        try:
            backend_chain(backend)
        except InputError as exc:
            problems.append(("mpc.backend", str(exc).removeprefix("mpc.backend: ")))
    return problems + push_problems(scenario, spec)


def _check_stages(scenario: Scenario, source: str, lines: Lines) -> None:
    """The robot exists and the merged parameters (robot defaults + overrides) meet every stage's rules."""
    try:
        spec = read_robot_yaml(scenario.robot)
    except UnknownRobotError as exc:
        raise ScenarioError(source, "robot", str(exc), lines.get(("robot",))) from None
    problems = stage_problems(scenario, spec)
    if problems:
        field, message = problems[0]
        if field.split(".")[0] in STAGES and field.split(".")[0] != field and _path(field) not in lines:
            message += " (robot defaults merged with the scenario)"
        raise ScenarioError(source, field, message, nearest_line(lines, _path(field)))


def parse_scenario(text: str, source: str = "<string>") -> Scenario:
    """Parse and validate a scenario from YAML text; raises :class:`ScenarioError` naming `source`."""
    data, lines = read_yaml(text, source)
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
            path = _path(cause.field)
            message = cause.message
        else:
            message = describe(first)
        more = f" (and {len(errors) - 1} more problem{'s' if len(errors) > 2 else ''})" if len(errors) > 1 else ""
        raise ScenarioError(source, dotted(path), message + more, nearest_line(lines, path)) from None
    _check_stages(scenario, source, lines)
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


def scenario_sensors(scenario: Scenario) -> str:
    """``plant.sensors`` of a run of `scenario`: its own, else its robot.yaml's, else :class:`PlantParams`'."""
    return str(stage_params(scenario, read_robot_yaml(scenario.robot))["plant"].sensors)


def stage_params(scenario: Scenario, robot_defaults: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The parameter objects actually used: robot defaults overridden by the scenario."""
    return {
        stage: build_params(cls, _defaults(robot_defaults, stage), scenario.overrides(stage), where=stage)
        for stage, cls in STAGES.items()
    }


__all__ = ["MAX_FILE_BYTES", "STAGES", "estimator_settings", "load_scenario", "parse_scenario", "plant_settings", "push_problems", "robot_bodies",
           "scenario_sensors", "sensor_settings", "stage_params",
           "stage_problems"]
