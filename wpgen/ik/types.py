"""Typed output of the whole-body inverse kinematics."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass(frozen=True, eq=False)
class JointTrajectory:
    """Base pose and joint angles at every control sample.

    Attributes:
        t: (N,) [s].
        base_position: (N, 3) root link origin, world [m].
        base_quat_wxyz: (N, 4) root link orientation, world, (w, x, y, z).
        q: (N, n_joints) joint angles [rad], in ``joints`` order.
        joints: Joint names.
        residuals: Per-sample task errors, each (N,): "com", "lfoot", "rfoot" (positions) [m],
            "lfoot_orientation", "rfoot_orientation" (whole rotation, yaw included), "chest" (soft task) [rad].
        stats: Iterations, solver figures for meta.json: "max" and "p95" of each residual,
            "iterations", "joint_limit_margin_min" [rad], "joint_speed_max" [rad/s] (see wpgen.ik.trajectory).
    """

    t: np.ndarray
    base_position: np.ndarray
    base_quat_wxyz: np.ndarray
    q: np.ndarray
    joints: tuple[str, ...]
    residuals: dict[str, np.ndarray] = field(default_factory=dict)
    stats: dict[str, Any] = field(default_factory=dict)
