"""The `wpgen` CLI: every command has help, bad input exits 2 with one message, unbuilt stages exit 1."""

from __future__ import annotations

import json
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


@pytest.mark.parametrize("command", [["simulate", "scenarios/straight.yaml", "--mode", "torque"], ["report"], ["regress"]])
def test_unbuilt_stages_exit_1_without_output(command: list[str], tmp_path: Path) -> None:
    result = runner.invoke(app, command)
    assert result.exit_code == 1, result.output
    assert "not built yet" in result.output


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
