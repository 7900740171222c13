"""``wpgen bench mpc``: per-tick solve time of every QP backend on one walking problem.

The problem is a brisker, curved version of the paper's first experiment: fixed
14 cm steps of 0.9 s with 0.25 s of double support (the paper: 1.25 s and 0.65 s),
and the paper-era ZMP weight (500), so that the support-polygon constraints are
active on a share of the ticks.
The fast path runs the receding horizon once; its states give the sequence
of ticks (state, preview reference, polygons) that every backend then solves
in order, warm-starting from its own previous solution, so all backends see
exactly the same QPs. Each backend gets a wall-time budget: a slow one solves
only the first ticks (the ``ticks`` column says how many). The deviation of
each backend's ZMP prediction and first jerk from the fast path's checks
that they solve the same problem. The speed-up over IPOPT (the paper's
solver) is the ratio of median times on the ticks both solved.

This is a measurement, not a test: it never fails on a slow machine.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import numpy as np

from wpgen.mpc.backends import available_backends, make_backend
from wpgen.mpc.backends.base import MpcProblem, QpSolution, TickData
from wpgen.mpc.backends.condensed import UNCONSTRAINED
from wpgen.mpc.horizon import PreviewWindows
from wpgen.mpc.zmp_mpc import track_zmp
from wpgen.params import DT, MpcParams
from wpgen.planner.types import WalkPlan
from wpgen.robot import Robot, load_robot

TARGET_P50_MS = 0.3
"""Target median solve time of the default backend [ms] (issue 4)."""

TARGET_SPEEDUP = 50.0
"""Target speed-up of the default backend over IPOPT on the same ticks."""

PAPER_ZMP_WEIGHT = 500.0
"""The paper-era ZMP weight (walkingV2MPC.ini): the ZMP lags its reference and meets the polygon edges,
so the benchmark exercises the constrained QPs, not only the unconstrained optimum."""

STEP_DURATION = 0.9
"""Impact-to-impact duration of the benchmark walk's steps [s]."""

REFERENCE = "condensed"
"""The backend whose ticks and solutions the others are compared with."""


def benchmark_walk(seconds: float) -> tuple[WalkPlan, Robot, MpcParams]:
    """The benchmark walk planned for iCub; with the robot and its MPC parameters.

    Fixed 14 cm steps of 0.9 s (0.25 s double support) turning 0.1 rad each, as many as fit in
    `seconds` [s] with the lead-in, the closing step and the final stand.
    """
    from wpgen.planner import plan_walk
    from wpgen.scenario import parse_scenario, stage_params

    count = max(2, int((seconds - 4.0) / STEP_DURATION))
    text = f"""
name: bench_mpc
robot: icub
duration: {seconds}
reference: {{kind: steps, count: {count}, length: 0.14, duration: {STEP_DURATION}, double_support: 0.25, turn: 0.1}}
planner: {{t_min: {STEP_DURATION}, d_max: 0.2}}  # brisker than iCub's step limits (swings land 0.198 m away), on purpose
"""
    scenario = parse_scenario(text, "<bench mpc>")
    robot = load_robot(scenario.robot)
    params = stage_params(scenario, robot.defaults)
    plan = plan_walk(scenario.reference, scenario.duration, params["planner"], dt=DT)
    return plan, robot, dataclasses.replace(params["mpc"], zmp_weight=PAPER_ZMP_WEIGHT)


def _ticks(plan: WalkPlan, robot: Robot, params: MpcParams, problem: MpcProblem) -> list[TickData]:
    """The QP data of every tick of the fast path's receding-horizon run."""
    com = track_zmp(plan, dataclasses.replace(params, backend=REFERENCE), robot.soles)
    states = np.stack([com.com[:, :2], com.com_vel[:, :2], com.com_acc[:, :2]], axis=1)
    windows = PreviewWindows(plan, robot.soles, params.zmp_margin, problem.horizon, problem.dt)
    return [windows.tick(states[k], float(t)) for k, t in enumerate(plan.schedule.t[:-1])]


def _median(values: Any) -> float | None:
    """Median, or None (JSON null) for no values."""
    return float(np.percentile(values, 50)) if len(values) else None


