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


def test_the_frontier_table_puts_each_mode_ideal_beside_icub() -> None:
    from wpgen.report.sensing import frontier_table

    row = {"folder": "f", "variants": 12, "met": 3, "fell": 6, "failed": 3, "com_rms": 0.0056, "landing_max": 0.005}
    data = {"rows": [{**row, "world": "icub", "mode": "torque", "speed": 0.198, "step": {"duration": 0.7, "length": 0.15}},
                     {**row, "world": "ideal", "mode": "torque", "speed": 0.396, "step": {"duration": 0.5, "length": 0.21}},
                     {**row, "world": "icub", "mode": "position", "speed": None, "step": None, "met": 0}]}
    rows = frontier_table(data).rows
    assert [(r[0], r[1], r[2]) for r in rows] == [("position", "icub", "none"), ("torque", "ideal", "0.396"),
                                                  ("torque", "icub", "0.198")]
    assert rows[1][3] == "0.21 m in 0.5 s"
