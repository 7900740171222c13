"""The whole-body ZMP of a plan against its support polygon, and the momentum correction's passes.

A planning pass (planner, MPC, IK) gives joint trajectories; their whole-body ZMP
(:mod:`wpgen.dynamics.whole_body_zmp`) departs from the table-cart ZMP the MPC planned by the
shift s = p_wb - p_tc, mostly the swinging legs' angular momentum. The correction is a
dynamics filter (Kajita's, iterated): the next pass gives the MPC that shift per absolute
sample (``ZmpMpc(zmp_shift=s)``), which keeps p_tc + s, as well as p_tc, inside the support
polygon. The footholds do not depend on the CoM, so every pass plans the same
schedule, and the shift changes little between passes (the legs' motion is fixed by the
feet): the passes stop once the whole-body ZMP is ``momentum_margin`` inside the soles.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wpgen.ik.types import JointTrajectory
from wpgen.mpc.types import ComTrajectory
from wpgen.mpc.zmp_mpc import physical_margins
from wpgen.planner.types import WalkPlan
from wpgen.robot import Robot


@dataclass(frozen=True, eq=False)
class MultibodyZmp:
    """Whole-body ZMP of one planning pass.

    Attributes:
        zmp: (N, 2) whole-body ZMP [m] (``mbzmp_x|y`` of trajectory.parquet).
        shift: (N, 2) whole-body minus table-cart ZMP [m]: what the next pass feeds the MPC.
        margin: (N,) distance to the physical sole hull of the planned contacts, >0 inside [m].
        t: (N,) [s].
    """

    zmp: np.ndarray
    shift: np.ndarray
    margin: np.ndarray
    t: np.ndarray

    @property
    def margin_min(self) -> float:
        """Smallest margin [m] (negative: outside the soles)."""
        return float(self.margin.min())

    def summary(self) -> dict[str, Any]:
        """meta.json figures: min margin and max shift, where and when; samples outside the soles."""
        worst = int(np.argmin(self.margin))
        norm = np.hypot(self.shift[:, 0], self.shift[:, 1])
        largest = int(np.argmax(norm))
        outside = np.flatnonzero(self.margin < 0.0)
        return {
            "margin_min": float(self.margin[worst]),
            "margin_min_t": float(self.t[worst]),
            "margin_min_at": self.zmp[worst].tolist(),
            "samples_outside": int(outside.size),
            "first_outside_t": float(self.t[outside[0]]) if outside.size else None,
            "shift_max": float(norm[largest]),
            "shift_max_t": float(self.t[largest]),
            "shift_max_at": self.zmp[largest].tolist(),
            "shift_rms": float(np.sqrt(np.mean(norm**2))),
        }


def multibody_zmp(robot: Robot, plan: WalkPlan, com: ComTrajectory, joints: JointTrajectory) -> MultibodyZmp:
    """The whole-body ZMP of a planning pass, its shift from the table-cart ZMP and its support margin."""
    from wpgen.dynamics.whole_body_zmp import whole_body_zmp

    zmp = whole_body_zmp(robot, joints)
    return MultibodyZmp(zmp, zmp - com.zmp, physical_margins(plan, zmp, robot.soles), np.asarray(joints.t, float))


def passes_summary(final: MultibodyZmp, margins: list[float], correction: bool, target: float,
                   failed: dict[str, Any] | None = None) -> dict[str, Any]:
    """meta.json ``solver.multibody_zmp``: the final pass's figures and the passes that led to it.

    Args:
        final: The pass written to the run folder.
        margins: Whole-body ZMP min margin of every pass, in order [m].
        correction: ``mpc.momentum_correction``.
        target: ``mpc.momentum_margin`` [m].
        failed: {"pass", "error"} of a pass that failed (IK out of reach, ...), which ended the passes.
    """
    return {
        "momentum_correction": correction,
        "passes": len(margins),
        "pass_margin_min": margins,
        "target_margin": target,
        "target_met": final.margin_min >= target,
        "failed_pass": failed,
        **final.summary(),
    }


__all__ = ["MultibodyZmp", "multibody_zmp", "passes_summary"]
