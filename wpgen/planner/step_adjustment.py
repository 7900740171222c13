"""Step location and timing adaptation from the measured DCM (push recovery, issue 19; Khadiv et al. 2020).

The divergent component of motion (DCM) of the linear inverted pendulum on a stance ZMP ``u_0``,

    xi = c + c_dot / omega,   omega = sqrt(g / z)  [1/s],   xi_dot = omega (xi - u_0),

reaches, at the impact of the swing foot ``T`` [s] from now,

    xi_T = (xi - u_0) tau + u_0,   tau = exp(omega T)  [-]

and the walk goes on as planned when the DCM offset at that impact, ``b = xi_T - p_1``, from the next
stance ZMP ``p_1 = u + d`` (foothold ``u`` plus the sole's local ZMP ``d``, paper III-A), is the plan's
``b_nom``. The step adjuster solves, in ``x = (u_x, u_y, tau, b_x, b_y)``, the QP of Khadiv et al. 2020:

    min  w_u ||u - u_nom||^2 + w_tau (tau - tau_nom)^2 + w_b ||b - b_nom||^2
    s.t. (xi - u_0) tau + u_0 = u + d + b                           (the DCM dynamics, linear in x)
         ||u - x_stance|| <= d_max                                   (eq. 17c, a second-order cone; or
                                                                      step_adjustment_d_max when set)
         ^r P_l,y >= w_min                                           (eq. 17e, linear: the landing yaw is the plan's)
         exp(omega T_lo) <= tau <= exp(omega T_hi)                   (eq. 16 and the swing time left)

with ``b_nom = xi_ref(k_impact) - u_plan - d`` the plan's own DCM offset at its impact: ``xi_ref`` is the DCM of
the plan's ZMP reference ``p_ref`` (:func:`plan_dcm`), which the MPC follows; it moves with the plan, so an
adjusted plan (its later footholds moved with the adjusted one) keeps its offset. The landing yaw is the plan's,
so eq. 17d holds as planned. The impact is rounded to the control grid and the QP solved again with that ``tau``.
Equations 16-17 are the paper's (Dafarra et al. 2018); the QP is the step location and timing adaptation of Khadiv,
Herzog, Moosavian and Righetti, "Walking control based on step timing adaptation", IEEE T-RO 2020, for one step. When no foothold gives ``b = b_nom`` (the limits bind) the answer
is the best one of the QP, flagged ``saturated``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import clarabel
import numpy as np
import scipy.sparse

from wpgen.params import GRAVITY, PlannerParams
from wpgen.planner.timeline import SolePose
from wpgen.planner.types import Foot

CAPTURE_TOLERANCE = 0.005
"""[m] a DCM offset this close to the plan's counts as captured (else the adjustment is ``saturated``)."""


@dataclass(frozen=True)
class CaptureProblem:
    """The swing in progress as the step adjuster sees it (world frame).

    Attributes:
        xi: (2,) measured DCM [m].
        nominal_offset: (2,) b_nom, the plan's DCM offset at the impact (:meth:`StepAdjuster.nominal_offset`) [m].
        stance_zmp: (2,) u_0, the stance foot's ZMP reference [m].
        stance: The stance sole pose.
        foot: The swinging foot.
        target: Its planned foothold (its yaw is kept).
        landing_zmp: (2,) d, the landing sole's local ZMP from its origin, world [m].
        remaining: Planned time to the impact [s].
        remaining_bounds: (T_lo, T_hi) admissible time to the impact [s].
    """

    xi: np.ndarray
    nominal_offset: np.ndarray
    stance_zmp: np.ndarray
    stance: SolePose
    foot: Foot
    target: SolePose
    landing_zmp: np.ndarray
    remaining: float
    remaining_bounds: tuple[float, float]


@dataclass(frozen=True)
class Capture:
    """The adjusted step: foothold, time to the impact [s] (on the grid), DCM offset error [m], limits bound."""

    target: SolePose
    remaining: float
    offset_error: float
    saturated: bool
    status: str


def plan_dcm(zmp_ref: np.ndarray, omega: float, dt: float) -> np.ndarray:
    """(L, 2) DCM [m] of a ZMP reference (L, 2) [m] held over each period dt [s], ending at rest on its last row.

    Backwards from xi_L-1 = p_L-1: xi_k = p_k + exp(-omega dt) (xi_k+1 - p_k), the exact solution of
    xi_dot = omega (xi - p) over one period (the unique bounded DCM of the reference).
    """
    decay = math.exp(-omega * dt)
    p = np.asarray(zmp_ref, float)
    xi = np.empty_like(p)
    xi[-1] = p[-1]
    for k in range(len(p) - 2, -1, -1):
        xi[k] = p[k] + decay * (xi[k + 1] - p[k])
    return xi


