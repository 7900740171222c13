"""What ``wpgen simulate`` and ``wpgen view`` do around the loop: find or make the run folder,
simulate, write the outputs, render pictures, replay."""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any, Callable

import wpgen
from wpgen.errors import InputError, RunFolderError, WpgenError
from wpgen.io import (
    RunOwner,
    check_plan_readable,
    check_replaceable,
    is_run_folder,
    read_meta,
    remove_from_run,
    scenario_sha256,
    short_reason,
)
from wpgen.provenance import scenario_spec

SPEC_KEY = "scenario_spec"
"""meta.json key holding the scenario as loaded (what produced the run)."""


def scenario_of_run(folder: Path) -> Any:
    """The scenario that produced a run folder, from its meta.json.

    Raises:
        RunFolderError: Not a run folder, or one whose meta.json cannot be read or does not record its scenario.
    """
    from wpgen.scenario import Scenario

    if not is_run_folder(folder):
        raise RunFolderError(f"{folder}: not a run folder (needs footsteps.csv, trajectory.parquet and meta.json)")
    meta = read_meta(folder)
    spec = meta.get(SPEC_KEY)
    if not isinstance(spec, dict):
        raise RunFolderError(f"{folder}: meta.json does not record the scenario that produced it (planned by an older "
                             "wpgen); simulate the scenario file instead")
    try:
        return Scenario.model_validate(spec)
    except Exception as exc:
        raise RunFolderError(f"{folder}: the scenario recorded in meta.json is not valid: {exc}") from None


def run_owner(folder: Path) -> RunOwner | None:
    """The owner recorded in a run folder's meta.json (None: unreadable, or planned by an older wpgen)."""
    try:
        meta = read_meta(folder)
    except RunFolderError:
        return None
    spec = meta.get(SPEC_KEY)
    if not isinstance(spec, dict):
        return None
    return RunOwner(str(meta.get("scenario")), scenario_sha256(spec), meta.get("scenario_file"))


def run_is_current(folder: Path, scenario: Any) -> bool:
    """The run folder was planned from this very scenario by this wpgen version."""
    if not is_run_folder(folder):
        return False
    try:
        meta = read_meta(folder)
    except RunFolderError:
        return False
    return meta.get("wpgen_version") == wpgen.__version__ and meta.get(SPEC_KEY) == scenario_spec(scenario)


def plan_into(scenario: Any, folder: Path, source: Path | str | None, *, force: bool = False,
              progress: Callable[[str, float], None] | None = None,
              hint: str = "use --force to replace it (its simulations go with it), or choose another --out") -> None:
    """Plan `scenario` (read from file `source`) into run folder `folder`, atomically.

    Raises:
        RunFolderError: `folder` holds another scenario's plan (unless `force`), files wpgen did not write, or
            cannot be written; checked before planning.
    """
    from wpgen.io import write_run
    from wpgen.pipeline import plan_scenario, run_files

    owner = RunOwner.of(scenario_spec(scenario), source)
    check_replaceable(folder, scenario.name, force=force, owner=owner, hint=hint)
    write_run(folder, run_files(plan_scenario(scenario, on_progress=progress)), force=force, source=source)


