"""The architecture of paper Fig. 4 as one steppable loop: planner, MPC, references for the body.

Every 10 ms tick k:

1. the ZMP MPC (eq. 19) solves from its state at t_k, previewing the plan active at t_k,
   and advances to chi_{k+1};
2. the receding-horizon planner replans if t_{k+1} is a merge point (III-A), from the plan
   or from measured feet;
3. the references of sample k+1 (CoM from the MPC, soles, contacts and load from the
   active plan) go to a whole-body controller: the IK (``wpgen plan``, position control)
   or the torque QP.

With ``planner.step_adjustment`` (issue 19), before step 1 the DCM of the measured CoM is compared with the
plan's (the MPC's predicted state); beyond ``step_adjustment_threshold`` during a swing, the swing's foothold
and impact are moved to capture it (:class:`~wpgen.planner.step_adjustment.StepAdjuster`, Khadiv et al. 2020)
and the planner replaces its plan from the next sample (:meth:`~wpgen.planner.stepper.RecedingPlanner.adjust`),
so the MPC previews the new support polygons and the body follows the retargeted swing foot; during the
recovery the MPC solves from the measured CoM in torque control (:class:`~wpgen.planner.recovery.PushRecovery`),
and with ``step_adjustment_sole_margin`` the MPC's support polygons and the torque QP's CoP bounds keep that
margin to the soles' edges instead of ``mpc.zmp_margin`` / ``controller.torque_cop_margin`` (a push towards the
stance foot's side, which no step of the swing foot can follow, is balanced on that foot's edge).

``wpgen plan`` is this loop with no plant: the measured state is the predicted one, so the
IK's output *is* the plan. ``wpgen simulate`` runs the same loop with MuJoCo measuring.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from wpgen.mpc.horizon import PreviewWindows
from wpgen.mpc.zmp_mpc import ZmpMpc
from wpgen.params import DT
from wpgen.planner.recovery import PushRecovery
from wpgen.planner.step_adjustment import StepAdjuster
from wpgen.planner.stepper import RecedingPlanner
from wpgen.planner.types import ContactSchedule, WalkPlan
from wpgen.robot import Robot
from wpgen.timing import Timings

if TYPE_CHECKING:
    from wpgen.dynamics.loop_shift import PlanZmpShift


@dataclass(frozen=True)
class BodyReferences:
    """What the planner and the MPC ask of the whole body at one sample (world frame).

    Attributes:
        k: Sample index; t: its time [s].
        com, com_vel, com_acc: (3,) CoM from the MPC [m, m/s, m/s^2] (z at the table-cart height).
        lfoot, rfoot: (4,) planned sole poses (x, y, z, yaw) [m, m, m, rad].
        lfoot_contact, rfoot_contact: The plan puts the foot on the ground.
        left_load: Share of the weight on the left foot [0, 1].
        lfoot_motion, rfoot_motion: (velocity (6,), acceleration (6,)) of the planned soles, world, linear then
            angular [m/s, rad/s, m/s^2, rad/s^2], by central differences of the plan (None unless asked for).
        sole_margin: Distance [m] the torque QP keeps the CoP inside the soles at this sample (None: its own
            ``controller.torque_cop_margin``); ``planner.step_adjustment_sole_margin`` while a push recovery lasts.
    """

    k: int
    t: float
    com: np.ndarray
    com_vel: np.ndarray
    com_acc: np.ndarray
    lfoot: np.ndarray
    rfoot: np.ndarray
    lfoot_contact: bool
    rfoot_contact: bool
    left_load: float
    lfoot_motion: tuple[np.ndarray, np.ndarray] | None = None
    rfoot_motion: tuple[np.ndarray, np.ndarray] | None = None
    sole_margin: float | None = None


def sole_derivatives(poses: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(velocity (L, 6), acceleration (L, 6)) of flat sole poses (L, 4) (x, y, z, yaw), world, linear then angular.

    Central differences: v_i = (p_{i+1} - p_{i-1}) / (2 dt), a_i = (p_{i+1} - 2 p_i + p_{i-1}) / dt^2; at the ends
    a one-sided velocity and no acceleration. Yaws are unwrapped first (a plan's yaws are continuous already).
    """
    poses = np.asarray(poses, float)
    n = len(poses)
    velocity, acceleration = np.zeros((n, 6)), np.zeros((n, 6))
    if n < 2:
        return velocity, acceleration
    flat = poses.copy()
    flat[:, 3] = np.unwrap(poses[:, 3])
    v, a = np.zeros((n, 4)), np.zeros((n, 4))
    v[0], v[-1] = (flat[1] - flat[0]) / dt, (flat[-1] - flat[-2]) / dt
    v[1:-1] = (flat[2:] - flat[:-2]) / (2 * dt)
    a[1:-1] = (flat[2:] - 2.0 * flat[1:-1] + flat[:-2]) / dt**2
    velocity[:, :3], velocity[:, 5] = v[:, :3], v[:, 3]
    acceleration[:, :3], acceleration[:, 5] = a[:, :3], a[:, 3]
    return velocity, acceleration


