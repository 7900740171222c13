"""When the loop adjusts steps: the push-recovery state between the planner and the MPC (issue 19).

A recovery starts when, during a swing, the DCM of the measured CoM, ``xi = c + c_dot / omega``, leaves the DCM
of the MPC's predicted state (the plan the body is asked to follow) by more than
``planner.step_adjustment_threshold``; below it nothing changes, so an unpushed walk is the walk without step
adjustment. It starts only from a swing that was below the threshold before: a push in a double support is
balanced on both feet by the whole-body controller as without step adjustment (measured on ``straight``: taking
such a push over at the next lift-off, or solving the MPC from the measured CoM in the double support, lowered the
double-support thresholds, to 66 N from 103 N in position control). The recovery adjusts the
swing in progress and the ``step_adjustment_steps - 1`` swings after it: at every sample of those swings, up to ``step_adjustment_min_swing`` before their impact, the capture
QP (:class:`~wpgen.planner.step_adjustment.StepAdjuster`) chooses the foothold and impact and the planner moves
the step (:meth:`~wpgen.planner.stepper.RecedingPlanner.adjust`). While it lasts, in torque control, the MPC
solves from the measured CoM (position and velocity; ``PlanningLoop(recovery_from_measured=True)``): the plan's
CoM is one the pushed body cannot return to, and the MPC has to move the ZMP onto the adjusted support polygons
from where the body is. Position control keeps the MPC on its plan: its CoM loop corrects the IK's target by the
measured error to that plan, which a reset would cancel (measured: thresholds fell by a third with it).
While a recovery lasts, ``step_adjustment_sole_margin`` (unset by default) replaces the MPC's ``zmp_margin`` and the
torque QP's ``torque_cop_margin`` (:class:`~wpgen.architecture.PlanningLoop`): a push towards the stance foot's side
in single support (the DCM heads for that foot's outer edge, where no foothold of the swing foot can follow without
crossing) is balanced on the stance sole up to its edge.
With ``step_adjustment_momentum`` the measured DCM counts the centroidal angular momentum the body must shed
(:func:`~wpgen.planner.momentum_dcm.momentum_dcm`; the measured L less the reference motion's), both for the
threshold and for the capture: a push that the torque QP, holding its CoM task, takes into the body's rotation
still starts a recovery.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from wpgen.planner.adjusted_step import Swing
from wpgen.planner.momentum_dcm import momentum_dcm
from wpgen.planner.step_adjustment import CaptureProblem, StepAdjuster, plan_dcm
from wpgen.planner.stepper import RecedingPlanner
from wpgen.planner.timeline import Step

ADJUSTMENT_RESOLUTION = 0.001
"""[m] a capture that moves the foothold less than this (and keeps the impact) is not applied."""


class PushRecovery:
    """The recovery state of one walk (module docstring).

    Args:
        adjuster: The capture QP.
        planner: The receding planner whose swings it moves.
        n: Samples of the walk (no impact after the last one).
        mass: Robot mass [kg], for the momentum DCM (``step_adjustment_momentum``; its CoM height z is the
            adjuster's).
    """

    def __init__(self, adjuster: StepAdjuster, planner: RecedingPlanner, n: int, mass: float = float("nan")) -> None:
        self.adjuster = adjuster
        self.planner = planner
        self.n = n
        self.dt = planner.dt
        self.params = planner.params
        self.mass = mass
        self._remaining = 0  # swings still to adjust (0: no recovery under way)
        self._active: tuple[str, int] | None = None  # (foot, lift) of the swing being adjusted
        self._armed: tuple[str, int] | None = None  # a swing seen with the DCM error below the threshold

    def tick(self, k: int, chi: np.ndarray, com: np.ndarray, com_vel: np.ndarray,
             momentum: np.ndarray | None = None) -> bool:
        """Start, continue or end a recovery at sample k; True when the MPC should solve from the measured CoM.

        Args:
            k: Current sample.
            chi: (3, 2) the MPC's predicted state at k.
            com, com_vel: Measured CoM position [m] and velocity [m/s] at k.
            momentum: (3,) angular momentum about the CoM [kg m^2/s], world axes, that the body must shed: the
                measured one less the reference motion's (:class:`~wpgen.control.centroidal_momentum.
                CentroidalMomentum`); counted in the DCM with ``step_adjustment_momentum`` (None: the CoM's DCM).
        """
        xi = self.dcm(com, com_vel, momentum)
        found = self.planner.swing(k)
        key = None if found is None else (found[0].step.foot, found[0].step.lift)
        if self._remaining == 0:
            if found is None:
                return False
            if float(np.linalg.norm(xi - self.adjuster.dcm(chi[0], chi[1]))) <= self.adjuster.threshold:
                self._armed = key
                return False
            if key != self._armed:  # the swing started with the error above the threshold already
                return False
            self._remaining, self._active = self.params.step_adjustment_steps, key
        elif key is not None and key != self._active:
            if self._active is not None:
                self._remaining -= 1
                if self._remaining == 0:
                    self._active = None
                    return False
            self._active = key
        if found is not None:
            self._adjust(k, *found, xi)
        return True

    def dcm(self, com: np.ndarray, com_vel: np.ndarray, momentum: np.ndarray | None) -> np.ndarray:
        """(2,) the measured DCM [m]: the momentum DCM with ``step_adjustment_momentum`` and L given, else c + c_dot / omega."""
        if momentum is None or not self.params.step_adjustment_momentum:
            return self.adjuster.dcm(com, com_vel)
        return momentum_dcm(com, com_vel, momentum, self.mass, self.adjuster.com_height, self.adjuster.omega,
                            self.params.step_adjustment_momentum_gain)

    def _adjust(self, k: int, swing: Swing, nominal: Step, xi: np.ndarray) -> None:
        """Solve the capture QP for the swing at k and move it (unless within min_swing of its impact).

        The time to the impact T is bounded by eq. 16 (t_min <= elapsed + T <= t_max, the step counted from the
        stance foot's impact; ``step_adjustment_t_min`` instead of t_min when set) and by
        ``step_adjustment_min_swing`` <= T.
        """
        p, dt, step = self.params, self.dt, swing.step
        if (step.impact - k) * dt < p.step_adjustment_min_swing:
            return
        elapsed = (k - swing.stance_impact) * dt
        t_min = p.t_min if p.step_adjustment_t_min is None else p.step_adjustment_t_min
        low = max(p.step_adjustment_min_swing, t_min - elapsed)
        high = max(low, min(p.t_max - elapsed, (self.n - 1 - k) * dt))
        zmp = self.planner.zmp_preview(k)
        xi_ref = plan_dcm(zmp, self.adjuster.omega, dt)
        landing = self.planner.landing_zmp(step.foot, step.target)
        offset = xi_ref[min(step.impact - k, len(xi_ref) - 1)] - np.array([step.target.x, step.target.y]) - landing
        problem = CaptureProblem(xi, offset, zmp[0], swing.stance, step.foot, nominal.target, landing,
                                 (nominal.impact - k) * dt, (low, high))
        capture = self.adjuster.solve(problem)
        impact = k + round(capture.remaining / dt)
        moved = math.hypot(capture.target.x - step.target.x, capture.target.y - step.target.y)
        if moved <= ADJUSTMENT_RESOLUTION and impact == step.impact:
            return
        record: dict[str, Any] = {"dcm_error": float(np.linalg.norm(xi - xi_ref[0])),
                                  "offset_error": capture.offset_error, "saturated": capture.saturated,
                                  "reason": capture.status}
        self.planner.adjust(k, capture.target, impact, record)


__all__ = ["ADJUSTMENT_RESOLUTION", "PushRecovery"]
