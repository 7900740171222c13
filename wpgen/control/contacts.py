"""Contact wrench constraints of eq. 27, ``C f <= b`` per foot in contact.

The wrench ``f = (f_x, f_y, f_z, m_x, m_y, m_z)`` is the floor's action on the foot at the
contact frame (bottom of the foot box, sole orientation, z up), in that frame's axes, so
that C and b are constant: the QP's sparsity *and values* of these rows never change.

Rows (11 per foot):

- unilateral: ``f_z >= f_min``;
- friction pyramid: ``|f_x| <= mu f_z``, ``|f_y| <= mu f_z`` (the pyramid circumscribes the
  cone; mu = 1/3 is a third of the simulated friction, 1.0);
- centre of pressure ``(-m_y / f_z, m_x / f_z)`` inside the sole rectangle shrunk by a margin;
- torsional friction ``|m_z| <= mu_t f_z`` (mu_t [m]).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wpgen.robot import SoleRectangle

ROWS_PER_FOOT = 11
"""Inequality rows of one contact."""


@dataclass(frozen=True)
class ContactRows:
    """``C f <= b`` for one foot: C (11, 6), b (11,)."""

    C: np.ndarray
    b: np.ndarray

    def slack(self, wrench_local: np.ndarray) -> np.ndarray:
        """(11,) ``b - C f``: non-negative when the wrench (contact frame axes) satisfies every row."""
        return self.b - self.C @ wrench_local


def contact_rows(sole: SoleRectangle, friction: float, torsional_friction: float, fz_min: float,
                 cop_margin: float = 0.0) -> ContactRows:
    """The rows of eq. 27 for a sole rectangle (sole frame [m]) and friction coefficients."""
    r = sole.shrunk(cop_margin)
    mu, mu_t = friction, torsional_friction
    #              fx    fy    fz        mx    my    mz
    C = np.array([
        [0.0, 0.0, -1.0, 0.0, 0.0, 0.0],  # f_z >= f_min
        [1.0, 0.0, -mu, 0.0, 0.0, 0.0],  # f_x <= mu f_z
        [-1.0, 0.0, -mu, 0.0, 0.0, 0.0],  # -f_x <= mu f_z
        [0.0, 1.0, -mu, 0.0, 0.0, 0.0],
        [0.0, -1.0, -mu, 0.0, 0.0, 0.0],
        [0.0, 0.0, -r.x_max, 0.0, -1.0, 0.0],  # cop_x = -m_y / f_z <= x_max
        [0.0, 0.0, r.x_min, 0.0, 1.0, 0.0],  # cop_x >= x_min
        [0.0, 0.0, -r.y_max, 1.0, 0.0, 0.0],  # cop_y = m_x / f_z <= y_max
        [0.0, 0.0, r.y_min, -1.0, 0.0, 0.0],  # cop_y >= y_min
        [0.0, 0.0, -mu_t, 0.0, 0.0, 1.0],  # m_z <= mu_t f_z
        [0.0, 0.0, -mu_t, 0.0, 0.0, -1.0],
    ])
    b = np.zeros(ROWS_PER_FOOT)
    b[0] = -fz_min
    return ContactRows(C=C, b=b)


__all__ = ["ROWS_PER_FOOT", "ContactRows", "contact_rows"]
