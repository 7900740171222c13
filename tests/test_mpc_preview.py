"""LQ preview control (Kajita 2003, paper II-C): the unconstrained limit of the MPC."""

from __future__ import annotations

import numpy as np
from mpc_fixtures import walk_plan

from wpgen.mpc.backends import MpcProblem, TickData, make_backend
from wpgen.mpc.backends.condensed import UNCONSTRAINED
from wpgen.mpc.horizon import PreviewWindows
from wpgen.mpc.polygon import SupportPolygons
from wpgen.mpc.preview import PreviewController, preview_gains
from wpgen.params import MpcParams
from wpgen.robot import load_robot

ROBOT = load_robot("icub")


def test_preview_law_is_the_long_horizon_limit_of_the_unconstrained_mpc() -> None:
    """Without edges, eq. 19 over a 10 s window applies the infinite-horizon LQ input of eq. 11."""
    problem = MpcProblem.from_params(MpcParams(horizon_samples=1000), 0.01)
    plan = walk_plan(4, 0.1)
    windows = PreviewWindows(plan, ROBOT.soles, 0.0, problem.horizon, problem.dt)
    mpc, preview = make_backend("condensed", problem), PreviewController(problem)
    rng = np.random.default_rng(2)
    for k in (0, 120, 250, 400):
        chi = np.vstack([plan.schedule.zmp_ref[k], rng.normal(0.0, 0.05, (2, 2))])
        walking = windows.tick(chi, float(plan.schedule.t[k]))
        unbounded = SupportPolygons(np.zeros_like(walking.polygons.normals), np.ones_like(walking.polygons.offsets))
        tick = TickData(chi, walking.zmp_ref, unbounded)
        solution = mpc.solve(tick)
        assert solution.status == UNCONSTRAINED
        np.testing.assert_allclose(preview.control(tick, 0.0)[0], solution.jerk, atol=1e-6)


def test_a_held_reference_is_reached_exactly() -> None:
    """The tail gain accounts for the reference held past the window: no steady-state error."""
    problem = MpcProblem.from_params(MpcParams(), 0.01)
    gains = preview_gains(problem.model, problem.horizon, problem.zmp_weight, problem.jerk_weight)
    target = np.array([0.05, -0.02])
    chi = np.zeros((3, 2))
    for _ in range(2000):
        jerk = -gains.state @ chi + gains.preview.sum() * target
        chi = problem.model.step(chi, jerk)
    np.testing.assert_allclose(chi[0], target, atol=1e-9)
    np.testing.assert_allclose(chi[1:], 0.0, atol=1e-9)
