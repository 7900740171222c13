"""`wpgen bench`: the figures are consistent and every allowed duration works (structure, never speed)."""

from __future__ import annotations

import time

import numpy as np
import pytest
from typer.testing import CliRunner

from wpgen import bench
from wpgen.bench import mpc as mpc_bench
from wpgen.bench.ik import bench_ik
from wpgen.bench.planner import bench_scenario
from wpgen.cli import app
from wpgen.errors import SolverError
from wpgen.mpc.backends import make_backend
from wpgen.mpc.backends.base import Backend, QpSolution
from wpgen.planner import plan_walk
from wpgen.robot import load_robot
from wpgen.scenario import stage_params

runner = CliRunner()
ROBOT = load_robot("icub")


def _run(name: str, ms: list[float], solved: list[bool], stopped: bool = False) -> mpc_bench.BackendRun:
    """A pass whose odd ticks are constrained."""
    k = np.arange(len(ms))
    return mpc_bench.BackendRun(name, "test", 0.0, np.asarray(ms), np.asarray(solved), k % 2 == 1,
                                np.ones(len(ms), int), np.zeros(len(ms)), np.zeros(len(ms)), stopped)


def test_compare_takes_every_figure_on_the_ticks_every_completed_backend_solved() -> None:
    ok = [True] * 6
    runs = [
        _run("condensed", [1.0] * 6, ok),
        _run("ipopt", [10.0, 10.0, 10.0, 10.0, 1000.0, 1000.0], ok),
        _run("flaky", [2.0, 2.0, 2.0, 2.0, 0.1, 0.1], [True] * 4 + [False] * 2),  # fails fast on ticks 4 and 5
        _run("slow", [5000.0], [True], stopped=True),
    ]
    result = mpc_bench.compare(runs)
    assert (result["ticks"], result["ticks_compared"]) == (6, 4)
    assert result["constrained_share"] == 0.5  # ticks 1 and 3 of the compared 0..3
    assert set(result["backends"]) == {"condensed", "ipopt", "flaky"}
    assert result["backends"]["flaky"]["failures"] == 2 and result["backends"]["ipopt"]["failures"] == 0
    assert result["backends"]["ipopt"]["p50_ms"] == 10.0 and result["backends"]["flaky"]["p50_ms"] == 2.0
    assert result["speedup_vs_ipopt"] == {"condensed": 10.0, "ipopt": 1.0, "flaky": 5.0}
    assert result["stopped"] == {"slow": {"formulation": "test", "ticks_attempted": 1, "mean_ms": 5000.0}}


class _Flaky(Backend):
    """The fast path, reporting a failure on every fifth tick."""

    name = "flaky"

    def __init__(self, problem) -> None:
        super().__init__(problem)
        self.inner, self.calls = make_backend("condensed", problem), 0

    def solve(self, tick) -> QpSolution:
        self.calls += 1
        solution = self.inner.solve(tick)
        if self.calls % 5:
            return solution
        return QpSolution(False, solution.jerk, solution.zmp, solution.slack, "failed", -1)


class _Slow(_Flaky):
    """Always above the test's tick limit (0.28 s), whatever the machine's load; the real backends stay below it
    even on a loaded 2-core machine (IPOPT: 22 ms per tick idle)."""

    def solve(self, tick) -> QpSolution:
        time.sleep(0.3)
        return self.inner.solve(tick)


@pytest.fixture(scope="module")
def mpc_figures() -> dict:
    fakes = {"flaky": _Flaky, "slow": _Slow}
    real = mpc_bench.make_backend
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(mpc_bench, "make_backend", lambda name, problem: fakes[name](problem) if name in fakes
                      else real(name, problem))
        return mpc_bench.bench_mpc(bench.MIN_DURATION, backends=["casadi-hpipm", "ipopt", "flaky", "slow"],
                                   max_ticks=25, tick_limit_s=0.28)


