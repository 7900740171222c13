"""Whole-body inverse kinematics of one 10 ms sample (paper III-B, after eq. 19).

The paper sends the MPC's CoM and the planner's feet to an IPOPT inverse
kinematics [34]; here the same problem is solved as a short sequence of QPs on
placo's ``KinematicsSolver`` (Gauss-Newton on the task errors, warm-started
from the previous sample). Variables: the floating base (6) and the 23
controlled joints; the other URDF joints are masked at 0 rad.

- Hard tasks (equalities): CoM position = ``com_world`` (MPC) and the left and
  right sole frames = ``T_world_sole`` (planner), flat on the ground in stance
  and flat (roll = pitch = 0) in swing too.
- Soft tasks (weighted): chest upright, facing the mean yaw of the feet
  (``torso_weight``), and posture regularisation toward the nominal posture
  (``posture_weight``), as the paper-era ``[IK]`` regularisation.
- Hard inequalities: joint position limits of the URDF and, while tracking, the
  joint velocity limits: every joint with a finite URDF speed limit (the legs,
  5.1-7.6 rad/s; 50000 rad/s in the URDF means none) stays within
  ``v_max * dt`` of its previous sample, across all the iterations of a sample.

Each sample starts from the previous one moved on by the last sample's change
(constant-velocity warm start) and stops iterating once every hard-task error
is below ``params.tolerance``. If an error still exceeds ``com_tolerance`` /
``foot_tolerance`` / ``yaw_tolerance`` after ``max_iterations``, or a QP has no
solution within the limits, :class:`UnreachableTargetError` names the time and
the task that is out of reach.

Why placo (measured on this 2-core machine; iCub: 29 variables, 15 equalities,
46 limit rows): one placo QP (dense, equalities eliminated, qpmad active set)
takes 0.03-0.05 ms and meets the linearised hard tasks exactly; the same QP
written with Pinocchio Jacobians and clarabel (interior point, 7 iterations)
takes 0.40 ms, for no gain in accuracy. On the 120 s benchmark walk, planned
and balanced (12 001 samples, ``wpgen bench ik``), the IK takes 1.2 s: 1.0 QP
per sample, 0.08 ms p50 / 0.13 ms p95 per sample; on the test walks an
independent forward kinematics of the output is within 1e-6 m of the planned
CoM and soles and 3e-6 rad of their yaw.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
import pinocchio as pin
import placo

from wpgen.errors import InfeasibleError, InputError
from wpgen.ik.model import joint_q_indices, locked_joints, placo_robot
from wpgen.params import DT, IkParams
from wpgen.planner.angles import mean_yaw
from wpgen.robot import Robot

BASE_QUAT_WXYZ = np.array([6, 3, 4, 5])
"""Where placo's configuration holds the base quaternion's w, x, y, z (it stores x, y, z, w after the position)."""

UNLIMITED_SPEED = 1.0e3
"""A URDF joint speed limit at or above this [rad/s] means "no limit" (iCub's URDF writes 50000)."""

SETTLE_MAX_ITERATIONS = 200
"""QP solves allowed to settle a standing configuration from the nominal posture [-]."""

SETTLE_STEP = 1.0e-9
"""A standing configuration is settled when a QP step is shorter than this [rad, m]."""

DIAGNOSIS_WEIGHT = 10.0
"""Weight of a hard task turned soft to find out which target is out of reach [-].

Measured on an unreachable CoM (0.60 m, straight legs reach 0.546 m): weights 1
and 10 converge (66 mm left with weight 10), 100 and above oscillate about the
straight-knee singularity (undamped Gauss-Newton steps)."""

TASK_LABELS = {
    "com": "CoM position",
    "lfoot": "left sole position",
    "rfoot": "right sole position",
    "lfoot_orientation": "left sole orientation",
    "rfoot_orientation": "right sole orientation",
}
"""Human names of the hard tasks, keyed like :class:`TaskErrors` fields."""


@dataclass(frozen=True)
class TaskErrors:
    """Errors of the IK tasks at one sample, after its iterations.

    Attributes:
        com: |CoM - target| [m].
        lfoot, rfoot: |sole origin - target| [m].
        lfoot_orientation, rfoot_orientation: Angle of R_target^T R_sole [rad] (yaw, roll and pitch).
        chest: Angle between the chest and its upright target [rad] (soft task, not checked).
        iterations: QP solves used [-].
    """

    com: float
    lfoot: float
    rfoot: float
    lfoot_orientation: float
    rfoot_orientation: float
    chest: float
    iterations: int

    def worst(self, params: IkParams, among: tuple[str, ...] = tuple(TASK_LABELS)) -> tuple[str, float, float]:
        """(task, error, tolerance) of the hard task (of `among`) furthest beyond its tolerance."""
        tolerances = {
            "com": params.com_tolerance,
            "lfoot": params.foot_tolerance,
            "rfoot": params.foot_tolerance,
            "lfoot_orientation": params.yaw_tolerance,
            "rfoot_orientation": params.yaw_tolerance,
        }
        task = max(among, key=lambda name: getattr(self, name) / tolerances[name])
        return task, float(getattr(self, task)), tolerances[task]

    def to_dict(self) -> dict[str, float]:
        """JSON-ready {field: value} (for meta.json)."""
        return asdict(self)


class UnreachableTargetError(InfeasibleError):
    """The IK could not meet a hard task (an :class:`InfeasibleError` of stage "ik").

    Attributes:
        task: Key of the failing task in :data:`TASK_LABELS` ("lfoot", "com", ...).
        errors: Every task error of the diagnosis solve (the culprit relaxed, the others hard), for meta.json.
    """

    def __init__(self, t: float, task: str, errors: TaskErrors, reason: str) -> None:
        self.task = task
        self.errors = errors
        value = getattr(errors, task)
        amount = f"{value:.3f} rad" if task.endswith("orientation") else f"{value * 1e3:.1f} mm"
        super().__init__("ik", t, f"{TASK_LABELS[task]} error {amount} (target unreachable: {reason})")


def sole_transform(pose: np.ndarray) -> np.ndarray:
    """4x4 ``T_world_sole`` of a flat sole at pose (x, y, z, yaw) [m, m, m, rad]."""
    c, s = math.cos(pose[3]), math.sin(pose[3])
    return np.array([[c, -s, 0.0, pose[0]], [s, c, 0.0, pose[1]], [0.0, 0.0, 1.0, pose[2]], [0.0, 0.0, 0.0, 1.0]])


def yaw_rotation(yaw: float) -> np.ndarray:
    """3x3 rotation about world z by `yaw` [rad]."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_angle(R_a_b: np.ndarray) -> float:
    """Angle of a rotation matrix (3, 3) [rad], accurate near 0 (atan2 of sine and cosine)."""
    # on Python floats (tolist): the same float operations as on numpy's scalars, without their per-element cost
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R_a_b.tolist()
    sine = 0.5 * math.sqrt((r21 - r12) ** 2 + (r02 - r20) ** 2 + (r10 - r01) ** 2)
    cosine = 0.5 * (r00 + r11 + r22 - 1.0)
    return math.atan2(sine, cosine)


class WholeBodyIk:
    """The IK QP of one robot, holding the configuration between samples (warm start).

    Args:
        robot: The robot (URDF, joints, frames, nominal posture).
        params: Weights, iterations and tolerances.
        dt: Sample period [s], for the joint velocity limits.
    """

    def __init__(self, robot: Robot, params: IkParams, dt: float = DT) -> None:
        if params.backend != "placo":
            raise InputError(f"ik: unknown backend '{params.backend}'; available: placo")
        self.robot = robot
        self.params = params
        self.dt = dt
        self.wrapper = placo_robot(robot)
        self.joint_indices = joint_q_indices(self.wrapper, robot.joints)
        self.frames = robot.frames
        self.solver = placo.KinematicsSolver(self.wrapper)
        self.solver.enable_joint_limits(True)
        self.solver.enable_velocity_limits(False)  # replaced by the per-sample windows of _limit_speed
        for name in locked_joints(self.wrapper, robot.joints):
            self.solver.mask_dof(name)
        self.position_limits = {name: np.array(self.wrapper.get_joint_limits(name)) for name in robot.joints}
        velocity_limit = self.wrapper.model.velocityLimit
        speeds = {name: float(velocity_limit[self.wrapper.get_joint_v_offset(name)]) for name in robot.joints}
        self.speed_limits = {name: speed for name, speed in speeds.items() if speed < UNLIMITED_SPEED}
        self._speed_q_indices = joint_q_indices(self.wrapper, tuple(self.speed_limits))
        self._speed_steps = np.array(list(self.speed_limits.values())) * dt
        self._speed_lower = np.array([self.position_limits[name][0] for name in self.speed_limits])
        self._speed_upper = np.array([self.position_limits[name][1] for name in self.speed_limits])
        self._add_tasks()
        self._q_previous: np.ndarray | None = None  # result of the sample before the current state, for _predict
        self._targets = (np.eye(4), np.eye(4), np.zeros(3), np.eye(3))
        """(T_world_lsole, T_world_rsole, CoM, R_world_chest) targets of the current sample."""
        self.R_upright_chest = self._upright_chest_rotation()

    def _add_tasks(self) -> None:
        self.lfoot_task = self.solver.add_frame_task(self.frames.left_sole, np.eye(4))
        self.lfoot_task.configure("left_sole", "hard", 1.0, 1.0)
        self.rfoot_task = self.solver.add_frame_task(self.frames.right_sole, np.eye(4))
        self.rfoot_task.configure("right_sole", "hard", 1.0, 1.0)
        self.com_task = self.solver.add_com_task(np.zeros(3))
        self.com_task.configure("com", "hard", 1.0)
        self.chest_task = self.solver.add_orientation_task(self.frames.chest, np.eye(3))
        self.chest_task.configure("chest_upright", "soft", self.params.torso_weight)
        self.posture_task = self.solver.add_joints_task()
        self.posture_task.set_joints(self.nominal_joints())
        self.posture_task.configure("posture", "soft", self.params.posture_weight)

    def nominal_joints(self) -> dict[str, float]:
        """The nominal posture as {joint: angle [rad]}."""
        return {name: float(value) for name, value in zip(self.robot.joints, self.robot.nominal_posture)}

    def _upright_chest_rotation(self) -> np.ndarray:
        """R_world_chest at the nominal posture with the soles flat and facing +x (yaw 0).

        The base is yawed by ``robot.base_yaw`` (pi for iCub, whose root_link faces -x; 0 for Talos
        and the G1); the chest frame need not be aligned with the world there (iCub's z axis points forward).
        """
        self._place_nominal(np.zeros(2), 0.0)
        return self.wrapper.get_T_world_frame(self.frames.chest)[:3, :3].copy()

    def _place_nominal(self, midpoint_xy: np.ndarray, yaw: float) -> None:
        """Nominal posture, base level and yawed so that the soles face `yaw` around `midpoint_xy` on the ground."""
        for name, value in self.nominal_joints().items():
            self.wrapper.set_joint(name, value)
        T_world_base = np.eye(4)
        T_world_base[:3, :3] = yaw_rotation(yaw + self.robot.base_yaw)
        self.wrapper.set_T_world_fbase(T_world_base)
        self.wrapper.update_kinematics()
        mid = 0.5 * (
            self.wrapper.get_T_world_frame(self.frames.left_sole)[:3, 3]
            + self.wrapper.get_T_world_frame(self.frames.right_sole)[:3, 3]
        )
        T_world_base[:2, 3] = midpoint_xy - mid[:2]
        T_world_base[2, 3] = -mid[2]
        self.wrapper.set_T_world_fbase(T_world_base)
        self.wrapper.update_kinematics()

    def reset(self, lfoot: np.ndarray, rfoot: np.ndarray) -> None:
        """Start from the nominal posture with the feet midpoint and mean yaw of poses `lfoot`, `rfoot`."""
        midpoint = 0.5 * (np.asarray(lfoot[:2]) + np.asarray(rfoot[:2]))
        self._place_nominal(midpoint, mean_yaw(float(lfoot[3]), float(rfoot[3])))
        self._q_previous = None

    def _set_targets(self, lfoot: np.ndarray, rfoot: np.ndarray, com_world: np.ndarray) -> None:
        """The tasks' targets, kept here too (what placo holds, read back without a copy through the binding)."""
        T_l, T_r = sole_transform(lfoot), sole_transform(rfoot)
        com = np.array(com_world, dtype=float)
        R_chest = yaw_rotation(mean_yaw(float(lfoot[3]), float(rfoot[3]))).dot(self.R_upright_chest)
        self.lfoot_task.T_world_frame = T_l
        self.rfoot_task.T_world_frame = T_r
        self.com_task.target_world = com
        self.chest_task.R_world_frame = R_chest
        self._targets = (T_l, T_r, com, R_chest)

    def _limit_speed(self, enabled: bool) -> None:
        """Narrow the position limits of the speed-limited joints to ``q_prev +- v_max dt``, or restore them."""
        lower, upper = self._speed_lower, self._speed_upper
        if enabled:
            q = self.wrapper.state.q[self._speed_q_indices]
            lower, upper = np.maximum(lower, q - self._speed_steps), np.minimum(upper, q + self._speed_steps)
        for name, low, high in zip(self.speed_limits, lower.tolist(), upper.tolist()):
            self.wrapper.set_joint_limits(name, low, high)

    def _predict(self, q_prev: np.ndarray) -> None:
        """Warm start one sample ahead: repeat the last sample's change of configuration.

        A constant-velocity guess ``q_k = q_{k-1} (+) (q_{k-1} (-) q_{k-2})`` (on the
        configuration manifold) leaves a second-order error, so a single QP
        usually brings the hard tasks below ``params.tolerance``.
        """
        if self._q_previous is not None:
            v = pin.difference(self.wrapper.model, self._q_previous, q_prev)
            self.wrapper.state.q = pin.integrate(self.wrapper.model, q_prev, v)
            self.wrapper.update_kinematics()
        self._q_previous = q_prev

    def _hard_errors(self) -> tuple[float, float, float, float, float]:
        """(com, lfoot, rfoot, lfoot_orientation, rfoot_orientation) errors [m, rad] of the current configuration."""
        T_l = self.wrapper.get_T_world_frame(self.frames.left_sole)
        T_r = self.wrapper.get_T_world_frame(self.frames.right_sole)
        target_l, target_r, target_com, _ = self._targets
        d_com = self.wrapper.com_world() - target_com
        d_l, d_r = T_l[:3, 3] - target_l[:3, 3], T_r[:3, 3] - target_r[:3, 3]
        return (
            math.sqrt(d_com.dot(d_com)),
            math.sqrt(d_l.dot(d_l)),
            math.sqrt(d_r.dot(d_r)),
            rotation_angle(target_l[:3, :3].T.dot(T_l[:3, :3])),
            rotation_angle(target_r[:3, :3].T.dot(T_r[:3, :3])),
        )

    def errors(self, iterations: int, hard: tuple[float, float, float, float, float] | None = None) -> TaskErrors:
        """Task errors of the current configuration against the current targets (`hard`: known hard-task errors)."""
        R_chest = self.wrapper.get_T_world_frame(self.frames.chest)[:3, :3]
        chest = rotation_angle(self._targets[3].T.dot(R_chest))
        return TaskErrors(*(hard or self._hard_errors()), chest=chest, iterations=iterations)

    def solve(
        self, lfoot: np.ndarray, rfoot: np.ndarray, com_world: np.ndarray, t: float, *, settle: bool = False,
        diagnose: bool = True,
    ) -> TaskErrors:
        """Move the configuration onto the targets of one sample.

        Args:
            lfoot, rfoot: Sole poses (x, y, z, yaw) in the world [m, m, m, rad].
            com_world: CoM position in the world [m].
            t: Sample time [s], for error messages.
            settle: Standing start: no velocity limits, iterate until the soft
                tasks have converged too (up to SETTLE_MAX_ITERATIONS).
            diagnose: On failure, find out which task is out of reach (costly); with False the
                configuration is restored to where it was and the error names the worst task as it stood
                (a closed loop that retries another target).

        Returns:
            The task errors after the iterations.

        Raises:
            UnreachableTargetError: A hard task still exceeds its tolerance, or a QP is infeasible;
                :meth:`_diagnose` names the task that cannot be met.
        """
        self._set_targets(lfoot, rfoot, com_world)
        self._limit_speed(enabled=not settle)
        q_start = self.state_q()
        if settle:
            self._q_previous = None
        else:
            self._predict(q_start)
        budget = SETTLE_MAX_ITERATIONS if settle else self.params.max_iterations
        errors, failure = self._iterate(budget, until_still=settle)
        if failure is None:
            task, value, tolerance = errors.worst(self.params)
            if value <= tolerance:
                return errors
            failure = f"still above {tolerance:g} after {errors.iterations} iterations"
        if not diagnose:
            self.wrapper.state.q = q_start
            self.wrapper.update_kinematics()
            task, _, _ = errors.worst(self.params)
            raise UnreachableTargetError(t, task, errors, failure)
        raise self._diagnose(t, q_start, failure)

    def _iterate(self, budget: int, until_still: bool) -> tuple[TaskErrors, str | None]:
        """Take QP steps until the hard tasks are within ``params.tolerance``.

        Args:
            budget: Most QP steps [-].
            until_still: Also wait for a step shorter than SETTLE_STEP (soft tasks converged).

        Returns:
            The errors after the last step, and why the QP failed (None if it did not).
        """
        iteration, hard = 0, None
        while iteration < budget:
            try:
                step = self.solver.solve(True)
            except RuntimeError as exc:  # placo raises its QPError as RuntimeError; the state is left as it was
                return self.errors(iteration), f"no QP solution within the joint position/speed limits ({exc})"
            iteration += 1
            self.wrapper.update_kinematics()
            hard = self._hard_errors()
            if max(hard) < self.params.tolerance and (not until_still or np.abs(step).max() < SETTLE_STEP):
                break
        return self.errors(iteration, hard), None

    def _diagnose(self, t: float, q_start: np.ndarray, failure: str) -> UnreachableTargetError:
        """Find which hard task cannot be met, restarting from `q_start` with the same limits.

        First the CoM task is relaxed (made soft): if the soles then converge,
        the CoM is the culprit. Otherwise the soles cannot be placed relative
        to each other (a floating base always reaches one sole alone), and the
        culprit is the sole whose target is further from where `q_start` puts
        it, i.e. the one that moved; it is relaxed too. The culprit's error in
        the relaxed solution tells how far out of reach its target is (an upper
        bound: the soft posture task still pulls against it).
        """
        errors, qp_failure = self._relaxed(q_start, ("com",))
        feet = (errors.lfoot, errors.rfoot, errors.lfoot_orientation, errors.rfoot_orientation)
        if qp_failure is None and max(feet) < self.params.tolerance:
            return UnreachableTargetError(t, "com", errors, failure)
        self.wrapper.state.q = q_start
        self.wrapper.update_kinematics()
        start = self.errors(0)
        moved = start.lfoot + start.lfoot_orientation >= start.rfoot + start.rfoot_orientation
        culprit = "lfoot" if moved else "rfoot"
        errors, _ = self._relaxed(q_start, ("com", culprit))
        task, _, _ = errors.worst(self.params, among=(culprit, f"{culprit}_orientation"))
        return UnreachableTargetError(t, task, errors, failure)

    def _relaxed(self, q_start: np.ndarray, tasks: tuple[str, ...]) -> tuple[TaskErrors, str | None]:
        """Iterate from `q_start` to stillness with the hard `tasks` made soft (hard again afterwards)."""
        self.wrapper.state.q = q_start
        self.wrapper.update_kinematics()
        for name in tasks:
            self._set_priority(name, "soft", DIAGNOSIS_WEIGHT)
        try:
            return self._iterate(SETTLE_MAX_ITERATIONS, until_still=True)
        finally:
            for name in tasks:
                self._set_priority(name, "hard", 1.0)

    def _set_priority(self, task: str, priority: str, weight: float) -> None:
        """Make hard task "com", "lfoot" or "rfoot" hard or soft (with `weight`)."""
        if task == "com":
            self.com_task.configure("com", priority, weight)
        else:
            frame_task = self.lfoot_task if task == "lfoot" else self.rfoot_task
            frame_task.configure("left_sole" if task == "lfoot" else "right_sole", priority, weight, weight)

    def state_q(self) -> np.ndarray:
        """A copy of placo's configuration [x, y, z, qx, qy, qz, qw, joints in placo's order]."""
        return np.array(self.wrapper.state.q, dtype=float)

    def configuration(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(base_position [m], base_quat_wxyz, joint angles in ``robot.joints`` order [rad])."""
        q = self.state_q()
        return q[:3].copy(), q[BASE_QUAT_WXYZ], q[self.joint_indices]  # fancy indexing copies


__all__ = [
    "SETTLE_MAX_ITERATIONS",
    "TASK_LABELS",
    "TaskErrors",
    "UnreachableTargetError",
    "WholeBodyIk",
    "mean_yaw",
    "rotation_angle",
    "sole_transform",
    "yaw_rotation",
]
