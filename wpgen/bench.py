"""Benchmarks behind `wpgen bench`: speed and memory of each stage and end to end.

These are measurements, not tests: they print tables (or JSON) and never fail
on a slow machine. Targets (issues 3-5, this 2-core machine): planner < 0.5 s
for a 120 s joystick walk; MPC p50 <= 0.3 ms per 10 ms step and >= 50x faster
than IPOPT; IK p50 <= 1 ms per sample; a 120 s walk end to end <= 6 s with
peak RSS < 1.5 GB.
"""

from __future__ import annotations

import resource
import time
from typing import Any

from rich.console import Console
from rich.table import Table

TARGETS = ("planner", "mpc", "ik", "plan")


def bench_plan(duration: float = 120.0) -> dict[str, Any]:
    """End-to-end `wpgen plan` of a long joystick walk (turning both ways, stop and go)."""
    from wpgen.pipeline import plan_scenario
    from wpgen.scenario import parse_scenario

    text = f"""
name: bench_plan
robot: icub
duration: {duration}
reference:
  kind: joystick
  keyframes:
    - {{t: 0.0, x: 0.0, y: 0.0}}
    - {{t: 2.0, x: 1.0, y: 0.0}}
    - {{t: {0.3 * duration:.2f}, x: 1.0, y: 0.5}}
    - {{t: {0.5 * duration:.2f}, x: 0.6, y: -0.5}}
    - {{t: {0.7 * duration:.2f}, x: 1.0, y: 0.0}}
    - {{t: {0.85 * duration:.2f}, x: 0.0, y: 0.0}}
"""
    scenario = parse_scenario(text, "<bench>")
    start = time.perf_counter()
    result = plan_scenario(scenario)
    wall = time.perf_counter() - start
    summary = result.timings.summary()
    rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return {
        "duration_s": duration,
        "wall_s": wall,
        "real_time_factor": duration / wall,
        "peak_rss_mb": rss_mb,
        "samples": len(result.plan.schedule),
        "steps": sum(1 for f in result.plan.footholds if f.impact_time > 0),
        "stages_ms": {k: v for k, v in summary.items()},
    }


def run(target: str, *, duration: float = 120.0, progress: Console | None = None) -> dict[str, Any]:
    """Run one benchmark (or all) and return its figures."""
    targets = TARGETS if target == "all" else (target,)
    results: dict[str, Any] = {}
    for name in targets:
        if progress is not None:
            progress.print(f"benchmark {name} ...")
        if name == "planner":
            from wpgen.planner.bench import bench_planner

            results[name] = bench_planner(duration=duration)
        elif name == "mpc":
            from wpgen.mpc.bench import bench_mpc

            results[name] = bench_mpc()
        elif name == "ik":
            from wpgen.ik.bench import bench_ik

            results[name] = bench_ik()
        elif name == "plan":
            results[name] = bench_plan(duration=duration)
    return results


def _rows(prefix: str, value: Any) -> list[tuple[str, str]]:
    if isinstance(value, dict):
        rows: list[tuple[str, str]] = []
        for key, sub in value.items():
            rows.extend(_rows(f"{prefix}.{key}" if prefix else str(key), sub))
        return rows
    if isinstance(value, float):
        return [(prefix, f"{value:.4g}")]
    return [(prefix, str(value))]


def print_tables(results: dict[str, Any], console: Console) -> None:
    """One table per benchmark; nested figures are flattened to dotted names."""
    for name, figures in results.items():
        table_rows = figures.pop("table", None) if isinstance(figures, dict) else None
        if table_rows:
            table = Table(title=f"wpgen bench {name}")
            for column in table_rows[0]:
                table.add_column(str(column))
            for row in table_rows[1:]:
                table.add_row(*[f"{c:.4g}" if isinstance(c, float) else str(c) for c in row])
            console.print(table)
        table = Table(title=f"wpgen bench {name}: figures")
        table.add_column("figure")
        table.add_column("value", justify="right")
        for key, value in _rows("", figures):
            table.add_row(key, value)
        console.print(table)


__all__ = ["TARGETS", "bench_plan", "print_tables", "run"]
