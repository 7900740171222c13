"""Receding-horizon ZMP MPC over the planner's output (paper III-B, eq. 19): ``track_zmp``.

At every 10 ms tick k the QP of eq. 19 is set up for the plan active at t_k
(its ZMP reference and support polygons over the next N samples, see
:mod:`wpgen.mpc.horizon`), solved with chi_0 fixed to the current state, and
only its first jerk is applied: chi_{k+1} = A chi_k + B u_0 (eq. 8-10). The
state is integrated, never reset, so a replan changes what the MPC previews
but never makes the CoM jump.

Solvers (chosen by measurement, ``wpgen bench mpc``; see :mod:`wpgen.mpc.backends`):
the default ``auto`` is the condensed QP with precomputed factorisation and a
warm-started dual active set (:mod:`~wpgen.mpc.backends.condensed`). When no
support edge is active the precomputed unconstrained optimum is the answer:
on the benchmark walk (N = 100, 800 ticks, this 2-core machine, shared and
loaded) at the shipped ZMP weight no tick is constrained and a tick takes
0.015 ms at the median, against 3.7 ms for HPIPM and 42.6 ms for IPOPT (the
paper's solver) on the multiple-shooting form of the same QPs; at the
paper-era weight 500, with 55 % of the ticks constrained, 0.13 ms against
8.1 ms for HPIPM, 8.6 ms for PIQP, 20.5 ms for Clarabel and 54 ms for IPOPT.
If it fails, the multiple-shooting QP goes to HPIPM, then Clarabel; each
fallback is counted in the stats. ``mpc.backend`` selects any registered
backend first.

The ZMP stays in the polygon between samples too: edges are sampled at the
output rate, a foot counts only where it is in contact over both intervals
around a sample, and the ZMP, a cubic in time between samples, departs from
its chord by far less than the margin in 10 ms. An unreachable reference
uses slack (exact penalty): how much, where and for how long is reported. A
walk whose CoM ends up far outside the feet (footsteps the table-cart model
cannot balance) stops with an error naming the time.
"""

from __future__ import annotations

import time
from collections import Counter
from typing import Any, Callable, Protocol

import numpy as np

from wpgen.errors import InfeasibleError, InputError, SolverError
from wpgen.mpc.backends import Backend, MpcProblem, TickData, backend_chain, make_backend
from wpgen.mpc.horizon import PreviewWindows
from wpgen.mpc.polygon import support_polygons
from wpgen.mpc.preview import PreviewController
from wpgen.mpc.rules import KINDS, MIN_HORIZON, check_mpc_params  # noqa: F401 (re-exported)
from wpgen.mpc.types import ComTrajectory
from wpgen.params import DT, MpcParams
from wpgen.planner.types import PlanSegment, WalkPlan
from wpgen.robot import SoleRectangle
from wpgen.timing import Timings

SLACK_REPORTED = 1e-5
"""Slack [m] above which a sample counts as outside the constrained polygon (below: solver tolerance)."""

LOST_BALANCE_DISTANCE = 0.25
"""Distance [m] of the CoM outside the support polygon at which a walk is lost: no ZMP in the feet
can bring it back and no leg reaches it. An unreachable but recoverable reference stays within
centimetres; footsteps too fast for the table-cart model make the CoM diverge exponentially."""


class ZmpController(Protocol):
    """One tick of a receding-horizon ZMP tracker."""

    def control(self, tick: TickData, t: float) -> tuple[np.ndarray, float]:
        """(jerk (2,) to apply [m/s^3], polygon slack at the next sample [m])."""

    def stats(self) -> dict[str, Any]:
        """Figures for meta.json ``solver``."""


