"""Run a sweep on Dask distributed: a LocalCluster over this machine's cores, or an existing cluster.

The client (this process) expands and checks the variants, skips those whose result is already in the sweep
folder, submits the rest as tasks (:func:`wpgen.sweep.task.run_job`, one variant each, ``pure=False``) and writes
each result atomically the moment it arrives (:func:`distributed.as_completed`); a bisection submits its next
value when the previous one returns. Workers need wpgen importable and nothing else: results travel back to
the client, so a remote cluster needs no shared disk.
"""

from __future__ import annotations

import logging
import os
import time
import warnings
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from wpgen.errors import InputError, ScenarioError
from wpgen.sweep.bisect import BisectGroup
from wpgen.sweep.metrics import METRICS
from wpgen.sweep.spec import SweepSpec, load_sweep
from wpgen.sweep.store import BISECT_FILE, SweepStore
from wpgen.sweep.task import run_job, warm_up
from wpgen.sweep.variants import Job, Variants

Progress = Callable[[int, int, dict[str, Any] | None], None]
"""Called with (results so far, total expected, the result that just arrived or None)."""


@dataclass
class SweepSummary:
    """What a sweep did: results written, skipped (already done), statuses, and the timing of the cluster."""

    folder: Path
    total: int = 0
    skipped: int = 0
    ran: int = 0
    statuses: Counter = field(default_factory=Counter)
    workers: int = 0
    startup_seconds: float = 0.0
    wall_seconds: float = 0.0
    compute_seconds: float = 0.0
    bisect: list[dict[str, Any]] = field(default_factory=list)

    @property
    def overhead_per_variant(self) -> float | None:
        """Worker-seconds not spent running variants, per variant run: (wall x workers - compute) / ran [s]."""
        if not self.ran or not self.workers:
            return None
        busy = min(self.workers, self.ran)
        return (self.wall_seconds * busy - self.compute_seconds) / self.ran


def meets(result: dict[str, Any], spec: SweepSpec) -> bool:
    """The variant ran, neither fell nor got lost (status ok) and every required metric is within its bounds."""
    if result["status"] != "ok":
        return False
    metrics = result.get("metrics") or {}
    for name, bound in spec.require.items():
        value = metrics.get(name)
        if value is None or (bound.min is not None and value < bound.min) or (bound.max is not None and value > bound.max):
            return False
    return True


def _keep(result: dict[str, Any], spec: SweepSpec) -> dict[str, Any]:
    """The result with only the metrics the sweep collects and whether it meets the requirements."""
    if spec.metrics is not None:
        result = dict(result, metrics={k: v for k, v in (result.get("metrics") or {}).items()
                                       if k in spec.metrics or k in spec.require})
    return dict(result, meets=meets(result, spec))


def _failed(job: Job, message: str) -> dict[str, Any]:
    import wpgen

    return {"id": job.id, "mode": job.mode, "values": job.values, "status": "failed", "error": message,
            "metrics": {}, "seconds": 0.0, "worker": "", "wpgen_version": wpgen.__version__,
            "stop_after_push": job.stop_after_push, "scenario_spec": job.scenario}


class _Plan:
    """The jobs of a sweep: a fixed grid, or bisection groups whose next jobs depend on the results so far."""

    def __init__(self, spec: SweepSpec, variants: Variants) -> None:
        self.spec = spec
        self.variants = variants
        self.groups: list[BisectGroup] = []
        self.sections = {path: "vary" for path in spec.vary}
        if spec.search is None:
            self.grid = variants.grid_jobs()
            self.total = len(self.grid)
            return
        s = spec.search
        self.sections[s.parameter] = "search"
        self.grid = []
        for values in variants.grid():
            for mode in (m for m in spec.modes if variants.runs_in(values, m)):
                group = BisectGroup(values, mode, s.parameter, s.low, s.high, s.tolerance)
                for end in (s.low, s.high):  # the ends are checked before anything runs; the values between are alike
                    self._job(group, end)
                self.groups.append(group)
        self.total = sum(g.trials_bound() for g in self.groups)

    def _job(self, group: BisectGroup, value: float) -> Job:
        index = self.groups.index(group) if group in self.groups else len(self.groups)
        return self.variants.job({**group.values, group.parameter: value}, group.mode, self.sections, group=str(index))

    def next_jobs(self, group: BisectGroup) -> list[Job]:
        """The jobs of the values `group` needs next; a value that is not a valid scenario is a failed job."""
        jobs = []
        for value in group.next_values():
            try:
                jobs.append(self._job(group, value))
            except ScenarioError as exc:
                index = str(self.groups.index(group))
                jobs.append(Job(f"invalid-{index}-{value}", group.mode, {**group.values, group.parameter: value}, {},
                                group=index, extra={"invalid": str(exc)}))
        return jobs


def _description(spec: SweepSpec, source: Path) -> dict[str, Any]:
    import wpgen

    metrics = spec.metrics or sorted(set().union(*(METRICS[m] for m in spec.modes)))
    return {"format_version": 1, "name": spec.name, "source": str(source), "wpgen_version": wpgen.__version__,
            "modes": spec.modes, "axes": spec.axes(), "metrics": metrics,
            "search": spec.search.model_dump(mode="json") if spec.search else None,
            "spec": spec.model_dump(mode="json", exclude_none=True)}


