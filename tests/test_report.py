"""``wpgen report`` (issue 10): a short walk's report writes every file it lists, its figures are deterministic,
a missing torque simulation leaves the other sections, and the page loads in a browser with nothing missing."""

from __future__ import annotations

import dataclasses
import json
import re
import shutil
import subprocess

import pytest
from typer.testing import CliRunner

from wpgen.cli import app
from wpgen.report.build import build_report, build_sections, paper_section
from wpgen.report.figures_walk import footsteps_figure
from wpgen.report.html import render_index
from wpgen.report.paper import paper_claims
from wpgen.report.runs import gather_run
from wpgen.report.sensing import gather_sensing, sensing_section, sensing_table
from wpgen.report.tables import comparison_table

WALK = """
name: report_walk
robot: icub
duration: 7.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 0.5, x: 1.0, y: -0.3}
    - {t: 3.0, x: 0.0, y: 0.0}
"""

MODES = ("position", "open-loop", "torque")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    root = tmp_path_factory.mktemp("report")
    scenario = root / "report_walk.yaml"
    scenario.write_text(WALK)
    lines: list[str] = []
    out = build_report([(scenario, MODES)], root / "out", runs_dir=root / "runs", video_seconds=1.0,
                       progress=lines.append, sensing=("position",))  # the twin of position only: cheaper
    return root, scenario, out, lines


def _torque_or_skip(run) -> None:
    if "torque" in run.missing:
        pytest.skip(f"torque simulation not available in this version: {run.missing['torque']}")


def test_the_report_writes_every_file_it_lists(report) -> None:
    root, _, out, lines = report
    html = (out / "index.html").read_text()
    listed = set(re.findall(r'(?:src|href)="([^"#]+)"', html))
    present = {p.name for p in out.iterdir()}
    assert listed and listed <= present, f"listed but not written: {sorted(listed - present)}"
    assert present - {"index.html"} <= listed, f"written but not shown: {sorted(present - {'index.html'} - listed)}"
    for stem in ("footsteps_report_walk", "zmp_report_walk", "steps_report_walk", "com_report_walk_position",
                 "com_report_walk_open-loop", "timing"):
        assert {f"{stem}.png", f"{stem}.svg"} <= present, stem
    stills = sorted(p for p in present if re.fullmatch(r"fig[35]_report_walk_position_[0-9.]+s\.png", p))
    assert len(stills) == 4, present
    assert "video_report_walk_position.mp4" in present
    assert any(line.startswith("simulate report_walk") for line in lines)


def test_torque_figures_when_torque_is_available(report) -> None:
    root, scenario, out, _ = report
    run = gather_run(scenario, root / "runs", MODES)
    _torque_or_skip(run)
    present = {p.name for p in out.iterdir()}
    assert {"fig7_report_walk_torque.png", "fig8_report_walk_torque.png", "video_report_walk_torque.mp4"} <= present


def test_up_to_date_runs_are_reused_and_figures_are_deterministic(report, tmp_path) -> None:
    root, scenario, out, _ = report
    lines: list[str] = []
    run = gather_run(scenario, root / "runs", MODES, lines.append)
    assert lines == [], "an up-to-date plan and its simulations are reused, not redone"
    footsteps_figure(run, tmp_path)
    for name in ("footsteps_report_walk.png", "footsteps_report_walk.svg"):
        assert (tmp_path / name).read_bytes() == (out / name).read_bytes(), name
    svg = (out / "zmp_report_walk.svg").read_text()
    assert "<dc:date>" not in svg


def test_a_missing_torque_simulation_leaves_the_other_sections(report, tmp_path) -> None:
    root, scenario, _, _ = report
    run = gather_run(scenario, root / "runs", MODES)
    without = dataclasses.replace(run, sims={m: s for m, s in run.sims.items() if m != "torque"},
                                  missing={"torque": "torque simulation not available: not built yet"})
    sections = build_sections([without], tmp_path, paper_set=False, video_seconds=0.0, progress=lambda _l: None)
    html = render_index("t", {"line": ""}, sections)
    assert "torque simulation not available: not built yet" in html
    assert "not simulated" in html  # the comparison table keeps a row for it
    assert not list(tmp_path.glob("fig7_*")) and list(tmp_path.glob("com_*_position.png"))
    assert list(tmp_path.glob("lfoot_*_position.png"))  # the left foot in position control stands in for Fig. 8
    assert "Footsteps from above" in html and "Computation time" in html


