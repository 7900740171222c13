"""A "lost" walk (wpgen/loop/lost.py): the robot stands, but its CoM stopped following the plan. The detector, the
closed loop ending such a run (sim_<mode>.json, the CLI), and every reader of outcomes counting it as not walked."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from short_walk import short_steps
from typer.testing import CliRunner

from wpgen.cli import app
from wpgen.loop.lost import LostDetector, horizontal_com_error, lost_time_of
from wpgen.params import DT, ControllerParams

WALK = short_steps("short_lost") + """controller:
  lost_com_error: 0.0003
  lost_time: 0.05
"""
"""A short walk whose thresholds (0.3 mm for 50 ms, below the 0.5 mm CoM RMS of an ideal position walk) get it
lost within half a second: the cheap way to a lost run."""


def _feed(detector: LostDetector, errors: list[float]) -> list[bool]:
    """Samples every DT with the measured CoM `errors` [m] off a planned CoM at the origin, along a diagonal."""
    ref = np.zeros(3)
    return [detector.update(k * DT, np.array([e / np.sqrt(2), e / np.sqrt(2), 0.3]), ref)
            for k, e in enumerate(errors)]


def test_a_sustained_error_gets_the_walk_lost_after_lost_time() -> None:
    detector = LostDetector(com_error=0.10, time=0.5)
    answers = _feed(detector, [0.02] * 10 + [0.15] * 60)  # above 10 cm from t = 0.10 s
    assert answers.index(True) == 10 + 50  # 0.5 s later, on the sample of t = 0.60 s
    assert detector.t_lost == pytest.approx(0.60) and detector.error == pytest.approx(0.15)
    assert "0.15 m off its plan" in detector.reason and "since t = 0.10 s" in detector.reason
    assert all(answers[60:])  # lost stays lost


def test_a_transient_shorter_than_lost_time_is_not_lost() -> None:
    detector = LostDetector(com_error=0.10, time=0.5)
    # a recovered push: 0.4 s above 10 cm (up to 0.3 m), back, then 0.4 s more: never 0.5 s in a row
    errors = [0.01] * 10 + list(np.linspace(0.11, 0.3, 40)) + [0.05] + [0.2] * 40 + [0.01] * 50
    assert not any(_feed(detector, errors))
    assert detector.t_lost is None and detector.reason is None and detector.since is None


def test_the_error_is_horizontal_only() -> None:
    detector = LostDetector(com_error=0.01, time=0.0)
    assert not detector.update(0.0, np.array([0.0, 0.0, 0.5]), np.zeros(3))  # 0.5 m lower: not horizontal
    assert detector.update(0.01, np.array([0.0, 0.02, 0.0]), np.zeros(3))


def test_a_stored_table_is_checked_like_the_loop() -> None:
    t = np.arange(0, 200) * DT
    error = np.where(t >= 1.0, 0.12, 0.0)
    frame = pd.DataFrame({"t": t, "com_x": error, "com_y": 0.0, "com_ref_x": 0.0, "com_ref_y": 0.0})
    assert horizontal_com_error(frame).max() == pytest.approx(0.12)
    t_lost, reason = lost_time_of(frame, 0.10, 0.5)
    assert t_lost == pytest.approx(1.5) and reason
    assert lost_time_of(frame, 0.10, 1.5) == (None, None)  # 0.99 s above it in all


def test_the_defaults_are_params_of_the_controller() -> None:
    defaults = ControllerParams()
    assert defaults.lost_com_error == 0.05 and defaults.lost_time == 1.0


def test_a_sweep_variant_that_got_lost_has_status_lost(monkeypatch: pytest.MonkeyPatch) -> None:
    import wpgen.loop.closed_loop as closed_loop
    from wpgen.loop.closed_loop import SimResult
    from wpgen.sweep.task import STATUSES, run_job

    frame = pd.DataFrame({"t": [0.0, 0.01], "base_x": 0.0, "base_y": 0.0, "lfoot_contact_ref": 1,
                          "rfoot_contact_ref": 1})
    info = {"fell": False, "lost": True, "t_lost": 0.01, "failure": None, "metrics": {"com_rms": 0.2}}
    monkeypatch.setattr(closed_loop, "simulate", lambda *args, **kwargs: SimResult(frame, info))
    scenario = yaml.safe_load(WALK)
    result = run_job({"id": "x", "mode": "position", "values": {}, "scenario": scenario})
    assert "lost" in STATUSES and result["status"] == "lost" and result["error"] is None, result["error"]
    assert result["metrics"]["t_lost"] == 0.01


def test_lost_is_not_survived_nor_walked() -> None:
    from wpgen.report.sensing import walked
    from wpgen.sweep.campaign import survival
    from wpgen.sweep.robustness import matrix

    frame = pd.DataFrame({"scenario": "straight", "mode": "position", "case": ["a=1"] * 4,
                          "status": ["ok", "lost", "fell", "ok"], "push_force": [10.0, 20.0, 30.0, 40.0],
                          "com_rms": [0.001, 0.2, None, 0.002], "foot_landing_error_max": 0.001})
    row = survival(frame).iloc[0]
    assert (row["survived"], row["lost"], row["fell"], row["smallest_fall"]) == (2, 1, 1, 20.0)
    cell = matrix(frame).iloc[0]
    assert cell["lost"] == 1 and cell["fall_rate"] == 0.5
    assert not walked({"fell": False, "lost": True, "failure": None, "com_rms": 0.001})
    assert walked({"fell": False, "lost": False, "failure": None, "com_rms": 0.001})


def test_the_campaign_scatter_marks_the_lost_pushes(tmp_path: Path) -> None:
    from wpgen.sweep.campaign import scatter

    frame = pd.DataFrame({"mode": "position", "case": "step_adjustment=on", "status": ["ok", "lost", "fell"],
                          "push_force": [10.0, 20.0, 30.0], "push_direction": [0.0, 90.0, 180.0]})
    (figure,) = scatter(frame, tmp_path, "c")
    assert "lost" in figure.caption
    assert "lost (off its plan)" in (tmp_path / f"{figure.stem}.svg").read_text()


def test_a_lost_walk_ends_there_and_the_cli_says_so(tmp_path: Path) -> None:
    scenario = tmp_path / "short_lost.yaml"
    scenario.write_text(WALK)
    run = tmp_path / "run"
    result = CliRunner().invoke(app, ["simulate", str(scenario), "--mode", "position", "--out", str(run), "--quiet"])
    assert result.exit_code == 1, result.output  # like a fall
    assert "lost at t = " in result.output and "m off its plan" in result.output
    info = json.loads((run / "sim_position.json").read_text())
    assert info["lost"] is True and info["fell"] is False and info["completed"] is False
    assert 0.05 <= info["t_lost"] < 1.0 and info["t_fall"] is None
    assert "more than lost_com_error 0.0003 m" in info["lost_reason"] and info["lost_com_error"] > 0.0003
    frame = pd.read_parquet(run / "sim_position.parquet")
    assert len(frame) == round(info["t_lost"] / DT) + 1  # everything up to t_lost is kept
    assert info["metrics"]["com_rms"] is not None  # the metrics up to that time
    assert horizontal_com_error(frame)[-round(0.05 / DT) - 1:].min() > 0.0003


def test_a_lost_run_fails_the_regression_with_its_reason() -> None:
    from wpgen.regress.baseline import Baseline
    from wpgen.regress.metrics import SIM_METRICS, sim_metrics
    from wpgen.regress.regression import ScenarioReport, _judge
    from wpgen.regress.runner import StageOutcome
    from wpgen.regress.table import _stage_cell

    metrics = sim_metrics({"completed": False, "fell": False, "lost": True, "metrics": {}})
    assert metrics["lost"] is True
    message = "lost at t=3.20 s (CoM 0.0712 m off its plan: more than lost_com_error 0.05 m ...)"
    baseline = Baseline("short_walk", {"position": {"status": "ok", "metrics": {m.name: None for m in SIM_METRICS}}})
    report = ScenarioReport("short_walk", Path("short_walk.yaml"), Path("x.json"), {
        "position": StageOutcome("short_walk", "position", "ok", metrics, message)})
    _judge(report, baseline, ("position",), update=False)
    assert report.problems[0] == f"position.lost: {message}" and report.failed
    assert "lost" in _stage_cell(report, "position")
