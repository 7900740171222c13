"""End to end: `wpgen plan` writes a complete, contract-conforming, deterministic run folder."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pinocchio as pin
import pytest
from typer.testing import CliRunner

from wpgen.cli import app
from wpgen.io import read_run
from wpgen.robot import load_robot

SCENARIO = """
name: short_turn
robot: icub
duration: 12.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 0.5, x: 1.0, y: 0.4}
    - {t: 6.0, x: 0.0, y: 0.0}
"""

REQUIRED = [
    "t", "com_x", "com_y", "com_z", "zmp_x", "zmp_y", "zmp_ref_x", "zmp_ref_y",
    "lfoot_x", "lfoot_y", "lfoot_z", "lfoot_yaw", "rfoot_x", "rfoot_y", "rfoot_z", "rfoot_yaw",
    "lfoot_contact", "rfoot_contact", "left_load",
    "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz",
]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("plan")
    scenario = root / "short_turn.yaml"
    scenario.write_text(SCENARIO)
    result = CliRunner().invoke(app, ["plan", str(scenario), "--out", str(root / "run"), "--quiet"])
    assert result.exit_code == 0, result.output
    return root / "run"


def test_run_folder_has_the_contract_files(run_dir: Path) -> None:
    run = read_run(run_dir)
    meta = run.meta
    assert meta["format_version"] == 1 and meta["scenario"] == "short_turn" and meta["robot"] == "icub"
    assert meta["dt"] == 0.01 and len(meta["joints"]) == 23
    for key in ("foot_polygon", "planner", "mpc", "timings", "solver", "wpgen_version", "reference_kind"):
        assert key in meta, key
    for stage in ("planner", "mpc", "ik"):
        assert {"count", "p50", "p95", "max"} <= set(meta["timings"][stage])
    assert set(meta["foot_polygon"]["left"]) == {"x_min", "x_max", "y_min", "y_max"}
    columns = REQUIRED + [f"q_{j}" for j in meta["joints"]]
    assert not [c for c in columns if c not in run.trajectory.columns]
    assert np.isfinite(run.trajectory[columns].to_numpy(float)).all()
    assert len(run.trajectory) == 1201
    assert list(run.footsteps.columns) == ["foot", "x", "y", "yaw", "impact_time", "lift_time"]
    assert run.footsteps.impact_time.iloc[:2].tolist() == [0.0, 0.0]
    assert run.footsteps.lift_time.iloc[:2].isna().all()
    assert len(run.footsteps) > 4


def test_independent_fk_reproduces_the_plan(run_dir: Path) -> None:
    """The base pose and q columns put the CoM and soles where the planner and MPC said (1 mm, 0.01 rad)."""
    robot = load_robot("icub")
    model, _, _ = pin.buildModelsFromUrdf(str(robot.urdf_path), package_dirs=[str(robot.package_dir)],
                                          root_joint=pin.JointModelFreeFlyer())
    data = model.createData()
    run = read_run(run_dir)
    df, joints = run.trajectory, run.meta["joints"]
    idx = {model.names[j]: model.joints[j].idx_q for j in range(2, model.njoints)}
    for k in range(0, len(df), 7):
        row = df.iloc[k]
        q = pin.neutral(model)
        q[:3] = [row.base_x, row.base_y, row.base_z]
        q[3:7] = [row.base_qx, row.base_qy, row.base_qz, row.base_qw]
        for name in joints:
            q[idx[name]] = row[f"q_{name}"]
        com = pin.centerOfMass(model, data, q)
        pin.updateFramePlacements(model, data)
        assert np.linalg.norm(com - [row.com_x, row.com_y, row.com_z]) < 1e-3
        for frame, prefix in (("l_sole", "lfoot"), ("r_sole", "rfoot")):
            M = data.oMf[model.getFrameId(frame)]
            assert np.linalg.norm(M.translation - [row[f"{prefix}_{a}"] for a in "xyz"]) < 1e-3
            yaw = math.atan2(M.rotation[1, 0], M.rotation[0, 0])
            assert abs((yaw - row[f"{prefix}_yaw"] + math.pi) % (2 * math.pi) - math.pi) < 0.01


def test_zmp_inside_the_physical_soles(run_dir: Path) -> None:
    robot = load_robot("icub")
    df = read_run(run_dir).trajectory
    for k in range(len(df)):
        row = df.iloc[k]
        corners = []
        if row.lfoot_contact:
            corners.append(robot.soles["left"].corners_world(row.lfoot_x, row.lfoot_y, row.lfoot_yaw))
        if row.rfoot_contact:
            corners.append(robot.soles["right"].corners_world(row.rfoot_x, row.rfoot_y, row.rfoot_yaw))
        assert corners, f"no foot in contact at t={row.t}"
        assert _inside_hull(np.vstack(corners), np.array([row.zmp_x, row.zmp_y])), f"ZMP outside at t={row.t:.2f}"


def _inside_hull(points: np.ndarray, p: np.ndarray) -> bool:
    pts = sorted(map(tuple, points))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for q in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    for q in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    hull = lower[:-1] + upper[:-1]
    return all(cross(hull[i], hull[(i + 1) % len(hull)], p) >= -1e-12 for i in range(len(hull)))


def test_walk_ends_standing_still(run_dir: Path) -> None:
    df = read_run(run_dir).trajectory
    end = df[df.t >= df.t.iloc[-1] - 0.5]
    assert (end.lfoot_contact == 1).all() and (end.rfoot_contact == 1).all()
    speed = np.hypot(np.diff(end.com_x), np.diff(end.com_y)) / 0.01
    assert speed.max() < 0.01


def test_repeated_runs_are_byte_identical(run_dir: Path, tmp_path: Path) -> None:
    scenario = tmp_path / "short_turn.yaml"
    scenario.write_text(SCENARIO)
    result = CliRunner().invoke(app, ["plan", str(scenario), "--out", str(tmp_path / "again"), "--quiet"])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "again" / "trajectory.parquet").read_bytes() == (run_dir / "trajectory.parquet").read_bytes()
    assert (tmp_path / "again" / "footsteps.csv").read_bytes() == (run_dir / "footsteps.csv").read_bytes()


def test_meta_records_the_parameters_used(run_dir: Path) -> None:
    meta = json.loads((run_dir / "meta.json").read_text())
    assert meta["planner"]["t_min"] == 1.3 and meta["planner"]["d_max"] == 0.175
    assert meta["mpc"]["horizon_samples"] >= 100
    assert meta["reference_kind"] == "joystick"
    assert pd.notna(meta["solver"]["ik"]["max"]["com"])


def test_brisk_fixed_steps_are_balanced(tmp_path: Path) -> None:
    """0.8 s steps with 0.2 s of double support: the lead-in standing lets the CoM start in time."""
    from wpgen.pipeline import plan_scenario
    from wpgen.scenario import parse_scenario

    scenario = parse_scenario(
        "name: brisk\nrobot: icub\nduration: 14.0\n"
        "reference: {kind: steps, count: 8, length: 0.1, duration: 0.8, double_support: 0.2}\n"
        "planner: {t_min: 0.8}\n"
    )
    result = plan_scenario(scenario)
    robot, s, zmp = result.robot, result.plan.schedule, result.com.zmp
    assert result.com.stats["slack"]["max"] < 1e-5
    for k in range(0, len(s), 3):
        corners = []
        if s.lfoot_contact[k]:
            corners.append(robot.soles["left"].corners_world(*s.lfoot[k, [0, 1, 3]]))
        if s.rfoot_contact[k]:
            corners.append(robot.soles["right"].corners_world(*s.rfoot[k, [0, 1, 3]]))
        assert _inside_hull(np.vstack(corners), zmp[k]), f"ZMP outside at t={s.t[k]:.2f}"
