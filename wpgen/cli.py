"""The `wpgen` command line: thin Typer commands that parse, call and print.

Exit codes: 0 success, 1 a computation failed (or the simulated robot fell or got lost),
2 bad input (scenario, arguments, run folder), 130 interrupted (SIGINT,
Ctrl-C), 143 terminated (SIGTERM). Errors are one line on stderr, never a
traceback (set WPGEN_DEBUG=1 to see one for an internal error). A signal
unwinds like an error: files are written atomically, so nothing half-written
is left behind.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import threading
import time
from contextlib import contextmanager
from enum import Enum
from pathlib import Path
from typing import Any, Iterator, Optional

import typer
from rich.console import Console
from rich.markup import escape
from typer.core import TyperGroup

from wpgen.errors import InputError, Terminated, WpgenError


class _Group(TyperGroup):
    """Lists commands with their whole first sentence, wrapped to the width, never cut with "..."."""

    def format_commands(self, ctx, formatter) -> None:
        rows = []
        for name in self.list_commands(ctx):
            command = self.get_command(ctx, name)
            if command is not None and not command.hidden:
                rows.append((name, command.get_short_help_str(limit=10_000)))
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


app = typer.Typer(
    name="wpgen",
    cls=_Group,
    help="Walking-pattern generation for humanoid robots (Dafarra et al. 2018): plan, simulate, report.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)
models_app = typer.Typer(cls=_Group, help="Robot models: build the MuJoCo files from the URDF, link their meshes.",
                        no_args_is_help=True)
app.add_typer(models_app, name="models")

err = Console(stderr=True, highlight=False)
out = Console(highlight=False)


def _raise_terminated(signum: int, frame: object) -> None:
    raise Terminated()


_PROCESS = {"owned": False}
"""``owned``: wpgen runs as its own process (the ``wpgen`` script, ``python -m wpgen``), not inside a caller."""


def _ignore_further_signals() -> None:
    """Once a signal is being handled, a second one (or one held back and re-raised) must not kill the exit path."""
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, signal.SIG_IGN)


def _exit_after_signal(code: int) -> None:
    """End a process interrupted by a signal with `code`, now.

    Everything the command was doing has unwound by the time the signal's exception reaches here
    (files are written atomically), so nothing is lost. A signal that lands while a module is being
    imported leaves that module half-initialised, and the interpreter's normal shutdown then died of
    SIGINT (exit -2) in about one run out of three (measured): a process of its own exits directly.
    """
    if _PROCESS["owned"]:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    raise typer.Exit(code)


def _show_version(value: bool) -> None:
    if value:
        from wpgen.provenance import version_text

        typer.echo(version_text())
        raise typer.Exit(0)


@app.callback()
def _main(
    ctx: typer.Context,
    version: bool = typer.Option(False, "--version", is_eager=True, callback=_show_version, help="Print the version and exit."),
) -> None:
    """Install the SIGTERM handler: SIGTERM unwinds like Ctrl-C and exits 143 (restored when the command ends)."""
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _raise_terminated)
        if previous is not None:
            ctx.call_on_close(lambda: signal.signal(signal.SIGTERM, previous))


@contextmanager
def _errors() -> Iterator[None]:
    """Turn wpgen errors into one message and an exit code."""
    try:
        yield
    except WpgenError as exc:
        err.print(f"[bold red]error:[/] {escape(str(exc))}", markup=True, soft_wrap=True)
        raise typer.Exit(exc.exit_code) from None
    except KeyboardInterrupt:
        _ignore_further_signals()
        err.print("interrupted (SIGINT); nothing half-written was left", soft_wrap=True)
        _exit_after_signal(130)
    except Terminated:
        _ignore_further_signals()
        err.print("terminated (SIGTERM); nothing half-written was left", soft_wrap=True)
        _exit_after_signal(Terminated.exit_code)
    except (typer.Exit, typer.Abort, typer.BadParameter):
        raise
    except Exception as exc:  # an internal error: say so plainly, keep the traceback behind a switch
        if os.environ.get("WPGEN_DEBUG"):
            raise
        err.print(f"[bold red]internal error:[/] {type(exc).__name__}: {escape(str(exc))} (set WPGEN_DEBUG=1 for the traceback)",
                  markup=True, soft_wrap=True)
        raise typer.Exit(1) from None


class LateProgress:
    """A rich progress bar on stderr, shown only when stderr is a terminal, once work has lasted `delay` seconds."""

    def __init__(self, quiet: bool, delay: float = 1.0) -> None:
        self.quiet = quiet or not err.is_terminal
        self.delay = delay
        self.start = time.perf_counter()
        self._progress = None

    def columns(self) -> tuple:
        """The bar's rich columns."""
        raise NotImplementedError

    def bar(self):
        """The started rich Progress, or None while quiet or before `delay`."""
        if self.quiet:
            return None
        if self._progress is None:
            if time.perf_counter() - self.start < self.delay:
                return None
            from rich.progress import Progress

            self._progress = Progress(*self.columns(), console=err, transient=False)
            self._progress.start()
            self.started(self._progress)
        return self._progress

    def started(self, progress) -> None:
        """Add the bar's tasks once it is shown."""

    def close(self) -> None:
        if self._progress is not None:
            self._progress.stop()


