"""The paper set (``wpgen report`` with no arguments) and the paper's figures set beside ours.

Each claim of Dafarra et al. 2018 is checked against the runs of the report, never against stored
results: **matched** when ours meets the paper's figure (within TOLERANCES), **beaten** when ours is
better by BEATEN_FACTOR or more where better is defined (computation time), **short** when ours misses it
or the data needed is missing (then the row says which).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable

import numpy as np

from wpgen.report.figures_tracking import PAPER_LOOP_MS, loop_ms
from wpgen.report.runs import Run
from wpgen.report.steps import step_table, timed
from wpgen.report.tables import Table, sim_outcome

PAPER_SET: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("scenarios/straight.yaml", ("position", "open-loop")),
    ("scenarios/turn_right.yaml", ("position",)),
    ("scenarios/joystick_ramp.yaml", ()),
    ("scenarios/straight_torque.yaml", ("position", "open-loop", "torque")),
)
"""Scenario files of the paper set and the simulations each needs (Fig. 3; Fig. 5; variable timing; Fig. 7-8)."""

PAPER_ROBOT = "icub"
"""The robot of the paper: its claims are checked on this robot's runs only (Talos' or the G1's steps, timings
and limits are their own; the report says which runs it left out)."""

MOMENTUM_SCENARIO = "scenarios/brisk_straight.yaml"
"""The brisk walk (0.30 m/s) whose whole-body ZMP the paper set draws with and without the correction (issue 13)."""

TOLERANCES = {"length": 0.005, "time": 0.011}
"""How close to the paper's step length [m] and times [s] counts as matched (one control period for times)."""

TORQUE_TRACKING = {"com_rms": 0.005, "landing": 0.005}
"""Fig. 7-8 bounds [m]: the measured CoM within 5 mm RMS of the desired one (the paper's Fig. 7 plots the two
overlapping, without a number; 5 mm is wpgen's acceptance bound for torque walks), and each landed foot within
5 mm of its foothold LANDING_DELAY after impact, once the footholds were reset from the measured feet (Fig. 8)."""

BEATEN_FACTOR = 2.0
"""Ours beats an upper bound of the paper when it is this many times smaller."""


@dataclass(frozen=True)
class Claim:
    """One row of the paper-vs-ours table."""

    figure: str
    paper: str
    ours: str
    status: str
    data: bool = True


def _sim_state(run: Run, mode: str) -> tuple[bool, str]:
    """(walked, what the `mode` simulation did): walked only when it completed, did not fall and did not fail."""
    sim = run.sims.get(mode)
    if sim is None:
        return False, run.missing.get(mode, f"no {mode} simulation")
    walked, what = sim_outcome(sim)
    return walked, f"{mode} simulation {what}" + (" without falling" if walked else "")


def _straight(runs: list[Run]) -> Claim:
    paper = "14 cm steps in 1.25 s, 0.65 s of double support, position control (IV-A, Fig. 3)"
    run = next((r for r in runs if r.name == "straight"), None)
    if run is None:
        return Claim("Fig. 3", paper, "no straight run in this report", "short", data=False)
    steps = timed(step_table(run.footsteps, run.scenario, float(run.meta["planner"]["t_max"])))
    walking = steps[steps["advance"] > TOLERANCES["length"]]
    if not len(walking):
        return Claim("Fig. 3", paper, "no timed steps", "short")
    advance, duration, ds = (walking[c].to_numpy() for c in ("advance", "duration", "double_support"))
    fits = (np.abs(advance - 0.14).max() <= TOLERANCES["length"] and np.abs(duration - 1.25).max() <= TOLERANCES["time"]
            and np.abs(ds - 0.65).max() <= TOLERANCES["time"])
    walked, state = _sim_state(run, "position")
    ours = (f"{len(walking)} steps of {advance.mean() * 100:.1f} cm in {duration.mean():.2f} s with "
            f"{ds.mean():.2f} s of double support; {state}")
    return Claim("Fig. 3", paper, ours, "matched" if fits and walked else "short")


def _variable_timing(runs: list[Run]) -> Claim:
    paper = "steps of 1.3-5.0 s, landing within 0.175 m of the stance foot, from a joystick (IV-B, Fig. 5)"
    chosen = [r for r in runs if getattr(r.scenario.reference, "kind", None) == "joystick"
              and abs(float(r.meta["planner"]["t_min"]) - 1.3) < 1e-9 and abs(float(r.meta["planner"]["d_max"]) - 0.175) < 1e-9]
    if not chosen:
        return Claim("Fig. 5", paper, "no joystick run with the paper's limits in this report", "short", data=False)
    durations, distances, labels, falls = [], [], [], []
    for run in chosen:
        steps = step_table(run.footsteps, run.scenario, float(run.meta["planner"]["t_max"]))
        durations += list(timed(steps)["duration"])
        distances += list(steps["distance_from_stance"])
        labels.append(run.label)
        falls += [f"{run.label} {m} {what}" for m, s in run.sims.items() for walked, what in [sim_outcome(s)] if not walked]
    within = min(durations) >= 1.3 - 1e-9 and max(durations) <= 5.0 + 1e-9 and max(distances) <= 0.175 + 1e-6
    ours = (f"{len(durations)} steps of {min(durations):.2f}-{max(durations):.2f} s, landing at most "
            f"{max(distances):.3f} m from the stance foot ({', '.join(labels)})"
            + (f"; did not walk to the end: {', '.join(falls)}" if falls else ""))
    return Claim("Fig. 5", paper, ours, "matched" if within and not falls else "short")


