"""The stack-of-tasks torque QP of paper III-C (eq. 20-28), solved by a dense QP backend (daqp by default).

Formulation: the paper's eq. 23. The decision variables are the control input
u = (tau (23), f_l (6), f_r (6)), the wrenches only of the feet in contact; the
accelerations are the affine function of u given by the floating-base dynamics (eq. 12),

    nu_dot(u) = M^-1 (S^T tau + J_c^T f - h),

with M and h from Pinocchio on the measured state, the joints' armature and damping
included (:mod:`wpgen.control.dynamics`; the robot description's values,
:mod:`wpgen.control.model`). Why this form rather than nu_dot as extra variables bound
by the dynamics equality: it is the paper's, and it is the smallest QP
(35 variables in double support, 29 in single support, against 64 + 29 dynamics rows);
the price is dense blocks (M^-1 couples everything), which dense solvers handle at this
size. The dynamics therefore hold exactly at every solution.

- High priority, equalities (eq. 24): the CoM linear acceleration and each foot's 6D
  acceleration (eq. 20-22) equal feedforward + PD (SO(3) PD for orientations). A foot in
  contact has the rigid-contact reference 0 plus a small PD; a swinging foot the plan's
  acceleration + PD, aimed ``torque_touchdown_depth`` below its planned pose while the plan
  has it down and the floor does not yet push.
- Relaxation: a foot whose planned contact and measured force disagree (touching down early
  or late, lifting late) is moved to the cost with weight ``torque_relaxed_weight``, reported
  in ``TorqueCommand.strict``; it is never dropped.
- Low priority, cost (eq. 25, 26, 28): chest orientation (SO(3) PD, ``torso_weight``),
  posture (PD; the gravity compensation of "PD + gravity compensation" comes from the
  dynamics: the torque realising s_ddot* includes g), ``torque_weight`` ||tau||^2 and the
  load-switching term w_f (F_r ||f_l||^2 + F_l ||f_r||^2), all halved.
- Optional, cost: the centroidal angular momentum task (``torque_momentum_weight`` > 0; Herzog et al. 2016,
  "Momentum control with hierarchical inverse dynamics on a torque-controlled humanoid", Wensing & Orin 2013),
  the momentum-based regulation of L, the angular momentum about the CoM in world axes [kg m^2/s]:

      A_g,ang nu_dot = -A'_g,ang nu - K_L (L - L_ref),   L_ref = 0,

  A_g,ang the angular rows of the centroidal momentum matrix (:class:`~wpgen.control.dynamics.CentroidalTerms`),
  K_L = ``torque_momentum_kd`` [1/s]. Its 3 rows follow the posture's; at weight 0 they do not exist (nor are the
  centroidal terms computed): the QP is the one without the task.
- Constraints: eq. 27 per foot in contact (:mod:`wpgen.control.contacts`), with
  ``controller.torque_joint_limits`` the joints' position limits as bounds on their accelerations
  (:mod:`wpgen.control.joint_limits`, rows ``a_min <= (N x + n0)_joints <= a_max`` after the contact rows), and the motors'
  torque limits (the tighter of the robot's effort limits, ``robot.actuation``, and ``torque_max``), bounds on
  the torque variables (an active-set backend's simple bounds). The solution is clipped
  to the limits before it is applied; how often and by how much the QP's own (unclipped) solution
  exceeded them is counted (``limits`` of :meth:`TorqueQp.statistics`): beyond the solver's tolerance
  it means the limit rows did not hold.
- Contact state: a foot is a contact of the QP when planned in contact AND its measured
  normal force exceeds ``contact_force_min`` (2 N; 20 N left the robot hovering). A foot that
  is not a contact has no wrench variable: its wrench is zero by construction.

Fallbacks, counted in ``counts``: if the backend does not solve the stack, every high-priority
task is moved to the cost (with the contact and torque constraints only, the QP is always
feasible: tau = 0, f_z = f_min); if that fails too the last torque is held.

One backend is kept per structure (which feet are contacts, which tasks are strict): the few
structures of a walk are built once and then only updated (``controller.torque_qp_backend``,
:mod:`wpgen.control.qp`).
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass

import numpy as np

from wpgen.actuation import BASE_NV
from wpgen.control.contacts import ROWS_PER_FOOT, ContactRows, contact_rows
from wpgen.control.dynamics import FEET, DynamicsTerms, WholeBodyDynamics
from wpgen.control.joint_limits import acceleration_bounds
from wpgen.control.model import control_model
from wpgen.control.qp import DenseQp, QpResult, make_qp
from wpgen.control.tasks import linear_pd, pose_pd, rotation_pd, yaw_rotation
from wpgen.control.torque_types import TorqueCommand, TorqueReference
from wpgen.params import DT, ControllerParams
from wpgen.robot import Robot
from wpgen.timing import Timings

WRENCH = 6
TASKS = ("com", "left", "right")
"""High-priority tasks, in the order of the equality rows."""

TORQUE_LIMIT_TOLERANCE = 1e-6
"""An unclipped QP torque beyond its limit by more than this [N m] counts as clipped (clarabel's own
feasibility tolerance is ~1e-8 relative, daqp's is set to 1e-9)."""


@dataclass(frozen=True)
class TaskRow:
    """One task as ``J nu_dot = r``: J (rows, nv), r (rows,) = reference acceleration - J'nu."""

    J: np.ndarray
    r: np.ndarray


@dataclass(frozen=True)
class QpProblem:
    """The QP of one tick, inspectable: min 1/2 x'Px + g'x, A_eq x = b_eq, A_in x <= b_in, lower <= x <= upper.

    Attributes:
        P, g, A_eq, b_eq, A_in, b_in: Dense data over x = (tau, wrenches of ``active`` feet, contact frame axes).
        lower, upper: (n,) bounds of x: the torque limits [N m], +-inf on the wrenches.
        nu_dot_map: (N, n0): nu_dot = N x + n0 (eq. 23).
        active: Feet that are contacts; strict: tasks held as equalities.
        key: The structure (feet in contact, strict tasks, inequality rows) that fixes the sparsity.
    """

    P: np.ndarray
    g: np.ndarray
    A_eq: np.ndarray
    b_eq: np.ndarray
    A_in: np.ndarray
    b_in: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    nu_dot_map: tuple[np.ndarray, np.ndarray]
    active: dict[str, bool]
    strict: dict[str, bool]

    @property
    def key(self) -> tuple[bool | int, ...]:
        return (*(self.active[f] for f in FEET), *(self.strict[t] for t in TASKS), self.A_in.shape[0])


TASK_ROWS = {"com": slice(0, 3), "left": slice(3, 9), "right": slice(9, 15), "torso": slice(15, 18)}
"""Rows of the stacked tasks (CoM, feet, chest orientation); the posture's follow from POSTURE_ROW."""

POSTURE_ROW = 18
MOMENTUM_ROWS = 3
"""The angular momentum task's rows, after the posture's (only with ``torque_momentum_weight`` > 0)."""


class QpLayout:
    """Where the blocks of the QP of one structure are: the columns of each wrench, the soft and the hard task rows.

    Args:
        nv: Velocity dimension (the joints are nv - 6).
        feet: The feet in contact, in FEET order (a wrench of 6 variables each, after the joint torques).
        strict: Per task of TASKS, held as an equality (else in the cost with ``torque_relaxed_weight``).
        params: The weights (``torso_weight``, ``torque_posture_weight``, ``torque_momentum_weight``,
            ``torque_relaxed_weight``, ``torque_weight``).
    """

    def __init__(self, nv: int, feet: tuple[str, ...], strict: dict[str, bool], params: ControllerParams) -> None:
        nj = nv - BASE_NV
        self.feet = feet
        self.n = nj + WRENCH * len(feet)
        self.wrenches = [(foot, slice(nj + WRENCH * i, nj + WRENCH * (i + 1))) for i, foot in enumerate(feet)]
        """(foot, its wrench's columns of x)."""
        self.rhs = np.zeros((nv, self.n + 1))
        """[S^T, J_c^T, -h] of eq. 23: S^T written here, the rest every tick."""
        self.rhs[BASE_NV:, :nj] = np.eye(nj)
        posture = np.arange(POSTURE_ROW, POSTURE_ROW + nj)
        soft = [(np.arange(15, 18), params.torso_weight), (posture, params.torque_posture_weight)]
        if params.torque_momentum_weight > 0:  # the angular momentum rows, after the posture's
            momentum = np.arange(POSTURE_ROW + nj, POSTURE_ROW + nj + MOMENTUM_ROWS)
            soft.append((momentum, params.torque_momentum_weight))
        soft += [(np.arange(TASK_ROWS[t].start, TASK_ROWS[t].stop), params.torque_relaxed_weight)
                 for t in TASKS if not strict[t]]
        self.soft = np.concatenate([rows for rows, _ in soft])
        """Stacked task rows in the cost: chest, posture, angular momentum (weight > 0), then the relaxed tasks."""
        self.root = np.concatenate([np.full(len(rows), np.sqrt(weight)) for rows, weight in soft])
        """Square root of each soft row's weight."""
        hard = [np.arange(TASK_ROWS[t].start, TASK_ROWS[t].stop) for t in TASKS if strict[t]]
        self.hard = np.concatenate(hard) if hard else np.zeros(0, dtype=int)
        """Stacked task rows held as equalities (eq. 24)."""
        self.diagonal = np.full(self.n, params.torque_weight)
        """The regularisation added to P's diagonal (the wrenches' entries set every tick from the load)."""


class TorqueQp:
    """Stack-of-tasks torque controller (paper III-C) on the measured state.

    Args:
        robot: The robot (Pinocchio model, joints, soles, chest frame, joint drives): the QP's whole model.
        params: Gains, weights and thresholds (``ControllerParams``: the ``torque_*`` fields and the WBC ones).
        dt: QP period [s]; informative (the QP is static), e.g. for the caller's torque hold.
        rebuild: Build the backend's solver anew every tick instead of updating it (clarabel: to measure what
            updating buys).
    """

    def __init__(self, robot: Robot, params: ControllerParams, dt: float = DT, *, rebuild: bool = False) -> None:
        self.robot = robot
        self.params = params
        self.dt = dt
        self.rebuild = rebuild
        self.control = control_model(robot)
        self.dynamics = WholeBodyDynamics(robot, self.control)
        self.nv = self.dynamics.model.nv
        self.nj = self.nv - BASE_NV
        self.tau_max = np.minimum(self.control.torque_limits, params.torque_max)
        """(23,) torque bound per joint [N m]."""
        self.contact: dict[str, ContactRows] = {foot: self._contact_rows(foot, params.torque_cop_margin) for foot in FEET}
        self._contact_by_margin: dict[float, dict[str, ContactRows]] = {params.torque_cop_margin: self.contact}
        self.R_upright_chest = self.control.R_world_chest_upright
        model = self.dynamics.model
        self.joint_range = (np.asarray(model.lowerPositionLimit[7:], float), np.asarray(model.upperPositionLimit[7:], float))
        """(lower, upper) (23,) joint position limits [rad] (URDF), bounded with ``torque_joint_limits``."""
        self._joint_selection = np.eye(self.nv)[BASE_NV:]
        self._contact_gains = (np.full(6, params.torque_contact_kp), np.full(6, params.torque_contact_kd))
        self._swing_gains = (np.asarray(params.torque_feet_kp, float), np.asarray(params.torque_feet_kd, float))
        self._below_sole = np.array([0.0, 0.0, self.dynamics.depth])
        self._touchdown = np.array([0.0, 0.0, params.torque_touchdown_depth])
        self._zero = np.zeros(6)
        for constant in (*self._contact_gains, *self._swing_gains, self._below_sole, self._touchdown, self._zero):
            constant.setflags(write=False)
        self.momentum = params.torque_momentum_weight > 0
        """The angular momentum task is in the cost (its rows after the posture's)."""
        self._task_J = np.zeros((POSTURE_ROW, self.nv))
        self._task_r = np.zeros(POSTURE_ROW + self.nj + (MOMENTUM_ROWS if self.momentum else 0))
        self._layouts: dict[tuple[bool, ...], QpLayout] = {}
        self._inequality_cache: dict[tuple[str | float, ...], tuple[np.ndarray, ...]] = {}
        self._solvers: dict[tuple[bool | int, ...], DenseQp] = {}
        self.last_tau = np.zeros(self.nj)
        self.counts: Counter[str] = Counter()
        self.timings = Timings()
        self.clipped_solves = 0
        self.excess_max = 0.0

    def solve(self, q: np.ndarray, v: np.ndarray, ref: TorqueReference, measured_fz: dict[str, float]) -> TorqueCommand:
        """Joint torques for the measured state (q, v) (Pinocchio conventions, :func:`wpgen.control.state.pinocchio_state`).

        Args:
            q: (30,) configuration; v: (29,) velocity (base linear velocity in the base frame).
            ref: What the plan asks at this tick.
            measured_fz: Measured normal force per foot [N] ({"left": ..., "right": ...}).

        Returns:
            The command; never NaN, within the torque limits (see the module docstring for fallbacks).
        """
        start = time.perf_counter()
        terms = self.dynamics.compute(q, v, centroidal=self.momentum)
        model_time = time.perf_counter() - start
        self.timings.add("model", model_time)
        loaded = {foot: float(measured_fz.get(foot, 0.0)) > self.params.contact_force_min for foot in FEET}
        planned = {foot: ref.foot(foot).contact for foot in FEET}
        active = {foot: planned[foot] and loaded[foot] for foot in FEET}
        strict = {"com": True, **{foot: planned[foot] == loaded[foot] for foot in FEET}}
        tasks = self.task_rows(terms, ref, active, q[7:], v[BASE_NV:])
        bounds = None
        if self.params.torque_joint_limits:
            bounds = acceleration_bounds(q[7:], v[BASE_NV:], *self.joint_range, self.params.torque_qp_period,
                                         self.params.torque_joint_braking, self.params.torque_joint_limit_margin)
        problem = self.build(terms, tasks, ref.left_load, active, strict, bounds, ref.cop_margin)
        result = self._solve(problem)
        status, solve_time, iterations, ok = "solved", result.solve_time, result.iterations, result.ok
        if not ok:
            self.counts[f"failed:{result.status}"] += 1
            problem = self.build(terms, tasks, ref.left_load, active, dict.fromkeys(TASKS, False), bounds, ref.cop_margin)
            result = self._solve(problem)
            status, solve_time, ok = "relaxed", solve_time + result.solve_time, result.ok
            if not ok:
                self.counts[f"failed:{result.status}"] += 1
            if not ok and bounds is not None:  # the joint bounds beyond what the torques can give: without them
                problem = self.build(terms, tasks, ref.left_load, active, dict.fromkeys(TASKS, False), margin=ref.cop_margin)
                result = self._solve(problem)
                solve_time, ok = solve_time + result.solve_time, result.ok
                if not ok:
                    self.counts[f"failed:{result.status}"] += 1
        excess = 0.0
        if ok:
            x_tau = result.x[: self.nj]
            excess = float(np.max(np.abs(x_tau) - self.tau_max, initial=0.0))
            self.excess_max = max(self.excess_max, excess)
            self.clipped_solves += int(excess > TORQUE_LIMIT_TOLERANCE)
            tau = np.minimum(np.maximum(x_tau, -self.tau_max), self.tau_max)  # np.clip, without its overhead
            N, n0 = problem.nu_dot_map
            nu_dot = N.dot(result.x) + n0
            wrenches = self._world_wrenches(result.x, active, terms)
            iterations = result.iterations
            self.last_tau = tau
        else:
            status, iterations = "held", 0
            tau = self.last_tau.copy()
            nu_dot = np.full(self.nv, np.nan)
            wrenches = {foot: np.zeros(WRENCH) for foot in FEET}
        self.counts[status] += 1
        tick = time.perf_counter() - start
        self.timings.add("qp", solve_time)
        self.timings.add("tick", tick)
        return TorqueCommand(tau=tau, wrenches=wrenches, contacts=active, strict=problem.strict, status=status,
                             iterations=iterations, fallback=status != "solved", solve_time=solve_time,
                             tick_time=tick, nu_dot=nu_dot, model_time=model_time, torque_excess=excess)

    def statistics(self) -> dict[str, object]:
        """Counts per status (and per failed backend status), structures built, the torque limits (``limits``:
        ``clipped_solves``, solves whose unclipped torque exceeded a limit by more than TORQUE_LIMIT_TOLERANCE,
        and ``excess_max`` [N m], the largest excess of any solve, 0 when every solve kept within), and the
        timings [ms] of qp (the backend) / model / tick."""
        return {"counts": dict(self.counts), "structures": len(self._solvers),
                "limits": {"clipped_solves": self.clipped_solves, "excess_max": self.excess_max},
                "timings": self.timings.summary()}

    # ------------------------------------------------------------------ tasks

    def task_rows(self, terms: DynamicsTerms, ref: TorqueReference, active: dict[str, bool], q_joints: np.ndarray,
                  v_joints: np.ndarray) -> dict[str, TaskRow]:
        """Every task as ``J nu_dot = r``: "com", "left", "right" (high priority), "torso", "posture", and
        "momentum" when ``torque_momentum_weight`` > 0 (``terms.centroidal`` then required)."""
        p = self.params
        com_acc = linear_pd(ref.com_acc, ref.com_vel, ref.com, terms.com_vel, terms.com, p.torque_com_kp,
                            p.torque_com_kd)
        rows = {"com": TaskRow(terms.com_jacobian, com_acc - terms.com_drift)}
        for foot in FEET:
            plan, frame = ref.foot(foot), terms.feet[foot]
            R_ref = yaw_rotation(plan.pose[3])
            position_ref = plan.pose[:3] + self._below_sole  # the contact frame of a flat sole
            if active[foot]:  # rigid contact: zero acceleration plus a small PD towards the plan
                (kp, kd), acc_ff, vel_ref = self._contact_gains, self._zero, self._zero
            else:
                (kp, kd), acc_ff, vel_ref = self._swing_gains, plan.acceleration, plan.velocity
                if plan.contact:  # planned down but the floor does not push yet: aim below the floor
                    position_ref = position_ref - self._touchdown
            acc = pose_pd(acc_ff, vel_ref, position_ref, R_ref, frame.velocity, frame.position, frame.rotation, kp, kd)
            rows[foot] = TaskRow(frame.jacobian, acc - frame.drift)
        chest = terms.chest
        R_chest_ref = yaw_rotation(ref.torso_yaw).dot(self.R_upright_chest)
        torso_acc = rotation_pd(self._zero[:3], self._zero[:3], R_chest_ref, chest.velocity[3:], chest.rotation,
                                p.torque_torso_kp, p.torque_torso_kd)
        rows["torso"] = TaskRow(chest.jacobian[3:], torso_acc - chest.drift[3:])
        posture_acc = p.torque_posture_kp * (ref.posture - q_joints) - p.torque_posture_kd * v_joints
        rows["posture"] = TaskRow(self._joint_selection, posture_acc)
        if self.momentum:  # A_g,ang nu_dot = -A'_g,ang nu - K_L L  (L_ref = 0)
            centroidal = terms.centroidal
            if centroidal is None:
                raise ValueError("the angular momentum task needs the centroidal terms: compute(..., centroidal=True)")
            rows["momentum"] = TaskRow(centroidal.jacobian,
                                       -p.torque_momentum_kd * centroidal.momentum - centroidal.drift)
        return rows

    # -------------------------------------------------------------------- QP

    def build(self, terms: DynamicsTerms, tasks: dict[str, TaskRow], left_load: float, active: dict[str, bool],
              strict: dict[str, bool], joint_bounds: tuple[np.ndarray, np.ndarray] | None = None,
              margin: float | None = None) -> QpProblem:
        """The QP of eq. 28 in u = (tau, wrenches of the ``active`` feet), tasks in ``strict`` as equalities;
        `joint_bounds` (a_min, a_max) (23,) [rad/s^2] on the joint accelerations, rows after the contact rows;
        `margin` [m] of the CoP inside the soles (None: ``torque_cop_margin``)."""
        layout = self._layout(active, strict)
        n = layout.n
        # nu_dot = M^-1 (S^T tau + J_c^T f - h) = N x + n0 (eq. 23); rhs = [S^T, J_c^T, -h], S^T written once
        rhs = layout.rhs
        for foot, columns in layout.wrenches:
            rhs[:, columns] = terms.feet[foot].jacobian_local.T
        rhs[:, n] = -terms.bias
        # numpy's LU, not scipy's Cholesky: scipy's threaded OpenBLAS took 30 ms here on the shared 2 cores.
        solved = np.linalg.solve(terms.mass_matrix, rhs)
        N, n0 = solved[:, :n], solved[:, n]

        # Every task at once: J nu_dot(x) = r  <=>  (J N) x = r - J n0 (the posture's J selects the joints): the
        # rows of [J N, J n0] in TASK_ROWS order, then the posture's, then (weight > 0) the angular momentum's.
        J, r = self._task_J, self._task_r
        for name, rows in TASK_ROWS.items():
            J[rows], r[rows] = tasks[name].J, tasks[name].r
        end = POSTURE_ROW + self.nj
        r[POSTURE_ROW:end] = tasks["posture"].r
        JN = np.empty((len(r), n + 1))
        JN[:POSTURE_ROW] = J.dot(solved)
        JN[POSTURE_ROW:end] = solved[BASE_NV:]
        if self.momentum:
            r[end:] = tasks["momentum"].r
            JN[end:] = tasks["momentum"].J.dot(solved)
        target = r - JN[:, n]
        G = JN[layout.soft, :n] * layout.root[:, None]
        P = G.T.dot(G)
        g = -(G.T.dot(target[layout.soft] * layout.root))
        diagonal = layout.diagonal.copy()
        loads = {"left": 1.0 - left_load, "right": left_load}  # F_r weighs ||f_l||^2, F_l weighs ||f_r||^2
        for foot, columns in layout.wrenches:
            diagonal[columns] = self.params.force_weight * loads[foot] + 1e-9
        P.flat[:: n + 1] += diagonal
        A_in, b_in, lower, upper = self._inequalities(layout.feet, margin)
        if joint_bounds is not None:  # a_min - n0 <= N_joints x <= a_max - n0
            a_min, a_max = joint_bounds
            N_j, n0_j = N[BASE_NV:], n0[BASE_NV:]
            A_in = np.vstack([A_in, N_j, -N_j])
            b_in = np.concatenate([b_in, a_max - n0_j, n0_j - a_min])
        return QpProblem(P=P, g=g, A_eq=JN[layout.hard, :n], b_eq=target[layout.hard], A_in=A_in, b_in=b_in,
                         lower=lower, upper=upper, nu_dot_map=(N, n0), active=dict(active), strict=dict(strict))

    def _layout(self, active: dict[str, bool], strict: dict[str, bool]) -> QpLayout:
        """The :class:`QpLayout` of one structure, built on its first use."""
        key = (*(active[f] for f in FEET), *(strict[t] for t in TASKS))
        layout = self._layouts.get(key)
        if layout is None:
            layout = self._layouts[key] = QpLayout(self.nv, tuple(f for f in FEET if active[f]), strict, self.params)
        return layout

    def _contact_rows(self, foot: str, margin: float) -> ContactRows:
        p = self.params
        return contact_rows(self.robot.soles[foot], p.friction, p.torsional_friction, p.fz_min, margin)

    def _inequalities(self, feet: tuple[str, ...], margin: float | None = None) -> tuple[np.ndarray, ...]:
        """Constant ``A_in, b_in, lower, upper``: the rows of eq. 27 for each foot in ``feet`` (the CoP `margin` [m]
        inside the soles, None: ``torque_cop_margin``), the torque limits as bounds (+-inf on the wrenches)."""
        key: tuple[str | float, ...] = feet
        contact = self.contact
        if margin is not None and margin != self.params.torque_cop_margin:
            key = (*feet, margin)
            if margin not in self._contact_by_margin:
                self._contact_by_margin[margin] = {foot: self._contact_rows(foot, margin) for foot in FEET}
            contact = self._contact_by_margin[margin]
        cached = self._inequality_cache.get(key)
        if cached is not None:
            return cached
        n = self.nj + WRENCH * len(feet)
        m_contact = ROWS_PER_FOOT * len(feet)
        A_in = np.zeros((m_contact, n))
        b_in = np.empty(m_contact)
        for i, foot in enumerate(feet):
            rows = slice(ROWS_PER_FOOT * i, ROWS_PER_FOOT * (i + 1))
            A_in[rows, self.nj + WRENCH * i : self.nj + WRENCH * (i + 1)] = contact[foot].C
            b_in[rows] = contact[foot].b
        upper = np.full(n, np.inf)
        upper[: self.nj] = self.tau_max
        lower = -upper
        arrays = (A_in, b_in, lower, upper)
        for array in arrays:
            array.setflags(write=False)
        self._inequality_cache[key] = arrays
        return arrays

    def _solve(self, problem: QpProblem) -> QpResult:
        solver = self._solvers.get(problem.key)
        if solver is None:
            eq_mask = np.ones(problem.A_eq.shape, dtype=bool)
            in_mask = problem.A_in != 0.0
            in_mask[ROWS_PER_FOOT * sum(problem.active.values()):] = True  # joint-limit rows: dense, any value
            bounded = np.isfinite(problem.upper)
            solver = self._solvers[problem.key] = make_qp(self.params.torque_qp_backend, problem.P.shape[0], eq_mask,
                                                          in_mask, bounded, rebuild=self.rebuild)
        return solver.solve(problem.P, problem.g, problem.A_eq, problem.b_eq, problem.A_in, problem.b_in,
                            problem.lower, problem.upper)

    def _world_wrenches(self, x: np.ndarray, active: dict[str, bool], terms: DynamicsTerms) -> dict[str, np.ndarray]:
        """Wrench per foot in world axes at the contact point (zeros for a foot that is not a contact)."""
        out, i = {}, 0
        for foot in FEET:
            if active[foot]:
                f = x[self.nj + WRENCH * i : self.nj + WRENCH * (i + 1)]
                R = terms.feet[foot].rotation
                out[foot] = np.concatenate([R.dot(f[:3]), R.dot(f[3:])])
                i += 1
            else:
                out[foot] = np.zeros(WRENCH)
        return out


__all__ = ["MOMENTUM_ROWS", "POSTURE_ROW", "QpLayout", "QpProblem", "TASK_ROWS", "TORQUE_LIMIT_TOLERANCE", "TaskRow", "TorqueQp"]
