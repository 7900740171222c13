"""Whole-body IK of a whole walk: one warm-started :class:`WholeBodyIk` solve per 10 ms sample."""

from __future__ import annotations

import time
from typing import Callable

import numpy as np

from wpgen.errors import InfeasibleError, WpgenError
from wpgen.ik.types import JointTrajectory
from wpgen.ik.whole_body import TaskErrors, WholeBodyIk
from wpgen.mpc.types import ComTrajectory
from wpgen.params import IkParams
from wpgen.planner.types import ContactSchedule
from wpgen.robot import Robot
from wpgen.timing import Timings

RESIDUALS = ("com", "lfoot", "rfoot", "lfoot_orientation", "rfoot_orientation", "chest")
"""Keys of ``JointTrajectory.residuals``: CoM and sole positions [m], sole and chest orientations [rad]."""

PROGRESS_EVERY = 100
"""``on_progress`` is called every this many samples [-] (and after the last one)."""

LIMIT_SLACK = 1.0e-9
"""Numerical slack of the joint-limit check of the output [rad]."""


def check_inputs(schedule: ContactSchedule, com: ComTrajectory) -> None:
    """The schedule and the CoM trajectory must share their sample times."""
    if len(schedule) == 0:
        raise WpgenError("ik: the contact schedule is empty")
    if com.com.shape != (len(schedule), 3) or not np.allclose(com.t, schedule.t, rtol=0.0, atol=1e-9):
        raise WpgenError(
            f"ik: the CoM trajectory ({com.t.shape[0]} samples from t={com.t[0]:.2f} s) does not match "
            f"the contact schedule ({len(schedule)} samples from t={schedule.t[0]:.2f} s)"
        )


def solve_trajectory(
    robot: Robot,
    schedule: ContactSchedule,
    com: ComTrajectory,
    params: IkParams,
    *,
    timings: Timings | None = None,
    on_progress: Callable[[int, int], None] | None = None,
) -> JointTrajectory:
    """Base pose and joint angles that put the CoM and the soles on their plans at every sample.

    Sample 0 settles from the nominal posture (as :func:`standing_configuration`);
    every later sample starts from the previous one (paper III-B).

    Args:
        robot: The robot.
        schedule: Planned sole poses ``lfoot`` / ``rfoot`` (N, 4) [m, m, m, rad], world.
        com: Planned CoM ``com`` (N, 3) [m], world, on the same sample times.
        params: IK weights, iterations and tolerances.
        timings: Receives ``"ik"`` [s] per sample.
        on_progress: Called as ``on_progress(samples_done, samples_total)``.

    Returns:
        The joint trajectory, with per-sample residuals (see :data:`RESIDUALS`)
        and summary ``stats`` (max and p95 of each residual, iterations, joint-limit margin).

    Raises:
        UnreachableTargetError: A sample's CoM or sole target is out of reach (names time and task).
    """
    check_inputs(schedule, com)
    n = len(schedule)
    ik = WholeBodyIk(robot, params, dt=schedule.dt)
    ik.reset(schedule.lfoot[0], schedule.rfoot[0])
    states = np.empty((n, ik.wrapper.model.nq))
    errors: list[TaskErrors] = []
    for k in range(n):
        start = time.perf_counter()
        errors.append(ik.solve(schedule.lfoot[k], schedule.rfoot[k], com.com[k], float(schedule.t[k]), settle=k == 0))
        states[k] = ik.wrapper.state.q
        if timings is not None:
            timings.add("ik", time.perf_counter() - start)
        if on_progress is not None and ((k + 1) % PROGRESS_EVERY == 0 or k + 1 == n):
            on_progress(k + 1, n)
    return joint_trajectory(ik, schedule.t, states, errors)


def joint_trajectory(ik: WholeBodyIk, t: np.ndarray, states: np.ndarray, errors: list[TaskErrors]) -> JointTrajectory:
    """Assemble the IK's placo configurations `states` (N, nq) at times `t` (N,) [s] into a :class:`JointTrajectory`.

    Raises:
        InfeasibleError: A joint outside its limits.
    """
    n = len(t)
    dt = float(t[1] - t[0]) if n > 1 else ik.dt
    q = states[:, ik.joint_indices]
    margin = joint_limit_margin(ik, q, t)
    residuals = {key: np.array([getattr(e, key) for e in errors]) for key in RESIDUALS}
    iterations = np.array([e.iterations for e in errors])
    speed = np.abs(np.diff(q, axis=0)) / dt if n > 1 else np.zeros_like(q)
    speed_limit = np.array([ik.speed_limits.get(name, np.inf) for name in ik.robot.joints])
    return JointTrajectory(
        t=np.asarray(t, float).copy(),
        base_position=states[:, :3].copy(),
        base_quat_wxyz=states[:, [6, 3, 4, 5]].copy(),
        q=q,
        joints=ik.robot.joints,
        residuals=residuals,
        stats=trajectory_stats(residuals, iterations, margin, speed, speed_limit),
    )


def joint_limit_margin(ik: WholeBodyIk, q: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Distance of each sample's closest joint to its limit [rad] (N,); raises on a violation."""
    lower = np.array([ik.position_limits[name][0] for name in ik.robot.joints])
    upper = np.array([ik.position_limits[name][1] for name in ik.robot.joints])
    per_joint = np.minimum(q - lower, upper - q)
    k, j = np.unravel_index(np.argmin(per_joint), per_joint.shape)
    if per_joint[k, j] < -LIMIT_SLACK:
        name = ik.robot.joints[j]
        limits = f"[{lower[j]:.4f}, {upper[j]:.4f}]"
        raise InfeasibleError("ik", float(t[k]), f"joint {name} at {q[k, j]:.4f} rad outside its limits {limits}")
    return per_joint.min(axis=1)


def trajectory_stats(
    residuals: dict[str, np.ndarray],
    iterations: np.ndarray,
    margin: np.ndarray,
    speed: np.ndarray,
    speed_limit: np.ndarray,
) -> dict:
    """Summary for meta.json: residual max / p95 [m, rad], QP solves, joint-limit margin [rad], speeds [rad/s].

    ``iterations`` counts the tracking samples; ``iterations.settle`` is sample
    0's settling from the nominal posture. ``joint_speed_limit_ratio_max`` is
    the largest |dq/dt| / v_max (<= 1 by construction; `speed_limit` is inf for
    joints without a limit).
    """
    tracking = iterations[1:] if iterations.shape[0] > 1 else iterations
    return {
        "backend": "placo",
        "max": {key: float(values.max()) for key, values in residuals.items()},
        "p95": {key: float(np.percentile(values, 95)) for key, values in residuals.items()},
        "iterations": {
            "mean": float(tracking.mean()),
            "p95": float(np.percentile(tracking, 95)),
            "max": int(tracking.max()),
            "settle": int(iterations[0]),
        },
        "joint_limit_margin_min": float(margin.min()),
        "joint_speed_max": float(speed.max()),
        "joint_speed_limit_ratio_max": float((speed / speed_limit).max()),
    }


__all__ = ["RESIDUALS", "joint_trajectory", "solve_trajectory"]
