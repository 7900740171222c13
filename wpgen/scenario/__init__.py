"""Scenario files (CONTRACT.md "Scenario file"): schema, YAML lines, validation.

A scenario is refused before anything runs when it breaks any rule: the message names the file,
the field, the YAML line where known and what is expected, and the CLI exits with code 2
(:class:`wpgen.errors.ScenarioError`).

- :mod:`~wpgen.scenario.schema`: the typed, bounded models (``Scenario``, the reference kinds);
- :mod:`~wpgen.scenario.yaml_lines`: YAML to data and the line of every field;
- :mod:`~wpgen.scenario.messages`: plain-language schema errors;
- :mod:`~wpgen.scenario.validation`: every stage's rules on the merged parameters; ``load_scenario``.

    scenario = load_scenario("scenarios/turn_right.yaml")
"""

from wpgen.scenario.schema import (
    MAX_DURATION,
    JoystickKeyframe,
    JoystickReference,
    Push,
    Scenario,
    StepsReference,
    Waypoint,
    WaypointsReference,
    scenario_json_schema,
)
from wpgen.scenario.validation import load_scenario, parse_scenario, stage_params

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
