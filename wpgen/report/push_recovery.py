"""Push recovery by step adjustment in the report (issue 19): one push drawn off vs on, the thresholds, the campaign.

Three studies write JSON into ``reports/push_recovery/`` (they simulate for minutes, so the report reads them and
does not run them):

- ``python -m wpgen.report.push_recovery demo``: the paper's straight steps (``scenarios/straight.yaml``) in torque
  control, a +y chest push of :data:`DEMO_FORCE` for 0.1 s mid single support, with the step adjustment off (it
  falls) and on (it walks on): the CoM, its DCM (xi = c + c_dot / omega) and the plan's, the feet measured and
  desired, the planned footholds and the adjusted ones (``recovery.json``).
- ``python -m wpgen.report.push_recovery thresholds [--world ideal|icub] [--mode M] ...``: the largest push
  survived (:func:`~wpgen.loop.pushes.largest_push`) per mode, phase and direction, adjustment off and on
  (``thresholds.json``; ``icub`` is the iCub-like sensing of :mod:`wpgen.report.sensing` plus ``plant.preset
  icub``).
- ``python -m wpgen.report.push_recovery campaign SWEEP_DIR``: the survival table of a random-push campaign's
  sweep folder (``scenarios/sweeps/push_campaign.yaml``; ``campaign.json``).

:func:`push_recovery_section` draws :func:`recovery_figure` and the two tables when their JSON is there.
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from wpgen.report.figure import Figure, new_figure, save
from wpgen.report.html import Group, Section
from wpgen.report.tables import Table

DEMO_SCENARIO = "scenarios/straight.yaml"
DEMO_FORCE = 95.0
"""[N] the demo's push: above the torque mode's 75 N without adjustment, below the 103 N with it (README)."""
DEMO_WATCH = 2.5
"""[s] simulated after the push."""
RECOVERY_FILE, THRESHOLD_FILE, CAMPAIGN_FILE = "recovery.json", "thresholds.json", "campaign.json"
CASES = (("double", "+y"), ("double", "-y"), ("single", "+y"), ("single", "-y"), ("single", "+x"), ("single", "-x"))
"""(phase, direction) of the threshold study."""
SERIES = ("t", "com_x", "com_y", "com_ref_x", "com_ref_y", "lfoot_x", "lfoot_y", "lfoot_z", "rfoot_x", "rfoot_y",
          "rfoot_z", "lfoot_ref_x", "lfoot_ref_y", "lfoot_ref_z", "rfoot_ref_x", "rfoot_ref_y", "rfoot_ref_z")
"""Columns of the simulation kept in ``recovery.json`` (from 1 s before the push)."""


def study_env() -> dict[str, Any]:
    from wpgen.report.sensing_study import study_env as env  # not at import: both are run as python -m

    return env()


def studies_dir() -> Path:
    from wpgen.provenance import SOURCE_ROOT

    return SOURCE_ROOT / "reports" / "push_recovery"


def _write(path: Path, data: dict[str, Any]) -> None:
    from wpgen.io import dumps_json, write_file_atomically

    path.parent.mkdir(parents=True, exist_ok=True)
    write_file_atomically(path, dumps_json(data).encode())


def demo_study(out: Path, force: float = DEMO_FORCE) -> dict[str, Any]:
    """Simulate the demo push off and on and write ``recovery.json`` into `out` (see the module docstring)."""
    from wpgen.loop.closed_loop import simulate
    from wpgen.loop.pushes import push_time, stop_at, with_step_adjustment
    from wpgen.params import GRAVITY
    from wpgen.pipeline import plan_scenario
    from wpgen.provenance import SOURCE_ROOT
    from wpgen.report.sensing import world_scenario
    from wpgen.robot import load_robot
    from wpgen.scenario import load_scenario, stage_params
    from wpgen.scenario.schema import Push

    base = world_scenario(load_scenario(SOURCE_ROOT / DEMO_SCENARIO), "ideal")  # measured in the ideal world
    com_height = stage_params(base, load_robot(base.robot).defaults)["mpc"].com_height
    plan = plan_scenario(with_step_adjustment(base, False)).plan
    t_push = push_time(plan, "single")
    push = Push(t=t_push, body=load_robot(base.robot).frames.chest, force=[0.0, force, 0.0], duration=0.1)
    data: dict[str, Any] = {**study_env(), "scenario": DEMO_SCENARIO, "mode": "torque", "push": push.model_dump(),
                            "omega": math.sqrt(GRAVITY / com_height),
                            "footholds": [{"foot": f.foot, "x": f.x, "y": f.y, "yaw": f.yaw, "impact": f.impact_time}
                                          for f in plan.footholds],
                            "command": "python -m wpgen.report.push_recovery demo", "runs": {}}
    for adjust in (False, True):
        scenario = with_step_adjustment(base, adjust).model_copy(update={"pushes": [push]})
        result = simulate(scenario, "torque", should_stop=stop_at(t_push + DEMO_WATCH))
        frame = result.frame[result.frame["t"] >= t_push - 1.0]
        data["runs"]["on" if adjust else "off"] = {
            "fell": bool(result.info["fell"]), "t_fall": result.info["t_fall"], "failure": result.info["failure"],
            "lost": bool(result.info.get("lost")), "t_lost": result.info.get("t_lost"),
            "adjustments": result.info["adjustments"],
            "series": {c: [round(float(v), 5) for v in frame[c]] for c in SERIES},
        }
    _write(out / RECOVERY_FILE, data)
    return data


def threshold_study(out: Path, world: str = "ideal", modes: tuple[str, ...] = ("position", "torque"),
                    cases: tuple[tuple[str, str], ...] = CASES, tolerance: float = 5.0,
                    high: float = 300.0, recovery_limits: tuple[float, float] | None = None,
                    planner: dict[str, Any] | None = None, controller: dict[str, Any] | None = None) -> dict[str, Any]:
    """Bisect the largest push survived on ``straight.yaml`` per mode and case, adjustment off and on; the rows
    are merged into ``thresholds.json`` (a row of the same world, mode, case and adjustment is replaced).

    `recovery_limits` (``step_adjustment_t_min`` [s], ``step_adjustment_d_max`` [m]): adjustment on only, with
    recovery steps allowed that fast and that long; its rows' world is ``<world>, recovery <t> s / <d> m``.
    `planner`: other ``planner.*`` overrides (adjustment on only; the world's label lists them).
    `controller`: ``controller.*`` overrides (both off and on, as they change the walk without adjustment too; the
    world's label lists them as ``controller.<name> <value>``).
    """
    from wpgen.loop.pushes import direction_angle, largest_push, with_planner
    from wpgen.provenance import SOURCE_ROOT
    from wpgen.report.sensing import WORLDS
    from wpgen.scenario import load_scenario
    from wpgen.scenario.sensing import with_sensing

    scenario = load_scenario(SOURCE_ROOT / DEMO_SCENARIO)
    scenario = (with_sensing(scenario, **WORLDS["icub"], plant="icub") if world == "icub"
                else with_sensing(scenario, **WORLDS["ideal"]))
    adjustments: tuple[bool, ...] = (False, True)
    label = world
    if recovery_limits is not None:
        scenario = with_planner(scenario, step_adjustment_t_min=recovery_limits[0],
                                step_adjustment_d_max=recovery_limits[1])
        adjustments, label = (True,), f"{world}, recovery {recovery_limits[0]:g} s / {recovery_limits[1]:g} m"
    if planner:
        scenario = with_planner(scenario, **planner)
        adjustments = (True,)
        label += ", " + ", ".join(f"{k.removeprefix('step_adjustment_')} {v:g}" for k, v in planner.items())
    if controller:
        from wpgen.scenario.schema import ControllerOverrides

        current: dict[str, Any] = scenario.controller.model_dump(exclude_none=True)  # type: ignore[attr-defined]
        scenario = scenario.model_copy(update={"controller": ControllerOverrides.model_validate({**current, **controller})})
        label += ", " + ", ".join(f"controller.{k} {v}" for k, v in controller.items())
    path = out / THRESHOLD_FILE
    data = _read(path) or {"results": []}
    flags = "".join([f" --recovery-limits {recovery_limits[0]:g} {recovery_limits[1]:g}" if recovery_limits else "",
                     *(f" --planner {k}={v}" for k, v in (planner or {}).items()),
                     *(f" --controller {k}={v}" for k, v in (controller or {}).items())])
    data.update(study_env(), command=f"python -m wpgen.report.push_recovery thresholds --world {world} --tolerance "
                                f"{tolerance:g}{flags}")
    for mode in modes:
        for phase, direction in cases:
            for adjust in adjustments:
                started = time.perf_counter()
                r = largest_push(scenario, mode, phase, direction_angle(direction), high=high, tolerance=tolerance,
                                 step_adjustment=adjust)
                row = {"world": label, "mode": mode, "phase": phase, "direction": direction, "adjustment": adjust,
                       "survived": r.survived, "fell": r.fell, "impulse": r.impulse, "t_push": r.t_push,
                       "trials": r.trials, "seconds": round(time.perf_counter() - started, 1)}
                key = ("world", "mode", "phase", "direction", "adjustment")
                data["results"] = [x for x in data["results"] if any(x[k] != row[k] for k in key)] + [row]
                _write(path, data)
                print(f"{label} {mode} {phase} {direction} adjustment {'on' if adjust else 'off'}: "
                      f"{r.survived:.0f} N (falls at {r.fell})", file=sys.stderr)
    return data


def campaign_study(folder: Path, out: Path) -> dict[str, Any]:
    """``campaign.json``: the survival rows of the push campaign's sweep folder `folder`."""
    import pandas as pd

    from wpgen.sweep.campaign import survival, totals
    from wpgen.sweep.store import RESULTS_FILE, SWEEP_FILE

    frame = pd.read_parquet(folder / RESULTS_FILE)
    sweep = json.loads((folder / SWEEP_FILE).read_text())
    clean = lambda rows: [{k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()}  # noqa: E731
                          for r in rows.to_dict("records")]
    data = {**study_env(), "sweep": sweep["source"], "campaign": sweep["spec"]["random_pushes"],
            "stop_after_push": sweep["spec"].get("stop_after_push"),
            "command": f"wpgen sweep {sweep['source']}; python -m wpgen.report.push_recovery campaign {folder}",
            "totals": clean(totals(frame)), "rows": clean(survival(frame))}
    _write(out / CAMPAIGN_FILE, data)
    return data


def _read(path: Path) -> dict[str, Any] | None:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def _dcm(series: dict[str, list[float]], prefix: str, omega: float) -> np.ndarray:
    """(n, 2) DCM xi = c + c_dot / omega [m] of the CoM columns `prefix`_x|y (velocity by central differences)."""
    t = np.asarray(series["t"])
    c = np.column_stack([series[f"{prefix}_x"], series[f"{prefix}_y"]])
    return c + np.gradient(c, t, axis=0) / omega


def _moves(adjustments: list[dict[str, Any]]) -> list[tuple[list[float], list[float]]]:
    """(first old, last new) foothold of each chain of adjustments (one swing re-adjusted tick after tick)."""
    moves: list[tuple[list[float], list[float]]] = []
    for a in adjustments:
        if moves and a["old"][:2] == moves[-1][1][:2]:
            moves[-1] = (moves[-1][0], a["new"])
        else:
            moves.append((a["old"], a["new"]))
    return moves


def recovery_figure(data: dict[str, Any], folder: Path) -> Figure:
    """From above: footholds planned and adjusted, the DCM off and on; over time: DCM y against the plan's, and
    the swing foot's desired y and z, planned (off) and retargeted (on)."""
    omega = data["omega"]  # [1/s] of the MPC's table-cart height
    push = data["push"]
    fig, axes = new_figure(3, 2.4, sharex=False)
    top, dcm_ax, foot_ax = axes[:, 0]
    colors = {"off": "#d62728", "on": "#1f77b4"}
    xs = np.concatenate([np.asarray(r["series"][f"{c}_x"]) for r in data["runs"].values() for c in ("com", "lfoot", "rfoot")])
    window = (float(xs.min()) - 0.1, float(xs.max()) + 0.1)
    for f in data["footholds"]:
        if window[0] <= f["x"] <= window[1]:
            top.plot(f["x"], f["y"], "s", color="0.6", ms=6, mfc="none")
    top.plot([], [], "s", color="0.6", mfc="none", label="planned footholds")
    for name, run in data["runs"].items():
        s = run["series"]
        xi = _dcm(s, "com", omega)
        label = f"DCM, adjustment {name}" + (f" (fell at {run['t_fall']:.2f} s)" if run["fell"] else
                                             f" (lost at {run['t_lost']:.2f} s)" if run.get("lost") else " (walks on)")
        top.plot(xi[:, 0], xi[:, 1], color=colors[name], lw=1.2, label=label)
        t = np.asarray(s["t"])
        dcm_ax.plot(t, xi[:, 1], color=colors[name], lw=1.2, label=f"measured, {name}")
        for old, new in _moves(run["adjustments"]):
            top.annotate("", xy=(new[0], new[1]), xytext=(old[0], old[1]),
                         arrowprops={"arrowstyle": "->", "color": colors[name], "lw": 0.8})
            top.plot(new[0], new[1], "*", color=colors[name], ms=9)
    on = data["runs"]["on"]
    if on["adjustments"]:
        top.plot([], [], "*", color=colors["on"], ms=9, label="adjusted foothold (from the planned one)")
    s = data["runs"]["off"]["series"]
    xi_ref = _dcm(s, "com_ref", omega)
    dcm_ax.plot(s["t"], xi_ref[:, 1], color="0.4", ls="--", lw=1, label="plan's (off)")
    top.set_xlim(*window)
    top.set_aspect("equal", adjustable="box")
    top.set_xlabel("x [m] (world)")
    top.set_ylabel("y [m]")
    top.legend(fontsize=7, loc="best")
    for ax in (dcm_ax, foot_ax):
        ax.axvspan(push["t"], push["t"] + push["duration"], color="#ff7f0e", alpha=0.25, lw=0)
    foot = on["adjustments"][0]["foot"] if on["adjustments"] else "left"
    prefix = "lfoot" if foot == "left" else "rfoot"
    height_ax = foot_ax.twinx()
    for name, run in data["runs"].items():
        s = run["series"]
        foot_ax.plot(s["t"], s[f"{prefix}_ref_y"], color=colors[name], lw=1.2, label=f"desired y, {name}")
        height_ax.plot(s["t"], s[f"{prefix}_ref_z"], color=colors[name], lw=0.8, ls=":", label=f"desired z, {name}")
        for a in run["adjustments"]:
            dcm_ax.axvline(a["t"], color=colors[name], lw=0.6, ls=":")
            foot_ax.axvline(a["t"], color=colors[name], lw=0.6, ls=":")
    dcm_ax.set_ylabel("DCM y [m]")
    dcm_ax.legend(fontsize=7, loc="best")
    foot_ax.set_ylabel(f"{foot} sole y [m] (solid)")
    height_ax.set_ylabel("z [m] (dotted)")
    foot_ax.set_xlabel("t [s] (orange: the push; dotted verticals: an adjustment)")
    lines = [*foot_ax.get_legend_handles_labels()[0], *height_ax.get_legend_handles_labels()[0]]
    foot_ax.legend(lines, [ln.get_label() for ln in lines], fontsize=7, loc="center right", ncols=2)
    return save(fig, folder, "push_recovery", "push recovery by step adjustment",
                f"{data['scenario']}, torque control, {push['force'][1]:.0f} N +y on the chest for {push['duration']} s "
                "mid single support: without step adjustment the DCM runs off and the robot falls; with it the swing "
                "foot's foothold moves out (the arrow) and lands earlier, and the DCM is caught. Bottom: the swing "
                "foot's desired y and z, continuous through the retarget.")


def threshold_table(data: dict[str, Any]) -> Table:
    """The largest push survived [N] per world, mode and case, adjustment off -> on."""
    found = {(r["world"], r["mode"], r["phase"], r["direction"], r["adjustment"]): r for r in data["results"]}
    keys = list(dict.fromkeys((r["world"], r["mode"]) for r in data["results"]))
    cases = [c for c in CASES if any((w, m, *c, a) in found for w, m in keys for a in (False, True))]
    cell = lambda r: "—" if r is None else f"{r['survived']:.0f}" + ("+" if r.get("fell") is None else "")  # noqa: E731
    rows = tuple((world, mode, *(f"{cell(found.get((world, mode, *c, False)))} -> {cell(found.get((world, mode, *c, True)))}"
                                 for c in cases)) for world, mode in keys)
    return Table("Push thresholds, step adjustment off -> on",
                 f"Largest chest push of 0.1 s survived [N] on {DEMO_SCENARIO} (bisection; + : no force tried "
                 f"toppled it): {data.get('command', '')}. Measured {data.get('started', '?')}.",
                 ("world", "mode", *(f"{p} support, {d}" for p, d in cases)), rows)


def campaign_table(data: dict[str, Any]) -> Table:
    """Survival of the random-push campaign per mode and adjustment (every walk), then per walk."""
    c = data.get("campaign") or {}
    rows = []
    for r in [*data["totals"], *data["rows"]]:
        rows.append((r.get("scenario", "every walk"), r["mode"], r["case"], f"{r['survived']} / {r['pushes']}",
                     f"{100 * r['survival']:.0f} %", "—" if r["smallest_fall"] is None else f"{r['smallest_fall']:.0f}"))
    return Table("Random-push campaign",
                 f"{c.get('count', '?')} pushes of {c.get('duration', '?')} s drawn (seed {c.get('seed', '?')}) at "
                 f"t in {c.get('t')} s, {c.get('force')} N, directions {c.get('direction')} deg, per walk; survived: "
                 f"neither fallen nor lost (standing with the CoM off its plan) {data.get('stop_after_push')} s later. {data.get('command', '')}; summed "
                 f"{data.get('started', '?')}.",
                 ("walk", "mode", "step adjustment", "survived", "survival", "smallest that fell or got lost [N]"), tuple(rows))


def push_recovery_section(folder: Path, studies: Path | None = None) -> Section | None:
    """The section, or None when no study has written its JSON."""
    where = studies_dir() if studies is None else Path(studies)
    recovery, thresholds, campaign = (_read(where / n) for n in (RECOVERY_FILE, THRESHOLD_FILE, CAMPAIGN_FILE))
    if recovery is None and thresholds is None and campaign is None:
        return None
    groups = (Group(recovery["scenario"], (recovery_figure(recovery, folder),)),) if recovery else ()
    tables = tuple(t for t in (threshold_table(thresholds) if thresholds and thresholds.get("results") else None,
                               campaign_table(campaign) if campaign else None) if t is not None)
    notes = tuple(f"{where / name} not found: `python -m wpgen.report.push_recovery {cmd}` measures it."
                  for name, cmd, d in ((RECOVERY_FILE, "demo", recovery), (THRESHOLD_FILE, "thresholds", thresholds),
                                       (CAMPAIGN_FILE, "campaign SWEEP_DIR", campaign)) if d is None)
    return Section("push_recovery", "Push recovery by step adjustment",
                   "After a push the next foothold and its timing follow the measured DCM (planner.step_adjustment, "
                   "issue 19; README \"Push recovery\").", groups, tables, notes)


def main(argv: list[str]) -> int:
    import argparse

    parser = argparse.ArgumentParser(prog="python -m wpgen.report.push_recovery", description=__doc__.split("\n")[0])
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--out", type=Path, default=None, help="default reports/push_recovery/")
    sub = parser.add_subparsers(dest="study", required=True)
    sub.add_parser("demo", parents=[common])
    th = sub.add_parser("thresholds", parents=[common])
    th.add_argument("--world", choices=("ideal", "icub"), default="ideal")
    th.add_argument("--mode", action="append", choices=("position", "torque"))
    th.add_argument("--case", action="append", choices=[f"{p}{d}" for p, d in CASES],
                    help="phase and direction, e.g. single+y (default: all)")
    th.add_argument("--tolerance", type=float, default=5.0)
    th.add_argument("--planner", action="append", default=[], metavar="KEY=VALUE",
                    help="a planner parameter for the adjustment-on runs, e.g. step_adjustment_double_support=0.1")
    th.add_argument("--controller", action="append", default=[], metavar="KEY=VALUE",
                    help="a controller parameter for the off and on runs, e.g. torque_joint_limits=true")
    th.add_argument("--recovery-limits", type=float, nargs=2, metavar=("T_MIN", "D_MAX"), default=None,
                    help="adjustment on only, recovery steps as fast as T_MIN [s] and as long as D_MAX [m]")
    ca = sub.add_parser("campaign", parents=[common])
    ca.add_argument("folder", type=Path)
    args = parser.parse_args(argv)
    out = args.out or studies_dir()
    if args.study == "demo":
        data = demo_study(out)
        print({k: (v["fell"], len(v["adjustments"])) for k, v in data["runs"].items()})
    elif args.study == "thresholds":
        cases = tuple(c for c in CASES if args.case is None or f"{c[0]}{c[1]}" in args.case)
        limits = tuple(args.recovery_limits) if args.recovery_limits else None
        import yaml

        planner = {k: yaml.safe_load(v) for k, v in (item.split("=", 1) for item in args.planner)}
        controller = {k: yaml.safe_load(v) for k, v in (item.split("=", 1) for item in args.controller)}
        threshold_study(out, args.world, tuple(args.mode or ("position", "torque")), cases, args.tolerance,
                        recovery_limits=limits, planner=planner or None, controller=controller or None)
    else:
        campaign_study(args.folder, out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))


__all__ = ["CASES", "campaign_study", "campaign_table", "demo_study", "push_recovery_section", "recovery_figure",
           "threshold_study", "threshold_table"]