class RecedingMpc:
    """Eq. 19 at each tick, solved by the first backend of a chain that succeeds.

    Fallback backends are built on first use (building a casadi solver takes
    a fraction of a second).
    """

    def __init__(self, problem: MpcProblem, backend: str) -> None:
        self.problem = problem
        self.names = backend_chain(backend)
        self._backends: dict[str, Backend] = {}
        self._statuses: Counter[str] = Counter()
        self._iterations: list[int] = []
        self._fallbacks: list[tuple[float, str]] = []  # (time [s], backend that solved)
        self._preview_slack_max = 0.0

    def _backend(self, name: str) -> Backend:
        if name not in self._backends:
            self._backends[name] = make_backend(name, self.problem)
        return self._backends[name]

    def control(self, tick: TickData, t: float) -> tuple[np.ndarray, float]:
        """Solve eq. 19 at time t [s]; falls back along the chain.

        Raises:
            SolverError: Every backend of the chain failed at this tick.
        """
        failures = []
        for name in self.names:
            try:
                solution = self._backend(name).solve(tick)
            except Exception as exc:  # a third-party solver error is one more failed backend, reported below
                failures.append(f"{name}: {type(exc).__name__}: {exc}")
                self._statuses[f"{name}: error"] += 1
                continue
            self._statuses[f"{name}: {solution.status}"] += 1
            if solution.solved and np.isfinite(solution.jerk).all():  # array methods: np.all and np.max cost more
                if name == self.names[0]:
                    self._iterations.append(solution.iterations)
                else:
                    self._fallbacks.append((t, name))
                self._preview_slack_max = max(self._preview_slack_max, float(solution.slack.max()))
                return solution.jerk, max(0.0, float(solution.slack[0]))
            failures.append(f"{name}: {solution.status}")
        raise SolverError("mpc", t, "every QP backend failed (" + "; ".join(failures) + ")")

    def stats(self) -> dict[str, Any]:
        """Statuses, iterations of the primary backend, fallbacks and the largest previewed slack."""
        iterations = np.asarray(self._iterations or [0])
        return {
            "kind": "mpc",
            "backend": self.names[0],
            "fallback_chain": self.names[1:],
            "statuses": dict(self._statuses),
            "iterations": {"p50": float(np.percentile(iterations, 50)), "max": int(iterations.max())},
            "fallbacks": {
                "count": len(self._fallbacks),
                "first_t": self._fallbacks[0][0] if self._fallbacks else None,
                "last_t": self._fallbacks[-1][0] if self._fallbacks else None,
                "used": dict(Counter(used for _, used in self._fallbacks)),
            },
            "preview_slack_max": self._preview_slack_max,
        }


def slack_summary(t: np.ndarray, slack: np.ndarray) -> dict[str, Any]:
    """How much polygon slack the applied samples used, where and for how long.

    Returns:
        max [m], samples over SLACK_REPORTED, first_t / last_t [s] (None when unused),
        intervals: up to 20 [t_start, t_end] runs [s].
    """
    used = slack > SLACK_REPORTED
    runs: list[list[float]] = []
    for k in np.flatnonzero(used):
        if runs and used[k - 1]:
            runs[-1][1] = round(float(t[k]), 6)
        else:
            runs.append([round(float(t[k]), 6)] * 2)
    return {
        "max": float(slack.max(initial=0.0)),
        "samples": int(used.sum()),
        "first_t": runs[0][0] if runs else None,
        "last_t": runs[-1][1] if runs else None,
        "intervals": runs[:20],
    }


def physical_margins(plan: WalkPlan, zmp: np.ndarray, soles: dict[str, SoleRectangle]) -> np.ndarray:
    """(N,) distance of each ZMP (N, 2) [m] to the physical sole hull of the contacts of its sample, >0 inside [m]."""
    s, n = plan.schedule, len(zmp)  # a closed loop that stopped early has fewer samples than its plan
    physical = support_polygons(s.t[:n], s.lfoot[:n], s.rfoot[:n], s.lfoot_contact[:n], s.rfoot_contact[:n], soles, 0.0)
    return physical.margin(zmp)


def support_margin_summary(plan: WalkPlan, zmp: np.ndarray, soles: dict[str, SoleRectangle]) -> dict[str, Any]:
    """Distance of the output ZMP to the physical sole hull of the contacts of each sample (no margin).

    Returns:
        min [m] (negative: outside), samples_outside, first_outside_t [s].
    """
    s = plan.schedule
    margin = physical_margins(plan, zmp, soles)
    outside = np.flatnonzero(margin < 0.0)
    return {
        "min": float(margin.min()),
        "samples_outside": int(outside.size),
        "first_outside_t": float(s.t[outside[0]]) if outside.size else None,
    }


def _warnings(stats: dict[str, Any]) -> list[str]:
    out = []
    slack = stats.get("slack", {})
    if slack.get("samples"):
        out.append(
            f"ZMP reference unreachable: the ZMP left the constrained support polygon by up to "
            f"{slack['max'] * 1e3:.1f} mm on {slack['samples']} samples between t={slack['first_t']:.2f} s "
            f"and t={slack['last_t']:.2f} s"
        )
    fallbacks = stats.get("fallbacks", {})
    if fallbacks.get("count"):
        out.append(f"QP backend {stats['backend']} handed {fallbacks['count']} ticks to its fallbacks (first at "
                   f"t={fallbacks['first_t']:.2f} s), which solved them: {fallbacks['used']}")
    margin = stats["support_margin"]
    if margin["samples_outside"]:
        out.append(f"ZMP outside the physical support polygon on {margin['samples_outside']} samples "
                   f"(first at t={margin['first_outside_t']:.2f} s, worst {-margin['min'] * 1e3:.1f} mm)")
    return out


