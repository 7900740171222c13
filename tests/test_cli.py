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
