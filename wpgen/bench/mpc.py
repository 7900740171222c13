"""``wpgen bench mpc``: per-tick solve time of every QP backend on one walking problem.

The problem is a brisker, curved version of the paper's first experiment: fixed
14 cm steps of 0.9 s with 0.25 s of double support turning 0.1 rad each (the
paper: 1.25 s and 0.65 s, straight). It is solved at two ZMP weights: the
shipped one (5e4), with which the ZMP tracks its reference so closely that few
ticks meet the support-polygon edges, and the paper-era 500, with which most do.

At each weight the fast path runs the receding horizon once; its states give
the ticks (state, preview reference, polygons) of the whole walk, which every
backend then solves in order, so all backends see exactly the same QPs. The
``formulation`` column says which QP a backend solves (the condensed one or the
paper's multiple shooting) and whether it warm-starts from its previous
solution. A backend whose mean time per tick exceeds ``tick_limit_s`` is
stopped and listed without figures. The figures of the others are all taken on
the same ticks, those every one of them solved: failures are counted and
excluded. The share of constrained ticks (an active edge in the fast path's
solution) is given for those ticks. The deviation of each backend's ZMP
prediction from the fast path's checks that they solve the same problem. The
speed-up over IPOPT (the paper's solver) is the ratio of the medians.

This is a measurement, not a test: it never fails on a slow machine.
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any, Callable, Iterator

import numpy as np

from wpgen.mpc.backends import available_backends, make_backend
from wpgen.mpc.backends.base import Backend, MpcProblem, TickData
from wpgen.mpc.backends.condensed import UNCONSTRAINED, CondensedBackend
from wpgen.mpc.horizon import PreviewWindows
from wpgen.mpc.zmp_mpc import track_zmp
from wpgen.params import DT, MpcParams
from wpgen.planner import plan_walk
from wpgen.planner.types import WalkPlan
from wpgen.robot import Robot, load_robot
from wpgen.scenario import parse_scenario, stage_params

TARGET_P50_MS = 0.3
"""Target median solve time of the default backend [ms] (issue 4)."""

TARGET_SPEEDUP = 50.0
"""Target speed-up of the default backend over IPOPT on the same ticks."""

PAPER_ZMP_WEIGHT = 500.0
"""The paper-era ZMP weight (walkingV2MPC.ini): the ZMP lags its reference and meets the polygon edges,
so the benchmark exercises the constrained QPs, not only the unconstrained optimum."""

STEP_DURATION = 0.9
"""Impact-to-impact duration of the benchmark walk's steps [s]."""

TICK_LIMIT_S = 1.0
"""Mean time per tick [s] above which a backend is stopped (qpOASES through casadi takes seconds)."""

REFERENCE = "condensed"
"""The backend whose ticks and solutions the others are compared with."""


def benchmark_walk(seconds: float) -> tuple[WalkPlan, Robot, MpcParams]:
    """The benchmark walk planned for iCub; with the robot and its shipped MPC parameters.

    Fixed 14 cm steps of 0.9 s (0.25 s double support) turning 0.1 rad each, as many as fit in
    `seconds` [s] (at least 4.5) with the lead-in, the closing step and the final stand.
    """

    count = max(1, int((seconds - 4.0) / STEP_DURATION))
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
    return plan, robot, params["mpc"]


class Ticks:
    """The QP data of every tick of the fast path's receding-horizon run, built anew at each pass
    (a long walk has too many ticks to keep their previews)."""

    def __init__(self, plan: WalkPlan, robot: Robot, params: MpcParams, problem: MpcProblem,
                 max_ticks: int | None = None) -> None:
        com = track_zmp(plan, dataclasses.replace(params, backend=REFERENCE), robot.soles)
        self._states = np.stack([com.com[:, :2], com.com_vel[:, :2], com.com_acc[:, :2]], axis=1)
        self._times = plan.schedule.t[:-1][:max_ticks]
        self._windows = PreviewWindows(plan, robot.soles, params.zmp_margin, problem.horizon, problem.dt)

    def __len__(self) -> int:
        return len(self._times)

    def __iter__(self) -> Iterator[TickData]:
        return (self._windows.tick(self._states[k], float(t)) for k, t in enumerate(self._times))


def formulation(backend: Backend) -> str:
    """Which QP `backend` solves (condensed, or the paper's multiple shooting) and whether it warm-starts
    from its previous solution (warm) or not (cold)."""
    if isinstance(backend, CondensedBackend):
        return "condensed, warm"
    return "multi-shooting, " + ("warm" if getattr(backend, "warm_start", False) else "cold")


