"""A swing foot retargeted mid-step to a new foothold and impact, without a jump in its reference (issue 19).

From the sample ``k0`` of the retarget, with the reference's position ``p_0`` and velocity ``v_0`` there
(central difference of the old reference), the planar pose (x, y, yaw) follows the cubic Hermite

    p(s) = h00(s) p_0 + h10(s) D v_0 + h01(s) u,   s = (k - k0) / n_p,  D = n_p dt  [s]
    h00 = 2s^3 - 3s^2 + 1,  h10 = s^3 - 2s^2 + s,  h01 = -2s^3 + 3s^2

to the new foothold ``u`` with zero velocity, ``n_p = n - PLANAR_LEAD / dt`` samples after ``k0`` (at least
two), and stays there until the new impact ``k0 + n``. The height keeps the old profile,
time-scaled from its rest ``[k0, k_impact_old]`` onto ``[k0, k0 + n]``, plus ``(v_0,z - v_scaled) D h10(s)`` so
that its velocity stays continuous at ``k0`` too (it still lands at z = 0 with zero velocity).
"""

from __future__ import annotations

import numpy as np

from wpgen.planner.angles import unwrap_near
from wpgen.planner.timeline import SolePose

PLANAR_LEAD = 0.1
"""[s] a retargeted sole reaches its new foothold this long before the impact and comes down onto it: a swing
foot lands early when the body sags (about 0.1 s in MuJoCo after a push), and would be dragged on the floor."""


def hermite(s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(h00, h10, h01) of the cubic Hermite at s in [0, 1]."""
    return 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2


def retarget_swing(old: np.ndarray, target: SolePose, samples: int, dt: float) -> np.ndarray:
    """Rows k0+1 .. k0+samples-1 of a swing foot (x, y, z, yaw) retargeted at k0 (module docstring).

    Args:
        old: (m + 2, 4) the old reference at samples k0-1 .. k0+m, its impact k0+m (m >= 1).
        target: The new foothold (yaw on any branch: taken nearest the current yaw).
        samples: n, samples from k0 to the new impact (>= 2).
        dt: Control period [s].

    Returns:
        (n - 1, 4) sole poses; at k0 + n the foot lands at `target`.
    """
    p0, v0 = old[1], (old[2] - old[0]) / (2.0 * dt)
    planar_samples = max(2, samples - round(PLANAR_LEAD / dt))
    s = np.minimum(np.arange(1, samples) / planar_samples, 1.0)
    h00, h10, h01 = hermite(s)
    goal = np.array([target.x, target.y, unwrap_near(target.yaw, float(p0[3]))])
    planar = h00[:, None] * p0[[0, 1, 3]] + h10[:, None] * planar_samples * dt * v0[[0, 1, 3]] + h01[:, None] * goal
    duration = samples * dt
    h10 = hermite(np.arange(1, samples) / samples)[1]
    rest = len(old) - 2  # m: old samples from k0 to the old impact
    scale = rest / samples
    z = np.interp(np.arange(1, samples) * scale, np.arange(rest + 1), old[1:, 2])
    z = np.maximum(z + (v0[2] - v0[2] * scale) * duration * h10, 0.0)
    return np.column_stack((planar[:, 0], planar[:, 1], z, planar[:, 2]))


__all__ = ["PLANAR_LEAD", "hermite", "retarget_swing"]
