"""Joint-position control through the whole-body IK (paper III-B, experiments IV-A and IV-B).

Every tick the IK (:class:`~wpgen.ik.WholeBodyIk`, warm-started from its previous sample) turns
the next sample's CoM target and sole poses into joint set-points for the position servos. The
CoM target is the MPC's, corrected by :class:`~wpgen.control.feedback.ComFeedback`. When the
corrected target is out of the IK's reach (joint position or speed limits) the IK retries the
MPC's own CoM, then holds the last command; both are counted. Closed loop, the feet standing on the
ground are targeted where they are measured (:meth:`PositionController.feet_targets`). With
``controller.foot_damping`` the ankle set-points of the IK's solution yield to each stance foot's measured CoP
(:class:`~wpgen.control.foot_damping.FootDamping`).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections import Counter
from typing import Any

import numpy as np

from wpgen.architecture import BodyReferences
from wpgen.control.base import PositionCommand
from wpgen.control.feedback import ComFeedback
from wpgen.control.foot_damping import FootDamping, FootDampingGains
from wpgen.control.state import RobotState
from wpgen.ik.whole_body import TaskErrors, UnreachableTargetError, WholeBodyIk
from wpgen.params import DT, IkParams
from wpgen.planner.angles import yaw_difference
from wpgen.robot import Robot
from wpgen.timing import Timings

STANCE_OFFSET_DECAY = 0.1
"""Time constant [s] with which a lifted foot's offset to its plan fades during the swing."""

PLANAR = np.array([0, 1, 3])
"""x, y and yaw of a sole pose (x, y, z, yaw): what a stance offset corrects."""