@dataclasses.dataclass(frozen=True, eq=False)
class BackendRun:
    """One backend's pass over the ticks; arrays have one entry per tick attempted (fewer than the
    ticks when stopped).

    Attributes:
        name: Backend name.
        formulation: See :func:`formulation`.
        build_ms: Time to build the backend [ms].
        ms: Solve time of each tick [ms].
        solved: The backend reported success.
        constrained: An active polygon edge in the solution (the fast path's statuses say so).
        iterations: Solver iterations, -1 where the solver does not report them.
        zmp_dev: Largest deviation of the predicted ZMP from the reference's [m] (NaN unless both solved).
        jerk_dev: Deviation of the first jerk from the reference's [m/s^3] (NaN unless both solved).
        stopped: Stopped for exceeding the mean time per tick.
    """

    name: str
    formulation: str
    build_ms: float
    ms: np.ndarray
    solved: np.ndarray
    constrained: np.ndarray
    iterations: np.ndarray
    zmp_dev: np.ndarray
    jerk_dev: np.ndarray
    stopped: bool


def run_backend(name: str, problem: MpcProblem, ticks: Ticks, tick_limit_s: float = TICK_LIMIT_S,
                reference: str | None = REFERENCE) -> BackendRun:
    """Solve the ticks in order; stop once the mean time per tick exceeds `tick_limit_s` [s].

    A second, untimed instance of the `reference` backend solves the same ticks alongside, for the deviations.
    """
    start = time.perf_counter()
    backend = make_backend(name, problem)
    build_ms = (time.perf_counter() - start) * 1e3
    twin = make_backend(reference, problem) if reference is not None else None
    seconds: list[float] = []
    rows: list[tuple[bool, bool, int, float, float]] = []
    for tick in ticks:
        t0 = time.perf_counter()
        solution = backend.solve(tick)
        seconds.append(time.perf_counter() - t0)
        zmp_dev = jerk_dev = 0.0
        if twin is not None:
            other = twin.solve(tick)
            both = solution.solved and other.solved
            zmp_dev = float(np.abs(solution.zmp - other.zmp).max()) if both else math.nan
            jerk_dev = float(np.abs(solution.jerk - other.jerk).max()) if both else math.nan
        rows.append((solution.solved, solution.status != UNCONSTRAINED, solution.iterations, zmp_dev, jerk_dev))
        if len(rows) < len(ticks) and sum(seconds) > tick_limit_s * len(seconds):
            break
    columns = [np.array(column) for column in zip(*rows)]
    solved, constrained, iterations, zmp_devs, jerk_devs = columns
    return BackendRun(name, formulation(backend), build_ms, np.asarray(seconds) * 1e3, solved.astype(bool),
                      constrained.astype(bool), iterations.astype(int), zmp_devs.astype(float),
                      jerk_devs.astype(float), stopped=len(rows) < len(ticks))


def _median(values: Any) -> float | None:
    """Median, or None (JSON null) for no values."""
    return float(np.median(values)) if len(values) else None


def _run_figures(run: BackendRun, common: np.ndarray, constrained: np.ndarray) -> dict[str, Any]:
    """Figures of a completed run on the `common` ticks (boolean mask over all ticks)."""
    ms, iterations = run.ms[common], run.iterations[common]
    return {
        "formulation": run.formulation,
        "failures": int((~run.solved).sum()),
        "p50_ms": _median(ms),
        "p95_ms": float(np.percentile(ms, 95)) if ms.size else None,
        "max_ms": float(ms.max()) if ms.size else None,
        "constrained_p50_ms": _median(ms[constrained]),
        "iterations_p50": _median(iterations[iterations >= 0]),
        "zmp_dev_max_m": float(run.zmp_dev[common].max(initial=0.0)),
        "jerk0_dev_max": float(run.jerk_dev[common].max(initial=0.0)),
        "build_ms": run.build_ms,
    }


def compare(runs: list[BackendRun]) -> dict[str, Any]:
    """Figures of every run on the same ticks; the first run is the reference (the fast path).

    Returns:
        ``ticks`` (all), ``ticks_compared`` (those every completed run solved), ``constrained_share``
        (of the compared ticks), ``backends`` (figures of completed runs), ``stopped`` (name -> ticks
        attempted and mean time) and ``speedup_vs_ipopt`` (ratio of the medians, when IPOPT completed).
    """
    done = [r for r in runs if not r.stopped]
    common = np.logical_and.reduce([r.solved for r in done])
    constrained = runs[0].constrained[common]
    figures = {r.name: _run_figures(r, common, constrained) for r in done}
    ipopt = figures.get("ipopt", {}).get("p50_ms")
    speedup = {name: ipopt / f["p50_ms"] for name, f in figures.items() if ipopt and f["p50_ms"]}
    return {
        "ticks": len(runs[0].ms),
        "ticks_compared": int(common.sum()),
        "constrained_share": float(constrained.mean()) if constrained.size else 0.0,
        "backends": figures,
        "stopped": {r.name: {"formulation": r.formulation, "ticks_attempted": len(r.ms),
                             "mean_ms": float(r.ms.mean())} for r in runs if r.stopped},
        "speedup_vs_ipopt": speedup,
    }


