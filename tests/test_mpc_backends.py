"""QP backends: every registered solver finds the same optimum of eq. 19; fallbacks and failures."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest
from mpc_fixtures import walk_plan

import wpgen.mpc.backends.condensed as condensed
from wpgen.errors import SolverError
from wpgen.mpc import available_backends, track_zmp
from wpgen.mpc.backends import AUTO_CHAIN, MpcProblem, TickData, backend_chain, make_backend
from wpgen.mpc.horizon import PreviewWindows
from wpgen.params import MpcParams
from wpgen.planner.types import PlanSegment, WalkPlan
from wpgen.robot import load_robot

ROBOT = load_robot("icub")
PARAMS = MpcParams(**ROBOT.defaults["mpc"])
PROBLEM = MpcProblem.from_params(dataclasses.replace(PARAMS, horizon_samples=40), 0.01)
"""Single QPs are compared on a 0.4 s window (qpOASES takes seconds on the 1 s one); the closed loop needs 1 s."""

TOLERANCE = {"zmp": 5e-4, "slack": 5e-4, "jerk": 5e-2}
"""Agreement with the exact active-set solution: [m], [m], [m/s^3] (interior-point and ADMM tolerances)."""


def _ticks(plan: WalkPlan) -> list[TickData]:
    com = track_zmp(plan, PARAMS, ROBOT.soles)
    windows = PreviewWindows(plan, ROBOT.soles, PARAMS.zmp_margin, PROBLEM.horizon, PROBLEM.dt)
    states = np.stack([com.com[:, :2], com.com_vel[:, :2], com.com_acc[:, :2]], axis=1)
    return [windows.tick(states[k], t) for k, t in enumerate(plan.schedule.t[:-1])]


@pytest.fixture(scope="module")
def ticks() -> dict[str, TickData]:
    """One tick per regime: unconstrained optimum, active edges, slack in use."""
    exact = make_backend("condensed", PROBLEM)
    out: dict[str, TickData] = {}
    for plan in (walk_plan(4, 0.2, 0.1, step_time=0.7, double_support=0.1),
                 walk_plan(3, 0.3, step_time=0.3, double_support=0.02)):
        for tick in _ticks(plan):
            solution = exact.solve(tick)
            regime = ("slack" if solution.slack.max() > 1e-3 else
                      "active" if solution.status == condensed.ACTIVE_SET else "unconstrained")
            out.setdefault(regime, tick)
    assert sorted(out) == ["active", "slack", "unconstrained"]
    return out


@pytest.mark.parametrize("name", available_backends())
def test_every_backend_finds_the_exact_optimum(name: str, ticks: dict[str, TickData]) -> None:
    exact = make_backend("condensed", PROBLEM)
    backend = make_backend(name, PROBLEM)
    for regime, tick in ticks.items():
        reference, solution = exact.solve(tick), backend.solve(tick)
        assert solution.solved, f"{name=} {regime=}: {solution.status}"
        assert np.abs(solution.zmp - reference.zmp).max() <= TOLERANCE["zmp"], f"{name=} {regime=}"
        assert np.abs(solution.slack - reference.slack).max() <= TOLERANCE["slack"], f"{name=} {regime=}"
        assert np.abs(solution.jerk - reference.jerk).max() <= TOLERANCE["jerk"], f"{name=} {regime=}"


def test_the_condensed_solution_keeps_every_edge_up_to_its_slack(ticks: dict[str, TickData]) -> None:
    backend = make_backend("condensed", PROBLEM)
    for tick in ticks.values():
        solution = backend.solve(tick)
        violation = tick.polygons.margin(solution.zmp) + solution.slack
        assert violation.min() >= -1e-9
        assert solution.slack.min() >= 0.0


def test_the_auto_chain_is_the_fast_path_then_fallbacks() -> None:
    assert backend_chain("auto")[0] == "condensed"
    assert backend_chain("ipopt") == ["ipopt", *AUTO_CHAIN]
    assert "ipopt" in available_backends()  # the paper's solver stays selectable


def test_a_failing_backend_falls_back_and_is_reported(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(condensed, "MAX_STEPS", 0)  # the active set gives up whenever an edge is active
    plan = walk_plan(4, 0.2, step_time=0.7, double_support=0.1)  # brisk: the feet bind now and then
    com = track_zmp(plan, PARAMS, ROBOT.soles)
    fallbacks = com.stats["fallbacks"]
    assert fallbacks["count"] > 0 and fallbacks["used"] == {"casadi-hpipm": fallbacks["count"]}
    assert any("handed" in w and "casadi-hpipm" in w for w in com.stats["warnings"])
    assert com.stats["support_margin"]["min"] >= PARAMS.zmp_margin - 1e-4


def test_when_every_backend_fails_the_error_names_the_time() -> None:
    plan = walk_plan(2)
    s = plan.schedule
    zmp_ref = s.zmp_ref.copy()
    zmp_ref[150] = np.nan  # previewed from t = 0.50 s on (1 s window)
    broken = dataclasses.replace(s, zmp_ref=zmp_ref)
    bad = WalkPlan(plan.footholds, broken, (PlanSegment(0.0, broken),), "steps")
    with pytest.raises(SolverError, match=r"mpc at t=0\.50 s: every QP backend failed \(condensed: .*; casadi-hpipm: "):
        track_zmp(bad, PARAMS, ROBOT.soles)


def test_importing_the_mpc_loads_no_solver_package() -> None:
    code = "import sys, wpgen.mpc; print(sorted(m for m in ('casadi', 'clarabel') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
