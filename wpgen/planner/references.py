"""What the unicycle follows: the desired point F* of each reference kind (CONTRACT.md, paper IV-B).

- ``joystick``: axes (x, y) in [-1, 1], at rest before the first keyframe, linear between keyframes
  and held after the last.
  F* = F + R(theta) (x, y) joystick_reach. Online, a replan at time t knows only the value at t
  and holds it over its horizon (the future of a joystick is unknown).
- ``waypoints``: a world-frame trajectory of F*, linear between points and held after the last
  (and before the first). It is a known path, so a replan uses its future over the horizon.
- ``steps``: a fixed footstep list, planned without the unicycle (see fixed_steps.py).

The planner reads only attributes of the reference object (``kind``, ``keyframes[i].t/x/y``,
``points[i].t/x/y``, ``count/length/duration/double_support/turn``), so any object with them works.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from wpgen.errors import InputError

REFERENCE_KINDS = ("joystick", "waypoints", "steps")


@dataclass(frozen=True)
class Keyframe:
    """Joystick axes x, y [-] in [-1, 1] at time t [s] (the planner's own type; scenario files give the same)."""

    t: float
    x: float
    y: float


@dataclass(frozen=True)
class Joystick:
    """A joystick reference built in code (benchmarks, tests): keyframes strictly increasing in t."""

    keyframes: tuple[Keyframe, ...]
    kind: Literal["joystick"] = "joystick"


def reference_kind(reference: Any) -> str:
    """The kind of a reference object, refusing unknown ones with :class:`InputError`."""
    kind = getattr(reference, "kind", None)
    if kind not in REFERENCE_KINDS:
        raise InputError(f"planner: unknown reference kind {kind!r}; expected one of: {', '.join(REFERENCE_KINDS)}")
    return str(kind)


def joystick_axes(reference: Any, t: float) -> tuple[float, float]:
    """Joystick axes (x, y) [-] at time t [s]: at rest (0, 0) before the first keyframe, linear between
    keyframes, held after the last (a joystick nobody touches yet is at rest)."""
    times = [float(f.t) for f in reference.keyframes]
    if t < times[0] - 1e-9:
        return 0.0, 0.0
    return (
        float(np.interp(t, times, [float(f.x) for f in reference.keyframes])),
        float(np.interp(t, times, [float(f.y) for f in reference.keyframes])),
    )


def waypoint_path(reference: Any, t: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """F* and its rate at sample times t, for a waypoints reference.

    Args:
        reference: Object with ``points[i].t/x/y``, strictly increasing in t.
        t: (n,) sample times [s].
        dt: Sample period [s].

    Returns:
        (n, 2) F* [m] and (n, 2) x_F*' [m/s], the latter as the change of F* over the next sample
        (the slope of the path between points, zero after the last; bounded even where points are
        closer than a sample, i.e. where F* jumps).
    """
    times = np.array([float(p.t) for p in reference.points])
    xy = np.array([[float(p.x), float(p.y)] for p in reference.points])

    def at(when: np.ndarray) -> np.ndarray:
        return np.column_stack((np.interp(when, times, xy[:, 0]), np.interp(when, times, xy[:, 1])))

    point = at(t)
    return point, (at(t + dt) - point) / dt


__all__ = ["REFERENCE_KINDS", "Joystick", "Keyframe", "joystick_axes", "reference_kind", "waypoint_path"]