def _run_backend(name: str, problem: MpcProblem, ticks: list[TickData], budget_s: float,
                 reference: list[QpSolution] | None) -> tuple[dict[str, Any], np.ndarray, list[QpSolution]]:
    """Solve the ticks in order until the budget [s] is spent; figures, times [ms] and solutions.

    ``active_p50_ms`` is the median over the ticks where the reference solution has an active edge.
    """
    start = time.perf_counter()
    backend = make_backend(name, problem)
    build_ms = (time.perf_counter() - start) * 1e3
    times, iterations, solutions = [], [], []
    failures, zmp_dev, jerk_dev = 0, 0.0, 0.0
    began = time.perf_counter()
    for k, tick in enumerate(ticks):
        t0 = time.perf_counter()
        solution = backend.solve(tick)
        times.append(time.perf_counter() - t0)
        solutions.append(solution)
        if not solution.solved:
            failures += 1
        else:
            if solution.iterations >= 0:
                iterations.append(solution.iterations)
            if reference is not None and reference[k].solved:
                zmp_dev = max(zmp_dev, float(np.abs(solution.zmp - reference[k].zmp).max()))
                jerk_dev = max(jerk_dev, float(np.abs(solution.jerk - reference[k].jerk).max()))
        if time.perf_counter() - began > budget_s:
            break
    ms = np.asarray(times) * 1e3
    active = np.array([s.status != UNCONSTRAINED for s in (reference or solutions)[: len(ms)]])
    figures = {
        "ticks": len(ms),
        "p50_ms": _median(ms),
        "p95_ms": float(np.percentile(ms, 95)),
        "max_ms": float(ms.max()),
        "active_ticks": int(active.sum()),
        "active_p50_ms": _median(ms[active]),
        "build_ms": build_ms,
        "iterations_p50": _median(iterations),
        "failures": failures,
        "zmp_dev_max_m": zmp_dev,
        "jerk0_dev_max": jerk_dev,
    }
    return figures, ms, solutions


def bench_mpc(
    horizon_samples: int = 100,
    seconds: float = 12.0,
    backends: list[str] | None = None,
    budget_s: float = 4.0,
) -> dict[str, Any]:
    """Time every backend on the same walking problem (see the module docstring).

    Args:
        horizon_samples: N, preview samples (the paper's 100 = 1 s).
        seconds: Length of the benchmark walk [s] (one tick per 10 ms).
        backends: Names to time (default: every available backend; the fast path always runs first).
        budget_s: Wall time each backend may spend on ticks [s].

    Returns:
        ``problem`` and ``backends`` figures, ``speedup_vs_ipopt`` per backend, ``target`` and a ``table``.
    """
    plan, robot, params = benchmark_walk(seconds)
    params = dataclasses.replace(params, horizon_samples=horizon_samples)
    problem = MpcProblem.from_params(params, DT)
    ticks = _ticks(plan, robot, params, problem)
    names = backends or available_backends()
    names = [REFERENCE] + [n for n in names if n != REFERENCE]
    figures: dict[str, dict[str, Any]] = {}
    times: dict[str, np.ndarray] = {}
    reference = None
    for name in names:
        figures[name], times[name], solutions = _run_backend(name, problem, ticks, budget_s, reference)
        if reference is None:
            reference = solutions
    speedup = {}
    if "ipopt" in times:
        for name, ms in times.items():
            m = min(len(ms), len(times["ipopt"]))
            speedup[name] = float(np.median(times["ipopt"][:m]) / np.median(ms[:m]))
    fast = figures[REFERENCE]
    active = sum(1 for s in (reference or []) if s.status != UNCONSTRAINED) / max(len(ticks), 1)
    table: list[list[Any]] = [["backend", "ticks", "p50 ms", "p95 ms", "max ms", "p50 ms (active)", "iters p50",
                               "fails", "ZMP dev [m]", "x IPOPT"]]
    for name in names:
        f = figures[name]
        table.append([name, f["ticks"], f["p50_ms"], f["p95_ms"], f["max_ms"], f["active_p50_ms"],
                      f["iterations_p50"], f["failures"], f["zmp_dev_max_m"], speedup.get(name)])
    return {
        "problem": {
            "walk_s": seconds,
            "ticks": len(ticks),
            "horizon_samples": horizon_samples,
            "ticks_with_active_constraints": active,
            "condensed_variables": 3 * horizon_samples,
            "multiple_shooting_variables": 10 * horizon_samples + 7,
            "budget_s": budget_s,
        },
        "backends": figures,
        "speedup_vs_ipopt": speedup,
        "target": {
            "p50_ms": TARGET_P50_MS,
            "speedup": TARGET_SPEEDUP,
            "p50_met": fast["p50_ms"] <= TARGET_P50_MS,
            "speedup_met": speedup.get(REFERENCE, 0.0) >= TARGET_SPEEDUP if speedup else None,
        },
        "table": table,
    }


__all__ = ["REFERENCE", "TARGET_P50_MS", "TARGET_SPEEDUP", "bench_mpc", "benchmark_walk"]
