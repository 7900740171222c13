"""`wpgen regress` (issue 10): passes on its baseline, fails naming the metric on a perturbed one, rewrites it with
--update saying what changed, reports missing or unreadable baselines and falls.

Fast: the scenario is tests/regress/short_walk.yaml (6.5 s), plan and position stages only; the public
scenarios run in .ci/run.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from wpgen.cli import app
from wpgen.regress import METRICS
from wpgen.regress.baseline import compare_value, read_baseline
from wpgen.regress.metrics import PLAN_STAGE, SIM_METRICS, tolerance_table
from wpgen.regress.regression import ScenarioReport, _judge
from wpgen.regress.runner import StageOutcome
from wpgen.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
WALK = ROOT / "tests" / "regress" / "short_walk.yaml"
FALL = ROOT / "tests" / "regress" / "pushed_over.yaml"
FAST = ["--stage", "plan", "--stage", "position", "--quiet"]
runner = CliRunner()


def invoke(*args: str | Path):
    return runner.invoke(app, ["regress", *map(str, args)])


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A baseline folder just written by --update (in this process: --jobs 1)."""
    folder = tmp_path_factory.mktemp("baselines")
    result = invoke(WALK, "--baselines", folder, "--update", "--jobs", "1", *FAST)
    assert result.exit_code == 0, result.output
    assert "1 of 1 baselines written" in result.output
    return folder


def perturbed(recorded: Path, tmp_path: Path, **changes: float) -> Path:
    """A copy of the recorded baselines with some metrics ("stage__metric") replaced."""
    folder = tmp_path / "baselines"
    shutil.copytree(recorded, folder)
    path = folder / "short_walk.json"
    data = json.loads(path.read_text())
    for key, value in changes.items():
        stage, metric = key.split("__")
        data["stages"][stage]["metrics"][metric] = value
    path.write_text(json.dumps(data))
    return folder


def test_the_baseline_holds_every_metric_of_the_table(recorded: Path) -> None:
    baseline = read_baseline(recorded / "short_walk.json")
    assert baseline.scenario == "short_walk" and baseline.scenario_sha256
    for stage in ("plan", "position"):
        assert baseline.stages[stage]["status"] == "ok"
        assert set(baseline.stages[stage]["metrics"]) == set(METRICS[stage])
    walk = baseline.stages["position"]["metrics"]
    assert walk["completed"] is True and walk["fell"] is False and walk["landings"] == 3
    assert baseline.stages["plan"]["metrics"]["steps"] == 3


def test_passes_on_its_baseline_on_worker_processes(recorded: Path) -> None:
    result = invoke(WALK, "--baselines", recorded, "--jobs", "2", *FAST)
    assert result.exit_code == 0, result.output
    assert "all 1 scenarios pass" in result.output
    assert "regress" in result.output and "short_walk" in result.output


def test_a_perturbed_baseline_fails_naming_the_scenario_and_the_metric(recorded: Path, tmp_path: Path) -> None:
    base = read_baseline(recorded / "short_walk.json").stages
    folder = perturbed(recorded, tmp_path, position__com_rms=base["position"]["metrics"]["com_rms"] / 3,
                       plan__steps=4, plan__zmp_margin_min=base["plan"]["metrics"]["zmp_margin_min"] + 0.005,
                       position__com_max=base["position"]["metrics"]["com_max"] * 3)
    result = invoke(WALK, "--baselines", folder, "--jobs", "1", *FAST)
    assert result.exit_code == 1, result.output
    for metric in ("position.com_rms", "plan.steps", "plan.zmp_margin_min"):
        assert f"FAIL short_walk: regression {metric}" in result.output, result.output
    assert "plan.replans" not in result.output  # only what moved
    assert "1 of 1 scenarios FAILED" in result.output
    # an improvement beyond the tolerance is reported, and does not fail the run
    improved = [line for line in result.output.splitlines() if "position.com_max" in line]
    assert len(improved) == 1 and "improved" in improved[0], result.output
    assert "better than the baseline beyond the tolerance: 1 metric(s)" in result.output
    assert "FAIL short_walk: regression position.com_max" not in result.output


def test_update_rewrites_the_baseline_and_says_what_changed(recorded: Path, tmp_path: Path) -> None:
    folder = perturbed(recorded, tmp_path, position__landings=7, plan__walk_end=1.25)
    result = invoke(WALK, "--baselines", folder, "--update", "--jobs", "1", *FAST)
    assert result.exit_code == 0, result.output
    assert "baseline changes (old -> new)" in result.output
    lines = {line.split("│")[2].strip(): line for line in result.output.splitlines() if line.count("│") >= 4}
    assert "7" in lines["position.landings"] and "3" in lines["position.landings"]
    assert "1.25 s" in lines["plan.walk_end"]
    fresh = read_baseline(recorded / "short_walk.json").stages
    rewritten = read_baseline(folder / "short_walk.json").stages
    assert rewritten["position"]["metrics"]["landings"] == 3
    assert rewritten["plan"]["metrics"]["walk_end"] == fresh["plan"]["metrics"]["walk_end"]
    assert not list(folder.glob(".*")), "no temporary file left behind"


