"""Benchmarks behind `wpgen bench`: speed and memory of each stage and end to end.

These are measurements, not tests: they print tables (or JSON) and never fail
on a slow machine. ``sim`` (:mod:`wpgen.bench.sim`): the closed loop's tick over its physics, per mode and
sensor preset, in one run (issue 17: <= 2.0 position, <= 4.0 torque, icub <= 15 % over ideal). Targets (issues 3-5, this 2-core machine): planner < 0.5 s
for a 120 s joystick walk; MPC p50 <= 0.3 ms per 10 ms step and >= 50x faster
than IPOPT; IK p50 <= 1 ms per sample; a 120 s walk end to end <= 6 s with
peak RSS < 1.5 GB.

The planner, IK and end-to-end benchmarks run the same joystick walk
(:func:`wpgen.bench.planner.bench_scenario`); the MPC benchmark a fixed-step
walk that every QP backend solves tick by tick (:mod:`wpgen.bench.mpc`).
"""

from __future__ import annotations

import resource
import time
from typing import Any, Callable

from rich.console import Console
from rich.table import Table

MIN_DURATION = 5.0
"""Shortest benchmark walk [s]: the shortest joystick walk that steps before its final stand."""

DEFAULT_DURATION = {"planner": 120.0, "mpc": 8.0, "ik": 120.0, "plan": 120.0, "sim": 10.0}
"""Walk length [s] of each benchmark when none is given (the MPC's slow reference solvers solve every tick; sim:
the first 10 s of its scenario, run six times)."""

TARGETS = tuple(DEFAULT_DURATION)

NOTHING_MEASURED = "the walk took no step: nothing meaningful was measured"


def bench_plan(duration: float = 120.0) -> dict[str, Any]:
    """End-to-end `wpgen plan` (planner, MPC, IK) of the benchmark joystick walk of `duration` [s].

    ``peak_rss_mb`` is the peak of the whole process so far (``wpgen bench`` runs this in a fresh one).
    """
    from wpgen.bench.planner import bench_scenario
    from wpgen.pipeline import plan_scenario

    scenario = bench_scenario(duration)
    start = time.perf_counter()
    result = plan_scenario(scenario)
    wall = time.perf_counter() - start
    rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return {
        "duration_s": duration,
        "wall_s": wall,
        "real_time_factor": duration / wall,
        "peak_rss_mb": rss_mb,
        "samples": len(result.plan.schedule),
        "steps": int(result.plan.stats["steps"]),
        "stages_ms": result.timings.summary(),
    }


def _bench_planner(duration: float, log: Callable[[str], None]) -> dict[str, Any]:
    from wpgen.bench.planner import bench_planner

    return bench_planner(duration=duration)


def _bench_mpc(duration: float, log: Callable[[str], None]) -> dict[str, Any]:
    from wpgen.bench.mpc import bench_mpc

    return bench_mpc(duration, log=log)


def _bench_ik(duration: float, log: Callable[[str], None]) -> dict[str, Any]:
    from wpgen.bench.ik import bench_ik

    return bench_ik(duration)


def _bench_plan(duration: float, log: Callable[[str], None]) -> dict[str, Any]:
    """:func:`bench_plan` in a fresh interpreter: its peak RSS is that of a `wpgen plan`, not of the benchmarks before."""
    import multiprocessing

    with multiprocessing.get_context("spawn").Pool(1) as pool:
        return pool.apply(bench_plan, (duration,))


def _bench_sim(duration: float, log: Callable[[str], None], scenario: str | None = None) -> dict[str, Any]:
    from wpgen.bench.sim import bench_sim

    return bench_sim(duration, scenario, log=log)


BENCHMARKS: dict[str, Callable[..., dict[str, Any]]] = {
    "planner": _bench_planner,
    "mpc": _bench_mpc,
    "ik": _bench_ik,
    "plan": _bench_plan,
    "sim": _bench_sim,
}
"""Benchmark name -> function of (walk duration [s], log line callback) returning its figures."""


def run(
    target: str,
    *,
    duration: float | None = None,
    log: Callable[[str], None] | None = None,
    on_result: Callable[[str, dict[str, Any]], None] | None = None,
    scenario: str | None = None,
) -> dict[str, Any]:
    """Run one benchmark (or ``all``, in turn) and return the figures of each.

    Args:
        target: A name of :data:`TARGETS` or ``all``.
        duration: Walk length of every benchmark [s] (at least :data:`MIN_DURATION`); default
            :data:`DEFAULT_DURATION`.
        log: Called with progress lines.
        on_result: Called with (name, figures) as each benchmark ends, before the next starts.
        scenario: The scenario file of ``sim`` (default ``scenarios/turn_right.yaml``); the others ignore it.

    Returns:
        {name: figures}; a benchmark whose walk took no step has a ``warning``.
    """
    if duration is not None and duration < MIN_DURATION:
        raise ValueError(f"benchmark walks last at least {MIN_DURATION:g} s, not {duration:g} s")
    say = log or (lambda line: None)
    results: dict[str, Any] = {}
    for name in TARGETS if target == "all" else (target,):
        seconds = DEFAULT_DURATION[name] if duration is None else duration
        say(f"benchmark {name} ({seconds:g} s walk) ...")
        figures = BENCHMARKS[name](seconds, say, scenario=scenario) if name == "sim" and scenario is not None \
            else BENCHMARKS[name](seconds, say)
        if figures.get("steps", figures.get("problem", {}).get("steps")) == 0:
            figures["warning"] = NOTHING_MEASURED
        results[name] = figures
        if on_result is not None:
            on_result(name, figures)
    return results


def _rows(prefix: str, value: Any) -> list[tuple[str, str]]:
    if isinstance(value, dict):
        rows: list[tuple[str, str]] = []
        for key, sub in value.items():
            rows.extend(_rows(f"{prefix}.{key}" if prefix else str(key), sub))
        return rows
    return [(prefix, _cell(value))]


def _cell(value: Any) -> str:
    if value is None:
        return "-"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def print_tables(results: dict[str, Any], console: Console) -> None:
    """Per benchmark: its ``tables`` (title -> rows, the first row the header), then its other figures
    flattened to dotted names (except ``backends`` and ``runs`` entries, which the tables show)."""
    for name, figures in results.items():
        for title, rows in figures.get("tables", {}).items():
            table = Table(title=f"wpgen bench {name}: {title}")
            for column in rows[0]:
                table.add_column(str(column))
            for row in rows[1:]:
                table.add_row(*[_cell(c) for c in row])
            console.print(table)
        table = Table(title=f"wpgen bench {name}: figures")
        table.add_column("figure")
        table.add_column("value", justify="right")
        rest = {key: value for key, value in figures.items() if key != "tables"}
        for key, value in _rows("", rest):
            if ".backends." not in key and not key.startswith("runs."):
                table.add_row(key, value)
        console.print(table)


__all__ = ["BENCHMARKS", "DEFAULT_DURATION", "MIN_DURATION", "NOTHING_MEASURED", "TARGETS", "bench_plan",
           "print_tables", "run"]
