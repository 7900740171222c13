"""`wpgen sweep`: variants on a Dask LocalCluster, one atomic result each, resumable; bad sweep files exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from wpgen.cli import app
from wpgen.io import dumps_json
from wpgen.sweep.bisect import BisectGroup
from wpgen.sweep.paths import PathError, apply_override, parse_path
from wpgen.sweep.spec import load_sweep
from wpgen.sweep.task import run_job
from wpgen.sweep.variants import Variants

runner = CliRunner()

SHORT = """\
name: short
robot: icub
duration: 6.0
reference: {kind: steps, count: 2, length: 0.1, duration: 1.0, double_support: 0.3, turn: 0.0}
planner: {t_min: 1.0}
"""

FOUR = """\
name: four
base: short.yaml
modes: [plan]
metrics: [speed, steps, support_margin_min, wbzmp_margin_min]
vary:
  reference.length: [0.08, 0.1]
  reference.double_support: {start: 0.2, stop: 0.3, step: 0.1}
"""


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def four(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """A 4-variant plan-only sweep run once on a 2-worker LocalCluster: (sweep file, sweep folder)."""
    folder = tmp_path_factory.mktemp("sweep")
    _write(folder, "short.yaml", SHORT)
    spec = _write(folder, "four.yaml", FOUR)
    out = folder / "out"
    result = runner.invoke(app, ["sweep", str(spec), "--out", str(out), "--workers", "2"])
    assert result.exit_code == 0, result.output
    return spec, out


def test_four_variants_match_one_by_one(four: tuple[Path, Path]) -> None:
    spec_path, out = four
    spec, lines = load_sweep(spec_path)
    jobs = Variants(spec, spec_path, lines).grid_jobs()
    assert len(jobs) == 4 and len({j.id for j in jobs}) == 4
    frame = pd.read_parquet(out / "results.parquet")
    assert list(frame["id"]) == [j.id for j in jobs]
    assert set(frame["status"]) == {"ok"}
    for job in jobs:
        stored = json.loads((out / "variants" / f"{job.id}.json").read_text())
        alone = json.loads(dumps_json(run_job(job.as_dict())))
        wanted = {k: alone["metrics"][k] for k in spec.metrics}
        assert stored["metrics"] == wanted
        assert stored["scenario_spec"] == job.scenario and stored["wpgen_version"]
        assert stored["values"] == job.values
    assert sorted(frame["reference.double_support"].unique()) == [0.2, 0.3]


def test_resumed_sweep_skips_finished_variants(four: tuple[Path, Path]) -> None:
    spec, out = four
    files = sorted((out / "variants").glob("*.json"))
    stamps = {p: p.stat().st_mtime_ns for p in files}
    again = runner.invoke(app, ["sweep", str(spec), "--out", str(out)])
    assert again.exit_code == 0, again.output
    assert "4 already done" in again.output
    assert {p: p.stat().st_mtime_ns for p in files} == stamps
    files[0].unlink()  # as if interrupted before that variant finished
    resumed = runner.invoke(app, ["sweep", str(spec), "--out", str(out), "--workers", "1"])
    assert resumed.exit_code == 0, resumed.output
    assert "3 already done" in resumed.output and "1 run on 1 worker" in resumed.output
    assert files[0].exists()
    assert {p: p.stat().st_mtime_ns for p in files[1:]} == {p: stamps[p] for p in files[1:]}
    assert len(pd.read_parquet(out / "results.parquet")) == 4


def test_failing_variant_is_a_result(tmp_path: Path) -> None:
    _write(tmp_path, "short.yaml", SHORT)
    spec = _write(tmp_path, "fail.yaml", """\
name: fail
base: short.yaml
modes: [plan]
set: {planner.t_min: 0.3, planner.d_max: 0.6, reference.duration: 0.3, reference.double_support: 0.1}
vary:
  reference.length: [0.45]
