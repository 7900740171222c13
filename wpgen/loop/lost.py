"""A walk that is *lost*: the robot stands but no longer follows its plan.

A run is lost once MuJoCo's ground-truth horizontal CoM (the log's ``com_x|y``, never the estimate) has been
farther than ``controller.lost_com_error`` [m] from the loop's planned CoM of the same sample (``refs.com``, the
log's ``com_ref_x|y``: it already follows replanning and step adjustment) at every sample for
``controller.lost_time`` [s]. Like a fall, it ends the run there (``sim_<mode>.json``: ``lost: true``,
``t_lost``, ``lost_reason``; ``fell`` stays false, ``completed`` false).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

TIME_TOLERANCE = 1e-9
"""Slack on the time comparisons [s] (sample times are multiples of 10 ms in floating point)."""


@dataclass
class LostDetector:
    """Watches the horizontal CoM error sample by sample and says when the walk is lost.

    Args:
        com_error: The largest horizontal distance [m] of the measured CoM from the planned CoM that still counts
            as following the plan (``controller.lost_com_error``).
        time: How long [s] the error must stay above `com_error`, at every sample, for the walk to be lost
            (``controller.lost_time``; 0: the first sample above it).
    """

    com_error: float
    time: float
    since: float | None = None
    """Time [s] of the first sample of the current run of samples above `com_error` (None: the last was below)."""
    largest: float = 0.0
    """Largest horizontal error [m] of the current run of samples above `com_error`."""
    t_lost: float | None = None
    """Time [s] of the sample at which the walk was found lost (None: not lost)."""
    reason: str | None = None
    """Why it is lost: the error [m] at `t_lost`, the threshold [m], since when [s], the largest error [m]; or None."""
    error: float | None = None
    """Horizontal CoM error [m] at `t_lost` (None: not lost)."""

    def update(self, t: float, com: np.ndarray, com_ref: np.ndarray) -> bool:
        """Take the sample at `t` [s]: measured CoM `com` and planned CoM `com_ref` (world [m]; x, y used).

        Returns:
            True once the walk is lost (and at every later call).
        """
        if self.t_lost is not None:
            return True
        error = float(np.hypot(com[0] - com_ref[0], com[1] - com_ref[1]))
        if error <= self.com_error:
            self.since, self.largest = None, 0.0
            return False
        if self.since is None:
            self.since = t
        self.largest = max(self.largest, error)
        if t - self.since >= self.time - TIME_TOLERANCE:
            self.t_lost = t
            self.reason = (f"CoM {error:.3g} m off its plan: more than lost_com_error {self.com_error:g} m at every "
                           f"sample since t = {self.since:.2f} s ({t - self.since:.2f} s >= lost_time {self.time:g} s; "
                           f"largest {self.largest:.3g} m)")
            self.error = error
            return True
        return False


def horizontal_com_error(frame: pd.DataFrame) -> np.ndarray:
    """Horizontal distance [m] of the measured CoM from the planned CoM, per row of a simulation table."""
    return np.hypot(frame["com_x"].to_numpy() - frame["com_ref_x"].to_numpy(),
                    frame["com_y"].to_numpy() - frame["com_ref_y"].to_numpy())


def lost_time_of(frame: pd.DataFrame, com_error: float, time: float) -> tuple[float | None, str | None]:
    """The time [s] and the reason a simulation table (``com_*``, ``com_ref_*``, ``t``) is lost, else (None, None):
    the detector run over a stored table (the studies' check of runs made before it existed)."""
    detector = LostDetector(com_error, time)
    com = frame[["com_x", "com_y"]].to_numpy()
    ref = frame[["com_ref_x", "com_ref_y"]].to_numpy()
    for t, c, r in zip(frame["t"].to_numpy(), com, ref):
        if detector.update(float(t), c, r):
            break
    return detector.t_lost, detector.reason


__all__ = ["LostDetector", "TIME_TOLERANCE", "horizontal_com_error", "lost_time_of"]
