"""Ideal vs iCub-like sensing (issue 17): the fastest step duration and the push thresholds in both worlds.

``python -m wpgen.report.sensing_study push|steps [--out reports/sensing]`` runs one study and writes its JSON
(``push_thresholds.json``, ``step_time.json``; ``seeds SWEEP_DIR...`` sums up the seed study's sweeps of
``scenarios/sweeps/sensing_icub_*.yaml`` into ``seed_study.json`` and prints its Markdown table), rewritten after every result so that a study cut short keeps what
ran. The worlds: ``ideal`` (exact, immediate state: today's default) and ``icub`` (plant.sensors icub, the
floating-base estimator, a 10 ms measurement-to-actuation delay, noise seed 0). The report's section "ideal vs
iCub-like sensing" (:mod:`wpgen.report.sensing`) reads these files when they exist.

- push: ``wpgen push scenarios/straight.yaml`` (0.1 s lateral chest push, bisection to 10 N up to 200 N) in double
  and single support, +y and -y, position (the robot's default feedback) and torque mode.
- steps: fixed 0.10 m straight steps, 30 % double support, ``planner.t_min`` lowered, at 1.3 ... 0.4 s; each
  world and mode descends until the first fall (the fastest step is the last that walked).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any

from wpgen.report.sensing import FRONTIER_FILE, PUSH_FILE, SEED_FILE, STEP_FILE, WORLDS, walked  # noqa: E402  (the report reads them)

ACCEPTANCE_FILE = "icub_acceptance.json"
"""Issue 18's acceptance sweeps summed (scenarios/sweeps/icub_acceptance_*.yaml)."""

STEP_DURATIONS = (1.3, 1.0, 0.8, 0.7, 0.6, 0.5, 0.4)
PUSH_CASES = (("double", 1), ("double", -1), ("single", 1), ("single", -1))
"""Phase and lateral direction of the push study: +1 is +y (90 deg from world x), -1 is -y (-90 deg)."""
ROOT = Path(__file__).resolve().parents[2]


