"""Benchmark of the whole-body IK alone (behind ``wpgen bench ik``), on a real plan.

The walk is the planner benchmark's joystick walk (:func:`wpgen.bench.planner.bench_scenario`),
planned and balanced by the footstep planner and the ZMP MPC; only the IK is timed.
"""

from __future__ import annotations

import time
from typing import Any

from wpgen.ik.trajectory import solve_trajectory
from wpgen.params import DT
from wpgen.robot import load_robot
from wpgen.scenario import stage_params
from wpgen.timing import Timings


def bench_ik(duration: float = 120.0) -> dict[str, Any]:
    """Time :func:`solve_trajectory` per 10 ms sample on the benchmark walk of `duration` [s].

    Returns:
        {"samples", "walk_s", "steps", "wall_s", "per_sample_ms": {p50, p95, max}, "iterations": {...},
        "residual_max": {...}} with times in [ms] / [s] and residuals in [m] / [rad].
    """
    from wpgen.bench.planner import bench_scenario
    from wpgen.mpc import track_zmp
    from wpgen.planner import plan_walk

    scenario = bench_scenario(duration)
    robot = load_robot(scenario.robot)
    params = stage_params(scenario, robot.defaults)
    plan = plan_walk(scenario.reference, scenario.duration, params["planner"], dt=DT)
    com = track_zmp(plan, params["mpc"], robot.soles, dt=DT)
    timings = Timings()
    start = time.perf_counter()
    trajectory = solve_trajectory(robot, plan.schedule, com, params["ik"], timings=timings)
    wall = time.perf_counter() - start
    summary = timings.summary()["ik"]
    return {
        "samples": len(plan.schedule),
        "walk_s": float(plan.schedule.t[-1] - plan.schedule.t[0]),
        "steps": int(plan.stats["steps"]),
        "wall_s": wall,
        "per_sample_ms": {key: summary[key] for key in ("p50", "p95", "max")},
        "iterations": trajectory.stats["iterations"],
        "residual_max": trajectory.stats["max"],
    }


__all__ = ["bench_ik"]