def test_a_missing_baseline_is_bad_input_saying_how_to_create_it(tmp_path: Path) -> None:
    result = invoke(WALK, "--baselines", tmp_path)
    assert result.exit_code == 2, result.output
    assert "no baseline for scenario 'short_walk'" in result.output
    assert "wpgen regress --update" in result.output
    missing = invoke(WALK, "--baselines", tmp_path / "nowhere")
    assert missing.exit_code == 2 and "no such folder" in missing.output


def test_an_unreadable_baseline_or_an_unknown_scenario_is_bad_input(tmp_path: Path) -> None:
    (tmp_path / "short_walk.json").write_text('{"format_version": 1, "scenario": "short_walk",\n "stages": {,}}')
    result = invoke(WALK, "--baselines", tmp_path)
    assert result.exit_code == 2, result.output
    assert "short_walk.json:2: not valid JSON" in result.output
    result = invoke(tmp_path / "nope.yaml", "--baselines", tmp_path)
    assert result.exit_code == 2, result.output
    assert "nope.yaml" in result.output and "Traceback" not in result.output


def test_a_baseline_of_another_world_is_refused_saying_which(recorded: Path, tmp_path: Path) -> None:
    """A baseline records its world (plant.sensors); a run in another is not compared with it (exit 2)."""
    assert json.loads((recorded / "short_walk.json").read_text())["sensors"] == "icub"  # the iCub's default
    folder = tmp_path / "baselines"
    shutil.copytree(recorded, folder)
    path = folder / "short_walk.json"
    path.write_text(path.read_text().replace('"sensors": "icub"', '"sensors": "ideal"'))
    result = invoke(WALK, "--baselines", folder, "--jobs", "1", *FAST)
    assert result.exit_code == 2, result.output
    assert "measured with plant.sensors ideal" in result.output and "--sensors ideal" in result.output
    other = invoke(WALK, "--baselines", recorded, "--sensors", "ideal", "--jobs", "1", *FAST)
    assert other.exit_code == 2 and "measured with plant.sensors icub" in other.output


def test_a_fall_is_a_regression(tmp_path: Path) -> None:
    args = (FALL, "--baselines", tmp_path, "--stage", "position", "--jobs", "1", "--quiet")
    recorded = invoke(*args, "--update")
    assert recorded.exit_code == 1, recorded.output
    assert "FAIL pushed_over: position.fell: fell at t=" in recorded.output
    result = invoke(*args)  # even against a baseline that fell too
    assert result.exit_code == 1, result.output
    assert "FAIL pushed_over: position.fell" in result.output


def test_a_crash_is_a_reported_failure(monkeypatch: pytest.MonkeyPatch, recorded: Path) -> None:
    def crash(task):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr("wpgen.regress.runner._run_stage", crash)
    result = invoke(WALK, "--baselines", recorded, "--stage", "plan", "--jobs", "1", "--quiet")
    assert result.exit_code == 1, result.output
    assert "FAIL short_walk: plan failed: crashed: ZeroDivisionError: boom" in result.output
    assert "Traceback" not in result.output


def test_a_stage_the_baseline_has_must_still_run() -> None:
    baseline = read_baseline_dict({"plan": {"status": "ok", "metrics": {}},
                                   "torque": {"status": "ok", "metrics": {m.name: None for m in SIM_METRICS}}})
    report = ScenarioReport("short_walk", WALK, Path("x.json"), {
        "torque": StageOutcome("short_walk", "torque", "unavailable", message="not built"),
        "position": StageOutcome("short_walk", "position", "ok", {"completed": True, "fell": False}),
    })
    _judge(report, baseline, ("position", "torque"), update=False)
    assert report.problems == ["torque is not available in this version, but the baseline has it (not built)"]
    assert any("baseline has no position metrics" in note for note in report.notes)


