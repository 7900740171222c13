"""The simulation table ``sim_<mode>.parquet``: one row per 10 ms plan sample (CONTRACT.md columns and wpgen's extras)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from wpgen.architecture import BodyReferences
from wpgen.estimation import EstimatedState
from wpgen.sim.measure import Measurement

EST_COLUMNS = (["est_base_x", "est_base_y", "est_base_z", "est_base_qw", "est_base_qx", "est_base_qy", "est_base_qz",
                "est_com_x", "est_com_y", "est_com_z", "est_com_vx", "est_com_vy", "est_com_vz"]
               + [f"est_{foot}_{axis}" for foot in ("lfoot", "rfoot") for axis in ("x", "y", "z", "yaw")]
               + ["est_lfoot_contact", "est_rfoot_contact"])
"""The floating-base estimate of the sample (:class:`~wpgen.estimation.FloatingBaseEstimator`), beside the truth:
base origin [m] and orientation (w, x, y, z), CoM [m] and its velocity [m/s], soles (x, y, z [m], yaw [rad]) in the
world frame; ``est_*_contact`` the Schmitt trigger's contact state (0.0/1.0, floats). Every est_ column is NaN where the estimator does not run
(ideal sensors on the ground truth, :attr:`~wpgen.loop.closed_loop.Sensing.estimates`)."""

STATUS_CODES = {"ok": 0, "solved": 0, "uncorrected": 1, "relaxed": 1, "held": 2, "fallback": 3}
"""``command_status`` column: how the command of each sample was obtained (0 as asked; 1 position: the CoM
correction dropped, torque: high-priority tasks relaxed into the cost; 2 the last command held)."""


class SimLog:
    """Rows of the simulation table, one per control sample.

    The truth (MuJoCo's exact state at t_k: every column without a prefix, as before issue 17), the references
    of sample k, the command computed for sample k (``q_ref_*``, ``com_target_*``, ``command_status``: computed
    from the state of t_(k-1); with ``controller.delay`` it acts later) and the estimate (:data:`EST_COLUMNS`).
    Beside them: ``lfoot_roll|pitch``, ``rfoot_roll|pitch`` [rad], the soles' roll and pitch (ZYX Euler angles of
    the sole frame in the world, :func:`~wpgen.sim.measure.sole_tilt`), and ``zmp_x|y`` [m], the planned ZMP of
    the sample (the MPC's table-cart ZMP C chi_k, eq. 7, as ``trajectory.parquet``'s ``zmp_x|y``).
    """

    def __init__(self, joints: tuple[str, ...]) -> None:
        self.joints = joints
        self.rows: list[np.ndarray] = []
        self.columns = (
            ["t", "com_x", "com_y", "com_z", "com_ref_x", "com_ref_y", "com_ref_z",
             "com_target_x", "com_target_y", "com_target_z", "com_vx", "com_vy", "com_vz"]
            + [f"{foot}_{axis}" for foot in ("lfoot", "rfoot", "lfoot_ref", "rfoot_ref") for axis in ("x", "y", "z", "yaw")]
            + ["lfoot_roll", "lfoot_pitch", "rfoot_roll", "rfoot_pitch"]
            + ["lfoot_contact_ref", "rfoot_contact_ref", "left_load_ref", "zmp_x", "zmp_y"]
            + ["lfoot_fz", "rfoot_fz", "lfoot_cop_x", "lfoot_cop_y", "rfoot_cop_x", "rfoot_cop_y", "cop_x", "cop_y"]
            + [f"{foot}_{c}" for foot in ("lfoot", "rfoot") for c in ("fx", "fy", "tx", "ty", "tz")]
            + ["base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"]
            + [f"q_{j}" for j in joints] + [f"q_ref_{j}" for j in joints] + [f"tau_{j}" for j in joints]
            + ["command_status"] + EST_COLUMNS
        )

    def append(self, m: Measurement, refs: BodyReferences, com_target: np.ndarray, q_ref: np.ndarray,
               status: int, zmp: np.ndarray, est: EstimatedState | None) -> None:
        """One row: the truth `m`, the references, the command computed for the sample, the estimate (None: NaN)."""
        left, right = m.contacts["left"], m.contacts["right"]
        self.rows.append(np.concatenate([
            [refs.t], m.com, refs.com, com_target, m.com_vel,
            m.lfoot, m.rfoot, refs.lfoot, refs.rfoot, m.lfoot_tilt, m.rfoot_tilt,
            [float(refs.lfoot_contact), float(refs.rfoot_contact), refs.left_load], zmp,
            [left.fz, right.fz], left.cop, right.cop, m.cop(),
            left.force[:2], left.torque, right.force[:2], right.torque,
            m.base_position, m.base_quat_wxyz, m.q, q_ref, m.tau, [status],
            self._estimate(est),
        ]))

    @staticmethod
    def _estimate(est: EstimatedState | None) -> np.ndarray:
        if est is None:
            return np.full(len(EST_COLUMNS), np.nan)
        return np.concatenate([est.base_position, est.base_quat_wxyz, est.com, est.com_vel, est.lfoot, est.rfoot,
                               [float(est.contacts["left"].loaded), float(est.contacts["right"].loaded)]])

    def frame(self) -> pd.DataFrame:
        data = np.vstack(self.rows) if self.rows else np.zeros((0, len(self.columns)))
        frame = pd.DataFrame(data, columns=self.columns)
        for c in ("lfoot_contact_ref", "rfoot_contact_ref", "command_status"):
            frame[c] = frame[c].astype(np.int8)
        return frame


__all__ = ["EST_COLUMNS", "STATUS_CODES", "SimLog"]
