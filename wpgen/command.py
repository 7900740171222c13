"""What a plant accepts from a controller (the other side of :mod:`wpgen.observation`).

A plant drives one actuator set and reads the field of a command it needs: position actuators the joint
set-points ``q``, motors the joint torques ``tau``. The controllers' commands
(:class:`wpgen.control.base.PositionCommand`, :class:`wpgen.control.torque_types.TorqueCommand`) carry them;
no plant imports a controller.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np


class SetPoints(Protocol):
    """Joint-position set-points: the servos move from the previously applied ones to these over one period."""

    @property
    def q(self) -> np.ndarray:
        """(23,) joint angles [rad], ``robot.joints`` order."""


class Torques(Protocol):
    """Joint torques, held (zero-order hold) over one period."""

    @property
    def tau(self) -> np.ndarray:
        """(23,) joint torques [N m], ``robot.joints`` order."""


__all__ = ["SetPoints", "Torques"]