def test_a_baseline_from_before_a_metric_was_added_or_dropped_still_judges(recorded: Path) -> None:
    """A baseline written before foot_tilt_max ... existed, and holding the dropped zmp_margin_min|p05: the new
    metrics are reported as new (not regressions), the dropped ones are ignored, and the rest is still checked."""
    now = read_baseline(recorded / "short_walk.json").stages["position"]["metrics"]
    added = ("foot_tilt_max", "cop_edge_fraction", "cop_zmp_rms", "cop_zmp_max", "torque_clipped_ticks",
             "torque_excess_max")
    old = {k: v for k, v in now.items() if k not in added} | {"zmp_margin_min": -1e-5, "zmp_margin_p05": 8e-6}
    report = ScenarioReport("short_walk", WALK, Path("x.json"), {
        "position": StageOutcome("short_walk", "position", "ok", now)})
    _judge(report, read_baseline_dict({"position": {"status": "ok", "metrics": old}}), ("position",), update=False)
    assert report.problems == []
    verdicts = {c.metric: c.verdict for c in report.checks}
    assert {verdicts[m] for m in ("foot_tilt_max", "cop_edge_fraction", "cop_zmp_rms", "cop_zmp_max")} == {"new"}
    assert verdicts["torque_clipped_ticks"] == "ok"  # position mode has none, nor had the baseline
    assert "zmp_margin_min" not in verdicts and verdicts["com_rms"] == "ok"
    worse = ScenarioReport("short_walk", WALK, Path("x.json"), {"position": StageOutcome(
        "short_walk", "position", "ok", now | {"cop_zmp_rms": now["cop_zmp_rms"] + 0.01})})
    _judge(worse, read_baseline_dict({"position": {"status": "ok", "metrics": now}}), ("position",), update=False)
    assert [p for p in worse.problems if "position.cop_zmp_rms" in p], worse.problems


def test_the_feet_metrics_catch_soft_servos() -> None:
    """The tolerances of the measured-feet metrics fire on the short walk at position kp 1000 (tests/
    test_sim_position.py measures it: 21 mrad, 20 %, 19 mm, 143 mm) against today's 2.6 mrad, 11 %, 12 mm, 117 mm."""
    today = {"foot_tilt_max": 0.0026, "cop_edge_fraction": 0.115, "cop_zmp_rms": 0.012, "cop_zmp_max": 0.117}
    soft = {"foot_tilt_max": 0.021, "cop_edge_fraction": 0.196, "cop_zmp_rms": 0.0194, "cop_zmp_max": 0.143}
    for name, value in soft.items():
        assert compare_value("position", METRICS["position"][name], today[name], value).verdict == "regressed", name
    clipped = METRICS["torque"]["torque_clipped_ticks"]
    assert compare_value("torque", clipped, 0, 1).verdict == "regressed"
    assert compare_value("torque", METRICS["torque"]["torque_excess_max"], 0.0, 0.01).verdict == "regressed"


def read_baseline_dict(stages: dict) -> object:
    from wpgen.regress.baseline import Baseline

    return Baseline("short_walk", stages)


@pytest.mark.parametrize("better, baseline, now, verdict", [
    ("lower", 1.0, 1.2, "ok"), ("lower", 1.0, 1.6, "regressed"), ("lower", 1.0, 0.4, "improved"),
    ("higher", 1.0, 0.4, "regressed"), ("higher", 1.0, 1.6, "improved"), ("equal", 1.0, 0.4, "regressed"),
    ("equal", 1.0, 1.6, "regressed"), ("lower", None, 1.0, "new"), ("lower", 1.0, None, "missing"),
    ("lower", None, None, "ok"),
])
def test_one_metric_against_its_tolerance(better: str, baseline, now, verdict: str) -> None:
    from wpgen.regress.metrics import Metric

    metric = Metric("x", "m", better, abs_tol=0.1, rel_tol=0.5)  # allowed: max(0.1, 0.5 * 1.0) = 0.5
    assert compare_value(PLAN_STAGE, metric, baseline, now).verdict == verdict


def test_required_values_hold_whatever_the_baseline() -> None:
    fell = METRICS["position"]["fell"]
    assert compare_value("position", fell, True, True).verdict == "regressed"
    assert compare_value("position", fell, True, False).verdict == "ok"


def test_the_readme_table_is_the_code_table() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert tolerance_table() in readme, "regenerate the README's table: wpgen.regress.metrics.tolerance_table()"


@pytest.mark.parametrize("world, folder", [("icub", "tests/baselines"), ("ideal", "tests/baselines/ideal")])
def test_the_committed_baselines_cover_every_public_scenario(world: str, folder: str) -> None:
    """In both worlds: the default (icub, .ci/run's `wpgen regress`) and the ideal one (`--sensors ideal`)."""
    for path in sorted((ROOT / "scenarios").glob("*.yaml")):
        name = load_scenario(path).name
        baseline = read_baseline(ROOT / folder / f"{name}.json")
        assert baseline.scenario == name and baseline.sensors == world
        for stage, entry in baseline.stages.items():
            if entry["status"] == "ok":
                assert set(entry["metrics"]) == set(METRICS[stage]), f"{name}: {stage}: rerun wpgen regress --update"
        assert {"plan", "position", "torque"} <= set(baseline.stages), f"{name}: a stage has no baseline"