class PositionController:
    """IK + CoM feedback, commanding MuJoCo's position actuators.

    Args:
        robot: The robot.
        ik_params: IK parameters.
        feedback: How the CoM loop is closed.
        dt: Control period [s].
        foot_damping: Gains of the ankle admittance on the measured CoPs (None: off, the IK's set-points as they are).
    """

    mode = "position"
    substeps = 1
    foot_motion = False
    leads_delay = True

    def __init__(self, robot: Robot, ik_params: IkParams, feedback: ComFeedback, dt: float = DT,
                 foot_damping: FootDampingGains | None = None) -> None:
        self.period = dt
        self.ik = WholeBodyIk(robot, ik_params, dt=dt)
        self.feedback = feedback
        self._counts: Counter[str] = Counter()
        self._last: PositionCommand | None = None
        self.errors: list[TaskErrors] = []
        self.first_fallback_t: float | None = None
        self._stance_offset = {"left": np.zeros(3), "right": np.zeros(3)}
        self._offset_decay = math.exp(-dt / STANCE_OFFSET_DECAY)
        self.foot_damping = FootDamping(robot, foot_damping, dt) if foot_damping is not None else None

    def _command(self, com_target: np.ndarray, status: str) -> PositionCommand:
        base_position, base_quat_wxyz, q = self.ik.configuration()
        return PositionCommand(q, base_position, base_quat_wxyz, np.asarray(com_target, float), status)

    def start(self, refs: BodyReferences) -> PositionCommand:
        """Settle the IK at sample 0 from the nominal posture (the robot's initial configuration)."""
        self.ik.reset(refs.lfoot, refs.rfoot)
        self.errors.append(self.ik.solve(refs.lfoot, refs.rfoot, refs.com, refs.t, settle=True))
        self._last = self._command(refs.com, "ok")
        return self._last

    def feet_targets(self, refs_next: BodyReferences, measured: RobotState | None) -> tuple[np.ndarray, np.ndarray]:
        """Sole targets of the IK: the planned poses, or, closed loop, the measured poses of the feet that stand.

        The IK's world is then the robot's (a foot on the ground is where it is, not where it was planned
        to land), so the swing foot's planned landing is reached in the world and a per-step shortfall does
        not accumulate into drift. A foot lifting off starts from its measured pose: its offset to the plan
        fades out during the swing (time constant STANCE_OFFSET_DECAY).
        """
        targets = []
        for foot, planned, contact in (("left", refs_next.lfoot, refs_next.lfoot_contact),
                                       ("right", refs_next.rfoot, refs_next.rfoot_contact)):
            planned = np.asarray(planned, float)
            if measured is None or self.feedback.kind == "none":
                targets.append(planned)
                continue
            pose = measured.lfoot if foot == "left" else measured.rfoot
            if contact and measured.contacts[foot].loaded:
                offset = np.array([pose[0] - planned[0], pose[1] - planned[1], yaw_difference(pose[3], planned[3])])
                self._stance_offset[foot] = offset
            else:
                offset = self._stance_offset[foot] * self._offset_decay
                self._stance_offset[foot] = offset
            target = planned.copy()
            target[PLANAR] += offset
            targets.append(target)
        return targets[0], targets[1]

    def hold(self, refs: BodyReferences, state: RobotState) -> PositionCommand:
        """The set-points of :meth:`start` (the servos hold the initial configuration while the robot settles)."""
        assert self._last is not None
        return self._last

    def inner(self, refs_now: BodyReferences, state: RobotState, timings: Timings | None = None) -> PositionCommand:
        """The last set-points (one command per tick: ``substeps`` is 1)."""
        assert self._last is not None
        return self._last

    def command(self, refs_next: BodyReferences, refs_now: BodyReferences, measured: RobotState | None,
                timings: Timings | None = None) -> PositionCommand:
        """Joint set-points for sample refs_next.k given the state measured at refs_now.t (times "ik")."""
        started = time.perf_counter()
        command = self._solve(refs_next, refs_now, measured)
        if timings is not None:
            timings.add("ik", time.perf_counter() - started)
        return command

    def _solve(self, refs_next: BodyReferences, refs_now: BodyReferences, measured: RobotState | None) -> PositionCommand:
        if measured is None:
            target = refs_next.com
        else:
            target = self.feedback.ik_target(refs_next.com, refs_now.com, refs_now.com_vel, measured.com, measured.com_vel)
        lfoot, rfoot = self.feet_targets(refs_next, measured)
        if self.foot_damping is not None and measured is not None:
            self.foot_damping.update(refs_now, measured)
        attempts = [(target, "ok")]
        if measured is not None and self.feedback.kind == "ik":
            attempts.append((refs_next.com, "uncorrected"))
        for com_target, status in attempts:
            try:
                self.errors.append(self.ik.solve(lfoot, rfoot, com_target, refs_next.t, diagnose=False))
            except UnreachableTargetError:
                continue
            self._counts[status] += 1
            if status != "ok" and self.first_fallback_t is None:
                self.first_fallback_t = refs_next.t
            self._last = self._command(com_target, status)
            if self.foot_damping is not None:
                self._last = dataclasses.replace(self._last, q=self.foot_damping.apply(self._last.q))
            return self._last
        self._counts["held"] += 1
        if self.first_fallback_t is None:
            self.first_fallback_t = refs_next.t
        assert self._last is not None
        self._last = PositionCommand(self._last.q, self._last.base_position, self._last.base_quat_wxyz,
                                     self._last.com_target, "held")
        return self._last

    def metrics(self) -> dict[str, Any]:
        """None of its own."""
        return {}

    def stats(self) -> dict[str, Any]:
        """Ticks solved with the corrected target, retried without it, and held (and the foot damping's, when on)."""
        extra = {"foot_damping": self.foot_damping.stats()} if self.foot_damping is not None else {}
        return {
            "ticks": dict(self._counts),
            "ik_retried_uncorrected": int(self._counts.get("uncorrected", 0)),
            "ik_held_last_command": int(self._counts.get("held", 0)),
            "first_fallback_t": self.first_fallback_t,
            **extra,
        }


__all__ = ["PositionController"]
