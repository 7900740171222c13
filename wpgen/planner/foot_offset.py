"""Eq. 14: where a sole stands relative to the unicycle, the one place this offset is written.

A foot placed by the unicycle at pose (x, theta) stands at ``x + R(theta) [0, l]`` with yaw theta,
where the lateral offset l is +m for the left foot and -m for the right, m = nominal_width / 2
(the unicycle's origin is the midpoint of the feet, its x axis the walking direction).
"""

from __future__ import annotations

import math
from typing import TypeVar

import numpy as np

from wpgen.planner.types import Foot

Angle = TypeVar("Angle", float, np.ndarray)


def lateral_offset(foot: Foot, width: float) -> float:
    """l of eq. 14 [m]: +width/2 for the left foot, -width/2 for the right (unicycle frame, y to the left)."""
    return width / 2.0 if foot == "left" else -width / 2.0


def foot_offset(theta: Angle, lateral: float) -> tuple[Angle, Angle]:
    """R(theta) [0, lateral] of eq. 14, world frame [m]: (dx, dy), for a scalar or an array of headings [rad]."""
    if isinstance(theta, np.ndarray):
        return -lateral * np.sin(theta), lateral * np.cos(theta)
    return -lateral * math.sin(theta), lateral * math.cos(theta)


__all__ = ["foot_offset", "lateral_offset"]