def _with_sim(run, mode: str, **info):
    """The run with the `mode` simulation's JSON changed (a run folder that fell, failed, ... without simulating)."""
    sim = run.sims[mode]
    return dataclasses.replace(run, sims={**run.sims, mode: dataclasses.replace(sim, info={**sim.info, **info})})


def _row(runs, figure: str) -> tuple[str, str]:
    """(verdict, ours) of the claims row of `figure` ("Fig. 5", "Fig. 7-8", ...)."""
    rows = [row for row in paper_claims(runs).rows if row[0] == figure]
    assert len(rows) == 1, rows
    return rows[0][3], rows[0][2]


def _slow_steps(run):
    """The run's footsteps with every time 3x (its steps then last >= 3 s, as the paper's torque walk)."""
    steps = run.footsteps.copy()
    steps[["impact_time", "lift_time"]] *= 3.0
    return dataclasses.replace(run, footsteps=steps, meta={**run.meta, "planner": {**run.meta["planner"], "t_max": 15.0}})


def test_paper_claims_are_computed_with_a_verdict(report) -> None:
    root, scenario, out, _ = report
    html = (out / "index.html").read_text()
    verdicts = re.findall(r'class="status-(\w+)"', html)
    assert verdicts and set(verdicts) <= {"matched", "beaten", "short"}
    run = gather_run(scenario, root / "runs", MODES)
    _torque_or_skip(run)
    rows = {row[0]: row for row in paper_claims([run]).rows if row[0] != "IV-A"}
    assert [r[0] for r in paper_claims([run]).rows] == ["Fig. 3", "Fig. 5", "Fig. 7-8", "IV-A", "IV-A"]
    assert rows["Fig. 3"][3] == "short" and "no straight run" in rows["Fig. 3"][2]
    assert rows["Fig. 5"][3] == "matched"  # a joystick walk with the paper's limits speaks to the variable timing
    verdict, ours = _row([run], "Fig. 7-8")  # steps of 1.3 s: not the paper's >= 3 s torque walk
    assert verdict == "short" and "steps shorter than 3 s" in ours
    assert "feet corrections from the measured feet" in ours and "mm RMS from the desired" in ours
    # the same torque walk with >= 3 s steps matches: CoM tracked, feet corrected and landed on the corrections
    verdict, ours = _row([_slow_steps(run)], "Fig. 7-8")
    assert verdict == "matched", ours
    corrections = len(run.sims["torque"].info["feet_corrections"])
    assert corrections > 0 and f"{corrections} feet corrections" in ours
    # the loop rows: the controller modules summed per tick against the paper's 8 ms
    for per_tick, expected in ((3.0, "beaten"), (6.0, "matched"), (9.0, "short")):
        timed = _with_sim(_with_sim(run, "position", timings={"tick": {"count": 10, "total": 999.0},
                                                              "mpc": {"count": 10, "total": 4.0 * per_tick},
                                                              "ik": {"count": 10, "total": 6.0 * per_tick},
                                                              "physics": {"count": 10, "total": 900.0}}),
                          "torque", timings={})
        loop_rows = [row for row in paper_claims([timed]).rows if row[0] == "IV-A"]
        assert len(loop_rows) == 1 and loop_rows[0][3] == expected, (per_tick, loop_rows)
        assert f"{per_tick:.2f} ms" in loop_rows[0][2]


