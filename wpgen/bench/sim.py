"""``wpgen bench sim``: the closed loop's cost over its physics, in one run, on the same walk and ticks.

Rows, all on the first ``duration`` seconds of one scenario (default ``scenarios/turn_right.yaml``, 10 s):

- ``<mode> playback``: physics only. Position mode: the plan's joint set-points (``wpgen plan``'s IK, computed
  once before anything is timed) replayed on the position servos, interpolated over each 10 ms as the loop
  does; torque mode: no controller, the motors held at the torques of the settled start, at the torque QP's
  period (the robot sags: its physics is that of a standing, not a walking, robot). Only the plant's MuJoCo
  steps run (:meth:`~wpgen.sim.plant.MujocoPlant.actuate`).
- ``<mode> ideal`` / ``<mode> icub``: the closed loop (``wpgen simulate`` with the scenario's other settings)
  with the ``ideal`` and the ``icub`` sensor preset (``--sensors icub``: the controllers on the estimate).

Per row: wall time of the timed loop, real-time factor, ``tick/physics`` (the p50 of the whole ticks over the
p50 of their MuJoCo steps, robust to the load's spikes; ``tick_over_physics_mean`` in the JSON: of the totals;
issue 17's goal, <= 2.0 position and <= 4.0 torque), the per-module p50 [ms]
(:data:`wpgen.timing.MODULES`), the process CPU time of the ticks over the playback's (``cpu/play``: robust to
the time a loaded machine keeps the process waiting); for icub its overhead over ideal of the same mode [%] on
the tick p50 and on the CPU time. A measurement, not a test: on a loaded machine compare the rows of one run only.
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any, Callable

from wpgen.params import DT
from wpgen.timing import MODULES, Timings

DEFAULT_SCENARIO = Path("scenarios/turn_right.yaml")
PRESETS = ("ideal", "icub")
MODES = ("position", "torque")
TABLE_MODULES = ("tick", "physics", "measure", "sensors", "estimation", "mpc", "ik", "ik_posture", "qp_model", "qp")
"""Per-module p50 columns of the table (every module's p50 is in the JSON)."""

TABLE_HEADER = ("run", "wall s", "RTF", "tick/phys", "cpu/play", *TABLE_MODULES, "icub +%", "icub +% cpu")
"""Columns: wall time, real-time factor, the ratio tick p50 / physics p50, the CPU time over the playback's,
each module's p50 [ms], icub's overhead over ideal on the tick p50 and on the CPU time [%]."""


def _figures(simulated: float, wall: float, cpu: float, timings: dict[str, dict[str, float]],
             ticks: int) -> dict[str, Any]:
    """A run's figures; ``tick_over_physics`` the ratio of the p50s (robust to the load's spikes), ``_mean`` of the
    totals; ``cpu_s`` the process CPU time of the ticks (not counting the time the process waited for a core)."""
    p50 = {name: timings[name]["p50"] for name in MODULES if name in timings}
    per_tick = {name: timings[name]["total"] / ticks for name in MODULES if name in timings and ticks}
    physics = timings.get("physics", {})
    # physics is booked per command period: several a tick with controller.torque_qp_period below 10 ms
    physics_tick = p50["physics"] * physics["count"] / ticks if physics.get("count") and ticks else None
    return {
        "ticks": ticks,
        "simulated_s": simulated,
        "wall_s": wall,
        "cpu_s": cpu,
        "real_time_factor": simulated / wall if wall > 0 else None,
        "tick_over_physics": p50["tick"] / physics_tick if physics_tick else None,
        "tick_over_physics_mean": per_tick["tick"] / per_tick["physics"] if per_tick.get("physics") else None,
        "p50_ms": p50,
        "per_tick_ms": per_tick,
    }


def playback(scenario: Any, mode: str, ticks: int, joints: Any) -> dict[str, Any]:
    """Physics only for `ticks` 10 ms ticks from the plan's start (`joints`: the plan's JointTrajectory)."""
    from types import SimpleNamespace

    from wpgen.robot import load_robot
    from wpgen.scenario import stage_params
    from wpgen.sim.plant import MujocoPlant

    robot = load_robot(scenario.robot)
    cparams = stage_params(scenario, robot.defaults)["controller"]
    period = DT if mode == "position" else cparams.torque_qp_period
    timings = Timings()
    plant = MujocoPlant(robot, mode, cparams, period, timings=timings)  # type: ignore[arg-type]
    plant.start(joints.base_position[0], joints.base_quat_wxyz[0], joints.q[0], cparams.settle_time)
    held = SimpleNamespace(tau=plant.data.qfrc_actuator[plant.index.qvel].copy())
    periods = int(round(DT / period))
    last = len(joints.q) - 1
    wall_start, cpu_start = time.perf_counter(), time.process_time()
    for k in range(ticks):
        tick_start = time.perf_counter()
        if mode == "position":
            plant.actuate(SimpleNamespace(q=joints.q[min(k + 1, last)]))
        else:
            for _ in range(periods):
                plant.actuate(held)
        timings.add("tick", time.perf_counter() - tick_start)
    wall, cpu = time.perf_counter() - wall_start, time.process_time() - cpu_start
    return _figures(float(plant.data.time), wall, cpu, timings.summary(), ticks)


def closed_loop(scenario: Any, mode: str, preset: str, ticks: int, zmp_shift: Any) -> dict[str, Any]:
    """``wpgen simulate`` of `scenario` in `mode` with the `preset` sensors, stopped after `ticks` ticks."""
    from wpgen.loop.closed_loop import simulate
    from wpgen.scenario.sensing import with_sensing

    polled, cpu = [0], [0.0, 0.0]

    def stop() -> bool:  # polled once a tick, after the tick's logging: the CPU time between the first and last poll
        polled[0] += 1
        if polled[0] == 1:
            cpu[0] = time.process_time()
        if polled[0] > ticks:
            cpu[1] = time.process_time()
            return True
        return False

    result = simulate(with_sensing(scenario, sensors=preset), mode, zmp_shift=zmp_shift, should_stop=stop)
    info = result.info
    timings = info["timings"]
    figures = _figures(float(info["simulated_time"]), float(info["wall_time"]), cpu[1] - cpu[0], timings,
                       int(timings.get("tick", {}).get("count", 0)))
    figures["fell"] = bool(info["fell"])
    figures["lost"] = bool(info.get("lost"))
    figures["failure"] = info["failure"]
    return figures


def _label(run: str) -> str:
    """The table's short run name: "position playback" -> "pos play"."""
    mode, kind = run.split(" ", 1)
    return f"{'pos' if mode == 'position' else 'trq'} {'play' if kind == 'playback' else kind}"


def _overhead(icub: dict[str, Any], ideal: dict[str, Any], key: str) -> float | None:
    if not icub.get(key) or not ideal.get(key):
        return None
    return 100.0 * (icub[key] / ideal[key] - 1.0)


def bench_sim(duration: float = 10.0, scenario_file: str | Path | None = None, *,
              modes: tuple[str, ...] = MODES, log: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Physics-only playback and the closed loop (ideal, icub) of each mode on the first `duration` [s] of a walk.

    Returns:
        {"scenario", "duration_s", "ticks", "load_average", "runs": {"<mode> playback|ideal|icub": figures},
        "icub_overhead_pct": {mode: {"tick", "wall"}}, "tables": {title: rows}}; times in [s] / [ms].
    """
    from wpgen.errors import InputError
    from wpgen.pipeline import plan_scenario
    from wpgen.scenario import load_scenario

    say = log or (lambda line: None)
    path = Path(scenario_file) if scenario_file is not None else DEFAULT_SCENARIO
    scenario = load_scenario(path)
    ticks = int(round(duration / DT))
    if ticks < 1:
        raise InputError(f"--duration: {duration:g} s is less than one {DT * 1e3:g} ms tick")
    if duration > scenario.duration:
        raise InputError(f"--duration: {duration:g} s is longer than {path} ({scenario.duration:g} s)")
    say(f"bench sim: planning {path} (for the playback and the MPC's momentum correction) ...")
    planned = plan_scenario(scenario)
    zmp_shift = planned.com.zmp_shift
    runs: dict[str, Any] = {}
    overhead: dict[str, Any] = {}
    for mode in modes:
        say(f"bench sim: {mode} playback ({duration:g} s) ...")
        runs[f"{mode} playback"] = playback(scenario, mode, ticks, planned.joints)
        for preset in PRESETS:
            say(f"bench sim: {mode} closed loop, {preset} sensors ({duration:g} s) ...")
            runs[f"{mode} {preset}"] = closed_loop(scenario, mode, preset, ticks, zmp_shift)
        play = runs[f"{mode} playback"]
        for preset in PRESETS:
            run = runs[f"{mode} {preset}"]
            run["cpu_over_playback"] = run["cpu_s"] / play["cpu_s"] if play["cpu_s"] > 0 else None
        icub, ideal = runs[f"{mode} icub"], runs[f"{mode} ideal"]
        overhead[mode] = {"tick_p50": _overhead(icub["p50_ms"], ideal["p50_ms"], "tick"),
                          "cpu": _overhead(icub, ideal, "cpu_s"), "wall": _overhead(icub, ideal, "wall_s")}
    rows: list[list[Any]] = [list(TABLE_HEADER)]
    for name, figures in runs.items():
        mode, kind = name.split(" ", 1)
        over = overhead[mode] if kind == "icub" else {}
        rows.append([_label(name), figures["wall_s"], figures["real_time_factor"], figures["tick_over_physics"],
                     figures.get("cpu_over_playback"), *[figures["p50_ms"].get(m) for m in TABLE_MODULES],
                     over.get("tick_p50"), over.get("cpu")])
    load = os.getloadavg()
    title = (f"{path.name}, first {duration:g} s ({ticks} ticks), one run; load average {load[0]:.2f} "
             f"{load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} cores")
    return {"scenario": str(path), "duration_s": duration, "ticks": ticks, "load_average": list(load),
            "runs": runs, "icub_overhead_pct": overhead, "tables": {title: rows}}


__all__ = ["DEFAULT_SCENARIO", "PRESETS", "TABLE_HEADER", "TABLE_MODULES", "bench_sim", "closed_loop", "playback"]
