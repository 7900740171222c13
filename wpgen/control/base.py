"""The interface every whole-body controller offers the simulation loop (as upkie's backends do)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from wpgen.architecture import BodyReferences


@dataclass(frozen=True)
class PositionCommand:
    """Joint-position set-points of one sample, from the whole-body IK.

    Attributes:
        q: (23,) joint angles [rad] in ``robot.joints`` order.
        base_position: (3,) [m] and base_quat_wxyz: (4,): the IK's base pose (for logs and the start).
        com_target: (3,) CoM target the IK was given [m] (the MPC's CoM plus any feedback correction).
        status: "ok"; "uncorrected" (the corrected target was out of reach, the MPC's CoM was used);
            "held" (neither was reachable: the last command is repeated).
    """

    q: np.ndarray
    base_position: np.ndarray
    base_quat_wxyz: np.ndarray
    com_target: np.ndarray
    status: str = "ok"


class Controller(Protocol):
    """A whole-body controller: starts the robot, then commands it every control tick."""

    mode: str
    """"position" or "torque": the MuJoCo actuator set it drives."""

    def start(self, refs: BodyReferences) -> Any:
        """The command that holds the robot at the references of sample 0 (its initial configuration)."""

    def command(self, refs_next: BodyReferences, refs_now: BodyReferences, measured: Any) -> Any:
        """The command that moves the robot from the measured state (at refs_now.t) to refs_next."""

    def stats(self) -> dict[str, Any]:
        """Counters for the simulation's JSON (fallbacks, retries)."""


__all__ = ["Controller", "PositionCommand"]
