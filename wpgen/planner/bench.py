"""Benchmark of the footstep planner (`wpgen bench planner`): a long joystick walk, planned end to end.

Target (issue 3): a 120 s joystick scenario plans (footholds and interpolation) in under 0.5 s
on the project's 2-core machine.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from wpgen.params import DT, PlannerParams, build_params
from wpgen.planner.receding import plan_walk
from wpgen.robot import read_robot_yaml
from wpgen.planner.references import Joystick, Keyframe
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


def bench_reference(duration: float) -> Joystick:
    """The benchmark's joystick profile stretched over `duration` [s]."""
    return Joystick(tuple(Keyframe(share * duration, x, y) for share, x, y in PROFILE))


def bench_planner(duration: float = 120.0, repeats: int = 3) -> dict[str, Any]:
    """Plan the benchmark joystick walk `repeats` times with the iCub defaults.

    Returns:
        ``wall_s`` (best of the repeats) and ``wall_s_median`` [s], ``duration`` [s], ``steps``,
        ``replans``, ``per_replan_ms`` (median and max over the replans of the best run) and ``target_s``.
    """
    params = build_params(PlannerParams, read_robot_yaml("icub").get("planner", {}), where="planner")
    reference = bench_reference(duration)
    walls, plans, timings = [], [], []
    for _ in range(max(1, repeats)):
        timings.append(Timings())
        started = time.perf_counter()
        plans.append(plan_walk(reference, duration, params, dt=DT, timings=timings[-1]))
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


__all__ = ["PROFILE", "bench_planner", "bench_reference"]
