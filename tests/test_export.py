"""`wpgen export`: the joint trajectory of a run for a robot, round trip, consistent derivatives, resampling, bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from wpgen.cli import app
from wpgen.export import FORMATS, read_export
from wpgen.io import RunFiles, write_run

runner = CliRunner()
JOINTS = ["l_knee", "r_knee", "torso_yaw"]
DT = 0.01
N = 101  # 1 s at 100 Hz


def synthetic_trajectory() -> pd.DataFrame:
    """A plan's columns: smooth joints, a left yaw across +-pi, a turning base, contacts that switch."""
    t = np.round(np.arange(N) * DT, 10)
    frame = {"t": t}
    for i, joint in enumerate(JOINTS):
        frame[f"q_{joint}"] = 0.3 * np.sin(2 * np.pi * (i + 1) * t) + 0.1 * i
    yaw = 0.5 * t
    frame.update({"base_x": 0.1 * t, "base_y": 0.02 * np.sin(4 * t), "base_z": 0.6 - 0.01 * t,
                  "base_qw": np.cos(yaw / 2), "base_qx": 0 * t, "base_qy": 0 * t, "base_qz": np.sin(yaw / 2),
                  "com_x": 0.1 * t + 0.01, "com_y": 0.03 * np.sin(3 * t), "com_z": 0.52 + 0 * t,
                  "zmp_x": 0.1 * t, "zmp_y": 0.05 * np.sign(np.sin(3 * t)),
                  "lfoot_x": 0.1 * t, "lfoot_y": 0.07 + 0 * t, "lfoot_z": 0.02 * np.maximum(0, np.sin(6 * t)),
                  "lfoot_yaw": (math.pi - 0.2 + 0.4 * t + math.pi) % (2 * math.pi) - math.pi,  # wraps at t = 0.5 s
                  "rfoot_x": 0.1 * t, "rfoot_y": -0.07 + 0 * t, "rfoot_z": 0 * t, "rfoot_yaw": 0.3 * t,
                  "lfoot_contact": (t < 0.3).astype(np.int8) | (t >= 0.7).astype(np.int8),
                  "rfoot_contact": np.ones(N, dtype=np.int8),
                  "left_load": np.clip(1 - t, 0, 1)})
    return pd.DataFrame(frame)


@pytest.fixture
def run(tmp_path: Path) -> Path:
    folder = tmp_path / "runs" / "synthetic"
    meta = {"format_version": 1, "scenario": "synthetic", "robot": "icub", "dt": DT, "joints": JOINTS,
            "wpgen_version": "0.1.0"}
    write_run(folder, RunFiles(pd.DataFrame({"foot": ["left"], "x": [0.0]}), synthetic_trajectory(), meta))
    return folder


def export(run: Path, *args: str) -> tuple[pd.DataFrame, dict[str, str], dict]:
    result = runner.invoke(app, ["export", str(run), *args])
    assert result.exit_code == 0, result.output
    path = Path(result.stdout.strip())
    assert path.is_file() and not [p for p in path.parent.iterdir() if ".tmp-" in p.name]  # atomic: no temporary left
    return read_export(path)


@pytest.mark.parametrize("fmt", FORMATS)
def test_export_at_the_plans_samples_round_trips(run: Path, fmt: str) -> None:
    frame, units, info = export(run, "--format", fmt)
    original = synthetic_trajectory()
    assert len(frame) == N
    for column in original.columns:
        np.testing.assert_allclose(frame[column].to_numpy(float), original[column].to_numpy(float), rtol=0,
                                   atol=1e-15, err_msg=column)  # exact but for the quaternion's renormalisation
    assert units["t"] == "s" and units["q_l_knee"] == "rad" and units["dq_l_knee"] == "rad/s"
    assert units["ddq_l_knee"] == "rad/s2" and units["com_x"] == "m" and units["lfoot_yaw"] == "rad"
    assert units["lfoot_contact"] == "1" and set(units) == set(frame.columns)
    assert info["joints"] == JOINTS
    if fmt != "csv":
        assert info["rate"] == 100.0 and not info["resampled"] and info["scenario"] == "synthetic"


