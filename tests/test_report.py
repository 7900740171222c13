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
from wpgen.report.build import build_report, build_sections
from wpgen.report.figures_walk import footsteps_figure
from wpgen.report.html import render_index
from wpgen.report.runs import gather_run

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
                       progress=lines.append)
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


def test_paper_claims_are_computed_with_a_verdict(report) -> None:
    _, _, out, _ = report
    html = (out / "index.html").read_text()
    verdicts = re.findall(r'class="status-(\w+)"', html)
    assert verdicts and set(verdicts) <= {"matched", "beaten", "short"}
    assert "Fig. 5" in html  # a joystick walk with the paper's limits speaks to the variable timing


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
                  "Left foot tracking (paper Fig. 8)", "Position vs torque vs open loop", "Computation time", "Runs"):
        assert title in result["sections"], title
