"""Yaw arithmetic on the circle: the one place where the planner compares two yaws [rad].

Yaws in the planner and in its outputs are continuous (they follow the unicycle heading, which
is integrated, never wrapped), but yaws that come from outside (measured feet, a simulator)
are usually wrapped to (-pi, pi]. Every difference of two yaws therefore goes through
:func:`yaw_difference`, and measured yaws are brought onto the plan's branch by
:func:`unwrap_near` before they are used, so the outputs stay continuous.
"""

from __future__ import annotations

import math
from typing import overload

import numpy as np


@overload
def yaw_difference(a: float, b: float) -> float: ...
@overload
def yaw_difference(a: np.ndarray, b: float | np.ndarray) -> np.ndarray: ...
@overload
def yaw_difference(a: float, b: np.ndarray) -> np.ndarray: ...
def yaw_difference(a: float | np.ndarray, b: float | np.ndarray) -> float | np.ndarray:
    """The shortest rotation from yaw b to yaw a, a - b wrapped to [-pi, pi] [rad] (scalars or arrays).

    A difference already in [-pi, pi] is returned exactly (no round-off from the wrap).
    """
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        raw = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
        return np.where(np.abs(raw) <= math.pi, raw, np.mod(raw + math.pi, 2.0 * math.pi) - math.pi)
    raw = float(a) - float(b)
    return raw if abs(raw) <= math.pi else (raw + math.pi) % (2.0 * math.pi) - math.pi


def unwrap_near(yaw: float, reference: float) -> float:
    """The angle equal to `yaw` modulo 2 pi that is nearest to `reference` [rad] (`yaw` itself when within pi)."""
    return float(yaw) if abs(float(yaw) - float(reference)) <= math.pi else float(reference) + yaw_difference(yaw, reference)


def mean_yaw(yaw_a: float, yaw_b: float) -> float:
    """Mid-angle of two yaws [rad], along the shorter arc (on the branch of `yaw_a`).

    The half difference is always wrapped (unlike :func:`yaw_difference`, exact within [-pi, pi]): the IK's
    chest and nominal yaw, hence the planned joints, are kept to the last bit.
    """
    delta = (yaw_b - yaw_a + math.pi) % (2.0 * math.pi) - math.pi
    return yaw_a + 0.5 * delta


__all__ = ["mean_yaw", "unwrap_near", "yaw_difference"]
