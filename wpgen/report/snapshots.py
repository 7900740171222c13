"""Pictures of a simulated walk: four MuJoCo stills one second apart (paper Fig. 3 and 5) and a short video.

The stills start at the first lift-off of the walk (Fig. 3, walking straight) or, when the walk turns, at
the lift-off of its first turning step (Fig. 5, "the robot walks while turning right").
"""

from __future__ import annotations

from pathlib import Path

from wpgen.report.figure import Figure
from wpgen.report.runs import Run, Simulation

STILL_SIZE = (640, 360)
"""Still width and height [px] (small: they are committed)."""

VIDEO_FPS = 10
"""Frames per second of the report's videos."""

VIDEO_SECONDS = 6.0
"""Length of a report video [s] from the first still's time."""

TURN_MIN = 0.01
"""A step turning more than this counts as turning [rad]."""


def snapshot_start(run: Run) -> tuple[float, bool]:
    """(time of the first still [s], whether the walk turns there)."""
    feet = run.footsteps
    previous: dict[str, float] = {}
    first_lift = None
    for f in feet.itertuples(index=False):
        if f.foot in previous and abs(f.yaw - previous[f.foot]) > TURN_MIN:
            return float(f.lift_time), True
        if first_lift is None and f.impact_time > 0:
            first_lift = float(f.lift_time)
        previous[f.foot] = f.yaw
    return (first_lift if first_lift is not None else 0.0), False


def _to_palette(path: Path) -> None:
    """Rewrite a still as a 256-colour PNG (a third of the size, no visible loss on these renders)."""
    from PIL import Image

    with Image.open(path) as image:
        small = image.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    small.save(path, format="PNG", optimize=True)


def stills(run: Run, sim: Simulation, folder: Path) -> list[Figure]:
    """Four stills at t0, t0 + 1, t0 + 2, t0 + 3 s (clipped to the walk) named ``fig3_*`` or ``fig5_*``."""
    from wpgen.robot import load_robot
    from wpgen.sim.render import render_stills

    t0, turning = snapshot_start(run)
    end = float(sim.frame["t"].iloc[-1])
    t0 = min(t0, max(0.0, end - 3.0))
    times = [round(t0 + k, 2) for k in range(4)]
    prefix = f"{'fig5' if turning else 'fig3'}_{run.label}_{sim.mode}"
    paths = render_stills(load_robot(run.scenario.robot), sim.frame, times, folder, prefix, size=STILL_SIZE)
    for path in paths:
        _to_palette(path)
    what = "turning right" if turning else "walking straight"
    return [Figure(p.stem, f"t = {t:g} s", f"{run.label}, {sim.mode} control, {what}: t0 + {k} s.", kind="still")
            for k, (t, p) in enumerate(zip(times, paths))]


def video(run: Run, sim: Simulation, folder: Path, seconds: float = VIDEO_SECONDS, fps: int = VIDEO_FPS) -> Figure:
    """An MP4 of `seconds` of the walk from the first still's time, at `fps` frames per second."""
    from wpgen.robot import load_robot
    from wpgen.sim.render import render_video

    t0, turning = snapshot_start(run)
    frame = sim.frame
    window = frame[(frame["t"] >= t0 - 1e-9) & (frame["t"] <= t0 + seconds + 1e-9)].copy()
    window["t"] = window["t"] - window["t"].iloc[0]
    stem = f"video_{run.label}_{sim.mode}"
    render_video(load_robot(run.scenario.robot), window.reset_index(drop=True), folder / f"{stem}.mp4", fps=fps)
    return Figure(stem, f"{run.label}, {sim.mode} control (video)",
                  f"{seconds:g} s of the walk from t = {t0:g} s, {fps} frames per second, tracking camera.", kind="video")


__all__ = ["STILL_SIZE", "VIDEO_FPS", "VIDEO_SECONDS", "snapshot_start", "stills", "video"]
