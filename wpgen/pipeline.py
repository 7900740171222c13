"""The planning pipeline: scenario -> footsteps -> CoM -> joints -> run folder.

Each stage is a plain function over typed values (see DESIGN in the README):

    plan_walk (planner/)  ->  WalkPlan        footholds, contact schedule, replans
    track_zmp (mpc/)      ->  ComTrajectory   CoM and ZMP at 100 Hz
    solve_trajectory (ik/)->  JointTrajectory base pose and 23 joint angles

This module only chains them, times them and lays their outputs out in the
columns of CONTRACT.md.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pandas as pd

import wpgen
from wpgen.errors import WpgenError
from wpgen.io import FORMAT_VERSION, RunFiles, write_run
from wpgen.params import DT, to_dict
from wpgen.robot import Robot, load_robot
from wpgen.scenario import Scenario, stage_params
from wpgen.timing import Timings

ProgressCallback = Callable[[str, float], None]
"""Called with (stage, fraction done in [0, 1])."""

STAGES = ("planner", "mpc", "ik")


@dataclass(frozen=True, eq=False)
class PlanResult:
    """Everything `wpgen plan` computed for one scenario (the last planning pass)."""

    scenario: Scenario
    robot: Robot
    params: dict[str, Any]
    plan: Any  # WalkPlan
    com: Any  # ComTrajectory
    joints: Any  # JointTrajectory
    timings: Timings
    multibody: Any = None  # wpgen.dynamics.correction.MultibodyZmp of the pass kept
    multibody_stats: dict[str, Any] | None = None  # meta.json solver.multibody_zmp


def _pass_progress(report: Callable[[str, float], None], index: int, passes: int, fraction: float) -> None:
    """Progress of pass `index` of `passes` at `fraction` of it, as a share of the whole plan."""
    report("plan", (index + fraction) / passes)


def plan_scenario(scenario: Scenario, *, on_progress: ProgressCallback | None = None) -> PlanResult:
    """Plan footsteps, CoM and joints (paper Fig. 4 with no plant: the measured state is the predicted one).

    The loop of :class:`~wpgen.architecture.PlanningLoop` (planner at merge points, MPC every tick)
    feeds the whole-body IK sample by sample, exactly as ``wpgen simulate`` does with MuJoCo measuring.
    With ``mpc.momentum_correction`` the loop runs again, up to ``mpc.momentum_passes`` times, with
    the MPC given the previous pass's whole-body ZMP shift (:mod:`wpgen.dynamics.correction`),
    until the whole-body ZMP is ``mpc.momentum_margin`` inside the soles; the pass with the
    largest margin is kept (also when a later pass fails: its error is reported in meta.json).
    """
    from wpgen.dynamics.correction import multibody_zmp, passes_summary

    report = on_progress or (lambda stage, fraction: None)
    robot = load_robot(scenario.robot)
    params = stage_params(scenario, robot.defaults)
    mpc = params["mpc"]
    timings = Timings()
    passes = mpc.momentum_passes if mpc.momentum_correction else 1
    shift, kept, margins = None, None, []
    failed = None
    for index in range(passes):
        try:
            plan, com, joints = plan_pass(scenario, robot, params, timings, shift,
                                          partial(_pass_progress, report, index, passes))
        except WpgenError as exc:
            if kept is None:
                raise
            failed = {"pass": index + 1, "error": str(exc)}  # keep the best pass so far
            break
        started = time.perf_counter()
        wbzmp = multibody_zmp(robot, plan, com, joints)
        timings.add("multibody_zmp", time.perf_counter() - started)
        margins.append(wbzmp.margin_min)
        if kept is None or wbzmp.margin_min > kept[3].margin_min:
            kept = (plan, com, joints, wbzmp)
        if wbzmp.margin_min >= mpc.momentum_margin:
            break
        shift = wbzmp.shift
    report("plan", 1.0)
    assert kept is not None  # the first pass either raised or was kept
    plan, com, joints, wbzmp = kept
    stats = passes_summary(wbzmp, margins, mpc.momentum_correction, mpc.momentum_margin, failed)
    return PlanResult(scenario, robot, params, plan, com, joints, timings, wbzmp, stats)


def plan_pass(scenario: Scenario, robot: Robot, params: dict[str, Any], timings: Timings,
              zmp_shift: np.ndarray | None, report: Callable[[float], None]) -> tuple[Any, Any, Any]:
    """One planning pass: (WalkPlan, ComTrajectory, JointTrajectory), the MPC given `zmp_shift` (N, 2) [m] or None."""
    from wpgen.architecture import PlanningLoop
    from wpgen.ik import WholeBodyIk
    from wpgen.ik.trajectory import joint_trajectory

    loop = PlanningLoop(scenario, robot, params, timings=timings, zmp_shift=zmp_shift)
    ik = WholeBodyIk(robot, params["ik"], dt=DT)
    n = loop.n
    states = np.empty((n, ik.wrapper.model.nq))
    errors = []
    refs = loop.references(0)
    ik.reset(refs.lfoot, refs.rfoot)
    for k in range(n):
        if k > 0:
            refs = loop.tick(k - 1)
        started = time.perf_counter()
        errors.append(ik.solve(refs.lfoot, refs.rfoot, refs.com, refs.t, settle=k == 0))
        states[k] = ik.wrapper.state.q
        timings.add("ik", time.perf_counter() - started)
        if k % 100 == 0:
            report((k + 1) / n)
    plan, com = loop.result()
    return plan, com, joint_trajectory(ik, plan.schedule.t, states, errors)


def footsteps_frame(plan: Any) -> pd.DataFrame:
    """footsteps.csv rows: foot, x, y, yaw, impact_time, lift_time (empty for the initial feet)."""
    rows = [
        {
            "foot": f.foot,
            "x": f.x,
            "y": f.y,
            "yaw": f.yaw,
            "impact_time": f.impact_time,
            "lift_time": np.nan if f.lift_time is None else f.lift_time,
        }
        for f in plan.footholds
    ]
    return pd.DataFrame(rows, columns=["foot", "x", "y", "yaw", "impact_time", "lift_time"])


def trajectory_frame(result: PlanResult) -> pd.DataFrame:
    """trajectory.parquet columns of CONTRACT.md, one row per 10 ms sample."""
    s, c, j = result.plan.schedule, result.com, result.joints
    columns: dict[str, np.ndarray] = {
        "t": s.t,
        "com_x": c.com[:, 0], "com_y": c.com[:, 1], "com_z": c.com[:, 2],
        "zmp_x": c.zmp[:, 0], "zmp_y": c.zmp[:, 1],
        "zmp_ref_x": s.zmp_ref[:, 0], "zmp_ref_y": s.zmp_ref[:, 1],
    }
    for prefix, pose in (("lfoot", s.lfoot), ("rfoot", s.rfoot)):
        for i, axis in enumerate(("x", "y", "z", "yaw")):
            columns[f"{prefix}_{axis}"] = pose[:, i]
    columns["lfoot_contact"] = s.lfoot_contact.astype(np.int8)
    columns["rfoot_contact"] = s.rfoot_contact.astype(np.int8)
    columns["left_load"] = s.left_load
    columns.update({"com_vx": c.com_vel[:, 0], "com_vy": c.com_vel[:, 1], "com_ax": c.com_acc[:, 0], "com_ay": c.com_acc[:, 1]})
    columns["zmp_slack"] = c.slack
    if result.multibody is not None:
        columns["mbzmp_x"], columns["mbzmp_y"] = result.multibody.zmp[:, 0], result.multibody.zmp[:, 1]
        shift = c.zmp_shift if c.zmp_shift is not None else np.zeros((len(s.t), 2))
        columns["zmp_shift_x"], columns["zmp_shift_y"] = shift[:, 0], shift[:, 1]
    for i, axis in enumerate(("x", "y", "z")):
        columns[f"base_{axis}"] = j.base_position[:, i]
    for i, axis in enumerate(("qw", "qx", "qy", "qz")):
        columns[f"base_{axis}"] = j.base_quat_wxyz[:, i]
    for i, name in enumerate(j.joints):
        columns[f"q_{name}"] = j.q[:, i]
    return pd.DataFrame(columns)


def meta_dict(result: PlanResult) -> dict[str, Any]:
    """meta.json of CONTRACT.md plus wpgen's extensions (reference_kind, lag, ik residuals, provenance).

    `scenario_spec` is the scenario as loaded (written back as YAML, it re-plans to the same files);
    `git_commit` is the commit of wpgen's source tree (None outside a git checkout). Nothing but
    `timings` depends on the clock, so two runs of one scenario differ only there.
    """
    from wpgen.provenance import scenario_spec, source_commit

    plan, robot = result.plan, result.robot
    return {
        "format_version": FORMAT_VERSION,
        "scenario": result.scenario.name,
        "description": result.scenario.description,
        "robot": robot.name,
        "dt": DT,
        "duration": result.scenario.duration,
        "reference_kind": plan.reference_kind,
        "joints": list(result.joints.joints),
        "foot_polygon": {"left": robot.soles["left"].to_dict(), "right": robot.soles["right"].to_dict()},
        "robot_description": robot.description(),
        "planner": to_dict(result.params["planner"]),
        "mpc": to_dict(result.params["mpc"]),
        "ik": to_dict(result.params["ik"]),
        "planner_lag": plan.lag,
        "planner_stats": plan.stats,
        "timings": result.timings.summary(),
        "solver": {"mpc": result.com.stats, "ik": result.joints.stats, "multibody_zmp": result.multibody_stats},
        "wpgen_version": wpgen.__version__,
        "git_commit": source_commit(),
        "scenario_spec": scenario_spec(result.scenario),
    }


def run_files(result: PlanResult) -> RunFiles:
    return RunFiles(footsteps=footsteps_frame(result.plan), trajectory=trajectory_frame(result), meta=meta_dict(result))


def plan_to_folder(scenario: Scenario, out_dir: Path, *, on_progress: ProgressCallback | None = None) -> tuple[Path, PlanResult]:
    """Plan `scenario` and write its run folder atomically."""
    result = plan_scenario(scenario, on_progress=on_progress)
    return write_run(out_dir, run_files(result)), result


__all__ = ["STAGES", "PlanResult", "meta_dict", "plan_pass", "plan_scenario", "plan_to_folder", "run_files", "trajectory_frame"]