def _write(path: Path, data: dict[str, Any]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")


def study_env() -> dict[str, Any]:
    """When a study ran and how loaded the machine was (its JSON's ``started``, ``load_average``)."""
    import os

    return {"load_average": list(os.getloadavg()), "started": time.strftime("%Y-%m-%d %H:%M:%S %Z")}


def push_study(out: Path, modes: tuple[str, ...] = ("position", "torque"), tolerance: float = 10.0) -> dict[str, Any]:
    from wpgen.loop.pushes import largest_push
    from wpgen.scenario import load_scenario
    from wpgen.scenario.sensing import with_sensing

    walk = load_scenario(ROOT / "scenarios" / "straight.yaml")
    data: dict[str, Any] = {"command": "wpgen push scenarios/straight.yaml --mode M --phase P --direction D "
                                       f"--tolerance {tolerance} [--sensors icub --estimation estimated --delay 10 --seed 0]",
                            "worlds": WORLDS, **study_env(), "results": []}
    for mode in modes:
        for phase, direction in PUSH_CASES:
            for world, sensing in WORLDS.items():
                started = time.perf_counter()
                angle = 90.0 * direction  # largest_push takes degrees from world x (1 would be almost +x)
                result = largest_push(with_sensing(walk, **sensing), mode, phase, angle, high=200.0,
                                      tolerance=tolerance)
                data["results"].append({"world": world, "mode": mode, "feedback": result.feedback, "phase": phase,
                                        "direction": direction, "angle": angle, "t_push": result.t_push, "survived": result.survived,
                                        "fell": result.fell, "trials": result.trials,
                                        "seconds": time.perf_counter() - started})
                _write(out / PUSH_FILE, data)
                print(world, mode, phase, direction, result.survived, result.fell, flush=True)
    data["finished"] = time.strftime("%Y-%m-%d %H:%M:%S %Z")
    _write(out / PUSH_FILE, data)
    return data


def step_scenario(duration: float) -> Any:
    """Fixed 0.10 m straight steps of `duration` [s], 30 % double support, the step limits lowered to it."""
    import yaml

    from wpgen.scenario import parse_scenario

    count = 10
    data = {"name": f"step_time_{round(duration * 100):03d}", "robot": "icub", "duration": round(count * duration + 4.0, 2),
            "reference": {"kind": "steps", "count": count, "length": 0.10, "duration": duration,
                          "double_support": round(0.3 * duration, 2), "turn": 0.0},
            "planner": {"t_min": min(duration, 1.3), "d_max": 0.2}}
    return parse_scenario(yaml.safe_dump(data, sort_keys=False), f"step_time {duration}")


STEP_WORLDS = {**WORLDS, "icub+plant": {**WORLDS["icub"], "plant": "icub"}}
"""The step study's worlds: the sensing comparison's two, and iCub-like sensing on the ``icub`` plant (issue 18)."""


def step_study(out: Path, modes: tuple[str, ...] = ("position", "torque")) -> dict[str, Any]:
    from wpgen.loop.closed_loop import simulate
    from wpgen.scenario.sensing import with_sensing

    data: dict[str, Any] = {"command": "python -m wpgen.report.sensing_study steps (fixed 0.10 m steps, 30 % double "
                                       "support, 1.3 ... 0.4 s, down to the first fall)",
                            "worlds": STEP_WORLDS, **study_env(), "results": []}
    for mode in modes:
        for world, sensing in STEP_WORLDS.items():
            for duration in STEP_DURATIONS:
                started = time.perf_counter()
                result = simulate(with_sensing(step_scenario(duration), **sensing), mode)
                info = result.info
                metrics = info.get("metrics") or {}
                row = {"world": world, "mode": mode, "duration": duration, "fell": bool(info.get("fell")),
                       "lost": bool(info.get("lost")), "t_lost": info.get("t_lost"),
                       "failure": info.get("failure"), "t_fall": info.get("t_fall"),
                       "com_rms": metrics.get("com_rms"), "landing_max": metrics.get("foot_landing_error_max"),
                       "seconds": time.perf_counter() - started}
                data["results"].append(row)
                _write(out / STEP_FILE, data)
                print(row, flush=True)
                if not walked(row):
                    break
    data["finished"] = time.strftime("%Y-%m-%d %H:%M:%S %Z")
    _write(out / STEP_FILE, data)
    return data


def seed_table(folders: list[Path]) -> dict[str, Any]:
    """The seed study's rows from sweep folders (``variants/*.json`` of sensing_icub_*.yaml): per scenario and mode,
    runs, falls, CoM RMS vs ground truth mean / worst, landing worst, the estimator's drifts and CoM RMS."""
    import statistics

    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    bases: dict[str, str] = {}
    for folder in folders:
        for path in sorted(Path(folder).glob("variants/*.json")):
            r = json.loads(path.read_text(encoding="utf-8"))
            name = (r.get("scenario_spec") or {}).get("name", str(r["values"].get("base")))
            groups.setdefault((name, r["mode"]), []).append(r)
            bases.setdefault(name, str(r["values"].get("base", "")))
    rows = []
    for (name, mode), results in groups.items():
        ok = [r for r in results if r["status"] != "failed"]
        m = lambda key, ok=ok: [r["metrics"][key] for r in ok if r["metrics"].get(key) is not None]  # noqa: E731
        stat = lambda v, f: f(v) if v else None  # noqa: E731
        rows.append({"scenario": name, "mode": mode, "runs": len(results),
                     "seeds": sorted(r["values"].get("plant.seed") for r in results),
                     "falls": sum(r["status"] == "fell" for r in results),
                     "lost": sum(r["status"] == "lost" for r in results),
                     "failed": sum(r["status"] == "failed" for r in results),
                     "com_rms_mean": stat(m("com_rms"), statistics.mean), "com_rms_max": stat(m("com_rms"), max),
                     "landing_max": stat(m("foot_landing_error_max"), max),
                     "drift_per_m_mean": stat(m("est_base_drift_per_m"), statistics.mean),
                     "drift_per_m_max": stat(m("est_base_drift_per_m"), max),
                     "yaw_per_m_max": stat(m("est_yaw_drift_per_m"), max),
                     "est_com_rms_mean": stat(m("est_com_rms"), statistics.mean),
                     "est_com_rms_max": stat(m("est_com_rms"), max),
                     "rtf_mean": stat(m("real_time_factor"), statistics.mean),
                     "self_collisions": stat(m("self_collisions"), sum),
                     "commands_not_ok_max": stat(m("commands_not_ok"), max)})
    rows.sort(key=lambda r: (r["mode"], "unseen" in bases.get(r["scenario"], ""), r["scenario"]))  # public first
    return {"folders": [str(f) for f in folders], **study_env(), "rows": rows}


def _number(value: Any, scale: float = 1e3, digits: int = 1) -> str:
    return "—" if value is None else f"{scale * value:.{digits}f}"


def _seed_row(r: dict[str, Any]) -> list[str]:
    """The columns every seed table starts with: scenario, mode, falls / runs, CoM RMS mean / worst, landing worst."""
    f = _number
    return [r["scenario"], r["mode"], f"{r['falls']} / {r['runs']}" + (f" ({r['failed']} failed)" if r["failed"] else "")
            + (f" ({r['lost']} lost)" if r.get("lost") else ""),
            f"{f(r['com_rms_mean'])} / {f(r['com_rms_max'])}", f(r["landing_max"])]


def markdown(rows: list[dict[str, Any]]) -> str:
    from wpgen.sweep.robustness import markdown as table

    f = _number
    header = ["scenario", "mode", "falls / runs", "CoM RMS mean / worst [mm]", "landing worst [mm]",
              "drift mean / worst [mm/m]", "yaw drift worst [deg/m]", "CoM estimate RMS mean / worst [mm]"]
    return table(header, [tuple(_seed_row(r) + [f"{f(r['drift_per_m_mean'])} / {f(r['drift_per_m_max'])}",
                                                f(r["yaw_per_m_max"], 1, 2),
                                                f"{f(r['est_com_rms_mean'], 1e3, 2)} / {f(r['est_com_rms_max'], 1e3, 2)}"])
                          for r in rows])


def frontier_table(folders: list[Path]) -> dict[str, Any]:
    """The speed frontier of speed_*.yaml sweep folders: per folder (world, mode), the fastest variant that meets
    the sweep's requirements (walked, CoM RMS within 1 cm) and how the others ended."""
    import pandas as pd

    rows = []
    for folder in folders:
        sweep = json.loads((Path(folder) / "sweep.json").read_text(encoding="utf-8"))
        frame = pd.read_parquet(Path(folder) / "results.parquet")
        world = "icub" if sweep["spec"].get("set", {}).get("plant.preset") == "icub" else "ideal"
        varied = [c for c in frame.columns if c.startswith("reference.")]
        for mode, cell in frame.groupby("mode"):
            met = cell[cell["meets"].astype(bool)]
            best = met.loc[met["speed"].idxmax()] if len(met) else None
            rows.append({"folder": str(folder), "world": world, "mode": mode, "variants": len(cell),
                         "met": len(met), "fell": int((cell["status"] == "fell").sum()),
                         "lost": int((cell["status"] == "lost").sum()),
                         "failed": int((cell["status"] == "failed").sum()),
                         "speed": None if best is None else float(best["speed"]),
                         "step": None if best is None else {k.removeprefix("reference."): float(best[k]) for k in varied},
                         "com_rms": None if best is None else float(best["com_rms"]),
                         "landing_max": None if best is None else float(best["foot_landing_error_max"])})
    return {"folders": [str(f) for f in folders], **study_env(), "rows": rows}


def acceptance_markdown(rows: list[dict[str, Any]]) -> str:
    """Issue 18's acceptance table: falls over the seeds, CoM RMS, landing, self-collisions, commands not solved."""
    from wpgen.sweep.robustness import markdown as table

    header = ["scenario", "mode", "falls / seeds", "CoM RMS mean / worst [mm]", "landing worst [mm]", "self-collisions",
              "commands not ok (worst seed)"]
    return table(header, [tuple(_seed_row(r) + [_number(r["self_collisions"], 1, 0),
                                                _number(r["commands_not_ok_max"], 1, 0)]) for r in rows])


USAGE = ("usage: python -m wpgen.report.sensing_study push|steps|seeds|acceptance|frontier [SWEEP_DIR...] [--out DIR] "
         "[--modes position,torque]")

FOLDER_STUDIES = ("seeds", "frontier", "acceptance")
"""The studies that sum up sweep folders (at least one needed)."""


def main(argv: list[str]) -> int:
    """Run or sum up one study; 2 on bad arguments (nothing run, nothing written)."""
    if "-h" in argv or "--help" in argv:
        print(USAGE)
        return 0
    options = {"--out", "--modes"}
    unknown = [a for a in argv if a.startswith("-") and a not in options]
    if unknown:
        print(f"error: unknown option {unknown[0]} (valid: {', '.join(sorted(options))})\n{USAGE}", file=sys.stderr)
        return 2
    if any(argv.index(o) + 1 >= len(argv) for o in options if o in argv):
        print(f"error: --out and --modes take a value\n{USAGE}", file=sys.stderr)
        return 2
    study = argv[0] if argv else ""
    values = {argv.index(o) + 1 for o in options if o in argv}
    positional = [a for i, a in enumerate(argv) if i and i not in values and not a.startswith("--")]
    if study in FOLDER_STUDIES and not [a for a in positional if Path(a).is_dir()]:
        print(f"error: {study} needs at least one sweep folder\n{USAGE}", file=sys.stderr)
        return 2
    out = Path(argv[argv.index("--out") + 1]) if "--out" in argv else ROOT / "reports" / "sensing"
    modes = tuple(argv[argv.index("--modes") + 1].split(",")) if "--modes" in argv else ("position", "torque")
    if study == "push":
        push_study(out, modes)
    elif study == "steps":
        step_study(out, modes)
    elif study == "seeds":  # python -m wpgen.report.sensing_study seeds SWEEP_DIR... [--out DIR]
        folders = [Path(a) for a in positional if Path(a).is_dir()]
        data = seed_table(folders)
        _write(out / SEED_FILE, data)
        print(markdown(data["rows"]))
    elif study == "frontier":  # python -m wpgen.report.sensing_study frontier SWEEP_DIR... [--out DIR]
        folders = [Path(a) for a in positional if Path(a).is_dir()]
        data = frontier_table(folders)
        _write(out / FRONTIER_FILE, data)
        from wpgen.report.sensing import frontier_table as table
        from wpgen.sweep.robustness import markdown as as_markdown

        t = table(data)
        print(as_markdown(list(t.header), list(t.rows)))
    elif study == "acceptance":  # python -m wpgen.report.sensing_study acceptance SWEEP_DIR... [--out DIR]
        folders = [Path(a) for a in positional if Path(a).is_dir()]
        data = seed_table(folders)
        _write(out / ACCEPTANCE_FILE, data)
        print(acceptance_markdown(data["rows"]))
    else:
        print(USAGE, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