def sole_motion(poses: np.ndarray, i: int, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(velocity (6,), acceleration (6,)) of flat sole poses (L, 4) at row i (:func:`sole_derivatives`).

    An interior row whose yaws need no unwrapping takes :func:`sole_derivatives`' central differences directly, the
    same operations on the same numbers (0.05 ms a foot for the general path, once per foot and torque tick).
    """
    lo, hi = max(i - 1, 0), min(i + 1, len(poses) - 1)
    window = np.asarray(poses[lo : hi + 1], float)
    if len(window) == 3:
        before, now, after = window.tolist()
        if abs(now[3] - before[3]) < math.pi and abs(after[3] - now[3]) < math.pi:
            v = [(after[j] - before[j]) / (2 * dt) for j in range(4)]
            a = [(after[j] - 2.0 * now[j] + before[j]) / dt**2 for j in range(4)]
            return (np.array([v[0], v[1], v[2], 0.0, 0.0, v[3]]), np.array([a[0], a[1], a[2], 0.0, 0.0, a[3]]))
    velocity_rows, acceleration_rows = sole_derivatives(window, dt)
    return velocity_rows[i - lo], acceleration_rows[i - lo]


def schedule_row(schedule: ContactSchedule, i: int) -> dict[str, Any]:
    """Row i of a schedule: feet poses (copies), contacts and load."""
    return {
        "lfoot": schedule.lfoot[i].copy(),
        "rfoot": schedule.rfoot[i].copy(),
        "lfoot_contact": bool(schedule.lfoot_contact[i]),
        "rfoot_contact": bool(schedule.rfoot_contact[i]),
        "left_load": float(schedule.left_load[i]),
    }


class PlanningLoop:
    """The planner and the MPC, advanced one tick at a time (paper Fig. 4, outer and middle loops).

    Args:
        scenario: The scenario (reference, duration).
        robot: The robot (sole rectangles).
        params: Stage parameters {"planner": PlannerParams, "mpc": MpcParams, ...}.
        timings: Receives "planner" and "mpc" durations.
        dt: Control period [s].
        foot_motion: Also give the soles' planned velocities and accelerations (the torque QP's feedforward).
        zmp_shift: (L, 2) predicted whole-body minus table-cart ZMP [m] per absolute sample, for the
            MPC's momentum correction (:class:`~wpgen.mpc.zmp_mpc.ZmpMpc`): an offline planning pass gives
            the next one its shift (the same plan, the same timing); None: plain table-cart.
        plan_shift: The momentum correction of a closed loop: the shift is computed from the loop's own
            plan at every replan (:class:`~wpgen.dynamics.loop_shift.PlanZmpShift`, ``self.shift``), so it
            keeps in step with the walk when replanning moves the step timing. Excludes `zmp_shift`.
        recovery_from_measured: While a push recovery adjusts steps (``planner.step_adjustment``), the MPC solves from
            the measured CoM (torque control: the QP tracks the MPC's CoM, which must start from the pushed body).
            Off for position control, whose CoM loop corrects the IK's target by the measured error to the plan.
    """

    def __init__(self, scenario: Any, robot: Robot, params: dict[str, Any], *, timings: Timings | None = None,
                 dt: float = DT, foot_motion: bool = False, zmp_shift: np.ndarray | None = None,
                 plan_shift: bool = False, recovery_from_measured: bool = False) -> None:
        if plan_shift and zmp_shift is not None:
            raise ValueError("PlanningLoop: zmp_shift (a planning pass's) and plan_shift (the loop's own) exclude each other")
        self.robot = robot
        self.foot_motion = foot_motion
        self.dt = dt
        self.n = round(scenario.duration / dt) + 1
        self.planner = RecedingPlanner(scenario.reference, scenario.duration, params["planner"], dt=dt, timings=timings)
        self.shift: PlanZmpShift | None = None
        if plan_shift:
            from wpgen.dynamics.loop_shift import PlanZmpShift

            self.shift = PlanZmpShift(robot, params, self.n, dt=dt, timings=timings)
            zmp_shift = self.shift.shift
        self.mpc = ZmpMpc(params["mpc"], robot.soles, dt=dt, timings=timings, zmp_shift=zmp_shift)
        self.com_height = params["mpc"].com_height
        self.recovery: PushRecovery | None = None
        self.recovery_from_measured = recovery_from_measured
        if params["planner"].step_adjustment:
            self.recovery = PushRecovery(StepAdjuster(params["planner"], self.com_height, dt), self.planner, self.n,
                                         robot.mass)
        self.recovery_margin: float | None = params["planner"].step_adjustment_sole_margin if self.recovery else None
        """[m] the sole margin of the MPC and the torque QP while a recovery lasts (None: theirs throughout)."""
        self._windows = (self.mpc.windows, None if self.recovery_margin is None else
                         PreviewWindows(None, robot.soles, self.recovery_margin, self.mpc.problem.horizon, dt))
        self._recovering = False
        first = self.planner.segment.schedule
        self.mpc.start(0.0, first.zmp_ref[0])
        if self.shift is not None:
            self.shift.record(0, self.mpc.state)
        self._refresh_shift()

    def references(self, k: int) -> BodyReferences:
        """References of sample k from the MPC's current state and the plan active at t_k."""
        segment = self.planner.segment
        i = k - round(segment.t_merge / self.dt)
        chi = self.mpc.state
        z = self.com_height
        motion: dict[str, Any] = {}
        if self.foot_motion:
            motion = {"lfoot_motion": sole_motion(segment.schedule.lfoot, i, self.dt),
                      "rfoot_motion": sole_motion(segment.schedule.rfoot, i, self.dt)}
        return BodyReferences(
            k=k,
            t=round(k * self.dt, 9),
            com=np.array([chi[0, 0], chi[0, 1], z]),
            com_vel=np.array([chi[1, 0], chi[1, 1], 0.0]),
            com_acc=np.array([chi[2, 0], chi[2, 1], 0.0]),
            **schedule_row(segment.schedule, i),
            **motion,
            sole_margin=self.recovery_margin if self._recovering else None,
        )

    def tick(self, k: int, *, mpc_state: np.ndarray | None = None, measured_feet: dict[str, Any] | None = None,
             measured_com: tuple[np.ndarray, np.ndarray] | None = None,
             measured_momentum: np.ndarray | None = None) -> BodyReferences:
        """Advance from sample k to k+1 and return the references of sample k+1.

        Args:
            k: Current sample (0 <= k < n - 1).
            mpc_state: State (3, 2) the MPC solves from (default: its own prediction).
            measured_feet: Sole poses {"left": (x, y, yaw), ...} [m, rad] the planner replans from when
                t_{k+1} is a merge point (default: the plan's).
            measured_com: (position (3,) [m], velocity (3,) [m/s]) of the CoM the controllers see at t_k; with
                step adjustment on, its DCM may move the swing in progress and the MPC then solves from it
                (:class:`~wpgen.planner.recovery.PushRecovery`).
            measured_momentum: (3,) angular momentum about the CoM [kg m^2/s], world axes, of the same state less
                the reference motion's; the recovery's DCM counts it with ``planner.step_adjustment_momentum``
                (None: not measured).
        """
        recovering = self.recovery is not None and measured_com is not None and self.recovery.tick(
            k, self.mpc.state, *measured_com, measured_momentum)
        if recovering and self.recovery_from_measured:
            assert measured_com is not None
            mpc_state = self.mpc.state.copy()
            mpc_state[0], mpc_state[1] = measured_com[0][:2], measured_com[1][:2]
        self._recovering = recovering
        if self._windows[1] is not None:  # the recovery's sole margin: its own preview (support polygons)
            self.mpc.windows = self._windows[1] if recovering else self._windows[0]
        self.mpc.tick(k * self.dt, self.planner.segment, mpc_state)
        if self.shift is not None:
            self.shift.record(k + 1, self.mpc.state)
        if self.planner.advance(k + 1, measured_feet):
            self._refresh_shift()
        return self.references(k + 1)

    def _refresh_shift(self) -> None:
        """The loop's own ZMP shift from the plan that just took over (``plan_shift``), read by the MPC."""
        if self.shift is not None:
            self.shift.refresh(self.planner.segment, self.mpc.state, self.planner.next_merge_k)
            self.mpc.zmp_shift = self.shift.shift

    def result(self) -> tuple[WalkPlan, Any]:
        """(WalkPlan, ComTrajectory) of the ticks run so far."""
        plan = self.planner.result()
        return plan, self.mpc.result(plan, self.robot.soles)


__all__ = ["BodyReferences", "PlanningLoop", "schedule_row", "sole_derivatives", "sole_motion"]
