"""The `wpgen` CLI: every command has help, bad input exits 2 with one message, unbuilt stages exit 1."""

from __future__ import annotations

import errno
import json
import os
import signal
import tempfile
from pathlib import Path

import pytest
from typer.testing import CliRunner

from wpgen.cli import app

runner = CliRunner()
SCENARIOS = sorted(Path("scenarios").glob("*.yaml"))


@pytest.mark.parametrize("command", [[], ["plan"], ["simulate"], ["report"], ["regress"], ["bench"], ["validate"], ["models"], ["models", "build"]])
def test_help(command: list[str]) -> None:
    result = runner.invoke(app, [*command, "--help"])
    assert result.exit_code == 0, result.output
    assert "Usage" in result.output


def test_validate_public_scenarios() -> None:
    result = runner.invoke(app, ["validate", *map(str, SCENARIOS)])
    assert result.exit_code == 0, result.output
    assert result.output.count("ok  ") == len(SCENARIOS)


def test_validate_bad_file_exit_2(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nrobot: icub\nduration: -3\nreference: {kind: joystick, keyframes: [{t: 0, x: 0, y: 0}]}\n")
    result = runner.invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2
    assert "bad.yaml:3" in result.output and "duration" in result.output
    assert "Traceback" not in result.output


def test_validate_schema_is_json() -> None:
    result = runner.invoke(app, ["validate", "--schema"])
    assert result.exit_code == 0
    assert json.loads(result.output)["title"] == "wpgen scenario"


def test_plan_bad_scenario_writes_nothing(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nrobot: ../../x\nduration: 3\nreference: {kind: joystick, keyframes: [{t: 0, x: 0, y: 0}]}\n")
    out = tmp_path / "out"
    result = runner.invoke(app, ["plan", str(bad), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert "robot" in result.output
    assert not out.exists()
    assert list(tmp_path.iterdir()) == [bad]


def test_plan_missing_file_exit_2(tmp_path: Path) -> None:
    result = runner.invoke(app, ["plan", str(tmp_path / "nope.yaml")])
    assert result.exit_code == 2
    assert "no such file" in result.output


def test_simulate_rejects_unknown_mode() -> None:
    result = runner.invoke(app, ["simulate", "scenarios/straight.yaml", "--mode", "velocity"])
    assert result.exit_code == 2


def test_plan_refuses_to_overwrite_a_non_run_folder(tmp_path: Path) -> None:
    keep = tmp_path / "src"
    keep.mkdir()
    (keep / "main.py").write_text("print('hi')")
    result = runner.invoke(app, ["plan", "scenarios/straight.yaml", "--out", str(keep), "--quiet"])
    assert result.exit_code == 2, result.output
    assert "not a wpgen run folder" in result.output
    assert (keep / "main.py").read_text() == "print('hi')"


@pytest.mark.parametrize("out", ["file_parent", "cwd"])
def test_plan_refuses_bad_out_paths_before_working(tmp_path: Path, out: str, monkeypatch: pytest.MonkeyPatch) -> None:
    if out == "file_parent":
        (tmp_path / "afile").write_text("x")
        target = str(tmp_path / "afile" / "run")
    else:
        monkeypatch.chdir(tmp_path)
        target = "."
    scenario = Path(__file__).parent.parent / "scenarios" / "straight.yaml"
    result = runner.invoke(app, ["plan", str(scenario), "--out", target, "--quiet"])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output


def test_error_messages_keep_brackets(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: Bad\nrobot: icub\nduration: 5\nreference: {kind: joystick, keyframes: [{t: 0, x: 0, y: 0}]}\n")
    result = runner.invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2
    assert "^[a-z0-9_-]+$" in result.output


# --- version, help --------------------------------------------------------------------------------------------------


def test_version() -> None:
    import wpgen

    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert result.output.startswith(f"wpgen {wpgen.__version__}")


def test_top_level_help_lists_every_command_without_cutting_it() -> None:
    import typer.main

    result = runner.invoke(app, ["--help"])
    assert result.exit_code == 0
    listing = " ".join(result.output.split("Commands:")[1].split())
    assert "..." not in listing
    for name, command in typer.main.get_command(app).commands.items():  # type: ignore[attr-defined]
        first = " ".join((command.help or "").split("\n\n")[0].split()).split(". ")[0]
        assert f"{name} {first}" in listing, name


# --- validate: folders, schema file -----------------------------------------------------------------------------------


def test_validate_folder(tmp_path: Path) -> None:
    result = runner.invoke(app, ["validate", "scenarios"])
    assert result.exit_code == 0, result.output
    assert result.output.count("ok  ") == len(SCENARIOS)
    (tmp_path / "good.yml").write_text(Path("scenarios/straight.yaml").read_text())
    (tmp_path / "bad.yaml").write_text("name: x\n")
    (tmp_path / "notes.txt").write_text("not a scenario")
    result = runner.invoke(app, ["validate", str(tmp_path)])
    assert result.exit_code == 2
    assert "good.yml" in result.output and "bad.yaml" in result.output and "notes.txt" not in result.output


def test_validate_empty_folder_exit_2(tmp_path: Path) -> None:
    result = runner.invoke(app, ["validate", str(tmp_path)])
    assert result.exit_code == 2
    assert "no scenario files" in result.output


def test_validate_schema_file(tmp_path: Path) -> None:
    target = tmp_path / "scenario.schema.json"
    result = runner.invoke(app, ["validate", "--schema", str(target)])
    assert result.exit_code == 0, result.output
    assert json.loads(target.read_text())["title"] == "wpgen scenario"
    target.write_text("mine")
    result = runner.invoke(app, ["validate", "--schema", str(target)])
    assert result.exit_code == 2
    assert "exists; use --force" in result.output
    assert target.read_text() == "mine"
    result = runner.invoke(app, ["validate", "--schema", str(target), "--force"])
    assert result.exit_code == 0, result.output
    assert json.loads(target.read_text())["title"] == "wpgen scenario"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scenario.schema.json"]


@pytest.mark.parametrize(("code", "reason"), [(errno.EROFS, "read-only file system"), (errno.EACCES, "permission denied")])
def test_validate_schema_unwritable(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, code: int, reason: str) -> None:
    def refuse(*args: object, **kwargs: object) -> None:
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    result = runner.invoke(app, ["validate", "--schema", str(tmp_path / "s.json")])
    assert result.exit_code == 2
    assert f"s.json: cannot be written ({reason})" in result.output
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("args", [["a.json", "b.json"], ["{dir}"], ["{dir}/missing/s.json"]])
def test_validate_schema_refuses_bad_targets(tmp_path: Path, args: list[str]) -> None:
    result = runner.invoke(app, ["validate", "--schema", *[a.format(dir=tmp_path) for a in args]])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output


# --- plan: progress, summary, --force, user files ------------------------------------------------------------------------


def test_no_progress_bar_when_stderr_is_not_a_terminal() -> None:
    from wpgen.cli import StageProgress

    progress = StageProgress(quiet=False, delay=0.0)
    progress("planner", 0.5)
    assert progress._progress is None
    progress.close()


def test_plan_summary_is_one_line_in_pipes(tmp_path: Path) -> None:
    out = tmp_path / ("a_rather_long_folder_name_" * 4) / "straight"
    result = runner.invoke(app, ["plan", "scenarios/straight.yaml", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert result.stdout == f"{out}\n"
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{out}: ") and "mm)" in lines[0]
    assert "━" not in result.stderr


def _fake_run(folder: Path, scenario: str) -> None:
    import pandas as pd

    from wpgen.io import RunFiles, write_run

    write_run(folder, RunFiles(pd.DataFrame({"x": [0.0]}), pd.DataFrame({"t": [0.0]}), {"scenario": scenario}))


def test_plan_refuses_another_scenarios_run_without_force(tmp_path: Path) -> None:
    out = tmp_path / "turn_right"
    _fake_run(out, "turn_right")
    result = runner.invoke(app, ["plan", "scenarios/straight.yaml", "--out", str(out), "--quiet"])
    assert result.exit_code == 2
    assert "holds the plan of scenario 'turn_right', not of 'straight'; use --force" in result.output
    assert json.loads((out / "meta.json").read_text()) == {"scenario": "turn_right"}
    result = runner.invoke(app, ["plan", "scenarios/straight.yaml", "--out", str(out), "--quiet", "--force"])
    assert result.exit_code == 0, result.output
    assert json.loads((out / "meta.json").read_text())["scenario"] == "straight"


def test_plan_keeps_user_files_in_a_run_folder(tmp_path: Path) -> None:
    out = tmp_path / "straight"
    _fake_run(out, "straight")
    (out / "my_notes.md").write_text("observations")
    for flags in ([], ["--force"]):
        result = runner.invoke(app, ["plan", "scenarios/straight.yaml", "--out", str(out), "--quiet", *flags])
        assert result.exit_code == 2
        assert "holds files wpgen did not write (my_notes.md)" in result.output
    assert (out / "my_notes.md").read_text() == "observations"


def test_sigterm_handler_is_restored_after_a_command() -> None:
    before = signal.getsignal(signal.SIGTERM)
    assert runner.invoke(app, ["validate", "scenarios/straight.yaml"]).exit_code == 0
    assert signal.getsignal(signal.SIGTERM) is before


# ---------------------------------------------------------------------------------------------------------------------
# Nothing lost (issue 16): each test reproduces a defect found by a new-user trial.

SHORT_WALK = Path("tests/regress/short_walk.yaml")


@pytest.fixture(scope="module")
def planned(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """tests/regress/short_walk.yaml planned once (2 s); copy it with :func:`_run_copy` before changing it."""
    out = tmp_path_factory.mktemp("planned") / "short_walk"
    result = runner.invoke(app, ["plan", str(SHORT_WALK), "--out", str(out), "--quiet"])
    assert result.exit_code == 0, result.output
    return out


def _run_copy(planned: Path, folder: Path) -> Path:
    import shutil

    shutil.copytree(planned, folder)
    return folder


def _fake_sim(folder: Path, mode: str = "position", **info: object) -> None:
    """A small complete simulation in `folder`, as `wpgen simulate` writes it."""
    import pandas as pd

    from wpgen.loop.outputs import write_sim

    write_sim(folder, mode, pd.DataFrame({"t": [0.0, 0.01], "com_x": [0.0, 0.0]}),
              {"format_version": 1, "mode": mode, "feedback": "ik" if mode == "position" else "none",
               "completed": True, "interrupted": False, "fell": False, "simulated_time": 6.5, **info})


def _fake_simulate(interrupted: bool):
    """A stand-in for wpgen.loop.closed_loop.simulate: a result in no time, stopped (Ctrl-C) or complete."""
    import pandas as pd

    from wpgen.loop.closed_loop import SimResult

    def simulate(scenario, mode, **_kwargs):
        info = {"format_version": 1, "mode": mode, "feedback": "ik", "completed": not interrupted,
                "interrupted": interrupted, "fell": False, "failure": None, "simulated_time": 0.5 if interrupted else 6.5,
                "timings": {}}
        return SimResult(pd.DataFrame({"t": [0.0, 0.01], "com_x": [0.0, 0.0]}), info, None)

    return simulate


def test_the_short_walk_walks_on_the_icub_plant_and_sensors(planned: Path, tmp_path: Path) -> None:
    """Issue 18: the full icub plant (friction, rotor inertia, link mismatch, floor, sole, leg collisions, servo lag)
    with the icub sensors walks the short walk in position mode, and the JSON records the plant as applied."""
    run = _run_copy(planned, tmp_path / "short_walk")
    result = runner.invoke(app, ["simulate", str(run), "--plant", "icub", "--sensors", "icub", "--seed", "1", "--quiet"])
    assert result.exit_code == 0, result.output
    info = json.loads((run / "sim_position.json").read_text())
    assert info["completed"] and not info["fell"]
    plant = info["plant"]
    assert (plant["preset"], plant["seed"], plant["floor_friction"], info["sensors"]["preset"]) == ("icub", 1, 0.6, "icub")
    assert plant["joints"]["l_knee"]["frictionloss"] == 1.0 and plant["actuators"]["servo_lag"] == 0.002
    assert plant["links"]["l_upper_leg"]["mass_scale"] != 1.0
    assert info["metrics"]["self_collisions"] == 0
    assert info["metrics"]["com_rms"] < 0.01


def test_an_unknown_plant_field_is_refused_listing_the_valid_ones(tmp_path: Path) -> None:
    walk = tmp_path / "walk.yaml"
    walk.write_text(SHORT_WALK.read_text() + "plant: {preset: icub, params: {friction_knee: 1.0}}\n")
    result = runner.invoke(app, ["simulate", str(walk), "--out", str(tmp_path / "run"), "--quiet"])
    assert result.exit_code == 2
    assert "friction_knee" in result.output and "friction_legs" in result.output


def test_an_interrupted_simulation_never_replaces_the_complete_one(planned: Path, tmp_path: Path,
                                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    from wpgen.loop.session import scenario_of_run, simulate_into

    run = _run_copy(planned, tmp_path / "short_walk")
    _fake_sim(run, "torque")
    complete = {name: (run / name).read_bytes() for name in ("sim_torque.json", "sim_torque.parquet")}
    scenario = scenario_of_run(run)
    monkeypatch.setattr("wpgen.loop.closed_loop.simulate", _fake_simulate(interrupted=True))
    for _ in range(2):  # a partial replaces a partial
        simulate_into(scenario, run, "torque")
        assert {name: (run / name).read_bytes() for name in complete} == complete
        partial = json.loads((run / "sim_torque.partial.json").read_text())
        assert partial["completed"] is False and partial["interrupted"] is True
        assert (run / "sim_torque.partial.parquet").is_file()
    monkeypatch.setattr("wpgen.loop.closed_loop.simulate", _fake_simulate(interrupted=False))
    simulate_into(scenario, run, "torque")  # a complete run replaces both
    assert json.loads((run / "sim_torque.json").read_text())["simulated_time"] == 6.5
    assert not list(run.glob("sim_torque.partial*"))


def test_report_keeps_a_simulation_made_with_other_settings(planned: Path, tmp_path: Path,
                                                             monkeypatch: pytest.MonkeyPatch) -> None:
    from wpgen.report.runs import gather_run

    runs = tmp_path / "runs"
    run = _run_copy(planned, runs / "short_walk")
    _run_copy(planned, runs / "short_walk-position-ik")  # the report's own sibling, already planned (saves 2 s)
    _fake_sim(run, "position", feedback="none")  # the user's `wpgen simulate --feedback none`
    mine = (run / "sim_position.json").read_bytes()
    made: list[Path] = []

    def simulate_into(scenario, folder, sim_mode, feedback=None, **_kwargs):
        made.append(Path(folder))
        _fake_sim(Path(folder), sim_mode)

    monkeypatch.setattr("wpgen.loop.session.simulate_into", simulate_into)
    lines: list[str] = []
    result = gather_run(run, runs, ("position",), lines.append)
    assert (run / "sim_position.json").read_bytes() == mine
    assert made == [runs / "short_walk-position-ik"]
    assert result.sims["position"].folder == runs / "short_walk-position-ik"
    assert any("made with --feedback none: kept" in line for line in lines), lines


def test_a_same_named_scenario_of_other_content_does_not_replace_the_run(planned: Path, tmp_path: Path) -> None:
    run = _run_copy(planned, tmp_path / "short_walk")
    _fake_sim(run)
    tweaked = tmp_path / "short_walk_longer.yaml"
    tweaked.write_text(SHORT_WALK.read_text().replace("length: 0.08", "length: 0.09"))
    for command in ("plan", "simulate"):
        result = runner.invoke(app, [command, str(tweaked), "--out", str(run), "--quiet"])
        assert result.exit_code == 2, result.output
        assert (f"holds the plan made from {SHORT_WALK.resolve()} (scenario 'short_walk'), whose content differs from "
                f"{tweaked.resolve()}") in result.output
        assert "use --force" in result.output and "Traceback" not in result.output
        assert (run / "sim_position.json").is_file()
    assert "--force" in runner.invoke(app, ["simulate", "--help"]).output


@pytest.mark.parametrize("video", ["/nonexistent/v.mp4", "/sys/v.mp4", "{tmp}", "{tmp}/v.avi"])
def test_an_unwritable_video_is_refused_before_simulating(planned: Path, tmp_path: Path, video: str) -> None:
    if video.startswith("/sys") and not Path("/sys").is_dir():
        pytest.skip("no /sys here")
    run = _run_copy(planned, tmp_path / "short_walk")
    result = runner.invoke(app, ["simulate", str(run), "--video", video.format(tmp=tmp_path), "--quiet"])
    assert result.exit_code == 2, result.output
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("error: --video "), result.stderr
    assert not list(run.glob("sim_*"))


@pytest.mark.parametrize(("times", "words"), [("100,nan", "finite"), ("1,100", "100 s is outside the walk (0 to 6.5 s)"),
                                             ("inf", "finite"), ("-1", ">= 0")])
def test_snapshot_times_outside_the_walk_are_refused(planned: Path, tmp_path: Path, times: str, words: str) -> None:
    run = _run_copy(planned, tmp_path / "short_walk")
    result = runner.invoke(app, ["simulate", str(run), "--snapshots", times, "--quiet"])
    assert result.exit_code == 2, result.output
    assert words in result.stderr and result.stderr.count("\n") == 1, result.stderr
    assert not list(run.glob("sim_*"))


def _truncate(path: Path) -> None:
    path.write_bytes(path.read_bytes()[: len(path.read_bytes()) // 3])


@pytest.mark.parametrize(("damage", "words"), [
    (lambda run: (run / "meta.json").write_text('{"scenario": "short_walk",'), "meta.json: not valid JSON (line 1"),
    (lambda run: _truncate(run / "trajectory.parquet"), "trajectory.parquet: cannot be read"),
    (lambda run: (run / "meta.json").write_text((run / "meta.json").read_text().replace(
        '"format_version": 1', '"format_version": 2')), "meta.json: format_version 2 is not one this wpgen"),
])
def test_a_corrupted_run_folder_is_named_not_simulated(planned: Path, tmp_path: Path, damage, words: str) -> None:
    run = _run_copy(planned, tmp_path / "short_walk")
    damage(run)
    before = {p.name: p.read_bytes() for p in run.iterdir()}
    for target in (run, SHORT_WALK):  # the run folder, or the scenario file whose run folder it is
        result = runner.invoke(app, ["simulate", str(target), "--out", str(run), "--quiet"][: 2 if target == run else 4])
        assert result.exit_code == 2, result.output
        assert f"{run}/" in result.stderr and words in result.stderr, result.stderr
        assert result.stderr.count("\n") == 1 and "Traceback" not in result.output
        assert {p.name: p.read_bytes() for p in run.iterdir()} == before


def test_report_shows_an_unreadable_simulation_as_missing(planned: Path, tmp_path: Path) -> None:
    from wpgen.report.runs import gather_run

    runs = tmp_path / "runs"
    run = _run_copy(planned, runs / "short_walk")
    _fake_sim(run)
    _truncate(run / "sim_position.parquet")
    result = gather_run(run, runs, ("position",))
    assert "position" not in result.sims
    assert f"{run / 'sim_position.parquet'}: cannot be read" in result.missing["position"], result.missing
    assert len(result.trajectory) > 0


def test_view_of_a_scenario_file_replays_its_run(planned: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import mujoco

    _fake_sim(_run_copy(planned, tmp_path / "runs" / "short_walk"))
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    scenario = str(Path(__file__).parent / "regress" / "short_walk.yaml")
    result = runner.invoke(app, ["view", scenario])
    assert result.exit_code == 1 and "needs a display" in result.stderr, result.output  # not "run simulate first"
    config = mujoco.MjLogConfig.get()
    logfile = config.logfile
    try:
        monkeypatch.setenv("DISPLAY", ":77")  # no X server there: MuJoCo's viewer would log into the cwd
        result = runner.invoke(app, ["view", scenario])
        assert result.exit_code == 1 and "cannot open a window on display :77" in result.stderr, result.output
        assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
        assert Path(mujoco.MjLogConfig.get().logfile).parent == Path(tempfile.gettempdir())
    finally:
        config.logfile = logfile
        config.set()


def test_blas_runs_one_thread_unless_the_user_says_otherwise():
    """`import wpgen` pins BLAS to one thread (the same bits from `wpgen simulate` as from a sweep's worker), and
    keeps a value the user exported."""
    import os
    import subprocess
    import sys

    code = "import wpgen, os; print(os.environ['OPENBLAS_NUM_THREADS'], os.environ['OMP_NUM_THREADS'])"
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert out.split() == ["1", "1"]
    out = subprocess.run([sys.executable, "-c", code], env={**env, "OPENBLAS_NUM_THREADS": "2"}, capture_output=True,
                         text=True, check=True).stdout
    assert out.split() == ["2", "1"]