def _torque(runs: list[Run]) -> Claim:
    """Fig. 7-8: the torque walk with steps >= 3 s walked to its end, its measured CoM tracked the desired one
    (com_rms within TORQUE_TRACKING), and the desired footholds were reset from the measured feet (counted,
    ``feet_corrections`` of sim_torque.json) with the landed feet within TORQUE_TRACKING of them."""
    paper = ("torque control walks with steps >= 3 s (t_min raised to 3 s, t_max 5 s), the measured CoM on the "
             "desired one (Fig. 7), the desired feet reset from the measured ones after each step (Fig. 8) (IV-C)")
    run = next((r for r in runs if "torque" in r.sims or "torque" in r.missing), None)
    if run is None:
        return Claim("Fig. 7-8", paper, "no torque simulation requested in this report", "short", data=False)
    walked, state = _sim_state(run, "torque")
    steps = timed(step_table(run.footsteps, run.scenario, float(run.meta["planner"]["t_max"])))
    shortest = float(steps["duration"].min()) if len(steps) else float("nan")
    parts = [f"{run.label}: shortest step {shortest:.2f} s", state]
    misses = [] if shortest >= 3.0 - 1e-9 else ["steps shorter than 3 s"]
    sim = run.sims.get("torque")
    if sim is not None:
        m = sim.metrics
        com_rms, landing, landings = m.get("com_rms"), m.get("foot_landing_error_max"), m.get("landings") or 0
        corrections = list(sim.info.get("feet_corrections") or [])
        bound = TORQUE_TRACKING["com_rms"]
        if com_rms is None:
            parts.append("no CoM tracking measured")
            misses.append("CoM tracking")
        else:
            parts.append(f"CoM {1e3 * com_rms:.2f} mm RMS from the desired (bound {1e3 * bound:g} mm)")
            misses += [] if com_rms <= bound else ["CoM tracking"]
        shifts = [np.hypot(*(np.asarray(c["planned"][f][:2], float) - np.asarray(c["measured"][f][:2], float)))
                  for c in corrections for f in ("left", "right") if f in c.get("planned", {}) and f in c.get("measured", {})]
        landed = (f"; landed {1e3 * landing:.2f} mm at most from the corrected footholds ({landings} landings, "
                  f"bound {1e3 * TORQUE_TRACKING['landing']:g} mm)" if landing is not None else "; no landing measured")
        parts.append(f"{len(corrections)} feet corrections from the measured feet"
                     + (f" (desired moved by {1e3 * max(shifts):.2f} mm at most)" if shifts else "") + landed)
        if not corrections:
            misses.append("no feet corrections")
        if landing is None or landing > TORQUE_TRACKING["landing"]:
            misses.append("landing error")
    ours = "; ".join(parts) + (f" — short: {', '.join(misses)}" if misses and walked else "")
    return Claim("Fig. 7-8", paper, ours, "matched" if walked and not misses else "short")


def _loop(runs: list[Run], mode: str) -> Claim | None:
    loops = [(r.label, ms) for r in runs for m, s in r.sims.items() if m == mode and (ms := loop_ms(s)) is not None]
    if not loops:
        return None
    worst_label, worst = max(loops, key=lambda item: item[1])
    status = "beaten" if worst * BEATEN_FACTOR <= PAPER_LOOP_MS else ("matched" if worst < PAPER_LOOP_MS else "short")
    what = "planner + MPC + IK" if mode != "torque" else "planner + MPC + IK + torque QP"
    return Claim("IV-A", f"less than 8 ms per control loop on average ({what})",
                 f"{worst:.2f} ms on average in {mode} control (slowest run: {worst_label}), this 2-core machine, Python",
                 status)


CLAIMS: tuple[Callable[[list[Run]], Claim | None], ...] = (
    _straight, _variable_timing, _torque, lambda runs: _loop(runs, "position"), lambda runs: _loop(runs, "torque"),
)
"""Every claim checked, in the order of the table."""


def paper_claims(runs: Iterable[Run], *, every_claim: bool = True, world: str | None = None) -> Table:
    """The paper's figures beside ours, each row matched / beaten / short.

    Args:
        runs: The runs of the report.
        every_claim: Keep the claims no run of the report speaks to (as short); False drops them.
        world: The world the simulations ran in, named in the title (None: not named).
    """
    runs = list(runs)
    claims = [c for c in (check(runs) for check in CLAIMS) if c is not None and (every_claim or c.data)]
    rows = tuple((c.figure, c.paper, c.ours, c.status) for c in claims)
    return Table("The paper's figures beside ours" + (f", {world}" if world else ""),
                 "Computed from the runs below: matched = ours meets the paper's figure; beaten = at least "
                 f"{BEATEN_FACTOR:g}x better; short = missed, or the data is missing (the row says why).",
                 ("paper", "the paper says", "ours", "verdict"), rows, status_column=3)


def paper_targets(root: Path) -> list[tuple[Path, tuple[str, ...]]]:
    """The paper set's scenario files under the source tree `root`, with the simulations each needs."""
    return [(Path(root) / path, modes) for path, modes in PAPER_SET]


__all__ = ["BEATEN_FACTOR", "CLAIMS", "Claim", "PAPER_ROBOT", "PAPER_SET", "TOLERANCES", "TORQUE_TRACKING", "paper_claims",
           "paper_targets"]
