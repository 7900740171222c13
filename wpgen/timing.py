"""Per-module wall-clock timings, summarised as count / p50 / p95 / max in [ms], and the control loop they add up to."""

from __future__ import annotations

from collections import defaultdict

import numpy as np


class Timings:
    """Collects durations per module name; ``summary()`` gives the meta.json ``timings`` block."""

    def __init__(self) -> None:
        self._samples: dict[str, list[float]] = defaultdict(list)

    def add(self, module: str, seconds: float) -> None:
        self._samples[module].append(seconds)

    def merge(self, other: "Timings") -> None:
        for key, values in other._samples.items():
            self._samples[key].extend(values)

    def summary(self) -> dict[str, dict[str, float]]:
        """{module: {count, p50, p95, max, total}} with times in [ms]."""
        out: dict[str, dict[str, float]] = {}
        for key, values in self._samples.items():
            ms = np.asarray(values, dtype=float) * 1e3
            out[key] = {
                "count": int(ms.size),
                "p50": float(np.percentile(ms, 50)) if ms.size else 0.0,
                "p95": float(np.percentile(ms, 95)) if ms.size else 0.0,
                "max": float(ms.max()) if ms.size else 0.0,
                "total": float(ms.sum()),
            }
        return out


CONTROLLER_MODULES = ("planner", "momentum", "mpc", "ik", "ik_posture", "qp_model", "qp")
"""The modules of the controller (paper Fig. 4 and 6) as ``wpgen simulate`` times them: the control loop the
paper's "less than 8 ms" speaks of (IV-A) is their sum per 10 ms tick. ``momentum``: wpgen's preview of each
new plan for the MPC's momentum correction (:mod:`wpgen.dynamics.loop_shift`), at replans."""

MODULES = (*CONTROLLER_MODULES, "estimation", "sensors", "measure", "physics", "tick")
"""Every module the simulation loop times: the controller's, the floating-base estimator (for the log's ``est_*`` columns
unless the sensors are ideal on the ground truth; it feeds the controllers under ``controller.state_estimation:
estimated``), the simulated sensors (``sensors``: the observation, once per period when the estimator runs), the truth read and the log (``measure``, once per tick), the MuJoCo physics steps and the
whole tick (``wpgen.loop.closed_loop``)."""


def loop_per_tick(summary: dict[str, dict[str, float]]) -> float | None:
    """Average control loop [ms]: the total of the CONTROLLER_MODULES over the number of ticks (None: no tick)."""
    tick = summary.get("tick") or {}
    if not tick.get("count"):
        return None
    total = sum(float((summary.get(name) or {}).get("total", 0.0)) for name in CONTROLLER_MODULES)
    return total / float(tick["count"])


__all__ = ["CONTROLLER_MODULES", "MODULES", "Timings", "loop_per_tick"]
