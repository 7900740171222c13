"""The `wpgen` command line: thin Typer commands that parse, call and print.

Exit codes: 0 success, 1 a computation failed (or a stage is not built yet),
2 bad input (scenario, arguments, run folder). Errors are one line on stderr,
never a traceback (set WPGEN_DEBUG=1 to see one for an internal error).
"""

from __future__ import annotations

import json
import os
import sys
import time
from contextlib import contextmanager
from enum import Enum
from pathlib import Path
from typing import Iterator, Optional

import typer
from rich.console import Console
from rich.markup import escape

from wpgen.errors import NotImplementedStageError, WpgenError

app = typer.Typer(
    name="wpgen",
    help="Walking-pattern generation for humanoid robots (Dafarra et al. 2018): plan, simulate, report.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)
models_app = typer.Typer(help="Robot models: build the MuJoCo files from the URDF.", no_args_is_help=True)
app.add_typer(models_app, name="models")

err = Console(stderr=True, highlight=False)
out = Console(highlight=False)


@contextmanager
def _errors() -> Iterator[None]:
    """Turn wpgen errors into one message and an exit code."""
    try:
        yield
    except WpgenError as exc:
        err.print(f"[bold red]error:[/] {escape(str(exc))}", markup=True, soft_wrap=True)
        raise typer.Exit(exc.exit_code) from None
    except KeyboardInterrupt:
        err.print("interrupted; nothing was written")
        raise typer.Exit(130) from None
    except (typer.Exit, typer.Abort, typer.BadParameter):
        raise
    except Exception as exc:  # an internal error: say so plainly, keep the traceback behind a switch
        if os.environ.get("WPGEN_DEBUG"):
            raise
        err.print(f"[bold red]internal error:[/] {type(exc).__name__}: {escape(str(exc))} (set WPGEN_DEBUG=1 for the traceback)",
                  markup=True, soft_wrap=True)
        raise typer.Exit(1) from None


class StageProgress:
    """A rich progress bar on stderr, shown only once work has lasted more than `delay` seconds."""

    def __init__(self, quiet: bool, delay: float = 1.0) -> None:
        self.quiet = quiet
        self.delay = delay
        self.start = time.perf_counter()
        self._progress = None
        self._tasks: dict[str, int] = {}

    def __call__(self, stage: str, fraction: float) -> None:
        if self.quiet:
            return
        if self._progress is None:
            if time.perf_counter() - self.start < self.delay:
                return
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

            self._progress = Progress(
                TextColumn("{task.description:>8}"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
                TimeElapsedColumn(), console=err, transient=False,
            )
            self._progress.start()
        if stage not in self._tasks:
            self._tasks[stage] = self._progress.add_task(stage, total=1.0)
        self._progress.update(self._tasks[stage], completed=fraction)

    def close(self) -> None:
        if self._progress is not None:
            self._progress.stop()


@app.command()
def plan(
    scenario: Path = typer.Argument(..., help="Scenario YAML file (see `wpgen validate --schema`)."),
    out_dir: Optional[Path] = typer.Option(None, "--out", help="Run folder to write (default runs/<name>/)."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar."),
) -> None:
    """Plan footsteps, CoM (ZMP MPC) and joints (IK); write the run folder atomically."""
    with _errors():
        from wpgen.io import check_replaceable
        from wpgen.pipeline import plan_to_folder
        from wpgen.scenario import load_scenario

        spec = load_scenario(scenario)
        target = out_dir if out_dir is not None else Path("runs") / spec.name
        check_replaceable(target)  # before any work: a bad --out is bad input
        progress = StageProgress(quiet)
        started = time.perf_counter()
        try:
            folder, result = plan_to_folder(spec, target, on_progress=progress)
        finally:
            progress.close()
        wall = time.perf_counter() - started
        if not quiet:
            steps = sum(1 for f in result.plan.footholds if f.impact_time > 0)
            stats = result.com.stats.get("slack", {}) if isinstance(result.com.stats, dict) else {}
            err.print(
                f"{folder}: {steps} steps, {len(result.plan.schedule)} samples, planned in {wall:.2f} s "
                f"(max ZMP slack {1000 * float(stats.get('max', 0.0)):.1f} mm)"
            )
        out.print(str(folder))


class SimMode(str, Enum):
    position = "position"
    torque = "torque"


def _not_built(command: str, what: str) -> None:
    with _errors():
        raise NotImplementedStageError(f"`wpgen {command}`: {what} is not built yet in this version; nothing was written")


@app.command()
def simulate(
    target: Path = typer.Argument(..., help="Scenario YAML or run folder."),
    mode: SimMode = typer.Option(..., "--mode", help="position | torque"),
    out_dir: Optional[Path] = typer.Option(None, "--out", help="Run folder to write into."),
    quiet: bool = typer.Option(False, "--quiet", "-q"),
) -> None:
    """Play a plan back in MuJoCo under joint-position control or the torque QP."""
    _not_built("simulate", f"MuJoCo playback in {mode.value} mode")


@app.command()
def report(
    runs: list[Path] = typer.Argument(None, help="Run folders (default: every folder under runs/)."),
    out_dir: Optional[Path] = typer.Option(None, "--out", help="Report folder (default reports/<name>/)."),
) -> None:
    """Build the HTML report and the figures that reproduce the paper's."""
    _not_built("report", "the report stage")


@app.command()
def regress(
    scenarios: list[Path] = typer.Argument(None, help="Scenario files (default scenarios/*.yaml)."),
) -> None:
    """Scenario regression for CI: plan (and simulate) every scenario and compare figures with the baselines."""
    _not_built("regress", "scenario regression")


class BenchTarget(str, Enum):
    planner = "planner"
    mpc = "mpc"
    ik = "ik"
    plan = "plan"
    all = "all"


@app.command()
def bench(
    target: BenchTarget = typer.Argument(BenchTarget.all, help="planner | mpc | ik | plan (end to end) | all"),
    as_json: bool = typer.Option(False, "--json", help="Print the figures as one JSON document at the end."),
    duration: Optional[float] = typer.Option(
        None, "--duration", min=5.0, max=3600.0,
        help="Length of every benchmark walk [s], 5 to 3600 (default 120; 8 for mpc, where every QP backend "
             "solves every tick, at two ZMP weights).",
    ),
) -> None:
    """Benchmarks (speed and memory), each printed as a table when it ends, or as JSON; not tests."""
    with _errors():
        from wpgen import bench as benchmarks

        tables = Console(highlight=False, width=max(out.width, 150))

        def show(name: str, figures: dict) -> None:
            if not as_json:
                benchmarks.print_tables({name: figures}, tables)
            if "warning" in figures:
                err.print(f"warning: bench {name}: {figures['warning']}")

        log = None if as_json else err.print
        results = benchmarks.run(target.value, duration=duration, log=log, on_result=show)
        if as_json:
            out.print_json(json.dumps(results))


@app.command()
def validate(
    files: list[Path] = typer.Argument(None, help="Scenario files to check."),
    schema: bool = typer.Option(False, "--schema", help="Print the JSON Schema of scenario files and exit."),
) -> None:
    """Check scenario files against the format; exit 2 naming the first problem of each bad file."""
    with _errors():
        from wpgen.errors import ScenarioError
        from wpgen.scenario import load_scenario, scenario_json_schema

        if schema:
            out.print_json(json.dumps(scenario_json_schema()))
            return
        if not files:
            err.print("error: give scenario files to check, or --schema")
            raise typer.Exit(2)
        bad = 0
        for path in files:
            try:
                spec = load_scenario(path)
            except ScenarioError as exc:
                bad += 1
                err.print(f"[bold red]invalid:[/] {escape(str(exc))}", markup=True, soft_wrap=True)
            else:
                out.print(f"ok  {path} ({spec.reference.kind}, {spec.duration:g} s)")
        if bad:
            raise typer.Exit(2)


@models_app.command("build")
def models_build(
    robot: str = typer.Option("icub", "--robot", help="Robot folder under models/."),
    out_dir: Optional[Path] = typer.Option(None, "--out", help="Where to write (default models/<robot>/)."),
) -> None:
    """Generate the MuJoCo robot and scene XML from the robot's URDF."""
    with _errors():
        from wpgen.robot import load_robot
        from wpgen.sim.mujoco_model import build_mjcf

        for path in build_mjcf(load_robot(robot), out_dir):
            out.print(str(path))


if __name__ == "__main__":  # pragma: no cover
    sys.exit(app())
