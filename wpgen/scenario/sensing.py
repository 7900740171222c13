"""The command line's sensing and plant options over a scenario's (``--sensors``, ``--seed``, ``--delay``,
``--estimation``, ``--plant``)."""

from __future__ import annotations

from typing import Any

from wpgen.scenario.schema import Scenario


def with_sensing(scenario: Scenario, *, sensors: str | None = None, seed: int | None = None,
                 delay: float | None = None, estimation: str | None = None, plant: str | None = None) -> Scenario:
    """A copy of `scenario` with ``plant.sensors`` (preset name), ``plant.seed``, ``plant.preset`` (``plant``), ``controller.delay`` [ms] and
    ``controller.state_estimation`` set where given (None: the scenario's, or the robot's default).

    The values are the command line's, already checked against their choices and bounds; a delay that is not a
    whole number of command periods is refused when the simulation starts (``controller.delay``).
    """
    section: dict[str, Any] = {k: v for k, v in (("sensors", sensors), ("seed", seed), ("preset", plant))
                               if v is not None}
    controller: dict[str, Any] = {k: v for k, v in (("delay", delay), ("state_estimation", estimation)) if v is not None}
    if not section and not controller:
        return scenario
    sections: Any = (scenario.plant, scenario.controller)  # pydantic models made at import (schema.py)
    return scenario.model_copy(update={"plant": sections[0].model_copy(update=section),
                                       "controller": sections[1].model_copy(update=controller)})


def sensing_text(scenario: Scenario) -> str:
    """The world a run of `scenario` is in, in a line (:func:`wpgen.params.world_text`: sensors, estimation, delay,
    plant), from its own keys and its robot's defaults."""
    from wpgen.params import world_text
    from wpgen.robot import read_robot_yaml
    from wpgen.scenario.validation import stage_params

    params = stage_params(scenario, read_robot_yaml(scenario.robot))
    return world_text(params["controller"], params["plant"])


__all__ = ["sensing_text", "with_sensing"]