def prepare_run(target: Path, out_dir: Path | None, *, quiet: bool = True, force: bool = False,
                progress: Callable[[str, float], None] | None = None,
                check: Callable[[Any], object] | None = None) -> tuple[Any, Path, bool]:
    """(scenario, run folder, reused) for ``wpgen simulate TARGET``: plans the scenario unless its run is current.

    A run folder given as TARGET whose plan cannot be read is refused, naming the file. For a scenario file,
    its run folder is re-planned when it is not current; a folder of another scenario's content (see
    :func:`wpgen.io.check_replaceable`), or one whose plan files cannot be read, is replanned only with `force`.

    Raises:
        InputError: TARGET is neither a scenario file nor a run folder, or --out is given with a run folder.
        RunFolderError: The run folder cannot be read, or may not be replaced.

    `check` is called with the scenario before anything is planned (e.g. to refuse bad options).
    """
    from wpgen.scenario import load_scenario

    target = Path(target)
    if target.is_dir():
        if out_dir is not None:
            raise InputError("--out: a run folder is simulated in place; --out applies to a scenario file")
        scenario = scenario_of_run(target)
        check_plan_readable(target)
        if check is not None:
            check(scenario)
        return scenario, target, True
    if not target.exists():
        raise InputError(f"{target}: no such scenario file or run folder")
    scenario = load_scenario(target)
    if check is not None:
        check(scenario)
    folder = Path(out_dir) if out_dir is not None else Path("runs") / scenario.name
    if run_is_current(folder, scenario):
        try:
            check_plan_readable(folder)
            return scenario, folder, True
        except RunFolderError as exc:
            if not force:
                raise RunFolderError(f"{exc}; use --force to re-plan {folder} (its simulations go with it)") from None
    plan_into(scenario, folder, target, force=force, progress=progress)
    return scenario, folder, False


PARTIAL = ".partial"
"""Infix of an interrupted simulation's outputs: ``sim_<mode>.partial.parquet|json``, beside the complete ones."""


def sim_name(mode: str, partial: bool = False) -> str:
    """Stem of a simulation's outputs in a run folder: ``sim_<mode>`` or, interrupted, ``sim_<mode>.partial``."""
    return f"sim_{mode}{PARTIAL if partial else ''}"


def simulate_into(scenario: Any, folder: Path, mode: str, *, feedback: str | None = None,
                  on_progress=None, should_stop=None, video: Path | None = None,
                  snapshots: list[float] | None = None) -> dict[str, Any]:
    """Simulate, write the outputs into `folder`, render the video and stills; returns the JSON written.

    A run that ends (completed, fell, lost or failed) is written as ``sim_<mode>.parquet|json`` and removes an
    interrupted one's ``sim_<mode>.partial.*``. A run stopped by `should_stop` (Ctrl-C) is written as
    ``sim_<mode>.partial.*``, beside a previous complete result, which stays as it was; its stills are
    ``sim_<mode>.partial_snapshot_*``, and no video is rendered (the user asked to stop).
    """
    from wpgen.loop.closed_loop import simulate
    from wpgen.loop.outputs import write_sim
    from wpgen.robot import load_robot

    result = simulate(scenario, mode, feedback=feedback, zmp_shift=planned_zmp_shift(folder), on_progress=on_progress,
                      should_stop=should_stop)
    info = result.info
    partial = bool(info.get("interrupted"))
    stem = sim_name(mode, partial)
    if snapshots:
        from wpgen.sim.render import render_stills

        started = time.perf_counter()
        paths = render_stills(load_robot(scenario.robot), result.frame, snapshots, folder, f"{stem}_snapshot")
        info["snapshots"] = [p.name for p in paths]
        info["timings"]["render_stills"] = {"total": (time.perf_counter() - started) * 1e3}
    write_sim(folder, stem.removeprefix("sim_"), result.frame, info)
    if not partial:
        for suffix in (".json", ".parquet"):  # the JSON first: a partial without it is not read
            remove_from_run(folder, sim_name(mode, True) + suffix)
    if video is not None and len(result.frame) > 1 and not partial:
        from wpgen.sim.render import render_video

        render_video(load_robot(scenario.robot), result.frame, video)
    return info


def planned_zmp_shift(folder: Path):
    """The whole-body ZMP shift (N, 2) [m] the run's offline plan gave its MPC (zeros when none was needed).

    ``simulate`` reads from it whether the plan needed the momentum correction; the closed loop computes its own
    shift from the plan it walks (``PlanningLoop(plan_shift=True)``).
    """
    import pandas as pd
    import pyarrow as pa

    path = Path(folder) / "trajectory.parquet"
    try:
        frame = pd.read_parquet(path, columns=["zmp_shift_x", "zmp_shift_y"])
    except KeyError:  # planned before the whole-body ZMP shift was recorded
        return None
    except (OSError, ValueError, pa.ArrowException) as exc:
        if "zmp_shift" in str(exc) and "not" in str(exc):  # a column missing (pyarrow's wording)
            return None
        raise RunFolderError(f"{path}: cannot be read ({short_reason(exc)})") from None
    return frame.to_numpy()


