"""The momentum correction's ZMP shift in a closed loop, from the loop's own plan (issues 13, 16).

Offline (:mod:`wpgen.dynamics.correction`) a planning pass gives the next pass the whole-body minus
table-cart ZMP shift per absolute sample. A closed loop replans (from measured feet in torque
mode), so the step timing it walks is not the offline plan's, and a shift read by absolute sample
goes out of step with the walk: the swing's spike lands in a double support. Here the shift is
computed the same way for the plan in force: at every replan (merge point) the loop's new plan is
previewed over the window the MPC will read before the next replan (the next merge point plus the
MPC horizon) - the CoM by a plain table-cart MPC from the loop's MPC state, the joints by the
whole-body IK from the feet and that CoM, continued from the configuration of the previous window -
and s = p_wb - p_tc of that preview replaces the shift from the window's first sample on.

Cost: one IK solve and one MPC tick per previewed sample, at replans only (about the walk's
length again plus one MPC horizon per step); timed as ``"momentum"``.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from wpgen.dynamics.whole_body_zmp import whole_body_zmp
from wpgen.errors import InfeasibleError
from wpgen.ik.types import JointTrajectory
from wpgen.ik.whole_body import WholeBodyIk
from wpgen.mpc.zmp_mpc import ZmpMpc
from wpgen.params import DT
from wpgen.planner.types import PlanSegment
from wpgen.robot import Robot
from wpgen.timing import Timings

HISTORY = 4
"""Samples before a window that its IK re-solves on the CoM the loop reached (the finite differences of the
whole-body ZMP reach two samples back, velocities and accelerations each one)."""


class PlanZmpShift:
    """Whole-body minus table-cart ZMP [m] of the loop's plan, per absolute sample, refreshed at each replan.

    Args:
        robot: The robot.
        params: Stage parameters ({"mpc": MpcParams, "ik": IkParams, ...}).
        n: Samples of the walk.
        dt: Control period [s].
        timings: Receives ``"momentum"`` [s] per refresh.

    Attributes:
        shift: (n, 2) the shift the MPC reads, by absolute sample (zero until a window covers it).
        applied: (n, 2) the shift of sample k+1 when tick k ran (the first sample it previewed).
        windows: (first, last) sample of every refresh.
        ik_failures: Refreshes cut short by an IK target out of reach (the rest keeps the previous values).
    """

    def __init__(self, robot: Robot, params: dict[str, Any], n: int, *, dt: float = DT,
                 timings: Timings | None = None) -> None:
        self.robot = robot
        self.dt = dt
        self.n = n
        self.timings = timings
        mpc = params["mpc"]
        self.preview = mpc.horizon_samples
        self.com_height = mpc.com_height
        self.mpc = ZmpMpc(mpc, robot.soles, dt=dt)  # no shift: the table-cart CoM the plan asks for
        self.ik = WholeBodyIk(robot, params["ik"], dt=dt)
        self.shift = np.zeros((n, 2))
        self.applied = np.zeros((n, 2))
        self.windows: list[tuple[int, int]] = []
        self.ik_failures = 0
        nq = self.ik.wrapper.model.nq
        self._q = np.full((n, nq), np.nan)  # IK configurations of the latest windows
        self._feet = np.full((n, 2, 4), np.nan)  # the sole poses they were solved for
        self._com = np.full((n, 2), np.nan)  # the CoM the loop's MPC reached at each sample

    def record(self, k: int, chi: np.ndarray) -> None:
        """Note the loop's MPC state (3, 2) at sample k, and the shift its tick k - 1 used for sample k."""
        if k < self.n:
            self._com[k] = chi[0]
            self.applied[k] = self.shift[k]

    def refresh(self, segment: PlanSegment, chi: np.ndarray, next_merge_k: int | None) -> None:
        """Recompute the shift from the first sample of `segment` (a new plan) on.

        Args:
            segment: The plan that took over; its first sample is the current one.
            chi: The loop's MPC state (3, 2) at that sample.
            next_merge_k: Its next merge point (None: it runs to the end).
        """
        started = time.perf_counter()
        schedule = segment.schedule
        k0 = round(segment.t_merge / self.dt)
        last = min(k0 + len(schedule) - 1, self.n - 1, (self.n if next_merge_k is None else next_merge_k) + self.preview)
        com = self._preview_com(segment, chi, k0, last)
        zmp_tc = self.mpc.model.zmp(com)
        feet = np.stack([schedule.lfoot[: last - k0 + 1], schedule.rfoot[: last - k0 + 1]], axis=1)
        first, q = self._joints(feet, com[:, 0], k0)
        if len(q) - (k0 - first) >= 3:
            end = first + len(q)
            joints = JointTrajectory(np.arange(first, end) * self.dt, q[:, :3], q[:, [6, 3, 4, 5]],
                                     q[:, self.ik.joint_indices], self.robot.joints)
            zmp_wb = whole_body_zmp(self.robot, joints)[k0 - first :]
            self.shift[k0:end] = zmp_wb - zmp_tc[: end - k0]
            self._q[first:end] = q
            self._feet[k0:end] = feet[: end - k0]
        self.windows.append((k0, last))
        if self.timings is not None:
            self.timings.add("momentum", time.perf_counter() - started)

    def _preview_com(self, segment: PlanSegment, chi: np.ndarray, k0: int, last: int) -> np.ndarray:
        """(L, 3, 2) MPC states chi_k0 ... chi_last of a plain table-cart MPC previewing `segment` from chi."""
        mpc = self.mpc
        mpc.start(k0 * self.dt, chi[0])
        mpc.state = np.array(chi, float)
        states = [mpc.state.copy()]
        for k in range(k0, last):
            try:
                states.append(mpc.tick(k * self.dt, segment).copy())
            except InfeasibleError:  # the plain preview lost balance: hold its last state
                states.append(states[-1])
        return np.asarray(states)

    def _joints(self, feet: np.ndarray, com: np.ndarray, k0: int) -> tuple[int, np.ndarray]:
        """(first sample, (L, nq) IK configurations from it): the window's feet (L, 2, 4) and CoM (L, 2) from k0 on.

        After the first window the IK re-solves the ``HISTORY`` samples before k0 on the CoM the loop really reached
        (from the configuration before them), with the feet moved as the new plan moved them (measured feet), so
        that the joints, hence their finite differences, run smoothly into the new window whatever the previous
        preview predicted.
        """
        ik = self.ik
        first = max(k0 - HISTORY, 0)
        known = np.isfinite(self._feet[first : k0 + 1]).all() and np.isfinite(self._com[first:k0]).all()
        if not known or (first > 0 and not np.isfinite(self._q[first - 1]).all()):
            first = k0
        # a replan from measured feet moves the (standing) feet: the history stands where the new plan starts
        moved = self._feet[first:k0] + (feet[0] - self._feet[k0]) if first < k0 else self._feet[first:k0]
        targets = [(moved[j, 0], moved[j, 1], self._com[first + j]) for j in range(k0 - first)]
        targets += [(feet[i, 0], feet[i, 1], com[i]) for i in range(len(feet))]
        restart = first > 0 and np.all(np.isfinite(self._q[first - 1]))
        ik.reset(targets[0][0], targets[0][1])
        if restart:
            ik.wrapper.state.q = self._q[first - 1].copy()
            ik.wrapper.update_kinematics()
        out = np.empty((len(targets), ik.wrapper.model.nq))
        for i, (lfoot, rfoot, c) in enumerate(targets):
            try:
                ik.solve(lfoot, rfoot, np.array([c[0], c[1], self.com_height]), (first + i) * self.dt,
                         settle=i == 0 and not restart, diagnose=False)
            except InfeasibleError:
                self.ik_failures += 1
                return first, out[:i]
            out[i] = ik.state_q()
        return first, out


__all__ = ["PlanZmpShift"]