def _check_balance(t: float, com: np.ndarray, tick: TickData, times: list[float], slack: list[float]) -> None:
    """Raise when the CoM (2,) [m] at time t [s] is LOST_BALANCE_DISTANCE outside the next support polygon.

    Raises:
        InfeasibleError: Names the time, the distance and since when the ZMP used slack.
    """
    outside = -(tick.polygons.offsets[0] - tick.polygons.normals[0].dot(com)).min()
    if outside <= LOST_BALANCE_DISTANCE:
        return
    slack_arr = np.asarray(slack)
    used = np.flatnonzero(slack_arr > SLACK_REPORTED)
    since = (f"; the ZMP left the constrained polygon from t={times[used[0]]:.2f} s, by up to {slack_arr.max() * 1e3:.0f} mm"
             if used.size else "")
    raise InfeasibleError("mpc", t, f"the CoM is {outside:.2f} m outside the support polygon: the walk cannot be "
                          f"balanced (steps too fast or too long for the table-cart model){since}")


class ZmpMpc:
    """The receding-horizon ZMP MPC one 10 ms tick at a time (eq. 19; paper Fig. 4, middle loop).

    At each tick the QP previews the plan segment it is given (the plan active at that
    instant), is solved from the MPC state chi = [c, c', c''] (3, 2) and its first jerk is
    applied: chi_{k+1} = A chi_k + B u_0 (eq. 8-10). By default the state is the MPC's own
    prediction; a closed loop may pass another state (e.g. blended with the measured CoM).

    With a ZMP shift s (the whole-body ZMP minus the table-cart ZMP, predicted per absolute
    sample, e.g. by the previous planning pass: wpgen.dynamics.correction), the QP keeps both
    the table-cart ZMP z and the whole-body ZMP z + s inside the support polygon
    (:meth:`SupportPolygons.holding_shifted`) and still tracks the planner's reference
    (measured: tracking zmp_ref - s follows the shift's 10-20 ms spikes, from IK velocity
    kinks, with the CoM, and drove a turning walk's IK out of reach).

    Args:
        params: MPC parameters (``kind`` "mpc" for eq. 19, "preview" for Kajita's LQ preview).
        soles: Physical sole rectangle per foot, in the sole frame [m].
        dt: Control period [s].
        timings: Receives one "mpc" duration per tick (window set-up, solve, integration).
        zmp_shift: (L, 2) ZMP shift [m] of the absolute samples 0..L-1 (held after the last),
            or None (the paper's plain table-cart MPC).

    Raises:
        InputError: Bad parameters.
    """

    def __init__(self, params: MpcParams, soles: dict[str, SoleRectangle], *, dt: float = DT,
                 timings: Timings | None = None, zmp_shift: np.ndarray | None = None) -> None:
        check_mpc_params(params, dt)
        self.zmp_shift = None if zmp_shift is None else np.asarray(zmp_shift, float).reshape(-1, 2)
        self.params = params
        self.dt = dt
        self.timings = timings
        self.problem = MpcProblem.from_params(params, dt)
        self.controller: ZmpController = (
            RecedingMpc(self.problem, params.backend) if params.kind == "mpc" else PreviewController(self.problem)
        )
        self.windows = PreviewWindows(None, soles, params.zmp_margin, self.problem.horizon, dt)
        self.model = self.problem.model
        self.state = np.zeros((3, 2))
        self._times: list[float] = []
        self._states: list[np.ndarray] = []
        self._jerk: list[np.ndarray] = []
        self._slack: list[float] = []

    def start(self, t: float, zmp_ref: np.ndarray) -> np.ndarray:
        """Stand at time t [s] on the ZMP reference (2,) [m]: zero velocity and acceleration; returns the state."""
        self.state = np.zeros((3, 2))
        self.state[0] = zmp_ref
        self._times, self._states, self._jerk, self._slack = [float(t)], [self.state.copy()], [], [0.0]
        return self.state

    def tick(self, t: float, segment: PlanSegment, state: np.ndarray | None = None) -> np.ndarray:
        """Solve eq. 19 at time t [s] over `segment` and advance one sample; returns chi_{k+1} (3, 2).

        Args:
            t: Current time [s].
            segment: The plan active at t.
            state: The state to solve from (default: the MPC's own prediction).

        Raises:
            InfeasibleError: The CoM ends LOST_BALANCE_DISTANCE outside the feet.
            SolverError: Every QP backend failed.
        """
        start = time.perf_counter()
        chi = self.state if state is None else np.asarray(state, float)
        tick = self.windows.tick(chi, t, segment)
        if self.zmp_shift is not None:
            tick = self._shifted(tick, t, self.zmp_shift)
        jerk, slack = self.controller.control(tick, t)
        self.state = self.model.step(chi, jerk)
        self._jerk.append(jerk)
        self._slack.append(slack)
        self._times.append(float(t) + self.dt)
        self._states.append(self.state)
        _check_balance(float(t) + self.dt, self.state[0], tick, self._times, self._slack)
        if self.timings is not None:
            self.timings.add("mpc", time.perf_counter() - start)
        return self.state

    def _shifted(self, tick: TickData, t: float, zmp_shift: np.ndarray) -> TickData:
        """The tick's QP with polygons that hold both z and z + shift (`zmp_shift` (L, 2) [m] per absolute sample)."""
        index = np.minimum(round(t / self.dt) + 1 + np.arange(len(tick.zmp_ref)), len(zmp_shift) - 1)
        shift = zmp_shift[index]
        return TickData(tick.chi0, tick.zmp_ref, tick.polygons.holding_shifted(shift))

    def result(self, plan: WalkPlan, soles: dict[str, SoleRectangle]) -> ComTrajectory:
        """The CoM trajectory of every tick so far (one row per sample from ``start``), with solver stats."""
        states = np.asarray(self._states)
        n = states.shape[0]
        jerk = np.zeros((n, 2))
        if self._jerk:
            jerk[: len(self._jerk)] = self._jerk
        slack = np.asarray(self._slack)
        times = np.asarray(plan.schedule.t[:n], float).copy()
        zmp = self.model.zmp(states)
        stats = self.controller.stats()
        stats["slack"] = slack_summary(times, slack)
        stats["support_margin"] = support_margin_summary(plan, zmp, soles)
        stats["warnings"] = _warnings(stats)
        height = np.full((n, 1), self.params.com_height)
        shift = None
        if self.zmp_shift is not None:
            shift = self.zmp_shift[np.minimum(np.arange(n), len(self.zmp_shift) - 1)].copy()
        return ComTrajectory(
            t=times,
            com=np.hstack([states[:, 0], height]),
            com_vel=np.hstack([states[:, 1], np.zeros((n, 1))]),
            com_acc=np.hstack([states[:, 2], np.zeros((n, 1))]),
            zmp=zmp,
            slack=slack,
            stats=stats,
            jerk=jerk,
            zmp_shift=shift,
        )