def test_a_fallen_failed_or_interrupted_run_turns_its_rows_short(report) -> None:
    root, scenario, _, _ = report
    run = _slow_steps(gather_run(scenario, root / "runs", MODES))
    _torque_or_skip(run)
    assert _row([run], "Fig. 7-8")[0] == "matched" and _row([run], "Fig. 5")[0] == "matched"
    fell = _with_sim(run, "torque", fell=True, completed=False, t_fall=2.0, simulated_time=2.0)
    verdict, ours = _row([fell], "Fig. 7-8")
    assert verdict == "short" and "fell at 2.00 s" in ours and "without falling" not in ours
    failed = _with_sim(run, "torque", completed=False, failure="mpc at t=3.20 s: infeasible", simulated_time=3.2)
    verdict, ours = _row([failed], "Fig. 7-8")
    assert verdict == "short" and "failure: mpc at t=3.20 s: infeasible" in ours
    stopped = _with_sim(run, "position", completed=False, interrupted=True, simulated_time=4.0)
    verdict, ours = _row([stopped], "Fig. 5")
    assert verdict == "short" and "interrupted at 4.00 s" in ours
    uncorrected = _with_sim(run, "torque", feet_corrections=[])
    verdict, ours = _row([uncorrected], "Fig. 7-8")
    assert verdict == "short" and "no feet corrections" in ours
    off = _with_sim(run, "torque", metrics={**run.sims["torque"].metrics, "com_rms": 0.02})
    verdict, ours = _row([off], "Fig. 7-8")
    assert verdict == "short" and "CoM tracking" in ours


def test_push_survived_only_when_the_run_walked_to_its_end(report) -> None:
    from wpgen.scenario.schema import Push

    root, scenario, _, _ = report
    run = gather_run(scenario, root / "runs", ("position",))
    pushed = dataclasses.replace(run, scenario=run.scenario.model_copy(
        update={"pushes": [Push(t=1.0, body="chest", force=[0.0, 50.0, 0.0], duration=0.1)]}))
    header = comparison_table([pushed]).header
    column, outcome = header.index("push survived"), header.index("outcome")
    assert comparison_table([pushed]).rows[0][column] == "yes"
    failed = _with_sim(pushed, "position", completed=False, failure="mpc at t=1.30 s: infeasible", simulated_time=1.3)
    row = comparison_table([failed]).rows[0]
    assert row[column] == "no (failure: mpc at t=1.30 s: infeasible)" and row[outcome].startswith("failure")
    fell = _with_sim(pushed, "position", completed=False, fell=True, t_fall=1.5)
    assert comparison_table([fell]).rows[0][column] == "no (fell at 1.50 s)"
    lost = _with_sim(pushed, "position", completed=False, lost=True, t_lost=2.5, lost_com_error=0.07)
    row = comparison_table([lost]).rows[0]
    assert row[column] == "no (lost at 2.50 s, CoM 0.07 m off its plan)" and row[outcome].startswith("lost at 2.50 s")
    stopped = _with_sim(pushed, "position", completed=False, interrupted=True, simulated_time=1.2)
    assert comparison_table([stopped]).rows[0][column] == "unknown (interrupted at 1.20 s)"


def test_the_sensing_section_puts_the_ideal_twin_beside_the_icub_walk(report, tmp_path) -> None:
    """The iCub walks in the icub world by default (issue 17): its twin is the ideal world's, and the other way."""
    root, scenario, out, _ = report
    own = json.loads((root / "runs" / "report_walk" / "sim_position.json").read_text())
    assert own["sensors"]["preset"] == "icub" and own["delay"] == 10 and own["state_estimation"] == "estimated"
    assert own["estimator"]["com_rms"] is not None
    twin = json.loads((root / "runs" / "report_walk-ideal" / "sim_position.json").read_text())
    assert twin["sensors"]["preset"] == "ideal" and twin["delay"] == 0 and twin["state_estimation"] == "ground_truth"
    assert not (root / "runs" / "report_walk-icub").exists()
    html = (out / "index.html").read_text()
    assert "Ideal vs iCub-like sensing" in html
    run = gather_run(scenario, root / "runs", MODES)
    sensing = gather_sensing([run], root / "runs", ("position",))  # current: reused, not simulated again
    assert sensing.sims["report_walk"]["position"].info["wall_time"] == twin["wall_time"]
    table = sensing_table([run], sensing)
    rows = {(r[1], r[2]): r for r in table.rows}
    assert set(rows) == {(m, w) for m in ("position", "torque") for w in ("ideal", "icub")}
    assert rows[("position", "ideal")][7] == "—" and rows[("position", "icub")][9] != "—"
    assert rows[("torque", "ideal")][6] == "not simulated"  # the fixture asked for the position twin only
    studies = tmp_path / "studies"
    studies.mkdir()
    (studies / "push_thresholds.json").write_text(json.dumps({"command": "wpgen push", "results": [
        {"world": w, "mode": "position", "phase": "double", "direction": 1, "survived": f, "fell": f + 10}
        for w, f in (("ideal", 90.0), ("icub", 60.0))]}))
    section = sensing_section([run], sensing, studies)
    push = next(t for t in section.tables if t.title.startswith("Push"))
    assert [r[:3] for r in push.rows] == [("position", "ideal", "90"), ("position", "icub", "60")]
    assert any("step_time.json not found" in n for n in section.notes)


