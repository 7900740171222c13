"""What ``wpgen simulate`` and ``wpgen view`` do around the loop: find or make the run folder,
simulate, write the outputs, render pictures, replay."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any, Callable

import wpgen
from wpgen.errors import InputError, RunFolderError, WpgenError
from wpgen.io import check_replaceable, is_run_folder
from wpgen.provenance import scenario_spec

SPEC_KEY = "scenario_spec"
"""meta.json key holding the scenario as loaded (what produced the run)."""


def scenario_of_run(folder: Path) -> Any:
    """The scenario that produced a run folder, from its meta.json.

    Raises:
        RunFolderError: Not a run folder, or one whose meta.json does not record its scenario.
    """
    from wpgen.scenario import Scenario

    if not is_run_folder(folder):
        raise RunFolderError(f"{folder}: not a run folder (needs footsteps.csv, trajectory.parquet and meta.json)")
    meta = json.loads((Path(folder) / "meta.json").read_text())
    spec = meta.get(SPEC_KEY)
    if not isinstance(spec, dict):
        raise RunFolderError(f"{folder}: meta.json does not record the scenario that produced it (planned by an older "
                             "wpgen); simulate the scenario file instead")
    try:
        return Scenario.model_validate(spec)
    except Exception as exc:
        raise RunFolderError(f"{folder}: the scenario recorded in meta.json is not valid: {exc}") from None


def run_is_current(folder: Path, scenario: Any) -> bool:
    """The run folder was planned from this very scenario by this wpgen version."""
    if not is_run_folder(folder):
        return False
    try:
        meta = json.loads((Path(folder) / "meta.json").read_text())
    except (OSError, ValueError):
        return False
    return meta.get("wpgen_version") == wpgen.__version__ and meta.get(SPEC_KEY) == scenario_spec(scenario)


def prepare_run(target: Path, out_dir: Path | None, *, quiet: bool = True,
                progress: Callable[[str, float], None] | None = None) -> tuple[Any, Path, bool]:
    """(scenario, run folder, reused) for ``wpgen simulate TARGET``: plans the scenario unless its run is current.

    Raises:
        InputError: TARGET is neither a scenario file nor a run folder, or --out is given with a run folder.
    """
    from wpgen.pipeline import plan_to_folder
    from wpgen.scenario import load_scenario

    target = Path(target)
    if target.is_dir():
        if out_dir is not None:
            raise InputError("--out: a run folder is simulated in place; --out applies to a scenario file")
        return scenario_of_run(target), target, True
    if not target.exists():
        raise InputError(f"{target}: no such scenario file or run folder")
    scenario = load_scenario(target)
    folder = Path(out_dir) if out_dir is not None else Path("runs") / scenario.name
    if run_is_current(folder, scenario):
        return scenario, folder, True
    check_replaceable(folder)
    plan_to_folder(scenario, folder, on_progress=progress)
    return scenario, folder, False


def simulate_into(scenario: Any, folder: Path, mode: str, *, feedback: str | None = None,
                  on_progress=None, should_stop=None, video: Path | None = None,
                  snapshots: list[float] | None = None) -> dict[str, Any]:
    """Simulate, write ``sim_<mode>.*`` into `folder`, render the video and stills; returns the JSON written."""
    from wpgen.robot import load_robot
    from wpgen.sim.outputs import write_sim
    from wpgen.sim.runner import simulate

    result = simulate(scenario, mode, feedback=feedback, zmp_shift=planned_zmp_shift(folder), on_progress=on_progress,
                      should_stop=should_stop)
    info = result.info
    robot = load_robot(scenario.robot)
    if snapshots:
        from wpgen.sim.render import render_stills

        started = time.perf_counter()
        paths = render_stills(robot, result.frame, snapshots, folder, f"sim_{mode}_snapshot")
        info["snapshots"] = [p.name for p in paths]
        info["timings"]["render_stills"] = {"total": (time.perf_counter() - started) * 1e3}
    write_sim(folder, mode, result.frame, info)
    if video is not None and len(result.frame) > 1:
        from wpgen.sim.render import render_video

        render_video(robot, result.frame, video)
    return info


def planned_zmp_shift(folder: Path):
    """The whole-body ZMP shift (N, 2) [m] the run's offline plan gave its MPC (zeros when none was needed).

    ``simulate`` reads from it whether the plan needed the momentum correction; the closed loop computes its own
    shift from the plan it walks (``PlanningLoop(plan_shift=True)``).
    """
    import pandas as pd

    try:
        frame = pd.read_parquet(Path(folder) / "trajectory.parquet", columns=["zmp_shift_x", "zmp_shift_y"])
    except (OSError, ValueError, KeyError):
        return None
    return frame.to_numpy()


def view_run(folder: Path, mode: str) -> None:
    """Replay ``sim_<mode>.parquet`` of a run folder in MuJoCo's interactive viewer.

    Raises:
        WpgenError: No display (says so, and what to use instead).
        RunFolderError: No simulation of that mode in the folder.
    """
    import pandas as pd

    table = Path(folder) / f"sim_{mode}.parquet"
    if not table.is_file():
        raise RunFolderError(f"{folder}: no sim_{mode}.parquet; run `wpgen simulate {folder} --mode {mode}` first")
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise WpgenError("wpgen view needs a display and none is available here (DISPLAY and WAYLAND_DISPLAY are "
                         "unset); use `wpgen simulate ... --video FILE.mp4` or `--snapshots 0,1,2` instead")
    import mujoco
    import mujoco.viewer

    from wpgen.sim.mujoco_index import mujoco_index
    from wpgen.sim.mujoco_model import load_scene
    from wpgen.robot import load_robot

    frame = pd.read_parquet(table)
    scenario = scenario_of_run(Path(folder))
    robot = load_robot(scenario.robot)
    model = load_scene(robot)
    data = mujoco.MjData(model)
    index = mujoco_index(robot, model)
    with mujoco.viewer.launch_passive(model, data) as viewer:
        while viewer.is_running():
            for _, row in frame.iterrows():
                if not viewer.is_running():
                    break
                b = index.base_qpos
                data.qpos[b : b + 3] = [row.base_x, row.base_y, row.base_z]
                data.qpos[b + 3 : b + 7] = [row.base_qw, row.base_qx, row.base_qy, row.base_qz]
                data.qpos[index.qpos] = [row[f"q_{j}"] for j in robot.joints]
                mujoco.mj_forward(model, data)
                viewer.sync()
                time.sleep(0.01)


__all__ = ["SPEC_KEY", "prepare_run", "run_is_current", "scenario_of_run", "simulate_into", "view_run"]
