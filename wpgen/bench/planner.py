"""Benchmark of the footstep planner (`wpgen bench planner`): a long joystick walk, planned end to end.

Target (issue 3): a 120 s joystick scenario plans (footholds and interpolation) in under 0.5 s
on the project's 2-core machine. The same walk (:func:`bench_scenario`) is the one the IK and
end-to-end benchmarks run.
"""

from __future__ import annotations

import json
import time
from typing import Any

import numpy as np

from wpgen.params import DT
from wpgen.planner.receding import plan_walk
from wpgen.robot import read_robot_yaml
from wpgen.scenario import Scenario, parse_scenario, stage_params
from wpgen.timing import Timings

PROFILE = (
    (0.0, 0.0, 0.0),
    (0.05, 1.0, 0.0),
    (0.25, 1.0, 0.0),
    (0.3, 0.6, -0.5),
    (0.45, 0.6, -0.5),
    (0.5, 0.0, 0.0),
    (0.55, 0.0, 0.0),
    (0.6, 0.4, 0.8),
    (0.75, -0.5, 0.0),
    (0.85, 1.0, 0.3),
    (0.95, 0.0, 0.0),
)
"""Joystick keyframes (share of the duration, x, y): full press, turns both ways, a stop, backwards, slow."""

PROFILE_MIN_DURATION = 20.0
"""Shortest walk [s] the stop-and-go profile is stretched over; a shorter one is a full press straight
ahead, the only profile that steps at all before the final stand (two steps in 5 s)."""


def bench_scenario(duration: float) -> "Scenario":
    """The benchmark joystick walk of `duration` [s] on iCub, validated like a scenario file."""

    profile = PROFILE if duration >= PROFILE_MIN_DURATION else ((0.0, 1.0, 0.0),)
    keyframes = [{"t": round(share * duration, 3), "x": x, "y": y} for share, x, y in profile]
    text = json.dumps({"name": "bench", "robot": "icub", "duration": duration,
                       "reference": {"kind": "joystick", "keyframes": keyframes}})
    return parse_scenario(text, "<bench>")


def bench_planner(duration: float = 120.0, repeats: int = 3) -> dict[str, Any]:
    """Plan the benchmark joystick walk `repeats` times with the iCub defaults.

    Returns:
        ``wall_s`` (best of the repeats) and ``wall_s_median`` [s], ``duration`` [s], ``steps``,
        ``replans``, ``per_replan_ms`` (median and max over the replans of the best run) and ``target_s``.
    """

    scenario = bench_scenario(duration)
    params = stage_params(scenario, read_robot_yaml(scenario.robot))["planner"]
    walls, plans, timings = [], [], []
    for _ in range(max(1, repeats)):
        timings.append(Timings())
        started = time.perf_counter()
        plans.append(plan_walk(scenario.reference, duration, params, dt=DT, timings=timings[-1]))
        walls.append(time.perf_counter() - started)
    best = int(np.argmin(walls))
    plan = plans[best]
    per_replan = timings[best].summary()["planner"]
    return {
        "duration": duration,
        "wall_s": float(walls[best]),
        "wall_s_median": float(np.median(walls)),
        "target_s": 0.5 * duration / 120.0,
        "steps": int(plan.stats["steps"]),
        "replans": int(plan.stats["replans"]),
        "per_replan_ms": {"p50": per_replan["p50"], "max": per_replan["max"]},
    }


__all__ = ["PROFILE", "PROFILE_MIN_DURATION", "bench_planner", "bench_scenario"]
