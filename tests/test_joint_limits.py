"""The torque QP's joint-limit bounds (controller.torque_joint_limits, Del Prete 2018): a joint that accelerates as
much as they allow never passes its limit, they do not bind far from it, and a joint beyond it brakes."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from wpgen.control.joint_limits import acceleration_bounds, upper_acceleration_bound

DT = 0.01
BRAKING = 30.0


@settings(max_examples=200, deadline=None)
@given(q=st.floats(-0.5, 0.49), v=st.floats(-3.0, 3.0))
def test_the_largest_acceleration_allowed_never_passes_the_limit(q: float, v: float) -> None:
    """From a viable state (it can stop before the limit at BRAKING), accelerating by the upper bound at every period
    keeps the joint below its limit (exact double integrator over each period) for a whole second."""
    limit = 0.5
    if v > 0 and v**2 > 2 * BRAKING * (limit - q):
        return  # not viable: no bound can keep it inside (it brakes at BRAKING, tested below)
    for _ in range(100):
        a = float(upper_acceleration_bound(np.array([limit - q]), np.array([v]), DT, BRAKING)[0])
        assert a >= -BRAKING - 1e-9
        q, v = q + v * DT + 0.5 * a * DT**2, v + a * DT
        assert q <= limit + 1e-9, (q, v, a)


def test_the_bounds_are_loose_far_from_the_limits_and_brake_beyond() -> None:
    lower, upper = np.array([-0.5, -np.inf]), np.array([0.5, np.inf])
    a_min, a_max = acceleration_bounds(np.array([0.0, 3.0]), np.array([0.0, 9.0]), lower, upper, DT, BRAKING, 0.02)
    assert a_max[0] > 500.0 and a_min[0] < -500.0  # at rest mid-range: far beyond what the motors give
    assert a_max[1] == np.inf and a_min[1] == -np.inf  # no range: no bound
    a_min, a_max = acceleration_bounds(np.array([0.55]), np.array([2.0]), lower[:1], upper[:1], DT, BRAKING, 0.02)
    assert a_max[0] == -BRAKING and a_min[0] <= a_max[0]  # beyond the limit, moving on: brake at BRAKING