TABLE_HEADER = ["backend", "formulation", "fails", "p50 ms", "p95 ms", "max ms", "p50 ms (constrained)",
                "iters p50", "ZMP dev [m]", "x IPOPT"]


def _table(result: dict[str, Any]) -> list[list[Any]]:
    """The table of :func:`compare`'s result: completed backends, then the stopped ones."""
    rows: list[list[Any]] = [TABLE_HEADER]
    for name, f in result["backends"].items():
        rows.append([name, f["formulation"], f["failures"], f["p50_ms"], f["p95_ms"], f["max_ms"],
                     f["constrained_p50_ms"], f["iterations_p50"], f["zmp_dev_max_m"],
                     result["speedup_vs_ipopt"].get(name)])
    for name, f in result["stopped"].items():
        rows.append([name, f["formulation"], "-", f"stopped: {f['mean_ms']:.0f} ms/tick"]
                    + ["-"] * (len(TABLE_HEADER) - 4))
    return rows


def bench_mpc(
    seconds: float = 8.0,
    *,
    zmp_weights: tuple[float, ...] | None = None,
    backends: list[str] | None = None,
    max_ticks: int | None = None,
    tick_limit_s: float = TICK_LIMIT_S,
    horizon_samples: int = 100,
    log: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Time every backend on the same walking problem (see the module docstring).

    Args:
        seconds: Length of the benchmark walk [s] (one tick per 10 ms), at least 4.5.
        zmp_weights: ZMP weights to run at (default: the shipped one, then the paper-era 500).
        backends: Names to time (default: every available backend; the fast path always runs first).
        max_ticks: Only the first ticks of the walk (default: all of them).
        tick_limit_s: Mean time per tick [s] above which a backend is stopped.
        horizon_samples: N, preview samples (the paper's 100 = 1 s).
        log: Called with one line as each backend finishes.

    Returns:
        ``problem``, then one entry per weight (``zmp_weight_<w>``, see :func:`compare`, plus ``target``)
        and ``tables`` (title -> rows, one per weight).
    """
    plan, robot, shipped = benchmark_walk(seconds)
    weights = zmp_weights or (shipped.zmp_weight, PAPER_ZMP_WEIGHT)
    names = backends or available_backends()
    names = [REFERENCE] + [n for n in names if n != REFERENCE]
    results: dict[str, Any] = {
        "problem": {
            "walk_s": seconds,
            "steps": sum(1 for f in plan.footholds if f.impact_time > 0),
            "horizon_samples": horizon_samples,
            "condensed_variables": 3 * horizon_samples,
            "multiple_shooting_variables": 10 * horizon_samples + 7,
            "tick_limit_s": tick_limit_s,
        },
    }
    tables: dict[str, list[list[Any]]] = {}
    for weight in weights:
        params = dataclasses.replace(shipped, zmp_weight=weight, horizon_samples=horizon_samples)
        problem = MpcProblem.from_params(params, DT)
        ticks = Ticks(plan, robot, params, problem, max_ticks)
        runs: list[BackendRun] = []
        for name in names:  # the reference first, over all ticks
            runs.append(run_backend(name, problem, ticks, tick_limit_s, reference=REFERENCE) if runs
                        else run_backend(name, problem, ticks, math.inf, reference=None))
            if log is not None:
                log(f"ZMP weight {weight:g}: {name} {len(runs[-1].ms)} ticks in {runs[-1].ms.sum() / 1e3:.1f} s")
        result = compare(runs)
        fast = result["backends"].get(REFERENCE, {})
        result["target"] = {
            "p50_ms": TARGET_P50_MS,
            "speedup": TARGET_SPEEDUP,
            "p50_met": fast.get("p50_ms") is not None and fast["p50_ms"] <= TARGET_P50_MS,
            "speedup_met": (result["speedup_vs_ipopt"][REFERENCE] >= TARGET_SPEEDUP
                            if REFERENCE in result["speedup_vs_ipopt"] else None),
        }
        label = "shipped" if weight == shipped.zmp_weight else "paper-era" if weight == PAPER_ZMP_WEIGHT else "custom"
        results[f"zmp_weight_{weight:g}"] = result
        tables[f"ZMP weight {weight:g} ({label}): {result['ticks_compared']} of {result['ticks']} ticks "
               f"(those every listed backend solved), {result['constrained_share']:.0%} constrained"] = _table(result)
    results["tables"] = tables
    return results


__all__ = ["PAPER_ZMP_WEIGHT", "REFERENCE", "TARGET_P50_MS", "TARGET_SPEEDUP", "TICK_LIMIT_S", "BackendRun",
           "Ticks", "bench_mpc", "benchmark_walk", "compare", "formulation", "run_backend"]