class StageProgress(LateProgress):
    """One bar per stage, each with its fraction done."""

    def __init__(self, quiet: bool, delay: float = 1.0) -> None:
        super().__init__(quiet, delay)
        self._tasks: dict[str, int] = {}

    def columns(self) -> tuple:
        from rich.progress import BarColumn, TextColumn, TimeElapsedColumn

        return (TextColumn("{task.description:>8}"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
                TimeElapsedColumn())

    def __call__(self, stage: str, fraction: float) -> None:
        progress = self.bar()
        if progress is None:
            return
        if stage not in self._tasks:
            self._tasks[stage] = progress.add_task(stage, total=1.0)
        progress.update(self._tasks[stage], completed=fraction)


@app.command()
def plan(
    scenario: Path = typer.Argument(..., metavar="SCENARIO", help="Scenario YAML file (see `wpgen validate --schema`)."),
    out_dir: Optional[Path] = typer.Option(None, "--out", help="Run folder to write (default runs/<name>/)."),
    force: bool = typer.Option(False, "--force", help="Replace a run folder holding another scenario's plan."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar, no summary."),
) -> None:
    """Plan footsteps, CoM and joints into a run folder.

    The planner, the ZMP MPC and the IK; the run folder (default runs/<name>/)
    is written atomically. It replaces a previous run folder of the same
    scenario, i.e. planned from the same file (edited since) or from the same
    content (wpgen's own files in it, simulation outputs included, belong to
    the old plan and go); another scenario's (another file with other content,
    even of the same name) only with --force; and never a folder holding files
    wpgen did not write.
    """
    with _errors():
        from wpgen.io import RunOwner, check_replaceable, write_run
        from wpgen.pipeline import plan_scenario, run_files
        from wpgen.provenance import scenario_spec
        from wpgen.scenario import load_scenario

        spec = load_scenario(scenario)
        target = out_dir if out_dir is not None else Path("runs") / spec.name
        owner = RunOwner.of(scenario_spec(spec), scenario)
        check_replaceable(target, spec.name, force=force, owner=owner)  # before any work: a bad --out is bad input
        progress = StageProgress(quiet)
        started = time.perf_counter()
        try:
            result = plan_scenario(spec, on_progress=progress)
        finally:
            progress.close()
        folder = write_run(target, run_files(result), force=force, source=scenario)
        wall = time.perf_counter() - started
        if not quiet:
            steps = sum(1 for f in result.plan.footholds if f.impact_time > 0)
            stats = result.com.stats.get("slack", {}) if isinstance(result.com.stats, dict) else {}
            err.print(
                f"{escape(str(folder))}: {steps} steps, {len(result.plan.schedule)} samples, planned in {wall:.2f} s "
                f"(max ZMP slack {1000 * float(stats.get('max', 0.0)):.1f} mm)",
                soft_wrap=True,
            )
        typer.echo(str(folder))


class SimMode(str, Enum):
    position = "position"
    torque = "torque"


class Feedback(str, Enum):
    none = "none"
    ik = "ik"
    mpc_blend = "mpc-blend"


class SensorPreset(str, Enum):
    ideal = "ideal"
    icub = "icub"


class Estimation(str, Enum):
    auto = "auto"
    ground_truth = "ground_truth"
    estimated = "estimated"


SENSING = {
    "sensors": typer.Option(None, "--sensors", help="Sensor preset: ideal (exact, immediate) | icub (noise, biases, "
                            "100 Hz IMU and F/T); default plant.sensors (the iCub's icub, Talos' and the G1's ideal)."),
    "seed": typer.Option(None, "--seed", min=0, max=2**32 - 1, help="Seed of the sensor noise and of the plant's "
                         "draws (default plant.seed, 0)."),
    "plant": typer.Option(None, "--plant", help="Plant preset: ideal (the controllers' own model) | icub (friction, "
                          "rotor inertia, torque limits and lag, link mismatch, floor, sole, leg collisions); "
                          "default plant.preset (ideal)."),
    "delay": typer.Option(None, "--delay", min=0.0, max=1000.0, help="Measurement-to-actuation delay [ms], a whole "
                          "number of 10 ms ticks (default controller.delay, else 0 with ideal sensors and 10 with icub)."),
    "estimation": typer.Option(None, "--estimation", help="What the controllers run on: ground_truth | estimated | "
                               "auto (estimated unless the sensors are ideal; default controller.state_estimation)."),
}
"""The options of ``wpgen simulate`` and ``wpgen push`` that set the scenario's sensing keys."""


def _sensing(scenario: Any, sensors: Optional[SensorPreset], seed: Optional[int], delay: Optional[float],
             estimation: Optional[Estimation], plant: Optional[SensorPreset] = None) -> Any:
    from wpgen.scenario.sensing import with_sensing

    return with_sensing(scenario, sensors=sensors.value if sensors else None, seed=seed, delay=delay,
                        estimation=estimation.value if estimation else None, plant=plant.value if plant else None)


def _parse_times(text: str | None) -> list[float]:
    """The --snapshots times [s]: finite and >= 0 (the end of the walk is checked once the scenario is known)."""
    import math

    if not text:
        return []
    try:
        times = [float(item) for item in text.split(",") if item.strip()]
    except ValueError:
        raise InputError(f"--snapshots: expected times in seconds separated by commas, got {text!r}") from None
    if not all(math.isfinite(t) for t in times):
        raise InputError(f"--snapshots: times must be finite numbers of seconds, got {text!r}")
    if any(t < 0 for t in times):
        raise InputError(f"--snapshots: times must be >= 0 s, got {text!r}")
    return times


@app.command()
def simulate(
    target: Path = typer.Argument(..., help="Scenario YAML (planned first, or its up-to-date run folder reused) or run folder."),
    mode: SimMode = typer.Option(SimMode.position, "--mode", help="position (IK + servos) | torque (torque QP)."),
    out_dir: Optional[Path] = typer.Option(None, "--out", help="Run folder (default runs/<name>/ for a scenario)."),
    feedback: Optional[Feedback] = typer.Option(None, "--feedback",
                                                help="Position-mode CoM loop: none | ik | mpc-blend (default controller.feedback)."),
    video: Optional[Path] = typer.Option(None, "--video", help="Also render an MP4 of the walk (30 fps, tracking camera)."),
    snapshots: Optional[str] = typer.Option(None, "--snapshots", help="Also write PNG stills at these times [s], e.g. 0,1,2,3."),
    force: bool = typer.Option(False, "--force", help="Re-plan a run folder holding another scenario's plan, or one "
                               "whose plan cannot be read (its simulations go with it)."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar, no summary (a fall is still said)."),
    sensors: Optional[SensorPreset] = SENSING["sensors"],
    seed: Optional[int] = SENSING["seed"],
    delay: Optional[float] = SENSING["delay"],
    estimation: Optional[Estimation] = SENSING["estimation"],
    plant: Optional[SensorPreset] = SENSING["plant"],
) -> None:
    """Walk the scenario in MuJoCo, planner, MPC and controller in the loop; write sim_<mode>.*.

    --sensors, --seed, --delay, --estimation and --plant override the scenario's plant.sensors, plant.seed,
    controller.delay, controller.state_estimation and plant.preset (recorded in sim_<mode>.json; the plan is not redone).

    A scenario file is planned into its run folder first unless the folder holds its current plan (see
    `wpgen plan` for what may be replaced). An interrupted simulation (Ctrl-C) is written as
    sim_<mode>.partial.*, beside a complete result, which it never replaces.
    """
    with _errors():
        import signal

        from wpgen.loop.session import prepare_run, sim_name, simulate_into
        from wpgen.scenario.sensing import sensing_text
        from wpgen.sim.render import check_snapshot_times, check_video_path

        if video is not None:
            check_video_path(video)
        times = _parse_times(snapshots)
        scenario, folder, reused = prepare_run(target, out_dir, quiet=quiet, force=force, progress=StageProgress(quiet),
                                               check=lambda s: check_snapshot_times(times, s.duration))
        received: list[int] = []
        previous = {sig: signal.signal(sig, lambda signum, _frame: received.append(signum))
                    for sig in (signal.SIGINT, signal.SIGTERM)}
        progress = SimProgress(quiet, scenario.duration)
        walk = _sensing(scenario, sensors, seed, delay, estimation, plant)
        try:
            info = simulate_into(walk, folder, mode.value,
                                 feedback=feedback.value if feedback else None,
                                 on_progress=progress, should_stop=lambda: bool(received),
                                 video=video, snapshots=times)
        finally:
            progress.close()
            for sig, handler in previous.items():
                signal.signal(sig, handler)
        metrics = info["metrics"]
        stopped = info["fell"] or info.get("lost") or info.get("failure")  # a failed walk: exit code 1
        state = "fell at t={:.2f} s ({})".format(info["t_fall"], info["fall_reason"]) if info["fell"] else (
            "lost at t = {:.2f} s: {}".format(info["t_lost"], info["lost_reason"]) if info.get("lost") else
            f"stopped: {info['failure']}" if info.get("failure") else "completed" if info["completed"] else "stopped early")
        com = metrics.get("com_rms")
        landing = metrics.get("foot_landing_error_max")
        if not quiet or stopped:
            err.print(f"{folder}: {mode.value} ({info['feedback']}; {sensing_text(walk)}), {state}; "
                      f"{info['simulated_time']:.2f} s at "
                      f"{info['real_time_factor']:.1f}x real time"
                      + (f"; CoM RMS {1e3 * com:.2f} mm" if com is not None else "")
                      + (f", landing max {1e3 * landing:.1f} mm" if landing is not None else ""), soft_wrap=True)
        written = folder / f"{sim_name(mode.value, bool(info.get('interrupted')))}.json"
        out.print(str(written))
        if received:
            signum = received[0]
            kept = folder / f"{sim_name(mode.value)}.json"
            err.print(f"{'interrupted' if signum == signal.SIGINT else 'terminated'}: wrote the "
                      f"{info['simulated_time']:.2f} s simulated so far to {written.name} (completed: false)"
                      + (f"; the complete {kept.name} is kept" if kept.is_file() else ""), soft_wrap=True)
            _exit_after_signal(130 if signum == signal.SIGINT else 143)
        if stopped:
            raise typer.Exit(1)


class SimProgress(LateProgress):
    """Simulated time and real-time factor of ``wpgen simulate``."""

    def __init__(self, quiet: bool, duration: float, delay: float = 1.0) -> None:
        super().__init__(quiet, delay)
        self.duration = duration
        self._task = None

    def columns(self) -> tuple:
        from rich.progress import BarColumn, TextColumn, TimeElapsedColumn

        return (TextColumn("simulate"), BarColumn(), TextColumn("{task.fields[t]:>7.2f} s"),
                TextColumn("{task.fields[rtf]:>5.1f}x real time"), TimeElapsedColumn())

    def started(self, progress) -> None:
        self._task = progress.add_task("simulate", total=self.duration, t=0.0, rtf=0.0)

    def __call__(self, t: float, rtf: float) -> None:
        progress = self.bar()
        if progress is not None:
            progress.update(self._task, completed=t, t=t, rtf=rtf)


@app.command()
def view(
    run: Path = typer.Argument(..., help="Run folder with a simulation (sim_position.parquet or sim_torque.parquet), "
                               "or a scenario file (its run folder, runs/<name>/)."),
    mode: SimMode = typer.Option(SimMode.position, "--mode", help="Which simulation to show."),
) -> None:
    """Replay a simulated walk in MuJoCo's interactive viewer (needs a display).

    MuJoCo's own log goes to the temporary folder, not to MUJOCO_LOG.TXT in the working directory.
    """
    with _errors():
        from wpgen.loop.session import view_run, view_target

        view_run(view_target(run), mode.value)


class PushPhase(str, Enum):
    double = "double"
    single = "single"


@app.command()
def push(
    scenario: Path = typer.Argument(..., help="Scenario YAML (its own pushes are replaced)."),
    mode: SimMode = typer.Option(SimMode.position, "--mode", help="position | torque."),
    phase: PushPhase = typer.Option(PushPhase.double, "--phase", help="Push mid double support or mid single support."),
    direction: str = typer.Option("+y", "--direction", help="+y (the robot's left at the start), -y, +x, -x, or an "
                                  "angle [deg] from world x; 1 and -1 are +y and -y."),
    duration: float = typer.Option(0.1, "--duration", min=0.01, max=2.0, help="How long the push lasts [s]."),
    step_adjustment: Optional[bool] = typer.Option(None, "--step-adjustment/--no-step-adjustment",
                                                   help="Push recovery by step adjustment (default: the scenario's "
                                                   "planner.step_adjustment)."),
    feedback: Optional[Feedback] = typer.Option(None, "--feedback", help="Position-mode CoM loop (default controller.feedback)."),
    high: float = typer.Option(200.0, "--high", min=1.0, max=2000.0, help="Largest force tried [N]."),
    tolerance: float = typer.Option(5.0, "--tolerance", min=0.5, max=100.0, help="Bisection stops within this [N]."),
    sensors: Optional[SensorPreset] = SENSING["sensors"],
    seed: Optional[int] = SENSING["seed"],
    delay: Optional[float] = SENSING["delay"],
    estimation: Optional[Estimation] = SENSING["estimation"],
    plant: Optional[SensorPreset] = SENSING["plant"],
) -> None:
    """Largest chest push the walk survives (neither falls nor gets lost, its CoM off its plan, within 2.5 s), by
    bisection over the force; reports the impulse [N s] too."""
    with _errors():
        from wpgen.loop.pushes import direction_angle, direction_name, largest_push
        from wpgen.scenario import load_scenario
        from wpgen.scenario.sensing import sensing_text

        angle = direction_angle(direction)
        walk = _sensing(load_scenario(scenario), sensors, seed, delay, estimation, plant)
        result = largest_push(walk, mode.value, phase.value, angle,
                              feedback=feedback.value if feedback else None, high=high, tolerance=tolerance,
                              duration=duration, step_adjustment=step_adjustment)
        fell = f", falls at {result.fell:.1f} N" if result.fell is not None else " (the most tried)"
        out.print(f"{result.mode} ({result.feedback}), step adjustment {'on' if result.step_adjustment else 'off'}, "
                  f"{result.phase} support at t={result.t_push:.2f} s, {direction_name(angle)}, {result.duration:g} s: "
                  f"survives {result.survived:.1f} N ({result.impulse:.2f} N s){fell}; {result.trials} simulations; "
                  f"{sensing_text(walk)}", soft_wrap=True)


@app.command()
def report(
    targets: list[Path] = typer.Argument(None, metavar="[SCENARIOS|RUNS]...",
                                         help="Scenario files or run folders (default: the paper set)."),
    out_dir: Optional[Path] = typer.Option(None, "--out", help="Report folder (default reports/paper/, reports/<run>/ "
                                           "for one target, reports/<a>_vs_<b>/ for several)."),
    runs_dir: Path = typer.Option(Path("runs"), "--runs", help="Where scenario files are planned and simulated."),
    modes: str = typer.Option(",".join(("position", "open-loop", "torque")), "--modes",
                              help="Simulations of each target, among position, open-loop, torque."),
    video_seconds: float = typer.Option(6.0, "--video-seconds", help="Length of each video [s]; 0: no videos."),
    sensing: str = typer.Option("position,torque", "--sensing",
                                help="Simulations that also run in the other world, for the section \"ideal vs "
                                     "iCub-like sensing\": ideal (exact state, no delay; <runs>/<run>-ideal/) for a run "
                                     "in the icub world (the iCub's default), else icub (iCub-like sensors, the "
                                     "estimator, 10 ms; <runs>/<run>-icub/); none: skip it."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress, no summary."),
) -> None:
    """Build the HTML report and the figures that reproduce the paper's (plans and simulates what is missing).

    Given one sweep folder (written by `wpgen sweep`), draws the sweep instead: each metric over the varied
    parameters (lines or heatmaps, falls marked) or the bisection's thresholds, and the table of variants
    (default reports/<folder name>/).
    """
    with _errors():
        from wpgen.provenance import SOURCE_ROOT
        from wpgen.report.build import build_report, default_out
        from wpgen.report.paper import paper_targets
        from wpgen.report.runs import MODES
        from wpgen.sweep import is_sweep_folder

        if targets and len(targets) == 1 and is_sweep_folder(targets[0]):
            from wpgen.sweep.figures import build_sweep_report

            folder = build_sweep_report(targets[0], out_dir if out_dir is not None else Path("reports") / targets[0].name)
            typer.echo(str(folder / "index.html"))
            return
        chosen = tuple(m.strip() for m in modes.split(",") if m.strip())
        unknown = [m for m in chosen if m not in MODES]
        if unknown:
            raise typer.BadParameter(f"--modes: {', '.join(unknown)} not among {', '.join(MODES)}")
        twins = tuple(m.strip() for m in sensing.split(",") if m.strip() and m.strip() != "none")
        if any(m not in ("position", "torque") for m in twins):
            raise typer.BadParameter(f"--sensing: {sensing} is not a list of position, torque (or none)")
        paper_set = not targets
        jobs = paper_targets(SOURCE_ROOT) if paper_set else [(t, chosen) for t in targets]
        out_path = out_dir if out_dir is not None else default_out(jobs, paper_set)
        progress = ReportProgress(quiet)
        started = time.perf_counter()
        try:
            folder = build_report(jobs, out_path, runs_dir=runs_dir, paper_set=paper_set,
                                  video_seconds=video_seconds, progress=progress, sensing=twins)
        finally:
            progress.close()
        if not quiet:
            files = [p for p in folder.iterdir() if p.is_file()]
            size = sum(p.stat().st_size for p in files)
            err.print(f"{escape(str(folder))}: {len(files)} files, {size / 1e6:.1f} MB, in "
                      f"{time.perf_counter() - started:.1f} s", soft_wrap=True)
        typer.echo(str(folder / "index.html"))


class ReportProgress:
    """Each step of ``wpgen report`` on stderr: a rich spinner on a terminal, one line per step otherwise."""

    def __init__(self, quiet: bool) -> None:
        self.quiet = quiet
        self.start = time.perf_counter()
        self._progress: Any = None  # rich.progress.Progress once shown (imported only then)
        self._task: Any = None

    def __call__(self, line: str) -> None:
        if self.quiet:
            return
        if not err.is_terminal:
            err.print(f"[{time.perf_counter() - self.start:6.1f} s] {escape(line)}", soft_wrap=True)
            return
        if self._progress is None:
            from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

            self._progress = Progress(SpinnerColumn(), TextColumn("report"), TextColumn("{task.description}"),
                                      TimeElapsedColumn(), console=err, transient=True)
            self._progress.start()
            self._task = self._progress.add_task(line, total=None)
        self._progress.update(self._task, description=escape(line))

    def close(self) -> None:
        if self._progress is not None:
            self._progress.stop()


class RegressStage(str, Enum):
    plan = "plan"
    position = "position"
    torque = "torque"


@app.command()
def sweep(
    spec: Path = typer.Argument(..., metavar="SPEC", help="Sweep YAML file (base scenario, parameters to vary, modes, metrics)."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Address of an existing Dask scheduler, "
                                            "e.g. tcp://HOST:8786 (default: a LocalCluster on this machine)."),
    workers: Optional[int] = typer.Option(None, "--workers", help="LocalCluster worker processes (default: the cores)."),
    out_dir: Optional[Path] = typer.Option(None, "--out", help="Sweep folder (default sweeps/<name>/)."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar, no summary."),
) -> None:
    """Run every variant of a sweep file on Dask; resumable, one result file per variant, results.parquet.

    A variant that fails or falls is a result; a rerun skips the variants
    already in DIR/variants/. Exit 2 when the sweep file or any variant is
    not valid (nothing runs).
    """
    with _errors():
        from wpgen.sweep import run_sweep

        if scheduler is not None and workers is not None:
            raise InputError("--workers sizes the LocalCluster; an existing cluster (--scheduler) is used unchanged")
        progress = SweepProgress(quiet)
        try:
            summary = run_sweep(spec, out_dir, scheduler=scheduler, workers=workers, progress=progress)
        finally:
            progress.close()
        if not quiet:
            statuses = ", ".join(f"{n} {s}" for s, n in sorted(summary.statuses.items())) or "nothing"
            timing = ""
            if summary.ran:
                overhead = summary.overhead_per_variant
                timing = (f"; {summary.ran} run on {summary.workers} worker{'s' if summary.workers != 1 else ''} in "
                          f"{summary.wall_seconds:.1f} s (+{summary.startup_seconds:.1f} s start-up), "
                          f"{summary.compute_seconds:.1f} s of variants"
                          + (f", overhead {overhead:.2f} s per variant" if overhead is not None else ""))
            err.print(f"{escape(str(summary.folder))}: {statuses}; {summary.skipped} already done{timing}",
                      soft_wrap=True)
        typer.echo(str(summary.folder))


class SweepProgress(LateProgress):
    """Variants done over variants expected, with the last result's mode and status."""

    def __init__(self, quiet: bool, delay: float = 1.0) -> None:
        super().__init__(quiet, delay)
        self._task = None
        self._total = 0

    def columns(self) -> tuple:
        from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeElapsedColumn

        return (TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[last]}"),
                TimeElapsedColumn())

    def started(self, progress) -> None:
        self._task = progress.add_task("sweep", total=self._total, last="")

    def __call__(self, done: int, total: int, result: dict | None) -> None:
        self._total = total
        progress = self.bar()
        if progress is not None:
            last = f"{result['mode']} {result['status']}" if result else ""
            progress.update(self._task, completed=done, total=max(total, done), last=last)


@app.command()
def regress(
    scenarios: list[Path] = typer.Argument(None, metavar="[SCENARIOS]...",
                                           help="Scenario files or folders (default scenarios/*.yaml)."),
    baselines: Path = typer.Option(Path("tests/baselines"), "--baselines", help="Folder of the baseline JSON files."),
    update: bool = typer.Option(False, "--update", help="Rewrite the baselines (atomically) and say what changed."),
    jobs: Optional[int] = typer.Option(None, "--jobs", "-j", min=1, help="Worker processes (default: the cores)."),
    stages: Optional[list[RegressStage]] = typer.Option(None, "--stage",
                                                        help="Run only this stage (repeatable): plan | position | torque."),
    show_all: bool = typer.Option(False, "--all", help="List every metric (with --update: every change, timings too)."),
    sensors: Optional[SensorPreset] = typer.Option(None, "--sensors", help="Run every scenario with this sensor preset "
                                                   "(ideal | icub; default: each scenario's plant.sensors, the iCub's "
                                                   "icub); a baseline records its world and is compared only in it."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar."),
) -> None:
    """Scenario regression for CI: plan and simulate every scenario, compare its metrics with the baselines.

    Exit 1 on any regression beyond the metric's tolerance, fall, or failed stage, naming the
    scenario and the metric; exit 2 on bad input (a scenario file, a missing or unreadable baseline, a
    baseline measured in another world). The stages run in parallel on worker processes (--jobs 1: in this
    process). The ideal world's baselines: `wpgen regress --sensors ideal --baselines tests/baselines/ideal`.
    """
    with _errors():
        from wpgen.regress import STAGES, run_regression
        from wpgen.regress.runner import default_jobs
        from wpgen.regress.table import print_report

        if not scenarios and not Path("scenarios").is_dir():
            raise InputError("no scenarios/ folder here: run from the repository root or give scenario files")
        files = _scenario_files(scenarios or [Path("scenarios")])
        progress = StageProgress(quiet)
        try:
            report = run_regression(
                files, baselines=baselines, update=update, jobs=jobs or default_jobs(),
                stages=tuple(s.value for s in stages) if stages else STAGES,
                on_done=lambda outcome, done, total: progress("regress", done / total),
                sensors=sensors.value if sensors else None,
            )
        finally:
            progress.close()
        print_report(report, Console(highlight=False, width=max(out.width, 150)), err, show_all=show_all)
        if report.exit_code:
            raise typer.Exit(report.exit_code)


class BenchTarget(str, Enum):
    planner = "planner"
    mpc = "mpc"
    ik = "ik"
    plan = "plan"
    sim = "sim"
    all = "all"


@app.command()
def bench(
    target: BenchTarget = typer.Argument(BenchTarget.all, help="planner | mpc | ik | plan (end to end) | sim "
                                         "(closed loop vs physics, ideal vs icub) | all"),
    as_json: bool = typer.Option(False, "--json", help="Print the figures as one JSON document at the end."),
    duration: Optional[float] = typer.Option(
        None, "--duration", min=5.0, max=3600.0,
        help="Length of every benchmark walk [s], 5 to 3600 (default 120; 8 for mpc, where every QP backend "
             "solves every tick, at two ZMP weights; 10 for sim).",
    ),
    scenario: Optional[Path] = typer.Option(None, "--scenario", help="Scenario file of bench sim "
                                            "(default scenarios/turn_right.yaml)."),
) -> None:
    """Benchmarks (speed and memory), each printed as a table when it ends, or as JSON; not tests."""
    with _errors():
        from wpgen import bench as benchmarks

        if scenario is not None and target not in (BenchTarget.sim, BenchTarget.all):
            raise InputError(f"--scenario: only bench sim runs a scenario, not bench {target.value}")
        tables = Console(highlight=False, width=max(out.width, 150))

        def show(name: str, figures: dict) -> None:
            if not as_json:
                benchmarks.print_tables({name: figures}, tables)
            if "warning" in figures:
                err.print(f"warning: bench {name}: {figures['warning']}")

        log = None if as_json else err.print
        results = benchmarks.run(target.value, duration=duration, log=log, on_result=show,
                                 scenario=str(scenario) if scenario is not None else None)
        if as_json:
            out.print_json(json.dumps(results))


def _scenario_files(paths: list[Path]) -> list[Path]:
    """The files to validate: each file given, and the *.yaml / *.yml files of each folder given."""
    files: list[Path] = []
    for path in paths:
        if path.is_dir():
            found = sorted(p for p in path.iterdir() if p.suffix in {".yaml", ".yml"} and not p.name.startswith("."))
            if not found:
                raise InputError(f"{path}: no scenario files (*.yaml, *.yml) in this folder")
            files.extend(found)
        else:
            files.append(path)
    return files


def _write_schema(path: Path, force: bool) -> None:
    """Write the scenario JSON Schema to `path` atomically; refuse to replace a file without `force`."""
    from wpgen.io import describe_os_error, write_file_atomically
    from wpgen.scenario import scenario_json_schema

    if path.is_dir():
        raise InputError(f"{path}: is a folder; give the schema file to write")
    if path.exists() and not force:
        raise InputError(f"{path}: exists; use --force to replace it")
    if not path.parent.is_dir():
        raise InputError(f"{path}: no such folder {path.parent}")
    try:
        write_file_atomically(path, (json.dumps(scenario_json_schema(), indent=2) + "\n").encode())
    except OSError as exc:
        raise InputError(f"{path}: cannot be written ({describe_os_error(exc)})") from None


@app.command()
def validate(
    paths: list[Path] = typer.Argument(None, metavar="PATH", help="Scenario files, or folders whose *.yaml files to check; with --schema, the file to write."),
    schema: bool = typer.Option(False, "--schema", help="Print the JSON Schema of scenario files (or write it to the file given) and exit."),
    force: bool = typer.Option(False, "--force", help="With --schema FILE: replace FILE if it exists."),
) -> None:
    """Check scenario files (or folders of them) against the format.

    Exit 2 naming the file, field and line of the first problem of each bad
    file. `--schema` prints the scenario JSON Schema; `--schema FILE` writes
    it to FILE atomically (an existing FILE only with --force).
    """
    with _errors():
        from wpgen.errors import ScenarioError
        from wpgen.scenario import load_scenario, scenario_json_schema

        if schema:
            if not paths:
                out.print_json(json.dumps(scenario_json_schema()))
            elif len(paths) == 1:
                _write_schema(paths[0], force)
                typer.echo(str(paths[0]))
            else:
                raise InputError("--schema writes one file; give at most one path")
            return
        if not paths:
            raise InputError("give scenario files or folders to check, or --schema")
        bad = 0
        for path in _scenario_files(paths):
            try:
                spec = load_scenario(path)
            except ScenarioError as exc:
                bad += 1
                err.print(f"[bold red]invalid:[/] {escape(str(exc))}", markup=True, soft_wrap=True)
            else:
                typer.echo(f"ok  {path} ({spec.reference.kind}, {spec.duration:g} s)")
        if bad:
            raise typer.Exit(2)


@app.command()
def export(
    run: Path = typer.Argument(..., metavar="RUN", help="Run folder (written by `wpgen plan`)."),
    rate: Optional[str] = typer.Option(None, "--rate", metavar="HZ",
                                       help="Resample at this rate [Hz] (default: the plan's 100 Hz samples)."),
    fmt: Optional[str] = typer.Option(None, "--format", metavar="csv|npz|json",
                                      help="File format (default: the suffix of --out, else csv)."),
    degrees: bool = typer.Option(False, "--degrees", help="Angles (joints, their rates, foot yaws) in degrees, not radians."),
    out_file: Optional[Path] = typer.Option(None, "--out", help="File to write (default <RUN>_joints.<format> beside RUN)."),
) -> None:
    """Write a run's joint trajectory for a robot: positions, velocities, accelerations, base, CoM and contacts.

    Positions are linear between the plan's 10 ms samples, as the simulator's position mode plays
    the set-points; velocities are each segment's slope and accelerations the change of slope over
    a sample (q_(k+1) = q_k + dt dq_k, dq_k = dq_(k-1) + dt ddq_k). Units are in the file (csv: a
    `# units:` line; npz, json: a `units` entry). Written atomically; prints the file.
    """
    with _errors():
        from wpgen.export import export_run

        typer.echo(str(export_run(run, out_file, fmt=fmt, rate=rate, degrees=degrees)))


@models_app.command("build")
def models_build(
    robot: str = typer.Option("icub", "--robot", help="Robot folder under models/."),
    out_dir: Optional[Path] = typer.Option(None, "--out", help="Where to write (default models/<robot>/)."),
) -> None:
    """Generate the MuJoCo robot and scene XML from the robot's URDF (and link their meshes into assets/)."""
    with _errors():
        from wpgen.models import build_mjcf
        from wpgen.models.assets import install_assets
        from wpgen.robot import load_robot

        written = build_mjcf(load_robot(robot), out_dir)
        for path in written:
            typer.echo(str(path))
        typer.echo(str(install_assets(robot, written[0].parent).folder))


@models_app.command("assets")
def models_assets(
    robot: str = typer.Option("icub", "--robot", help="Robot folder under models/."),
    folder: Optional[Path] = typer.Option(None, "--dir", help="Folder holding <robot>.xml (default models/<robot>/)."),
    copy: bool = typer.Option(False, "--copy", help="Copy the mesh files instead of linking them."),
) -> None:
    """Link the robot's meshes from the installed package into models/<robot>/assets/ (plain MuJoCo loads the scene).

    After it, `python -m mujoco.viewer --mjcf models/icub/scene.xml` and
    `mujoco.MjModel.from_xml_path("models/icub/scene.xml")` find every mesh. `make install` runs it.
    """
    with _errors():
        from wpgen.models.assets import install_assets

        assets = install_assets(robot, folder, copy=copy)
        typer.echo(str(assets.folder))


def main() -> None:
    """The ``wpgen`` script and ``python -m wpgen``: the CLI as a process of its own."""
    _PROCESS["owned"] = True
    app(prog_name="wpgen")


if __name__ == "__main__":  # pragma: no cover
    main()