def test_a_simulation_knows_its_world() -> None:
    """The twin is the other world of the two compared; a run in neither (another delay or seed) is compared with
    icub and labelled as simulated."""
    from wpgen.report.sensing import world_of

    icub = {"sensors": {"preset": "icub"}, "seed": 0, "delay": 10.0, "state_estimation": "estimated"}
    ideal = {"sensors": {"preset": "ideal"}, "seed": 4, "delay": 0.0, "state_estimation": "ground_truth"}
    assert world_of(icub) == "icub" and world_of(ideal) == "ideal"
    assert world_of({**icub, "delay": 20.0}) is None and world_of({**icub, "seed": 3}) is None
    assert world_of({**ideal, "state_estimation": "estimated"}) is None


def test_cli_report_of_a_run_folder(report, tmp_path) -> None:
    root, _, _, _ = report
    result = CliRunner().invoke(app, ["report", str(root / "runs" / "report_walk"), "--out", str(tmp_path / "r"),
                                      "--runs", str(root / "runs"), "--modes", "position", "--video-seconds", "0",
                                      "--quiet"])
    assert result.exit_code == 0, result.output
    assert result.stdout.strip().endswith("index.html") and (tmp_path / "r" / "index.html").is_file()
    (tmp_path / "notes.txt").write_text("mine")
    refused = CliRunner().invoke(app, ["report", str(root / "runs" / "report_walk"), "--out", str(tmp_path),
                                       "--runs", str(root / "runs"), "--modes", "position", "--quiet"])
    assert refused.exit_code == 2 and "not a previous report" in refused.output
    bad = CliRunner().invoke(app, ["report", "--modes", "sideways"])
    assert bad.exit_code == 2


CHECK = """
<script>
window.addEventListener("load", async () => {
  const videos = [...document.querySelectorAll("video")];
  await Promise.all(videos.map(v => v.readyState >= 1 ? null : new Promise(done => {
    v.addEventListener("loadedmetadata", done); v.addEventListener("error", done); v.load();
  })));
  const result = {
    images: [...document.images].map(i => ({src: i.getAttribute("src"), ok: i.complete && i.naturalWidth > 0})),
    videos: videos.map(v => ({src: v.getAttribute("src"), ok: !v.error && v.videoWidth > 0, error: v.error && v.error.code})),
    sections: [...document.querySelectorAll("section h2")].map(h => h.textContent),
    captions: [...document.querySelectorAll("figure")].filter(f => !f.querySelector("figcaption")?.textContent.trim()).length,
  };
  const pre = document.createElement("pre"); pre.id = "check"; pre.textContent = JSON.stringify(result);
  document.body.appendChild(pre);
});
</script>
"""


def test_the_page_loads_in_headless_chromium(report) -> None:
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.skip("headless Chromium is not installed (Debian: apt-get install -y chromium)")
    _, _, out, _ = report
    page = out / ".check.html"
    page.write_text((out / "index.html").read_text().replace("</body>", CHECK + "</body>"))
    try:
        dom = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--autoplay-policy=no-user-gesture-required",
                              "--virtual-time-budget=20000", "--dump-dom", page.as_uri()],
                             capture_output=True, text=True, timeout=120).stdout
    finally:
        page.unlink()
    found = re.search(r'<pre id="check">(.*?)</pre>', dom, re.S)
    assert found, "the page did not finish loading in Chromium"
    result = json.loads(found.group(1).replace("&quot;", '"').replace("&amp;", "&").replace("&lt;", "<").replace("&gt;", ">"))
    assert result["images"] and all(i["ok"] for i in result["images"]), [i for i in result["images"] if not i["ok"]]
    assert result["videos"] and all(v["ok"] for v in result["videos"]), result["videos"]
    assert result["captions"] == 0
    for title in ("The paper's figures beside ours", "Snapshots (paper Fig. 3 and Fig. 5)", "Footsteps from above",
                  "ZMP and CoP in the support polygon", "Variable step timing", "CoM tracking (paper Fig. 7)",
                  "Left foot tracking (paper Fig. 8)", "Position vs torque vs open loop", "Computation time", "Runs",
                  "Ideal vs iCub-like sensing"):
        assert title in result["sections"], title