def test_bench_mpc_reports_every_backend_on_the_same_ticks(mpc_figures: dict) -> None:
    weights = [key for key in mpc_figures if key.startswith("zmp_weight_")]
    assert weights == ["zmp_weight_50000", "zmp_weight_500"]  # the shipped weight, then the paper's
    for key in weights:
        result = mpc_figures[key]
        assert list(result["backends"]) == ["condensed", "casadi-hpipm", "ipopt", "flaky"]
        assert result["stopped"]["slow"]["ticks_attempted"] == 1
        assert result["backends"]["flaky"]["failures"] == 5  # ticks 5, 10, ..., 25
        assert (result["ticks"], result["ticks_compared"]) == (25, 20)
        for name, figures in result["backends"].items():
            assert result["speedup_vs_ipopt"][name] == pytest.approx(
                result["backends"]["ipopt"]["p50_ms"] / figures["p50_ms"])
            assert figures["zmp_dev_max_m"] < 1e-4, name  # the same QPs
        assert result["backends"]["casadi-hpipm"]["formulation"] == "multi-shooting, cold"
        assert result["backends"]["condensed"]["formulation"] == "condensed, warm"
    assert mpc_figures["zmp_weight_500"]["constrained_share"] > mpc_figures["zmp_weight_50000"]["constrained_share"]
    titles = list(mpc_figures["tables"])
    assert "ZMP weight 500 (paper-era): 20 of 25 ticks" in titles[1]
    rows = mpc_figures["tables"][titles[0]]
    assert rows[0] == mpc_bench.TABLE_HEADER and [row[0] for row in rows[1:]] == [
        "condensed", "casadi-hpipm", "ipopt", "flaky", "slow"]


@pytest.mark.parametrize("duration", [5.0, 5.3, 6.6, 9.0, 19.9, 20.0, 33.3])
def test_every_allowed_duration_gives_a_walk_that_steps(duration: float) -> None:
    scenario = bench_scenario(duration)
    plan = plan_walk(scenario.reference, duration, stage_params(scenario, ROBOT.defaults)["planner"])
    assert plan.stats["steps"] >= 2
    steps_walk, _, _ = mpc_bench.benchmark_walk(duration)
    assert sum(1 for f in steps_walk.footholds if f.impact_time > 0) >= 2  # a step and the closing one


def test_the_ik_benchmark_runs_on_a_real_plan() -> None:
    figures = bench_ik(bench.MIN_DURATION)
    assert figures["samples"] == 501 and figures["steps"] >= 2
    assert figures["residual_max"]["com"] < 1e-5


def test_the_end_to_end_benchmark_runs_in_a_fresh_process_at_the_shortest_duration() -> None:
    figures = bench.run("plan", duration=bench.MIN_DURATION)["plan"]
    assert figures["samples"] == 501 and figures["steps"] >= 2 and "warning" not in figures
    assert {"planner", "mpc", "ik"} <= set(figures["stages_ms"]) and figures["peak_rss_mb"] > 0


def _fake(log: list, name: str, steps: int = 3):
    def benchmark(duration: float, say) -> dict:
        log.append((name, duration))
        return {"steps": steps, "duration": duration}
    return benchmark


def test_run_applies_the_duration_to_every_benchmark_and_reports_each_as_it_ends(monkeypatch) -> None:
    events: list = []
    for name in bench.TARGETS:
        monkeypatch.setitem(bench.BENCHMARKS, name, _fake(events, name))
    bench.run("all", duration=7.0, on_result=lambda name, figures: events.append(("done", name)))
    assert events == [e for name in bench.TARGETS for e in ((name, 7.0), ("done", name))]
    events.clear()
    bench.run("all")
    assert events == [(name, bench.DEFAULT_DURATION[name]) for name in bench.TARGETS]
    with pytest.raises(ValueError, match="at least 5 s"):
        bench.run("planner", duration=4.0)


def test_cli_refuses_durations_below_the_minimum() -> None:
    result = runner.invoke(app, ["bench", "planner", "--duration", "4.9"])
    assert result.exit_code == 2
    assert "5" in result.output


