"""The default world (issue 17, "Defaults"): the iCub walks on iCub-like sensing by default (the sensors, the
floating-base estimator, a 10 ms delay), the ideal world is one flag away, Talos and the G1 (no iCub sensor
frames) stay ideal, and the studies measured in the ideal world name it."""

from __future__ import annotations

from pathlib import Path

import pytest

from wpgen.params import DELAY_BY_SENSORS, controller_delay
from wpgen.robot import read_robot_yaml
from wpgen.scenario import load_scenario, stage_params
from wpgen.scenario.sensing import sensing_text, with_sensing
from wpgen.sweep.spec import load_sweep

ROOT = Path(__file__).resolve().parent.parent


def world(scenario) -> tuple[str, float]:
    params = stage_params(scenario, read_robot_yaml(scenario.robot))
    return params["plant"].sensors, controller_delay(params["controller"], params["plant"])


def test_the_icub_walks_on_icub_sensing_by_default() -> None:
    scenario = load_scenario(ROOT / "scenarios" / "straight.yaml")
    assert world(scenario) == ("icub", 10.0)
    assert sensing_text(scenario) == "sensors icub (seed 0), estimated, 10 ms delay, plant ideal"


def test_the_ideal_world_is_one_flag_away() -> None:
    scenario = with_sensing(load_scenario(ROOT / "scenarios" / "straight.yaml"), sensors="ideal")
    assert world(scenario) == ("ideal", 0.0)
    assert sensing_text(scenario) == "sensors ideal, ground_truth, 0 ms delay, plant ideal"


def test_a_delay_that_is_set_is_kept_in_either_world() -> None:
    base = load_scenario(ROOT / "scenarios" / "straight.yaml")
    assert world(with_sensing(base, sensors="ideal", delay=20.0)) == ("ideal", 20.0)
    assert world(with_sensing(base, delay=0.0)) == ("icub", 0.0)
    assert DELAY_BY_SENSORS == {"ideal": 0.0, "icub": 10.0}


@pytest.mark.parametrize("name", ["talos_straight", "g1_turn"])
def test_robots_without_icub_sensor_frames_stay_ideal(name: str) -> None:
    assert world(load_scenario(ROOT / "scenarios" / "robots" / f"{name}.yaml")) == ("ideal", 0.0)


IDEAL_STUDIES = ["push_campaign", "push_campaign_edge", "push_campaign_foot_damping", "push_frontal",
                 "push_gains_position", "push_gains_position_frontal", "push_gains_torque", "push_gains_torque_frontal",
                 "push_lateral", "robustness_matrix", "robustness_reduced", "robustness_reduced_turn", "speed_position",
                 "speed_torque", "timing_qp_torque", "timing_torque", "tracking_square", "tracking_zigzag"]


@pytest.mark.parametrize("name", IDEAL_STUDIES)
def test_the_studies_of_the_ideal_world_name_it(name: str) -> None:
    """The sweep files measured before the default changed keep their world (plant.sensors ideal in their set);
    a case that turns the sensors on keeps the delay it was measured with (none) unless it names one."""
    spec, _ = load_sweep(ROOT / "scenarios" / "sweeps" / f"{name}.yaml")
    assert spec.set.get("plant.sensors") == "ideal"
    for case in spec.cases:
        if case.set.get("plant.sensors") == "icub":
            assert "controller.delay" in case.set, case.label
