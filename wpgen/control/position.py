"""Joint-position control through the whole-body IK (paper III-B, experiments IV-A and IV-B).

Every tick the IK (:class:`~wpgen.ik.WholeBodyIk`, warm-started from its previous sample) turns
the next sample's CoM target and sole poses into joint set-points for the position servos. The
CoM target is the MPC's, corrected by :class:`~wpgen.control.feedback.ComFeedback`. When the
corrected target is out of the IK's reach (joint position or speed limits) the IK retries the
MPC's own CoM, then holds the last command; both are counted.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

import numpy as np

from wpgen.architecture import BodyReferences
from wpgen.control.base import PositionCommand
from wpgen.control.feedback import ComFeedback
from wpgen.ik.whole_body import TaskErrors, UnreachableTargetError, WholeBodyIk
from wpgen.params import DT, IkParams
from wpgen.robot import Robot


class PositionController:
    """IK + CoM feedback, commanding MuJoCo's position actuators.

    Args:
        robot: The robot.
        ik_params: IK parameters.
        feedback: How the CoM loop is closed.
        dt: Control period [s].
    """

    mode = "position"

    def __init__(self, robot: Robot, ik_params: IkParams, feedback: ComFeedback, dt: float = DT) -> None:
        self.ik = WholeBodyIk(robot, ik_params, dt=dt)
        self.feedback = feedback
        self._counts: Counter[str] = Counter()
        self._last: PositionCommand | None = None
        self.errors: list[TaskErrors] = []
        self.first_fallback_t: float | None = None

    def _command(self, com_target: np.ndarray, status: str) -> PositionCommand:
        base_position, base_quat_wxyz, q = self.ik.configuration()
        return PositionCommand(q, base_position, base_quat_wxyz, np.asarray(com_target, float), status)

    def start(self, refs: BodyReferences) -> PositionCommand:
        """Settle the IK at sample 0 from the nominal posture (the robot's initial configuration)."""
        self.ik.reset(refs.lfoot, refs.rfoot)
        self.errors.append(self.ik.solve(refs.lfoot, refs.rfoot, refs.com, refs.t, settle=True))
        self._last = self._command(refs.com, "ok")
        return self._last

    def command(self, refs_next: BodyReferences, refs_now: BodyReferences, measured: Any) -> PositionCommand:
        """Joint set-points for sample refs_next.k given the state measured at refs_now.t."""
        if measured is None:
            target = refs_next.com
        else:
            target = self.feedback.ik_target(refs_next.com, refs_now.com, refs_now.com_vel, measured.com, measured.com_vel)
        attempts = [(target, "ok")]
        if measured is not None and self.feedback.kind == "ik":
            attempts.append((refs_next.com, "uncorrected"))
        for com_target, status in attempts:
            try:
                self.errors.append(self.ik.solve(refs_next.lfoot, refs_next.rfoot, com_target, refs_next.t,
                                                 diagnose=False))
            except UnreachableTargetError:
                continue
            self._counts[status] += 1
            if status != "ok" and self.first_fallback_t is None:
                self.first_fallback_t = refs_next.t
            self._last = self._command(com_target, status)
            return self._last
        self._counts["held"] += 1
        if self.first_fallback_t is None:
            self.first_fallback_t = refs_next.t
        assert self._last is not None
        self._last = PositionCommand(self._last.q, self._last.base_position, self._last.base_quat_wxyz,
                                     self._last.com_target, "held")
        return self._last

    def stats(self) -> dict[str, Any]:
        """Ticks solved with the corrected target, retried without it, and held."""
        return {
            "ticks": dict(self._counts),
            "ik_retried_uncorrected": int(self._counts.get("uncorrected", 0)),
            "ik_held_last_command": int(self._counts.get("held", 0)),
            "first_fallback_t": self.first_fallback_t,
        }


__all__ = ["PositionController"]