def view_target(target: Path) -> Path:
    """The run folder ``wpgen view TARGET`` replays: TARGET itself, or the run folder of scenario file TARGET.

    Raises:
        InputError: TARGET is neither a run folder nor a scenario file.
    """
    target = Path(target)
    if target.is_dir():
        return target
    if not target.exists():
        raise InputError(f"{target}: no such run folder or scenario file")
    from wpgen.scenario import load_scenario

    return Path("runs") / load_scenario(target).name


def mujoco_log_file() -> Path:
    """Where MuJoCo's own log goes (:func:`point_mujoco_log`): a file of this process in the temporary folder."""
    import tempfile

    return Path(tempfile.gettempdir()) / f"wpgen-mujoco-{os.getpid()}.log"


def point_mujoco_log(path: Path) -> None:
    """Send MuJoCo's log to `path` instead of ``MUJOCO_LOG.TXT`` in the working directory (MuJoCo's default).

    MuJoCo appends its warnings and errors (e.g. a display it cannot open) to the file of its log
    configuration, ``mjLogConfig.logfile``; older MuJoCo without it keep their default.
    """
    import mujoco

    config_class = getattr(mujoco, "MjLogConfig", None)
    if config_class is None:
        return
    config = config_class.get()
    config.logfile = str(path)
    config.set()


def _check_display(log: Path) -> None:
    """Refuse a display the viewer cannot open (MuJoCo's viewer would end the process from its thread)."""
    import warnings

    import glfw

    display = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        opened = glfw.init()
    if not opened:
        where = f"; MuJoCo's log: {log}" if log.is_file() else ""
        raise WpgenError(f"wpgen view cannot open a window on display {display} (GLFW cannot initialise); use "
                         f"`wpgen simulate ... --video FILE.mp4` or `--snapshots 0,1,2` instead{where}")


def view_run(folder: Path, mode: str) -> None:
    """Replay ``sim_<mode>.parquet`` of a run folder in MuJoCo's interactive viewer.

    MuJoCo's log goes to :func:`mujoco_log_file`, never into the working directory; a viewer that fails says
    where it is.

    Raises:
        WpgenError: No display (says so, and what to use instead), or the viewer failed.
        RunFolderError: No simulation of that mode in the folder, or it cannot be read.
    """
    import pandas as pd
    import pyarrow as pa

    folder = Path(folder)
    table = folder / f"sim_{mode}.parquet"
    if not table.is_file():
        partial = folder / f"{sim_name(mode, True)}.parquet"
        if not partial.is_file():
            raise RunFolderError(f"{folder}: no sim_{mode}.parquet; run `wpgen simulate {folder} --mode {mode}` first")
        table = partial
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise WpgenError("wpgen view needs a display and none is available here (DISPLAY and WAYLAND_DISPLAY are "
                         "unset); use `wpgen simulate ... --video FILE.mp4` or `--snapshots 0,1,2` instead")
    try:
        frame = pd.read_parquet(table)
    except (OSError, ValueError, pa.ArrowException) as exc:
        raise RunFolderError(f"{table}: cannot be read ({short_reason(exc)})") from None
    scenario = scenario_of_run(folder)
    import mujoco

    log = mujoco_log_file()
    point_mujoco_log(log)
    _check_display(log)
    import mujoco.viewer

    from wpgen.robot import load_robot
    from wpgen.sim.mujoco_index import mujoco_index
    from wpgen.sim.mujoco_model import load_scene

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


__all__ = ["PARTIAL", "SPEC_KEY", "plan_into", "prepare_run", "run_is_current", "run_owner", "scenario_of_run",
           "sim_name", "simulate_into", "view_run", "view_target"]