def track_zmp(
    plan: WalkPlan,
    params: MpcParams,
    soles: dict[str, SoleRectangle],
    *,
    dt: float = DT,
    timings: Timings | None = None,
    on_progress: Callable[[int, int], None] | None = None,
) -> ComTrajectory:
    """CoM trajectory whose ZMP tracks the plan's reference inside its support polygons (eq. 19).

    Args:
        plan: The planner's output; each tick previews ``plan.segment_at(t).schedule``.
        params: MPC parameters (``kind`` "mpc" for eq. 19, "preview" for Kajita's LQ preview).
        soles: Physical sole rectangle per foot, in the sole frame [m].
        dt: Control period [s]; the plan must be sampled at it.
        timings: Receives one "mpc" duration per tick (window set-up and solve).
        on_progress: Called with (ticks done, ticks total).

    Returns:
        One row per sample of ``plan.schedule``; CoM height constant at ``params.com_height``.

    Raises:
        InputError: Bad parameters, or a plan not sampled every dt.
        InfeasibleError: A plan sample with no foot in contact (no support polygon), or a CoM
            LOST_BALANCE_DISTANCE outside the feet (names the time).
        SolverError: Every QP backend failed at some tick (the message names the time).
    """
    schedule = plan.schedule
    if len(schedule) > 1 and abs(schedule.dt - dt) > 1e-9:
        raise InputError(f"mpc: the plan is sampled every {schedule.dt:g} s, the MPC runs every {dt:g} s")
    mpc = ZmpMpc(params, soles, dt=dt, timings=timings)
    mpc.start(float(schedule.t[0]), schedule.zmp_ref[0])
    n = len(schedule)
    for k in range(n - 1):
        t = float(schedule.t[k])
        mpc.tick(t, plan.segment_at(t))
        if on_progress is not None:
            on_progress(k + 1, n - 1)
    return mpc.result(plan, soles)


__all__ = [
    "KINDS",
    "LOST_BALANCE_DISTANCE",
    "MIN_HORIZON",
    "SLACK_REPORTED",
    "RecedingMpc",
    "ZmpController",
    "ZmpMpc",
    "check_mpc_params",
    "physical_margins",
    "slack_summary",
    "support_margin_summary",
    "track_zmp",
]
