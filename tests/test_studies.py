"""The studies' tables the report draws from reports/*/ JSON: what counts as a walk."""

from __future__ import annotations

from wpgen.report.sensing import step_table


def _row(world: str, duration: float, com_rms: float, fell: bool = False) -> dict:
    return {"world": world, "mode": "position", "duration": duration, "fell": fell, "failure": None,
            "com_rms": com_rms, "landing_max": 0.002}


def test_a_robot_that_stands_but_stopped_walking_is_not_a_walk() -> None:
    """0.4 s under icub: no fall, but the CoM 0.46 m RMS from its walk (it marched in place): the fastest walk is
    0.5 s, the first that did not walk 0.4 s; the 1 cm column takes the fastest within 10 mm."""
    data = {"worlds": {"ideal": {}, "icub": {}}, "results": [
        _row("ideal", 0.5, 0.0006), _row("ideal", 0.4, 0.0008),
        _row("icub", 0.6, 0.004), _row("icub", 0.5, 0.032), _row("icub", 0.4, 0.46)]}
    rows = {r[1]: r for r in step_table(data).rows}
    assert rows["ideal"][2] == "0.4" and rows["ideal"][6] == "none"
    assert rows["icub"][2] == "0.5" and rows["icub"][5] == "0.6" and rows["icub"][6] == "0.4"