def test_paper_claims_leave_out_other_robots_with_a_note(report) -> None:
    """The paper's figures are the iCub's: a Talos or G1 run is named in a note, not judged against them."""
    root, scenario, _, _ = report
    run = gather_run(scenario, root / "runs", MODES)
    other = dataclasses.replace(run, label="talos_walk", scenario=run.scenario.model_copy(update={"robot": "talos"}))
    alone = paper_section([other], paper_set=False)
    assert not alone.tables and "talos_walk (talos)" in alone.notes[0]
    both = paper_section([run, other], paper_set=False)
    assert both.tables[0].rows == paper_claims([run], every_claim=False).rows and "talos_walk" in both.notes[0]


def test_the_paper_comparison_shows_both_worlds(report) -> None:
    """Issue 17's Defaults: the paper's figures checked on the runs (the iCub's default world, icub) and on their
    twins in the ideal world, each table naming its world."""
    root, scenario, _, _ = report
    run = gather_run(scenario, root / "runs", MODES)
    sensing = gather_sensing([run], root / "runs", ("position",))
    section = paper_section([run], paper_set=False, sensing=sensing)
    own, twin = section.tables
    assert "under iCub-like sensing" in own.title and "in the ideal world" in twin.title
    assert own.rows == paper_claims([run], every_claim=False).rows
    loop = {r[2] for r in twin.rows if r[0] == "IV-A"}
    assert loop and all("position control" in text for text in loop)  # the twin has the position simulation only


def test_sensing_study_refuses_bad_arguments_without_writing(tmp_path, capsys) -> None:
    """``python -m wpgen.report.sensing_study``: --help prints the usage, an unknown option or a folder study without
    folders exits 2, and none of them runs a study or writes a file (a --help once ran the push study and wrote over
    reports/sensing/push_thresholds.json)."""
    from wpgen.report.sensing_study import main

    assert main(["push", "--help", "--out", str(tmp_path)]) == 0
    assert "usage:" in capsys.readouterr().out
    assert main(["seeds", "--bogus", "--out", str(tmp_path)]) == 2
    assert "unknown option --bogus" in capsys.readouterr().err
    assert main(["seeds", "--out", str(tmp_path)]) == 2
    assert "needs at least one sweep folder" in capsys.readouterr().err
    assert main(["push", "--out"]) == 2
    assert main(["nonsense"]) == 2
    assert list(tmp_path.iterdir()) == []


def test_sensing_push_study_pushes_sideways(tmp_path, monkeypatch) -> None:
    """The push study's +1 / -1 are +y / -y: largest_push gets 90 / -90 deg from world x (it takes degrees since
    issue 19; a bare 1 is a push 1 deg off +x, which a re-run measured as the frontal thresholds)."""
    import json

    import wpgen.loop.pushes as pushes
    from wpgen.report import sensing_study

    angles = []

    def fake(scenario, mode, phase, angle, **kwargs):
        angles.append(angle)
        return pushes.PushResult(mode, "ik", phase, angle, 3.0, 50.0, 55.0, 3)

    monkeypatch.setattr(pushes, "largest_push", fake)
    sensing_study.push_study(tmp_path, ("position",))
    assert sorted(set(angles)) == [-90.0, 90.0]
    rows = json.loads((tmp_path / "push_thresholds.json").read_text())["results"]
    assert {(r["direction"], r["angle"]) for r in rows} == {(1, 90.0), (-1, -90.0)}