""")
    out = tmp_path / "out"
    result = runner.invoke(app, ["sweep", str(spec), "--out", str(out), "--workers", "1"])
    assert result.exit_code == 0, result.output
    assert "1 failed" in result.output
    (stored,) = [json.loads(p.read_text()) for p in (out / "variants").glob("*.json")]
    assert stored["status"] == "failed" and "ik at t=" in stored["error"]
    row = pd.read_parquet(out / "results.parquet").iloc[0]
    assert row["status"] == "failed" and "unreachable" in row["error"]


@pytest.mark.parametrize("text, where, what", [
    ("name: b\nbase: short.yaml\nmodes: [plan, walk]\n", "b.yaml:3", "modes.1"),
    ("name: b\nbase: short.yaml\nmodes: [position]\nset:\n  pushes: [{t: 2.0, body: pelvis, force: [0, 30, 0], "
     "duration: 0.1}]\nvary:\n  reference.length: [0.08, 0.1]\n", "b.yaml:5", "no body 'pelvis' in robot 'icub'; valid: "),
    ("name: b\nbase: short.yaml\nmodes: [plan]\nvary:\n  pushes[0].force[1]: [10]\n", "b.yaml:5", "no item 0"),
    ("name: b\nbase: short.yaml\nmodes: [plan]\nvary:\n  reference.length: [0.08]\n  planner.t_min: [1.0, 1.2]\n",
     "b.yaml:6", "vary.planner.t_min"),
    ("name: b\nbase: short.yaml\nmodes: [plan]\nmetrics: [com_rms]\n", "b.yaml:4", "unknown metric 'com_rms'"),
    ("name: b\nbase: short.yaml\nmodes: [plan]\nvary:\n  reference.length: {start: 0.1, stop: 0.05, step: 0.01}\n",
     "b.yaml:5", "below start"),
    ("name: b\nbase: short.yaml\nmodes: [plan]\nvary: {reference.lenght: [0.1]}\n", "b.yaml:4", "unknown key"),
    ("name: b\nbase: missing.yaml\nmodes: [plan]\n", "b.yaml:2", "no scenario file"),
    ("name: b\nbase: short.yaml\nmodes: [plan]\nsearch: {kind: bisect, parameter: reference.length, low: 0.1, "
     "high: 0.1, tolerance: 0.01}\n", "b.yaml:4", "low and high must differ"),
])
def test_bad_sweep_file_exit_2(tmp_path: Path, text: str, where: str, what: str) -> None:
    _write(tmp_path, "short.yaml", SHORT)
    spec = _write(tmp_path, "b.yaml", text)
    out = tmp_path / "out"
    result = runner.invoke(app, ["sweep", str(spec), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert where in result.output and what in result.output, result.output
    assert "Traceback" not in result.output
    assert not out.exists()


def test_vary_base_runs_the_grid_on_each_scenario_file(tmp_path: Path) -> None:
    _write(tmp_path, "short.yaml", SHORT)
    _write(tmp_path, "other.yaml", SHORT.replace("name: short", "name: other").replace("turn: 0.0", "turn: 0.05"))
    spec_path = _write(tmp_path, "b.yaml", "name: b\nbase: short.yaml\nmodes: [plan]\nset: {plant.seed: 7}\n"
                                             "vary:\n  base: [short.yaml, other.yaml]\n  reference.length: [0.08, 0.1]\n")
    spec, lines = load_sweep(spec_path)
    jobs = Variants(spec, spec_path, lines).grid_jobs()
    assert [(j.scenario["name"], j.scenario["reference"]["turn"], j.values["reference.length"]) for j in jobs] == [
        ("short", 0.0, 0.08), ("short", 0.0, 0.1), ("other", 0.05, 0.08), ("other", 0.05, 0.1)]
    assert all(j.scenario["plant"]["seed"] == 7 and "base" not in j.scenario for j in jobs)
    assert len({j.id for j in jobs}) == 4
    bad = _write(tmp_path, "c.yaml", "name: c\nbase: short.yaml\nmodes: [plan]\nvary:\n  base: [gone.yaml]\n")
    result = runner.invoke(app, ["sweep", str(bad), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2 and "no scenario file" in result.output and "vary.base" in result.output, result.output


def test_override_paths() -> None:
    assert parse_path("pushes[0].force[1]") == ("pushes", 0, "force", 1)
    data = {"name": "a", "pushes": [{"t": 1.0, "force": [0, 0, 0]}]}
    assert apply_override(data, "pushes[0].force[1]", 40)["pushes"][0]["force"] == [0, 40, 0]
    assert apply_override(data, "controller.torque_com_kp", 5)["controller"] == {"torque_com_kp": 5}
    assert data["pushes"][0]["force"] == [0, 0, 0]  # a copy
    for bad in ("pushes[1].t", "a..b", "reference.x"):
        with pytest.raises(PathError):
            apply_override(data, bad, 1)


def test_bisection_brackets_the_threshold() -> None:
    group = BisectGroup({}, "plan", "pushes[0].force[1]", 0.0, 100.0, 5.0)
    threshold = 37.0
    while not group.finished:
        for value in group.next_values():
            group.record(value, value < threshold)
    passed, failed = group.bracket()
    assert passed < threshold <= failed and failed - passed <= 5.0
    assert group.summary()["trials"] <= group.trials_bound()
    strong = BisectGroup({}, "plan", "x", 0.0, 100.0, 5.0)
    for value in strong.next_values():
        strong.record(value, True)
    assert strong.finished and strong.summary()["note"] == "high still meets the requirements"


@pytest.mark.parametrize("threshold, survived, fell, trials", [(137.0, 135.9375, 140.625, 7), (400.0, 300.0, None, 1),
                                                              (3.0, 0.0, 4.6875, 7)])
def test_largest_push_is_the_sweeps_bisection(monkeypatch: pytest.MonkeyPatch, threshold: float, survived: float,
                                              fell: float | None, trials: int) -> None:
    """wpgen.loop.pushes bisects with BisectGroup (one bisection in the code): same brackets, trials counted."""
    import wpgen.pipeline
    from wpgen.loop import pushes

    tried = []

    def survives(scenario, mode, feedback, t_push, force, **kwargs) -> bool:
        tried.append(force)
        return abs(force) < threshold

    monkeypatch.setattr(pushes, "survives", survives)
    monkeypatch.setattr(pushes, "push_time", lambda plan, phase: 3.62)
    monkeypatch.setattr(wpgen.pipeline, "plan_scenario", lambda scenario: type("P", (), {"plan": None})())
    result = pushes.largest_push(object(), "torque", "single", -1)
    assert (result.survived, result.fell, result.trials) == (survived, fell, trials)
    assert tried[0] == -300.0 and len(tried) == trials and all(f < 0 for f in tried)


def test_stop_at_ends_a_simulation_on_the_control_grid() -> None:
    from wpgen.loop.pushes import stop_at
    from wpgen.params import DT

    should_stop = stop_at(0.05)
    assert [should_stop() for _ in range(7)] == [False] * round(0.05 / DT) + [True, True]


def test_report_of_a_sweep_folder(four: tuple[Path, Path], tmp_path: Path) -> None:
    _, out = four
    report = tmp_path / "report"
    result = runner.invoke(app, ["report", str(out), "--out", str(report)])
    assert result.exit_code == 0, result.output
    html = (report / "index.html").read_text()
    assert "four_plan_speed.png" in html and "Every variant" in html
    assert (report / "four_plan_speed.png").is_file()


def test_existing_cluster_is_used_unchanged(tmp_path: Path) -> None:
    from distributed import Client, LocalCluster

    _write(tmp_path, "short.yaml", SHORT)
    spec = _write(tmp_path, "one.yaml", FOUR.replace("[0.08, 0.1]", "[0.08]").replace("step: 0.1}", "step: 0.2}"))
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        before = set(client.scheduler_info()["workers"])
        result = runner.invoke(app, ["sweep", str(spec), "--out", str(tmp_path / "out"), "--scheduler",
                                     cluster.scheduler_address])
        assert result.exit_code == 0, result.output
        assert "1 ok" in result.output and "1 run on 1 worker" in result.output
        assert set(client.scheduler_info()["workers"]) == before  # still running, same workers
    refused = runner.invoke(app, ["sweep", str(spec), "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"])
    assert refused.exit_code == 2 and "--workers" in refused.output


def test_bisection_sweep_and_its_resume(tmp_path: Path) -> None:
    _write(tmp_path, "short.yaml", SHORT)
    spec = _write(tmp_path, "bis.yaml", """\
name: bis
base: short.yaml
modes: [plan]
set: {planner.d_max: 0.4}
require: {support_margin_min: {min: 0.015}}
search: {kind: bisect, parameter: reference.length, low: 0.05, high: 0.3, tolerance: 0.05}
""")
    out = tmp_path / "out"
    result = runner.invoke(app, ["sweep", str(spec), "--out", str(out), "--workers", "1"])
    assert result.exit_code == 0, result.output
    (group,) = json.loads((out / "bisect.json").read_text())["groups"]
    frame = pd.read_parquet(out / "results.parquet")
    assert len(frame) == group["trials"] and group["finished"]
    met = frame.set_index("reference.length")["meets"]
    if group["passed"] is not None and group["failed"] is not None:
        assert met[group["passed"]] and not met[group["failed"]]
        assert abs(group["failed"] - group["passed"]) <= 0.05
    again = runner.invoke(app, ["sweep", str(spec), "--out", str(out)])
    assert again.exit_code == 0 and f"{group['trials']} already done" in again.output, again.output
    assert json.loads((out / "bisect.json").read_text())["groups"] == [group]
