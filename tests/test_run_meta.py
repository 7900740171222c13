"""meta.json says what produced a run (the scenario as loaded, version, commit) and repeats byte for byte."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import pyarrow.parquet as pq
import pytest
import yaml
from typer.testing import CliRunner

import wpgen
from wpgen.cli import app
from wpgen.io import column_units

SCENARIO = """
name: meta_walk
description: a short turning walk
robot: icub
duration: 8.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 0.5, x: 1.0, y: -0.35}
    - {t: 4.0, x: 0.0, y: 0.0}
planner: {t_min: 1.2}
mpc: {zmp_margin: 0.0105}
"""


def _plan(scenario: Path, out: Path) -> Path:
    result = CliRunner().invoke(app, ["plan", str(scenario), "--out", str(out), "--quiet"])
    assert result.exit_code == 0, result.output
    return out


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    root = tmp_path_factory.mktemp("meta")
    scenario = root / "meta_walk.yaml"
    scenario.write_text(SCENARIO)
    return _plan(scenario, root / "a"), _plan(scenario, root / "b")


def _without_timings(run: Path) -> dict:
    meta = json.loads((run / "meta.json").read_text())
    meta.pop("timings")
    return meta


def test_repeated_runs_differ_only_in_timings(runs: tuple[Path, Path]) -> None:
    a, b = runs
    for name in ("trajectory.parquet", "footsteps.csv"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    assert _without_timings(a) == _without_timings(b)


def test_meta_keeps_the_scenario_and_replanning_it_gives_the_same_files(runs: tuple[Path, Path], tmp_path: Path) -> None:
    a, _ = runs
    spec = json.loads((a / "meta.json").read_text())["scenario_spec"]
    assert spec["reference"]["keyframes"][1] == {"t": 0.5, "x": 1.0, "y": -0.35}
    assert spec["planner"] == {"t_min": 1.2} and spec["mpc"] == {"zmp_margin": 0.0105}
    again = tmp_path / "again.yaml"
    again.write_text(yaml.safe_dump(spec, sort_keys=False))
    c = _plan(again, tmp_path / "c")
    for name in ("trajectory.parquet", "footsteps.csv"):
        assert (a / name).read_bytes() == (c / name).read_bytes(), name
    meta_a, meta_c = _without_timings(a), _without_timings(c)
    assert meta_c.pop("scenario_file") == str(again.resolve()) != meta_a.pop("scenario_file")  # the file it was read from
    assert meta_a == meta_c  # scenario_sha256 included: the same content


def test_meta_names_version_and_commit(runs: tuple[Path, Path]) -> None:
    meta = json.loads((runs[0] / "meta.json").read_text())
    assert meta["wpgen_version"] == wpgen.__version__
    root = Path(wpgen.__file__).resolve().parent.parent
    head = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True)
    assert meta["git_commit"] == (head.stdout.strip() if head.returncode == 0 else None)


def test_no_clock_outside_timings(runs: tuple[Path, Path]) -> None:
    text = json.dumps(_without_timings(runs[0]))
    assert not re.search(r"\d{4}-\d\d-\d\dT|\b1[6-9]\d{8}(\.\d+)?\b", text)  # no ISO date, no epoch seconds


def test_meta_floats_carry_no_binary_noise(runs: tuple[Path, Path]) -> None:
    text = (runs[0] / "meta.json").read_text()
    mantissas = re.findall(r"(?<![\w.])-?(\d+\.\d+)(?:e-?\d+)?", text)
    assert mantissas
    significant = {m: len(m.replace(".", "").lstrip("0")) for m in mantissas}
    assert max(significant.values()) <= 12, [m for m, n in significant.items() if n > 12]
    assert '"zmp_margin": 0.0105' in text


def test_every_trajectory_column_has_a_unit(runs: tuple[Path, Path]) -> None:
    units = column_units(runs[0] / "trajectory.parquet")
    assert [c for c, u in units.items() if u is None] == []
    assert units["t"] == "s" and units["com_x"] == "m" and units["lfoot_yaw"] == "rad" and units["lfoot_contact"] == "1"
    assert all(u == "rad" for c, u in units.items() if c.startswith("q_"))
    assert pq.read_schema(runs[0] / "trajectory.parquet").field("com_vx").metadata == {b"unit": b"m/s"}
