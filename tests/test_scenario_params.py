"""One source per parameter (wpgen/params.py): the README's table and the stages' rules come from it."""

from __future__ import annotations

from pathlib import Path

import pytest

from wpgen.errors import InputError
from wpgen.estimation.params import EstimatorParams
from wpgen.mpc.rules import check_mpc_params
from wpgen.params import (
    ControllerParams,
    IkParams,
    MpcParams,
    PlannerParams,
    PlantParams,
    field_problems,
    parameter_table,
)
from wpgen.robot import read_robot_yaml
from wpgen.sim.plant_params import PlantParams as PlantModelParams
from wpgen.sim.sensor_params import SENSOR_PRESETS, SensorParams

README = (Path(__file__).parent.parent / "README.md").read_text(encoding="utf-8")


@pytest.mark.parametrize("cls, stage", [(PlannerParams, "planner"), (MpcParams, "mpc"), (IkParams, "ik"),
                                        (ControllerParams, "controller"), (PlantParams, "plant"),
                                        (SensorParams, "plant.sensor_params"), (PlantModelParams, "plant.params"),
                                        (EstimatorParams, "controller.estimator")])
def test_the_readme_table_is_the_declared_parameters(cls: type, stage: str) -> None:
    assert parameter_table(cls, stage) in README, f"regenerate the {stage} table: wpgen.params.parameter_table"


def test_the_plant_presets_are_the_sensor_model_presets() -> None:
    import dataclasses

    sensors = next(f for f in dataclasses.fields(PlantParams) if f.name == "sensors")
    assert sensors.metadata["choices"] == tuple(SENSOR_PRESETS)


def test_icub_does_not_repeat_the_stage_defaults() -> None:
    spec = read_robot_yaml("icub")
    assert spec["planner"] == {} and spec["mpc"] == {} and spec["ik"] == {} and spec["controller"] == {} and spec["plant"] == {}


def test_a_direct_caller_meets_the_declared_bounds() -> None:
    assert field_problems(PlannerParams(), "planner") == []
    assert field_problems(PlannerParams(switch_ratio=0.97), "planner") == [
        ("planner.switch_ratio", "0.97 must be <= 0.95")]
    with pytest.raises(InputError, match=r"mpc.com_height: 0.05 must be >= 0.1 \[m\]"):
        check_mpc_params(MpcParams(com_height=0.05))


@pytest.mark.parametrize("cls", [PlannerParams, MpcParams, IkParams, ControllerParams])
def test_every_parameter_is_read_by_the_code(cls: type) -> None:
    """A knob nothing reads would make a sweep over it a silent wrong answer (the WBC's com_kp / feet_kp were)."""
    import dataclasses
    import re

    package = Path(__file__).parent.parent / "wpgen"
    source = "\n".join(p.read_text(encoding="utf-8") for p in package.rglob("*.py") if p.name != "params.py")
    unread = [f.name for f in dataclasses.fields(cls) if not re.search(rf"\.{f.name}\b|[\"']{f.name}[\"']", source)]
    assert unread == [], f"{cls.__name__} fields nothing reads: {unread}"