class StepAdjuster:
    """The QP of the module docstring (clarabel), for one robot and one set of planner parameters.

    Args:
        params: Planner parameters (eq. 16-17 limits, ``step_adjustment_*`` weights).
        com_height: z of the linear inverted pendulum [m] (the MPC's table-cart height).
        dt: Control period [s] (impacts fall on its grid).
    """

    def __init__(self, params: PlannerParams, com_height: float, dt: float) -> None:
        self.params = params
        self.com_height = com_height
        self.omega = math.sqrt(GRAVITY / com_height)
        self.dt = dt
        self.threshold = params.step_adjustment_threshold

    def dcm(self, com: np.ndarray, com_vel: np.ndarray) -> np.ndarray:
        """(2,) xi = c + c_dot / omega [m] of a planar CoM position [m] and velocity [m/s]."""
        return np.asarray(com, float)[:2] + np.asarray(com_vel, float)[:2] / self.omega

    def solve(self, problem: CaptureProblem) -> Capture:
        """The adjusted foothold and impact: the QP with free tau, its T rounded to the grid, the QP again."""
        low, high = problem.remaining_bounds
        free = self._qp(problem, (self._tau(low), self._tau(high)))
        if free is None:
            return Capture(problem.target, problem.remaining, math.nan, True, "solver failed")
        samples = round(math.log(max(free[2], 1.0)) / self.omega / self.dt)
        samples = int(np.clip(samples, math.ceil(low / self.dt - 1e-9), math.floor(high / self.dt + 1e-9)))
        tau = self._tau(samples * self.dt)
        on_grid = self._qp(problem, (tau, tau))
        fixed = free if on_grid is None else on_grid
        offset_error = float(np.linalg.norm(fixed[3:] - problem.nominal_offset))
        target = SolePose(float(fixed[0]), float(fixed[1]), problem.target.yaw)
        saturated = offset_error > CAPTURE_TOLERANCE
        return Capture(target, samples * self.dt, offset_error, saturated,
                       "saturated: eq. 16-17 limits bind" if saturated else "captured")

    def _tau(self, remaining: float) -> float:
        return math.exp(self.omega * remaining)

    def _qp(self, problem: CaptureProblem, tau_bounds: tuple[float, float]) -> np.ndarray | None:
        """x = (u_x, u_y, tau, b_x, b_y) of the QP with tau in `tau_bounds` (equal bounds: tau fixed), None if unsolved."""
        p = self.params
        u_nom = np.array([problem.target.x, problem.target.y])
        x_nom = np.concatenate([u_nom, [self._tau(problem.remaining)], problem.nominal_offset])
        weights = np.array([p.step_adjustment_weight_position] * 2 + [p.step_adjustment_weight_timing]
                           + [p.step_adjustment_weight_offset] * 2)
        P = scipy.sparse.csc_matrix(np.diag(2.0 * weights))
        q = -2.0 * weights * x_nom
        r = problem.xi - problem.stance_zmp
        # zero cone: r tau - u - b = d - u_0 (and tau fixed when the bounds are equal)
        eq_a = [[-1.0, 0.0, r[0], -1.0, 0.0], [0.0, -1.0, r[1], 0.0, -1.0]]
        eq_b = list(problem.landing_zmp - problem.stance_zmp)
        if p.step_adjustment_lateral_only:  # t . (u - u_nom) = 0, t the landing sole's x axis
            t = np.array([math.cos(problem.target.yaw), math.sin(problem.target.yaw)])
            eq_a.append([t[0], t[1], 0.0, 0.0, 0.0])
            eq_b.append(float(t @ u_nom))
        low, high = tau_bounds
        ineq_a: list[list[float]] = []
        ineq_b: list[float] = []
        if high - low < 1e-12:
            eq_a.append([0.0, 0.0, 1.0, 0.0, 0.0])
            eq_b.append(low)
        else:
            ineq_a += [[0.0, 0.0, 1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0, 0.0]]
            ineq_b += [high, -low]
        s = problem.stance
        if problem.foot == "left":  # n_s . (u - x_s) >= w_min, n_s the stance (right) sole's y axis
            n = np.array([-math.sin(s.yaw), math.cos(s.yaw)])
            ineq_a.append([-n[0], -n[1], 0.0, 0.0, 0.0])
            ineq_b.append(-p.w_min - float(n @ [s.x, s.y]))
        else:  # n_u . (x_s - u) >= w_min, n_u the landing (right) sole's y axis
            n = np.array([-math.sin(problem.target.yaw), math.cos(problem.target.yaw)])
            ineq_a.append([n[0], n[1], 0.0, 0.0, 0.0])
            ineq_b.append(float(n @ [s.x, s.y]) - p.w_min)
        cone_a = [[0.0] * 5, [-1.0, 0.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0, 0.0]]  # (d_max, u - x_s) in the SOC
        cone_b = [p.d_max if p.step_adjustment_d_max is None else p.step_adjustment_d_max, -s.x, -s.y]
        A = scipy.sparse.csc_matrix(np.array(eq_a + ineq_a + cone_a))
        b = np.array(eq_b + ineq_b + cone_b)
        cones = [clarabel.ZeroConeT(len(eq_a)), clarabel.NonnegativeConeT(len(ineq_a)), clarabel.SecondOrderConeT(3)]
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        solution = clarabel.DefaultSolver(P, q, A, b, cones, settings).solve()
        if solution.status not in (clarabel.SolverStatus.Solved, clarabel.SolverStatus.AlmostSolved):
            return None
        return np.asarray(solution.x, float)


__all__ = ["CAPTURE_TOLERANCE", "Capture", "CaptureProblem", "StepAdjuster", "plan_dcm"]