def _client(scheduler: str | None, workers: int | None) -> tuple[Any, Any]:
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout="20s"), None
        except (OSError, TimeoutError) as exc:
            raise InputError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
    n = workers or os.cpu_count() or 1
    with warnings.catch_warnings():  # the dashboard is off; the scheduler's health endpoint may move off port 8787
        warnings.filterwarnings("ignore", message="Port .* is already in use")
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None, silence_logs=logging.CRITICAL)
    return Client(cluster), cluster


def run_sweep(source: str | Path, out: Path | None = None, *, scheduler: str | None = None,
              workers: int | None = None, progress: Progress | None = None) -> SweepSummary:
    """Run the sweep file `source` into `out` (default ``sweeps/<name>/``); see the module docstring.

    Raises:
        ScenarioError: The sweep file, or one of its variants, is not valid (nothing runs, nothing is written).
        InputError: `out` holds something else, or the scheduler cannot be reached.
    """
    if workers is not None and workers < 1:
        raise InputError(f"--workers: must be at least 1 (got {workers})")
    source = Path(source)
    spec, lines = load_sweep(source)
    plan = _Plan(spec, Variants(spec, source, lines))
    folder = Path(out) if out is not None else Path("sweeps") / spec.name
    store = SweepStore(folder)
    store.open(spec.name, _description(spec, source))
    report = progress or (lambda done, total, result: None)
    summary = SweepSummary(folder, total=plan.total)
    results: dict[str, dict[str, Any]] = {}
    order: list[str] = []

    def accept(job: Job, result: dict[str, Any], fresh: bool) -> None:
        result = _keep(result, spec)
        if fresh:
            store.write(result)
            summary.ran += 1
            summary.compute_seconds += float(result.get("seconds") or 0.0)
        else:
            summary.skipped += 1
        results[job.id] = result
        order.append(job.id)
        summary.statuses[result["status"]] += 1
        if job.group:
            group = plan.groups[int(job.group)]
            group.record(job.values[group.parameter], result["meets"])
        report(len(results), summary.total, result if fresh else None)

    def stored_or_submit(jobs: list[Job]) -> list[Job]:
        """Accept the jobs already done (and what they lead to); return those to run."""
        todo, queue = [], list(jobs)
        while queue:
            job = queue.pop(0)
            if "invalid" in job.extra:
                accept(job, _failed(job, job.extra["invalid"]), fresh=False)
            elif (done := store.done(job.id)) is not None:
                accept(job, done, fresh=False)
            else:
                todo.append(job)
                continue
            if job.group:
                queue += plan.next_jobs(plan.groups[int(job.group)])
        return todo

    initial = plan.grid if not plan.groups else [j for g in plan.groups for j in plan.next_jobs(g)]
    todo = stored_or_submit(initial)
    try:
        if todo:
            _run_on_dask(todo, plan, scheduler, workers, summary, accept, stored_or_submit)
    finally:
        rows = [results[i] for i in order] if plan.groups else [results[j.id] for j in plan.grid if j.id in results]
        if plan.groups:
            assert spec.search is not None  # bisection groups come from a search
            parameter = spec.search.parameter
            rows.sort(key=lambda r: (next((k for k, g in enumerate(plan.groups) if _same(r, g)), 0),
                                     r["values"].get(parameter, 0)))
            summary.bisect = [g.summary() for g in plan.groups]
            store.write_json(BISECT_FILE, {"parameter": parameter, "groups": summary.bisect})
        if rows:
            store.write_results(rows)
    summary.total = len(results) if plan.groups else summary.total
    return summary


def _same(result: dict[str, Any], group: BisectGroup) -> bool:
    return result["mode"] == group.mode and all(result["values"].get(k) == v for k, v in group.values.items())


def _run_on_dask(todo: list[Job], plan: _Plan, scheduler: str | None, workers: int | None, summary: SweepSummary,
                 accept: Callable[[Job, dict[str, Any], bool], None],
                 stored_or_submit: Callable[[list[Job]], list[Job]]) -> None:
    from distributed import as_completed

    started = time.perf_counter()
    client, cluster = _client(scheduler, workers)
    futures: dict[Any, Job] = {}
    try:
        client.run(warm_up)
        summary.workers = len(client.nthreads())
        summary.startup_seconds = time.perf_counter() - started
        clock = time.perf_counter()

        def submit(jobs: list[Job]) -> list[Any]:
            submitted = []
            for job in jobs:
                future = client.submit(run_job, job.as_dict(), pure=False)
                futures[future] = job
                submitted.append(future)
            return submitted

        queue = as_completed(submit(todo))
        for future in queue:
            job = futures.pop(future)
            if future.status == "finished":
                result = future.result()
            else:  # the task itself never raises: its worker died (a crash, out of memory) or the cluster lost it
                exc = future.exception()
                result = _failed(job, f"the worker running it was lost: {type(exc).__name__}: {exc}")
            accept(job, result, True)
            if job.group:
                for extra in submit(stored_or_submit(plan.next_jobs(plan.groups[int(job.group)]))):
                    queue.add(extra)
        summary.wall_seconds = time.perf_counter() - clock
    finally:
        for future in futures:
            future.cancel()
        client.close()
        if cluster is not None:
            cluster.close()


__all__ = ["SweepSummary", "meets", "run_sweep"]
