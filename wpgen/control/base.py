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

    @property
    def q_ref(self) -> np.ndarray:
        """(23,) the joint reference this command logs (``q_ref_*`` columns): the set-points themselves [rad]."""
        return self.q


class Controller(Protocol):
    """A whole-body controller: starts the robot, then commands it every control tick.

    The loop (:mod:`wpgen.loop.closed_loop`) calls the same methods whatever the mode: every 10 ms tick one
    :meth:`command` for the next sample, then ``substeps - 1`` :meth:`inner` commands on the same references
    (a torque QP faster than the references), each acting for ``period`` [s]. A command carries what the log
    records: ``q_ref`` (23,) [rad], ``com_target`` (3,) [m] and ``status``; the plant reads its ``q``
    (set-points) or ``tau`` (torques) by its own actuators (:mod:`wpgen.command`).
    """

    mode: str
    """"position" or "torque": the actuator set it drives."""

    period: float
    """How long each command acts [s]: the 10 ms tick divided by ``substeps``."""

    substeps: int
    """Commands per 10 ms tick (>= 1)."""

    foot_motion: bool
    """It needs the planned soles' velocities and accelerations (``BodyReferences.lfoot_motion``), and the planner
    replans its steps from the state's feet (paper III-A end, Fig. 8)."""

    ik: Any
    """Its whole-body IK (:class:`~wpgen.ik.whole_body.WholeBodyIk`: position mode's set-points, torque mode's
    posture reference); its configuration is the reference motion (the push recovery's reference momentum)."""

    leads_delay: bool
    """With a measurement-to-actuation delay of d ticks, its commands target the sample they act on (k + 1 + d)
    rather than k + 1 (``controller.delay_compensation``): true for set-points that are mostly the plan's
    feed-forward; false for torques computed from the state of sample k."""

    def start(self, refs: BodyReferences) -> Any:
        """The command that holds the robot at the references of sample 0 (its initial configuration)."""

    def hold(self, refs: BodyReferences, state: Any) -> Any:
        """The command that keeps the robot standing on `refs` while it settles before t = 0."""

    def command(self, refs_next: BodyReferences, refs_now: BodyReferences, state: Any, timings: Any = None) -> Any:
        """The command that moves the robot from the state (at refs_now.t) to refs_next."""

    def inner(self, refs_now: BodyReferences, state: Any, timings: Any = None) -> Any:
        """A command between two ticks, on the references of the tick and a newer state."""

    def stats(self) -> dict[str, Any]:
        """Counters for the simulation's JSON (fallbacks, retries)."""

    def metrics(self) -> dict[str, Any]:
        """The controller's own entries of the simulation's ``metrics``."""


__all__ = ["Controller", "PositionCommand"]
