"""Scenario files: the public ones validate; every malformed one is refused with one clear message."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from wpgen.errors import ScenarioError
from wpgen.robot import load_robot
from wpgen.scenario import (
    JoystickReference,
    StepsReference,
    WaypointsReference,
    load_scenario,
    parse_scenario,
    scenario_json_schema,
    stage_params,
)

SCENARIOS = sorted((Path(__file__).parent.parent / "scenarios").glob("*.yaml"))

VALID = {
    "name": "walk",
    "robot": "icub",
    "duration": 10.0,
    "reference": {"kind": "joystick", "keyframes": [{"t": 0.0, "x": 0.0, "y": 0.0}, {"t": 2.0, "x": 1.0, "y": 0.0}]},
}


def _yaml(data: object) -> str:
    return yaml.safe_dump(data, sort_keys=False)


def _refused(text: str) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, "case.yaml")
    message = str(info.value)
    assert message.startswith("case.yaml"), message
    assert "\n" not in message and "Traceback" not in message
    return info.value


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_public_scenarios_validate(path: Path) -> None:
    scenario = load_scenario(path)
    assert scenario.name == path.stem
    assert scenario.robot == "icub"


def test_required_public_scenarios_exist() -> None:
    names = {p.stem for p in SCENARIOS}
    assert {"straight", "turn_right", "joystick_ramp", "straight_torque"} <= names


def test_paper_parameters_of_public_scenarios() -> None:
    straight = load_scenario(Path("scenarios/straight.yaml"))
    assert isinstance(straight.reference, StepsReference)
    assert (straight.reference.length, straight.reference.duration, straight.reference.double_support) == (0.14, 1.25, 0.65)
    torque = load_scenario(Path("scenarios/straight_torque.yaml"))
    assert isinstance(torque.reference, JoystickReference)
    assert stage_params(torque, load_robot("icub").defaults)["planner"].t_min == 3.0


def test_reference_kinds_parse() -> None:
    s = parse_scenario(_yaml(VALID))
    assert isinstance(s.reference, JoystickReference)
    w = dict(VALID, reference={"kind": "waypoints", "points": [{"t": 0, "x": 0.1, "y": 0}, {"t": 5, "x": 1, "y": 0}]})
    assert isinstance(parse_scenario(_yaml(w)).reference, WaypointsReference)


def test_yaml12_floats_are_numbers() -> None:
    s = parse_scenario(_yaml(VALID).replace("duration: 10.0", "duration: 1e1"))
    assert s.duration == 10.0


@pytest.mark.parametrize(
    ("text", "field", "words"),
    [
        ("", "", "empty"),
        ("   \n# only a comment\n", "", "empty"),
        ("name: [unclosed\n", "", "not valid YAML"),
        ("- a\n- b\n", "", "mapping"),
        ("just a string\n", "", "mapping"),
        ("!!python/object/apply:os.system [ls]\n", "", "not valid YAML"),
    ],
)
def test_broken_files(text: str, field: str, words: str) -> None:
    error = _refused(text)
    assert error.field == field
    assert words in error.message


def _mutated(path: str, value: object, delete: bool = False) -> str:
    data = copy.deepcopy(VALID)
    keys = path.split(".")
    node = data
    for key in keys[:-1]:
        node = node[int(key)] if isinstance(node, list) else node[key]
    last = keys[-1]
    if delete:
        del node[last]
    elif isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return _yaml(data)


@pytest.mark.parametrize(
    ("path", "value", "field", "words"),
    [
        ("name", None, "name", "required"),
        ("duration", None, "duration", "required"),
        ("reference", None, "reference", "required"),
        ("extra", 1, "extra", "unknown key"),
        ("reference.speed", 1, "reference.speed", "unknown key"),
        ("duration", "ten", "duration", "number"),
        ("duration", True, "duration", "number"),
        ("duration", float("nan"), "duration", "finite"),
        ("duration", float("inf"), "duration", "finite"),
        ("duration", -1.0, "duration", "greater than 0"),
        ("duration", 0.0, "duration", "greater than 0"),
        ("duration", 1.0e7, "duration", "less than or equal"),
        ("name", "Turn Right", "name", "must match"),
        ("name", "../../etc", "name", "must match"),
        ("robot", "../icub", "robot", "must match"),
        ("robot", "nao", "robot", "unknown robot 'nao'; available: g1, icub, talos"),
        ("reference.kind", "teleport", "reference", "expected one of: joystick, waypoints, steps"),
        ("reference.keyframes", [], "reference.keyframes", "at least 1"),
        ("reference.keyframes.1.x", 1.5, "reference.keyframes.1.x", "less than or equal to 1"),
        ("reference.keyframes.1.y", -2, "reference.keyframes.1.y", "greater than or equal to -1"),
        ("reference.keyframes.1.t", 0.0, "reference.keyframes.1.t", "strictly increasing"),
        ("reference.keyframes.1.t", 50.0, "reference.keyframes.1.t", "after the scenario's end"),
        ("reference.keyframes.0.t", -1.0, "reference.keyframes.0.t", "greater than or equal to 0"),
        ("planner", {"t_min": 6.0}, "planner.t_min", "is larger than t_max"),
        ("planner", {"t_min": 2.0, "t_max": 1.5}, "planner.t_min", "is larger than t_max"),
        ("planner", {"tmin": 1.0}, "planner.tmin", "unknown key"),
        ("planner", {"d_max": -0.1}, "planner.d_max", "greater than 0"),
        ("planner", {"d_max": 0.1}, "planner.nominal_width", "below d_max"),
        ("planner", [1, 2], "planner", "mapping"),
        ("mpc", {"kind": "lqr"}, "mpc.kind", "'mpc' or 'preview'"),
        ("mpc", {"horizon_samples": 100.5}, "mpc.horizon_samples", "whole number"),
        ("mpc", {"horizon_samples": 50}, "mpc.horizon_samples", "at least 100 (1.0 s at 0.01 s), got 50"),
        ("name", "a" * 65, "name", "at most 64 characters"),
        ("mpc", {"backend": "gurobi"}, "mpc.backend", "unknown QP backend 'gurobi'; available: auto, "),
        ("controller", {"friction": 0.0}, "controller.friction", "greater than 0"),
        ("planner", {"t_min": None}, "planner.t_min", "must be a number"),
        ("mpc", {"zmp_margin": 0.04}, "mpc.zmp_margin", "leaves no sole area"),
        ("mpc", {"horizon_samples": 700}, "planner.horizon", "more than the planner horizon"),
        ("ik", {"backend": "pinocchio"}, "ik.backend", "must be 'placo'"),
        ("pushes", [{"t": 1.0, "body": "chest", "force": [0, 40], "duration": 0.1}], "pushes.0.force", ""),
        ("pushes", [{"t": 99.0, "body": "chest", "force": [0, 40, 0], "duration": 0.1}], "pushes.0.t", "after"),
        ("pushes", [{"t": 1.0, "body": "pelvis", "force": [0, 40, 0], "duration": 0.1}], "pushes.0.body",
         "no body 'pelvis' in robot 'icub'; valid: root_link, l_hip_1, "),
        ("pushes", [{"t": 1.0, "body": "head", "force": [0, 40, 0], "duration": 0.1}], "pushes.0.body",
         "r_elbow_1"),  # a URDF link that the simulated robot fuses into its parent (the chest)
    ],
)
def test_bad_fields_are_named(path: str, value: object, field: str, words: str) -> None:
    error = _refused(_mutated(path, value, delete=value is None))
    assert error.field == field, str(error)
    assert words in error.message, str(error)


def test_line_numbers_point_at_the_field() -> None:
    text = _yaml(VALID).replace("x: 1.0", "x: 3.0")
    error = _refused(text)
    line = next(i for i, l in enumerate(text.splitlines(), 1) if "x: 3.0" in l)
    assert error.line == line


def test_registered_backends_can_be_chosen() -> None:
    assert parse_scenario(_mutated("mpc", {"backend": "casadi-hpipm"})).overrides("mpc") == {"backend": "casadi-hpipm"}


def test_deep_nesting_refused() -> None:
    assert "nests too deeply" in _refused("a: " + "[" * 5000 + "]" * 5000).message


def test_crossing_fixed_steps_refused() -> None:
    data = dict(VALID, duration=30.0,
                reference={"kind": "steps", "count": 6, "length": 0.0, "duration": 1.3, "double_support": 0.5, "turn": 0.785},
                planner={"theta_max": 1.0})
    error = _refused(_yaml(data))
    assert error.field == "reference.turn" and "would cross" in error.message


def test_too_short_phases_refused() -> None:
    data = dict(VALID, reference={"kind": "steps", "count": 2, "length": 0.1, "duration": 1.0, "double_support": 0.004})
    assert _refused(_yaml(data)).field == "reference.double_support"


def test_duplicate_keys_refused() -> None:
    error = _refused(_yaml(VALID) + "duration: 12.0\n")
    assert "duplicate key 'duration'" in error.message


def test_alias_bomb_refused() -> None:
    bomb = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
        f"{c}: &{c} [{', '.join(['*' + p] * 9)}]\n" for p, c in zip("abcdefgh", "bcdefghi")
    )
    error = _refused(bomb)
    assert "too many aliases" in error.message


def test_steps_must_fit_in_duration() -> None:
    data = dict(VALID, reference={"kind": "steps", "count": 20, "length": 0.1, "duration": 1.3, "double_support": 0.5})
    error = _refused(_yaml(data))
    assert error.field == "reference.count"
    data["reference"]["double_support"] = 1.5
    error = _refused(_yaml(data))
    assert error.field == "reference.double_support" and "leaves a swing of -0.200 s, shorter than 0.05 s" in error.message


def test_load_scenario_file_problems(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="no such file"):
        load_scenario(tmp_path / "missing.yaml")
    with pytest.raises(ScenarioError, match="not a regular file"):
        load_scenario(tmp_path)
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"\xff\xfe\x00name")
    with pytest.raises(ScenarioError, match="UTF-8"):
        load_scenario(binary)


def test_schema_lists_the_contract_fields() -> None:
    schema = scenario_json_schema()
    assert {"name", "robot", "duration", "reference", "planner", "mpc", "controller", "pushes"} <= set(schema["properties"])
    assert set(schema["required"]) == {"name", "robot", "duration", "reference"}


# --------------------------------------------------------------------------------------------------------------------
# Property test: any mutation of a valid scenario is accepted or refused cleanly, never anything else.

_values = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-10**12, max_value=10**12),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=20),
    st.lists(st.integers(), max_size=3),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
)

_BASES = [
    VALID,
    {"name": "s", "robot": "icub", "duration": 20.0,
     "reference": {"kind": "steps", "count": 4, "length": 0.1, "duration": 1.3, "double_support": 0.6, "turn": 0.1},
     "planner": {"t_min": 1.2}, "pushes": [{"t": 3.0, "body": "chest", "force": [0.0, 30.0, 0.0], "duration": 0.1}]},
    {"name": "w", "robot": "icub", "duration": 20.0,
     "reference": {"kind": "waypoints", "points": [{"t": 0.0, "x": 0.1, "y": 0.0}, {"t": 9.0, "x": 1.0, "y": 0.5}]},
     "mpc": {"kind": "preview"}},
]


def _paths(node: object, prefix: tuple = ()) -> list[tuple]:
    out = [prefix] if prefix else []
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, prefix + (i,))
    return out


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(base=st.sampled_from(_BASES), data=st.data(), value=_values, action=st.sampled_from(["set", "delete", "add"]))
def test_mutated_scenarios_accept_or_refuse_cleanly(base: dict, data: st.DataObject, value: object, action: str) -> None:
    doc = copy.deepcopy(base)
    path = data.draw(st.sampled_from(_paths(doc)))
    parent = doc
    for key in path[:-1]:
        parent = parent[key]
    last = path[-1]
    if action == "delete":
        del parent[last]
    elif action == "add" and isinstance(parent, dict):
        parent[str(data.draw(st.text(min_size=1, max_size=8)))] = value
    else:
        parent[last] = value
    try:
        text = yaml.safe_dump(doc, sort_keys=False, allow_unicode=True)
    except yaml.YAMLError:
        return
    try:
        scenario = parse_scenario(text, "mutant.yaml")
    except ScenarioError as exc:
        assert str(exc).startswith("mutant.yaml") and exc.message
        return
    assert scenario.duration > 0 and math.isfinite(scenario.duration)


@settings(max_examples=200, deadline=None)
@given(text=st.text(max_size=200))
def test_arbitrary_text_accepts_or_refuses_cleanly(text: str) -> None:
    try:
        parse_scenario(text, "noise.yaml")
    except ScenarioError:
        pass


def test_an_out_of_order_keyframe_is_pointed_at_on_its_own_line() -> None:
    text = _yaml(VALID).replace("t: 2.0", "t: 0.0")
    error = _refused(text)
    keyframe_lines = [i for i, line in enumerate(text.splitlines(), 1) if "- t:" in line]
    assert error.field == "reference.keyframes.1.t" and error.line == keyframe_lines[1]
    assert "t=0.0 s after t=0.0 s" in error.message


def test_json_schema_describes_every_parameter_with_its_unit() -> None:
    import dataclasses

    from wpgen.params import IkParams, MpcParams, PlannerParams

    definitions = scenario_json_schema()["$defs"]
    for cls, name in ((PlannerParams, "PlannerOverrides"), (MpcParams, "MpcOverrides"), (IkParams, "IkOverrides")):
        properties = definitions[name]["properties"]
        for f in dataclasses.fields(cls):
            assert properties[f.name]["description"] == f"{f.metadata['description']} [{f.metadata['unit']}]"


def test_params_field_names_is_gone() -> None:
    import wpgen.params

    assert not hasattr(wpgen.params, "field_names")
