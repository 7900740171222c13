"""One variant, run where Dask puts it: plan or simulate the scenario and return its result (never raises).

The result is a JSON-ready dict: ``id``, ``mode``, ``values``, ``status`` (``ok``, ``fell``, ``lost`` or ``failed``),
``error`` (the message of a failure), ``metrics``, ``seconds`` (wall time of the run on the worker), ``worker``
(host and process), ``wpgen_version`` and ``scenario_spec``, the exact scenario run (every digit). A fall, a lost walk
(the robot stands but its CoM stopped following the plan: :mod:`wpgen.loop.lost`) or a failure is a result like any
other; only ``ok`` walked.
"""

from __future__ import annotations

import os
import socket
import time
from typing import Any

STATUSES = ("ok", "fell", "lost", "failed")
"""A variant's outcome: walked (ok), fell, lost (stands, off its plan; ``t_lost``), failed (an error)."""


def run_job(job: dict[str, Any]) -> dict[str, Any]:
    """Run `job` (:meth:`wpgen.sweep.variants.Job.as_dict`) and return its result."""
    import wpgen

    started = time.perf_counter()
    status, error = "failed", None
    metrics: dict[str, Any] = {}
    try:
        metrics, status = _run(job)
    except Exception as exc:  # a variant that fails is recorded, not raised: the sweep goes on
        error = f"{type(exc).__name__}: {exc}" if not _is_wpgen(exc) else str(exc)
    return {
        "id": job["id"], "mode": job["mode"], "values": job["values"], "status": status, "error": error,
        "metrics": metrics, "seconds": time.perf_counter() - started,
        "worker": f"{socket.gethostname()}:{os.getpid()}", "wpgen_version": wpgen.__version__,
        "stop_after_push": job.get("stop_after_push"), "scenario_spec": job["scenario"],
    }


def _is_wpgen(exc: Exception) -> bool:
    from wpgen.errors import WpgenError

    return isinstance(exc, WpgenError)


def _run(job: dict[str, Any]) -> tuple[dict[str, Any], str]:
    """The metrics and the status (ok, fell, lost) of a job that ran; raises on a failure."""
    from wpgen.scenario import Scenario
    from wpgen.sweep.metrics import plan_metrics, sim_metrics

    scenario = Scenario.model_validate(job["scenario"])
    if job["mode"] == "plan":
        from wpgen.pipeline import plan_scenario

        return plan_metrics(plan_scenario(scenario)), "ok"
    from wpgen.loop.closed_loop import simulate
    from wpgen.loop.pushes import stop_at

    should_stop = None
    if job.get("stop_after_push") is not None and scenario.pushes:
        should_stop = stop_at(max(p.t + p.duration for p in scenario.pushes) + job["stop_after_push"])
    result = simulate(scenario, job["mode"], should_stop=should_stop)
    info = result.info
    if info.get("failure"):
        from wpgen.errors import WpgenError

        raise WpgenError(f"simulation stopped: {info['failure']}")
    return sim_metrics(result.frame, info), "fell" if info.get("fell") else "lost" if info.get("lost") else "ok"


def warm_up() -> str:
    """Import the heavy modules once per worker, before the clock of a sweep starts (``Client.run``)."""
    import wpgen.loop.closed_loop  # noqa: F401
    import wpgen.pipeline  # noqa: F401

    return f"{socket.gethostname()}:{os.getpid()}"


__all__ = ["STATUSES", "run_job", "warm_up"]