def test_cli_prints_each_benchmark_when_it_ends(monkeypatch) -> None:
    def failing(duration: float, say) -> dict:
        raise SolverError("mpc", 1.0, "no backend solved the QP")

    monkeypatch.setitem(bench.BENCHMARKS, "mpc", failing)
    result = runner.invoke(app, ["bench", "all", "--duration", "5"])
    assert result.exit_code == 1
    assert "wpgen bench planner: figures" in result.stdout  # printed before the MPC benchmark failed
    assert "no backend solved" in result.stderr


def test_cli_says_when_a_benchmark_measured_nothing(monkeypatch) -> None:
    monkeypatch.setitem(bench.BENCHMARKS, "planner", _fake([], "planner", steps=0))
    result = runner.invoke(app, ["bench", "planner", "--duration", "5"])
    assert result.exit_code == 0
    assert bench.NOTHING_MEASURED in result.stderr


SHORT_WALK = """name: short_turn
robot: icub
duration: 2.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 0.5, x: 1.0, y: -0.3}
"""


@pytest.fixture(scope="module")
def sim_figures(tmp_path_factory) -> dict:
    from wpgen.bench.sim import bench_sim

    path = tmp_path_factory.mktemp("bench") / "short_turn.yaml"
    path.write_text(SHORT_WALK)
    return bench_sim(0.2, path)  # 20 ticks, each mode: playback, ideal, icub


def test_bench_sim_runs_playback_and_both_presets_of_each_mode_on_the_same_ticks(sim_figures: dict) -> None:
    from wpgen.bench import sim as sim_bench

    assert sim_figures["scenario"].endswith("short_turn.yaml") and sim_figures["ticks"] == 20
    assert list(sim_figures["runs"]) == [f"{mode} {kind}" for mode in ("position", "torque")
                                         for kind in ("playback", "ideal", "icub")]
    for name, run in sim_figures["runs"].items():
        assert run["ticks"] == 20, name
        assert run["simulated_s"] == pytest.approx(0.2, abs=0.011), name
        assert run["wall_s"] > 0 and run["cpu_s"] >= 0 and run["real_time_factor"] > 0, name
        assert run["tick_over_physics"] >= 1.0 - 1e-9 or "playback" in name, name
        assert {"tick", "physics"} <= set(run["p50_ms"]), name
        if not name.endswith("playback"):
            assert not run["fell"] and run["cpu_over_playback"] is not None, name
    assert "estimation" in sim_figures["runs"]["position icub"]["p50_ms"]
    assert "estimation" not in sim_figures["runs"]["position ideal"]["p50_ms"]  # ideal runs on the ground truth
    assert "qp" in sim_figures["runs"]["torque ideal"]["p50_ms"] and "ik" in sim_figures["runs"]["position ideal"]["p50_ms"]
    assert set(sim_figures["icub_overhead_pct"]) == {"position", "torque"}
    (title, rows), = sim_figures["tables"].items()
    assert "load average" in title and tuple(rows[0]) == sim_bench.TABLE_HEADER and len(rows) == 7
    assert all(len(row) == len(rows[0]) for row in rows)


def test_cli_bench_sim_passes_the_scenario_and_refuses_it_elsewhere(monkeypatch) -> None:
    seen: list = []

    def fake(duration: float, say, scenario=None) -> dict:
        seen.append((duration, scenario))
        return {"runs": {}, "tables": {"t": [["run"], ["x"]]}}

    monkeypatch.setitem(bench.BENCHMARKS, "sim", fake)
    result = runner.invoke(app, ["bench", "sim", "--scenario", "scenarios/straight.yaml", "--json"])
    assert result.exit_code == 0, result.output
    assert seen == [(bench.DEFAULT_DURATION["sim"], "scenarios/straight.yaml")]
    assert runner.invoke(app, ["bench", "planner", "--scenario", "scenarios/straight.yaml"]).exit_code == 2
