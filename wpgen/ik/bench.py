"""Benchmark of the whole-body IK alone, on a synthetic walk (behind ``wpgen bench``)."""

from __future__ import annotations

import time

from wpgen.ik.synthetic import synthetic_walk
from wpgen.ik.trajectory import solve_trajectory
from wpgen.params import IkParams, build_params
from wpgen.robot import Robot, load_robot
from wpgen.timing import Timings


def bench_ik(
    robot: Robot | None = None, *, steps: int = 100, turn: float = 0.05, params: IkParams | None = None
) -> dict:
    """Time :func:`solve_trajectory` per 10 ms sample on a synthetic walk.

    The default, 100 steps of 0.6 s single + 0.6 s double support, is a
    122 s walk (12 200 samples), the length of the issue's 120 s budget.

    Args:
        robot: The robot; iCub when None.
        steps: Steps of the synthetic walk [-].
        turn: Yaw change per step [rad].
        params: IK parameters; the robot's ``ik`` defaults when None.

    Returns:
        {"samples", "walk_s", "wall_s", "per_sample_ms": {p50, p95, max}, "iterations": {...},
        "residual_max": {...}} with times in [ms] / [s] and residuals in [m] / [rad].
    """
    robot = robot or load_robot("icub")
    params = params or build_params(IkParams, robot.defaults.get("ik", {}), where="ik")
    schedule, com = synthetic_walk(steps, turn=turn)
    timings = Timings()
    start = time.perf_counter()
    trajectory = solve_trajectory(robot, schedule, com, params, timings=timings)
    wall = time.perf_counter() - start
    summary = timings.summary()["ik"]
    return {
        "samples": len(schedule),
        "walk_s": float(schedule.t[-1] - schedule.t[0]),
        "wall_s": wall,
        "per_sample_ms": {key: summary[key] for key in ("p50", "p95", "max")},
        "iterations": trajectory.stats["iterations"],
        "residual_max": trajectory.stats["max"],
    }


__all__ = ["bench_ik"]
