"""The random-push campaign of a sweep (issue 19): seeded draws, one push per variant, survival, its report."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

from wpgen.cli import app
from wpgen.sweep.campaign import draw_pushes, survival, totals
from wpgen.sweep.spec import parse_sweep
from wpgen.sweep.store import SweepStore
from wpgen.sweep.variants import Variants

runner = CliRunner()
SWEEPS = Path(__file__).parent.parent / "scenarios" / "sweeps"

CAMPAIGN = """\
name: campaign
scenarios: {straight: ../straight.yaml, turn_right: ../turn_right.yaml}
modes: [position, torque]
cases:
  - {knob: step_adjustment, level: "off", set: {planner.step_adjustment: false}, seeded: false}
  - {knob: step_adjustment, level: "on", set: {planner.step_adjustment: true}, seeded: false}
random_pushes: {count: 7, seed: 3, t: [2.0, 12.0], force: [10.0, 100.0], direction: [-180.0, 180.0]}
stop_after_push: 2.5
"""


def _variants(text: str) -> Variants:
    spec, lines = parse_sweep(text, "campaign.yaml")
    return Variants(spec, SWEEPS / "campaign.yaml", lines)


def test_draws_are_seeded_on_the_grid_and_within_their_ranges() -> None:
    pushes = draw_pushes(200, 3, (2.0, 12.0), (10.0, 100.0), (-180.0, 180.0), 0.1, "chest")
    assert pushes == draw_pushes(200, 3, (2.0, 12.0), (10.0, 100.0), (-180.0, 180.0), 0.1, "chest")
    assert pushes != draw_pushes(200, 4, (2.0, 12.0), (10.0, 100.0), (-180.0, 180.0), 0.1, "chest")
    for p in pushes:
        assert 2.0 <= p["t"] <= 12.0 and abs(p["t"] * 100 - round(p["t"] * 100)) < 1e-6
        assert 10.0 <= p["push_force"] <= 100.0 and -180.0 <= p["push_direction"] <= 180.0
        assert math.hypot(*p["force"][:2]) == pytest.approx(p["push_force"], abs=2e-3) and p["force"][2] == 0.0
        angle = math.degrees(math.atan2(p["force"][1], p["force"][0]))
        assert math.cos(math.radians(angle - p["push_direction"])) == pytest.approx(1.0, abs=1e-6)


def test_each_variant_holds_its_one_drawn_push_the_same_for_every_walk_case_and_mode() -> None:
    variants = _variants(CAMPAIGN)
    jobs = variants.grid_jobs()
    assert len(jobs) == 2 * 2 * 7 * 2  # scenarios x cases x pushes x modes
    for job in jobs:
        drawn = variants.pushes[job.values["push"]]
        (push,) = job.scenario["pushes"]
        assert push == {"t": drawn["t"], "body": "chest", "force": drawn["force"], "duration": 0.1}
        assert job.values["push_force"] == drawn["push_force"]
        assert job.scenario["planner"]["step_adjustment"] is job.values["case"].endswith("on")
    assert len({j.id for j in jobs}) == len(jobs)


@pytest.mark.parametrize("extra, field, message", [
    ("set:\n  pushes: [{t: 2.0, body: chest, force: [0, 30, 0], duration: 0.1}]\n", "random_pushes",
     "which set or vary also give"),
    ("", "random_pushes.force", "give [low, high]"),
])
def test_bad_campaign_exit_2(tmp_path: Path, extra: str, field: str, message: str) -> None:
    text = CAMPAIGN.replace("../", str(SWEEPS.parent) + "/") + extra
    if not extra:
        text = text.replace("force: [10.0, 100.0]", "force: [100.0, 10.0]")
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    result = runner.invoke(app, ["sweep", str(path), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2, result.output
    assert field in result.output and message in result.output and "Traceback" not in result.output
    assert not (tmp_path / "out").exists()


def _results(variants: Variants) -> list[dict]:
    """Results as a sweep writes them, the pushes above 60 N fallen (no simulation: the report's plumbing)."""
    out = []
    for job in variants.grid_jobs():
        fell = job.values["push_force"] > 60.0 and not (job.mode == "torque" and job.values["case"].endswith("on"))
        out.append({"id": job.id, "mode": job.mode, "values": job.values, "status": "fell" if fell else "ok",
                    "error": None, "metrics": {"t_fall": job.values["push_t"] + 0.5 if fell else None},
                    "seconds": 1.0, "meets": not fell})
    return out


def test_survival_counts_the_pushes_per_walk_mode_and_case() -> None:
    import pandas as pd

    from wpgen.sweep.store import results_frame

    variants = _variants(CAMPAIGN)
    frame = results_frame(_results(variants))
    rows = survival(frame)
    assert len(rows) == 2 * 2 * 2 and set(rows["pushes"]) == {7}
    strong = sum(p["push_force"] > 60.0 for p in variants.pushes)
    off = rows[(rows["mode"] == "position") & (rows["case"] == "step_adjustment=off")]
    assert set(off["survived"]) == {7 - strong}
    on = totals(frame).set_index(["mode", "case"]).loc[("torque", "step_adjustment=on")]
    assert on["pushes"] == 14 and on["survival"] == 1.0 and math.isnan(on["smallest_fall"])
    assert isinstance(rows, pd.DataFrame)


def test_report_of_a_campaign_folder(tmp_path: Path) -> None:
    from wpgen.sweep.runner import _description

    spec, lines = parse_sweep(CAMPAIGN, "campaign.yaml")
    variants = Variants(spec, SWEEPS / "campaign.yaml", lines)
    folder = tmp_path / "campaign"
    store = SweepStore(folder)
    store.open(spec.name, _description(spec, SWEEPS / "campaign.yaml"))
    results = _results(variants)
    for r in results:
        store.write(r)
    store.write_results(results)
    report = tmp_path / "report"
    result = runner.invoke(app, ["report", str(folder), "--out", str(report)])
    assert result.exit_code == 0, result.output
    html = (report / "index.html").read_text()
    assert "Random-push campaign" in html and "campaign_campaign_torque.png" in html
    table = (report / "campaign.md").read_text()
    assert "| torque | step_adjustment=on | 14/14 | 100% |" in table


def test_push_recovery_section_draws_the_studies(tmp_path: Path) -> None:
    """The report's push-recovery section from the studies' JSON: the committed demo (off falls, on walks, the
    swing's foothold moved), a thresholds file and a campaign file; a missing study is a note naming its command."""
    import json
    import shutil

    from wpgen.report.push_recovery import RECOVERY_FILE, push_recovery_section, studies_dir

    demo = json.loads((studies_dir() / RECOVERY_FILE).read_text())
    assert demo["runs"]["off"]["fell"] and not demo["runs"]["on"]["fell"] and demo["runs"]["on"]["adjustments"]
    studies = tmp_path / "studies"
    studies.mkdir()
    assert push_recovery_section(tmp_path, studies) is None
    shutil.copy(studies_dir() / RECOVERY_FILE, studies / RECOVERY_FILE)
    row = {"world": "ideal", "mode": "torque", "phase": "single", "direction": "+y", "survived": 75.0, "fell": 80.0,
           "impulse": 7.5, "t_push": 3.62, "trials": 7, "seconds": 1.0}
    (studies / "thresholds.json").write_text(json.dumps({"results": [{**row, "adjustment": False},
                                                                     {**row, "adjustment": True, "survived": 103.0}]}))
    figures = tmp_path / "figures"
    figures.mkdir()
    section = push_recovery_section(figures, studies)
    assert section is not None and (figures / "push_recovery.png").is_file()
    (table,) = section.tables
    assert table.rows == (("ideal", "torque", "75 -> 103"),)
    assert any("campaign" in note for note in section.notes)