@pytest.mark.parametrize("fmt", FORMATS)
def test_degrees_convert_every_angle_and_say_so(run: Path, fmt: str, tmp_path: Path) -> None:
    radians, _, _ = export(run, "--format", fmt, "--out", str(tmp_path / f"rad.{fmt}"))
    degrees, units, _ = export(run, "--format", fmt, "--degrees", "--out", str(tmp_path / f"deg.{fmt}"))
    for column in radians.columns:
        factor = 180 / math.pi if column.split("_")[0] in ("q", "dq", "ddq") or column.endswith("_yaw") else 1.0
        np.testing.assert_allclose(degrees[column], factor * radians[column], rtol=1e-14, atol=1e-12, err_msg=column)
    assert (units["q_l_knee"], units["dq_l_knee"], units["ddq_l_knee"], units["rfoot_yaw"]) == (
        "deg", "deg/s", "deg/s2", "deg")
    assert units["base_qw"] == "1" and units["com_x"] == "m"
    original = synthetic_trajectory()
    np.testing.assert_allclose(degrees["q_torso_yaw"], np.rad2deg(original["q_torso_yaw"]), rtol=1e-14)


def derivatives(frame: pd.DataFrame, joint: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    h = float(frame["t"].iloc[1] - frame["t"].iloc[0])
    return (frame[f"q_{joint}"].to_numpy(), frame[f"dq_{joint}"].to_numpy(), frame[f"ddq_{joint}"].to_numpy(), h)


@pytest.mark.parametrize("rate", [None, "100", "300"])
def test_velocities_are_finite_differences_of_the_positions(run: Path, rate: str | None) -> None:
    """At the plan's rate and its multiples: q_(i+1) = q_i + h dq_i; dq_k = dq_(k-1) + dt ddq_k at the plan's samples."""
    frame, _, _ = export(run, *(["--rate", rate] if rate else []))
    per_sample = 1 if rate is None else int(rate) // 100
    assert len(frame) == (N - 1) * per_sample + 1
    for joint in JOINTS:
        q, dq, ddq, h = derivatives(frame, joint)
        np.testing.assert_allclose(np.diff(q) / h, dq[:-1], rtol=1e-9, atol=1e-9, err_msg=joint)
        assert dq[-1] == 0.0  # the set-point is held after the last sample
        at_samples = slice(None, None, per_sample)
        dq_s, ddq_s = dq[at_samples], ddq[at_samples]
        np.testing.assert_allclose(np.diff(dq_s, prepend=0.0) / DT, ddq_s, rtol=1e-9, atol=1e-9, err_msg=joint)
        # ddq is the second difference of the positions (the first from rest)
        q_s = q[at_samples]
        np.testing.assert_allclose(ddq_s[1:-1], (q_s[2:] - 2 * q_s[1:-1] + q_s[:-2]) / DT**2, rtol=1e-7, atol=1e-7)
        assert np.abs(ddq_s[1:-1] + (2 * np.pi * (JOINTS.index(joint) + 1)) ** 2 * (q_s[1:-1] - 0.1 * JOINTS.index(joint))
                      ).max() < 0.05 * np.abs(ddq_s).max()  # close to the sinusoid's acceleration


def test_resampling_interpolates_as_the_simulator_plays_the_set_points(run: Path) -> None:
    original = synthetic_trajectory()
    t = original["t"].to_numpy()
    frame, _, info = export(run, "--rate", "250", "--format", "json")
    assert info["rate"] == 250 and info["resampled"]
    times = frame["t"].to_numpy()
    np.testing.assert_allclose(times, np.arange(251) / 250, atol=1e-12)  # 0 ... 1 s every 4 ms
    for joint in JOINTS:
        q = original[f"q_{joint}"].to_numpy()
        np.testing.assert_allclose(frame[f"q_{joint}"], np.interp(times, t, q), atol=1e-12)  # linear set-points
        segment = np.clip(np.searchsorted(t, times + 1e-9, side="right") - 1, 0, N - 2)
        slope = np.diff(q) / DT
        inside = times < t[-1] - 1e-9
        np.testing.assert_allclose(frame[f"dq_{joint}"][inside], slope[segment[inside]], atol=1e-9)
    for column in ("base_x", "com_y", "zmp_y", "lfoot_z", "left_load"):
        np.testing.assert_allclose(frame[column], np.interp(times, t, original[column]), atol=1e-12, err_msg=column)
    held = np.searchsorted(t, times + 1e-9, side="right") - 1
    np.testing.assert_array_equal(frame["lfoot_contact"], original["lfoot_contact"].to_numpy()[held])
    quat = frame[["base_qw", "base_qx", "base_qy", "base_qz"]].to_numpy()
    np.testing.assert_allclose(np.linalg.norm(quat, axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(2 * np.arctan2(quat[:, 3], quat[:, 0]), 0.5 * times, atol=1e-6)
    # the left yaw crosses +-pi between two samples: interpolated along the short arc, never through 0
    yaw = frame["lfoot_yaw"].to_numpy()
    assert np.abs(np.abs(yaw[(times > 0.45) & (times < 0.55)]) - math.pi).max() < 0.03
    down, _, _ = export(run, "--rate", "50")
    assert len(down) == 51
    np.testing.assert_allclose(down["q_l_knee"], original["q_l_knee"][::2], atol=1e-12)


def test_export_of_a_real_plan(tmp_path: Path) -> None:
    """A planned walk: every joint of meta.json, the plan's q and contacts, units in the csv header."""
    from wpgen.pipeline import plan_to_folder
    from wpgen.scenario import parse_scenario

    scenario = parse_scenario("name: tiny\nrobot: icub\nduration: 5.2\n"
                              "reference: {kind: steps, count: 1, length: 0.05, duration: 1.3, double_support: 0.65}\n")
    folder, _ = plan_to_folder(scenario, tmp_path / "tiny")
    trajectory = pd.read_parquet(folder / "trajectory.parquet")
    joints = json.loads((folder / "meta.json").read_text())["joints"]
    frame, units, info = export(folder, "--out", str(tmp_path / "tiny.csv"))
    header = (tmp_path / "tiny.csv").read_text().splitlines()[:5]
    assert header[0].startswith("# wpgen joint trajectory") and header[3].startswith("# units: s,rad,")
    assert info["joints"] == joints and len(joints) == 23
    assert len(frame) == len(trajectory)
    q = [f"q_{j}" for j in info["joints"]]
    np.testing.assert_allclose(frame[q].to_numpy(), trajectory[q].to_numpy(), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(frame["rfoot_contact"], trajectory["rfoot_contact"])
    assert np.abs(frame[[f"dq_{j}" for j in info["joints"]]].to_numpy()).max() < 10.0  # [rad/s] a walk, not noise


def test_default_output_is_beside_the_run_folder(run: Path) -> None:
    result = runner.invoke(app, ["export", str(run), "--format", "npz"])
    assert result.exit_code == 0, result.output
    assert Path(result.stdout.strip()) == run.parent / "synthetic_joints.npz"
    assert sorted(p.name for p in run.iterdir()) == ["footsteps.csv", "meta.json", "trajectory.parquet"]


@pytest.mark.parametrize("args, message", [
    (["--format", "xml"], "--format: unknown format 'xml'"),
    (["--rate", "0"], "--rate: must be a finite rate > 0 Hz"),
    (["--rate", "-5"], "--rate: must be a finite rate > 0 Hz"),
    (["--rate", "nan"], "--rate: must be a finite rate > 0 Hz"),
    (["--rate", "inf"], "--rate: must be a finite rate > 0 Hz"),
    (["--rate", "fast"], "--rate: expected a rate in Hz"),
    (["--rate", "1001"], "--rate: at most 1000 Hz"),
    (["--out", "x.npz", "--format", "json"], "contradicts --format json"),
    (["--out", "RUN/joints.csv"], "inside the run folder"),
    (["--out", "NOWHERE/joints.csv"], "no such folder"),
])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(run: Path, tmp_path: Path, args: list[str],
                                                           message: str) -> None:
    args = [a.replace("RUN", str(run)).replace("NOWHERE", str(tmp_path / "nowhere")) for a in args]
    before = sorted(p.name for p in tmp_path.rglob("*"))
    result = runner.invoke(app, ["export", str(run), *args])
    assert result.exit_code == 2, result.output
    assert len(result.stderr.strip().splitlines()) == 1 and message in result.stderr, result.stderr
    assert sorted(p.name for p in tmp_path.rglob("*")) == before


def test_not_a_run_folder_exits_2(tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    for target in (tmp_path / "empty", tmp_path / "missing"):
        result = runner.invoke(app, ["export", str(target)])
        assert result.exit_code == 2 and "not a run folder" in result.stderr and len(result.stderr.splitlines()) == 1


def test_a_run_without_the_joint_columns_exits_2(run: Path) -> None:
    trajectory = synthetic_trajectory().drop(columns=["q_r_knee"])
    (run / "trajectory.parquet").write_bytes(b"")
    trajectory.to_parquet(run / "trajectory.parquet")
    result = runner.invoke(app, ["export", str(run)])
    assert result.exit_code == 2 and "missing columns q_r_knee" in result.stderr, result.output
