"""Run the stages of many scenarios in parallel (a process pool) and collect their metrics.

One task is one stage of one scenario (its plan, or one simulation), so that the scenarios'
stages share the cores evenly; the longest tasks start first. A task never raises: anything that
goes wrong (an infeasible plan, a bug, a worker process that dies) is a ``failed`` outcome whose
message says what happened.
"""

from __future__ import annotations

import os
import signal
import time
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from wpgen.regress.metrics import PLAN_STAGE, SIM_MODES

STAGE_COST = {PLAN_STAGE: 0.05, "position": 0.25, "torque": 1.0}
"""Rough wall time per simulated second of each stage [s/s], to start the longest tasks first."""


@dataclass(frozen=True)
class Task:
    """One stage of one scenario."""

    scenario: str
    path: Path
    stage: str
    duration: float  # of the scenario [s]
    sensors: str | None = None  # plant.sensors over the scenario's (wpgen regress --sensors); None: its own

    @property
    def cost(self) -> float:
        return self.duration * STAGE_COST.get(self.stage, 1.0)


@dataclass(frozen=True)
class StageOutcome:
    """What one task produced.

    Attributes:
        status: ``ok``, ``unavailable`` (the stage is not built in this version) or ``failed``.
        metrics: The stage's metrics (``ok`` only; a fall is ``ok`` with ``fell`` true).
        message: Why a stage is unavailable or failed; how a simulation fell.
        wall_time: Wall time of the task [s].
    """

    scenario: str
    stage: str
    status: str
    metrics: dict[str, Any] = field(default_factory=dict)
    message: str = ""
    wall_time: float = 0.0


def default_jobs() -> int:
    """The cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


def run_task(task: Task) -> StageOutcome:
    """Run one stage and compute its metrics; never raises (but for Ctrl-C / SIGTERM in this process)."""
    from wpgen.errors import WpgenError

    started = time.perf_counter()
    try:
        metrics, message = _run_stage(task)
    except WpgenError as exc:
        return StageOutcome(task.scenario, task.stage, "failed", message=str(exc),
                            wall_time=time.perf_counter() - started)
    except Exception as exc:  # a crash is a reported failure, not a traceback
        return StageOutcome(task.scenario, task.stage, "failed", message=f"crashed: {type(exc).__name__}: {exc}",
                            wall_time=time.perf_counter() - started)
    return StageOutcome(task.scenario, task.stage, "ok", metrics, message, time.perf_counter() - started)


def _run_stage(task: Task) -> tuple[dict[str, Any], str]:
    from wpgen.regress.metrics import plan_metrics, sim_metrics
    from wpgen.scenario import load_scenario

    scenario = load_scenario(task.path)
    if task.sensors is not None:
        from wpgen.scenario.sensing import with_sensing

        scenario = with_sensing(scenario, sensors=task.sensors)
    if task.stage == PLAN_STAGE:
        from wpgen.pipeline import plan_scenario

        started = time.perf_counter()
        result = plan_scenario(scenario)
        return plan_metrics(result, time.perf_counter() - started), ""
    if task.stage in SIM_MODES:
        from wpgen.loop.closed_loop import simulate

        info = simulate(scenario, task.stage).info
        fell = f"fell at t={info['t_fall']:.2f} s ({info.get('fall_reason')})" if info.get("fell") else (
            f"lost at t={info['t_lost']:.2f} s ({info.get('lost_reason')})" if info.get("lost") else "")
        return sim_metrics(info), fell
    raise ValueError(f"unknown stage {task.stage!r}")


def _worker_init() -> None:
    """Workers leave Ctrl-C to the parent, which stops them (no traceback from every worker)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


DoneCallback = Callable[[StageOutcome, int, int], None]
"""Called in the parent with (outcome, tasks done, tasks in all) as each task ends."""


def run_tasks(tasks: list[Task], jobs: int, on_done: DoneCallback | None = None) -> list[StageOutcome]:
    """Run `tasks` on `jobs` worker processes (1: in this process), longest first; outcomes in the order of `tasks`.

    Ctrl-C or SIGTERM in the parent stops the workers and propagates.
    """
    order = sorted(range(len(tasks)), key=lambda i: -tasks[i].cost)
    outcomes: dict[int, StageOutcome] = {}
    report = on_done or (lambda outcome, done, total: None)
    if jobs <= 1 or len(tasks) <= 1:
        for i in order:
            outcomes[i] = run_task(tasks[i])
            report(outcomes[i], len(outcomes), len(tasks))
        return [outcomes[i] for i in range(len(tasks))]

    import multiprocessing

    # spawn, not fork: the parent may hold threads (progress bar) and initialised native libraries.
    executor = ProcessPoolExecutor(max_workers=min(jobs, len(tasks)), mp_context=multiprocessing.get_context("spawn"),
                                   initializer=_worker_init)
    futures: dict[Future[StageOutcome], int] = {}
    try:
        futures = {executor.submit(run_task, tasks[i]): i for i in order}
        pending = set(futures)
        while pending:
            done, pending = wait(pending, timeout=0.5, return_when=FIRST_COMPLETED)
            for future in done:
                i = futures[future]
                outcomes[i] = _outcome(future, tasks[i])
                report(outcomes[i], len(outcomes), len(tasks))
    except BaseException:
        _stop(executor)
        raise
    executor.shutdown(wait=True)
    return [outcomes[i] for i in range(len(tasks))]


def _outcome(future: Future[StageOutcome], task: Task) -> StageOutcome:
    try:
        return future.result()
    except BrokenProcessPool:
        return StageOutcome(task.scenario, task.stage, "failed",
                            message="crashed: a worker process died (killed, out of memory, or a crash in a native "
                                    "library); rerun with --jobs 1 to see which task")
    except Exception as exc:
        return StageOutcome(task.scenario, task.stage, "failed", message=f"crashed: {type(exc).__name__}: {exc}")


def _stop(executor: ProcessPoolExecutor) -> None:
    """Stop the workers now (they ignore SIGINT): terminate them and drop the queued tasks."""
    processes = list(getattr(executor, "_processes", {}).values())  # no public way to reach them
    executor.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(timeout=5)


__all__ = ["STAGE_COST", "StageOutcome", "Task", "default_jobs", "run_task", "run_tasks"]
