"""``wpgen report``: gather the runs, draw every figure, write the tables and index.html into the report folder.

The folder is built in a temporary sibling and swapped in when complete, so a failed or interrupted report
leaves the previous one as it was. It replaces only a previous report (a folder holding index.html) or an
empty folder.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Callable

from wpgen.errors import InputError
from wpgen.report.figures_tracking import com_figure, left_foot_figure, timing_figure
from wpgen.report.figures_walk import footsteps_figure, steps_figure, zmp_figure
from wpgen.report.html import Group, Section, render_index
from wpgen.report.paper import PAPER_ROBOT, paper_claims
from wpgen.report.runs import MODES, Progress, Run, gather_run
from wpgen.report.sensing import SENSING_MODES, SensingRuns, gather_sensing, sensing_section
from wpgen.report.snapshots import VIDEO_SECONDS, stills, video
from wpgen.report.tables import Table, comparison_table, differences_table, steps_table, timing_table

Target = tuple[Path, tuple[str, ...]]
"""A scenario file or run folder, and the simulations it needs (names of runs.MODES)."""


def _check_out(out: Path) -> None:
    if out.is_symlink() or out.is_file():
        raise InputError(f"--out {out}: not a folder")
    if out.is_dir() and any(out.iterdir()) and not (out / "index.html").is_file():
        raise InputError(f"--out {out}: the folder holds files and is not a previous report (no index.html); "
                         "choose another folder or empty it")


def _swap_in(tmp: Path, out: Path) -> None:
    old = out.with_name(f".{out.name}.old-{os.getpid()}")
    if out.exists():
        os.replace(out, old)
    os.replace(tmp, out)
    shutil.rmtree(old, ignore_errors=True)


def _pictures(runs: list[Run], folder: Path, video_seconds: float, progress: Progress) -> Section:
    groups = []
    for run in runs:
        figures, notes = [], []
        for mode in ("position", "torque"):
            sim = run.sims.get(mode)
            if sim is None:
                if mode in run.missing:
                    notes.append(run.missing[mode])
                continue
            if mode == "position":
                progress(f"render stills {run.label}")
                figures += stills(run, sim, folder)
            if video_seconds > 0:
                progress(f"render video {run.label} ({mode})")
                figures.append(video(run, sim, folder, seconds=video_seconds))
        if figures or notes:
            groups.append(Group(run.label, tuple(figures), tuple(notes)))
    return Section("snapshots", "Snapshots (paper Fig. 3 and Fig. 5)",
                   "MuJoCo renders of the simulated walk one second apart from the first step (fig3_*, walking "
                   "straight) or from the first turning step (fig5_*, turning right), and a short video.", tuple(groups))


def _per_run(runs: list[Run], draw: Callable[[Run], list], progress: Progress, what: str) -> tuple[Group, ...]:
    groups = []
    for run in runs:
        progress(f"{what} {run.label}")
        figures = draw(run)
        if figures:
            groups.append(Group(run.label, tuple(figures)))
    return tuple(groups)


def _torque_notes(runs: list[Run]) -> tuple[str, ...]:
    return tuple(f"{run.label}: {run.missing['torque']}" for run in runs if "torque" in run.missing)


def paper_section(runs: list[Run], *, paper_set: bool, sensing: "SensingRuns | None" = None) -> Section:
    """The paper's claims checked on the runs of its robot (:data:`~wpgen.report.paper.PAPER_ROBOT`) only, in the
    runs' own world and, with `sensing`, once more on their twins in the other world (ideal or icub).

    Another robot's runs (Talos, the G1) have their own steps, timings and limits: they are named in a note,
    not judged against the iCub's figures.
    """
    from wpgen.report.sensing import WORLD_TITLES, runs_world, twin_runs

    paper_runs = [run for run in runs if run.scenario.robot == PAPER_ROBOT]
    others = [f"{run.label} ({run.scenario.robot})" for run in runs if run.scenario.robot != PAPER_ROBOT]
    notes = ((f"Not compared with the paper, whose figures are the {PAPER_ROBOT}'s (its steps, timings and limits): "
              f"{', '.join(others)}; their tracking, timing and speed are in the sections below.",) if others else ())
    tables = []
    if paper_runs:
        twins = twin_runs(paper_runs, sensing) if sensing is not None else []
        own, other = runs_world(paper_runs), runs_world(twins) if any(t.sims for t in twins) else None
        tables.append(paper_claims(paper_runs, every_claim=paper_set, world=WORLD_TITLES.get(own or "") if other else None))
        if other:
            tables.append(paper_claims(twins, every_claim=paper_set, world=WORLD_TITLES[other]))
    return Section("paper", "The paper's figures beside ours",
                   "Each row compares a figure stated in Dafarra et al. 2018 with what these runs measured"
                   + (", in both worlds: the runs' own and their twins' (section \"Ideal vs iCub-like sensing\")."
                      if len(tables) > 1 else "."), tables=tuple(tables), notes=notes)


def build_sections(runs: list[Run], folder: Path, *, paper_set: bool, video_seconds: float,
                   progress: Progress, sensing: "SensingRuns | None" = None) -> list[Section]:
    """Every section of the report, drawing its figures into `folder` (`sensing`: the runs' twins in the other world,
    for the section "ideal vs iCub-like sensing"; None: no such section)."""
    sims = lambda run, modes: [run.sims[m] for m in modes if m in run.sims]  # noqa: E731
    sections = [
        paper_section(runs, paper_set=paper_set, sensing=sensing),
        _pictures(runs, folder, video_seconds, progress),
        Section("footsteps", "Footsteps from above",
                "Planned footholds, the unicycle they are placed around (eq. 14), the double-support polygons, the "
                "planned ZMP and CoM, and the measured CoP of every simulation.",
                _per_run(runs, lambda r: [footsteps_figure(r, folder)], progress, "footsteps")),
        Section("zmp", "ZMP and CoP in the support polygon",
                "Over time: the planned ZMP and the measured CoP against the extent of the support polygon in x and "
                "y, and their distance to its nearest edge.",
                _per_run(runs, lambda r: [zmp_figure(r, folder)], progress, "zmp")),
        Section("steps", "Variable step timing",
                "The unicycle planner chooses when each foot lands (eq. 15-17): durations and lengths follow the "
                "joystick press within the limits.",
                _per_run(runs, lambda r: [steps_figure(r, folder)], progress, "steps"), tables=(steps_table(runs),)),
        Section("com", "CoM tracking (paper Fig. 7)",
                "Desired CoM (the MPC's output) and measured CoM in the inertial frame; fig7_* is torque control.",
                _per_run(runs, lambda r: [com_figure(r, s, folder) for s in sims(r, ("torque", "position", "open-loop"))],
                         progress, "com"), notes=_torque_notes(runs)),
        Section("foot", "Left foot tracking (paper Fig. 8)",
                "Desired and measured left sole position; in torque control the desired footholds are replanned "
                "from the measured feet after each step (fig8_*).",
                _per_run(runs, lambda r: [left_foot_figure(r, s, folder) for s in sims(r, ("torque",) if "torque" in r.sims
                                                                                 else ("position",))],
                         progress, "foot"), notes=_torque_notes(runs)),
        Section("comparison", "Position vs torque vs open loop",
                "The same walks simulated in each control mode.", tables=(comparison_table(runs),),
                notes=_torque_notes(runs)),
    ]
    if sensing is not None and any(m in run.sims for run in runs for m in SENSING_MODES):
        sections.append(sensing_section(runs, sensing))
    from wpgen.report.push_recovery import push_recovery_section  # not at import: also a study (python -m)

    recovery = push_recovery_section(folder)
    if recovery is not None:
        sections.append(recovery)
    if paper_set:
        sections.append(_momentum_section(folder, progress))
    timed_sims = [(f"{run.label} {mode}", sim) for run in runs for mode, sim in run.sims.items()]
    if timed_sims:
        progress("timing")
        sections.append(Section("timing", "Computation time",
                                "Time per call of each module of the loop against the paper's \"less than 8 ms per "
                                "control loop\" (iCub's i7 at 1.7 GHz, C++; here Python on a shared 2-core machine).",
                                (Group("all simulations", (timing_figure(timed_sims, folder),)),),
                                tables=(timing_table(runs),)))
    differences = differences_table(runs)
    sections.append(Section("runs", "Runs", "The run folders this report was made from.",
                            tables=((runs_table(runs),) + ((differences,) if differences else ()))))
    return sections


def _momentum_section(folder: Path, progress: Progress) -> Section:
    """Whole-body vs table-cart ZMP of the brisk walk, planned without and with the momentum correction."""
    from wpgen.provenance import SOURCE_ROOT
    from wpgen.report.figures_momentum import momentum_figure, plan_both
    from wpgen.report.paper import MOMENTUM_SCENARIO
    from wpgen.scenario import load_scenario

    progress("whole-body ZMP")
    scenario = load_scenario(SOURCE_ROOT / MOMENTUM_SCENARIO)
    figure = momentum_figure(scenario.name, scenario.robot, plan_both(scenario), folder)
    return Section("momentum", "Whole-body ZMP and the momentum correction",
                   "The table-cart model sees the CoM alone; the swinging legs' angular momentum moves the robot's real "
                   "(whole-body) ZMP. At 0.30 m/s it leaves the soles unless the MPC is given the shift of the previous "
                   "planning pass (mpc.momentum_correction, README).",
                   (Group(scenario.name, (figure,)),))


def runs_table(runs: list[Run]) -> Table:
    """The run folders of the report: scenario, description, simulations present and missing."""
    rows = tuple((run.label, run.name, str(run.scenario.description or "").strip(), str(run.folder),
                  ", ".join(run.sims) or "none", "; ".join(run.missing.values()) or "—") for run in runs)
    return Table("Run folders", "Plans and simulations are reused while they are up to date with their scenario.",
                 ("run", "scenario", "description", "folder", "simulations", "missing"), rows)


def default_out(targets: list[Target], paper_set: bool) -> Path:
    """reports/paper/ for the paper set, reports/<run>/ for one target, reports/<a>_vs_<b>/ for several."""
    if paper_set:
        return Path("reports") / "paper"
    names = []
    for path, _ in targets:
        path = Path(path)
        if path.is_dir() or not path.exists():
            names.append(path.name)
        else:
            from wpgen.scenario import load_scenario

            names.append(load_scenario(path).name)
    return Path("reports") / "_vs_".join(names)


def build_report(targets: list[Target], out: Path, *, runs_dir: Path = Path("runs"), paper_set: bool = False,
                 video_seconds: float = VIDEO_SECONDS, progress: Progress = lambda _line: None,
                 sensing: tuple[str, ...] = SENSING_MODES) -> Path:
    """Gather `targets` (planning and simulating what is missing) and write the report folder `out`.

    Each run's position and torque simulations among `sensing` get a twin in the other world, ideal or icub, in
    ``<runs>/<label>-ideal/`` or ``<runs>/<label>-icub/`` (:mod:`wpgen.report.sensing`); ``sensing=()``: no section
    "ideal vs iCub-like sensing".

    Raises:
        InputError: A bad target, or `out` is not a report folder.
    """
    from wpgen.provenance import version_text

    out = Path(out)
    _check_out(out)
    runs = [gather_run(path, runs_dir, modes, progress) for path, modes in targets]
    twins = gather_sensing(runs, runs_dir, sensing, progress) if sensing else None
    labels = [run.label for run in runs]
    if len(set(labels)) != len(labels):
        raise InputError(f"two targets have the same run name ({', '.join(labels)}); give run folders with distinct names")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.tmp-{os.getpid()}")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir()
    try:
        sections = build_sections(runs, tmp, paper_set=paper_set, video_seconds=video_seconds, progress=progress,
                                  sensing=twins)
        title = "wpgen: reproducing Dafarra et al. 2018" if paper_set else f"wpgen report: {', '.join(labels)}"
        summary = {"line": f"{version_text()}; runs: {', '.join(labels)}; simulations: "
                           f"{sum(len(r.sims) for r in runs)} of {sum(len(m) for _, m in targets)} requested."}
        progress("index.html")
        (tmp / "index.html").write_text(render_index(title, summary, sections), encoding="utf-8")
        _swap_in(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


__all__ = ["MODES", "Target", "build_report", "default_out", "build_sections", "paper_section", "runs_table"]
