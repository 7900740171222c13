"""Receding-horizon ZMP MPC (eq. 19) over walk plans: polygon, table-cart consistency, rest, replans, baselines."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.spatial
from mpc_fixtures import replanned_walk, walk_plan

from wpgen.errors import InfeasibleError, InputError
from wpgen.mpc import track_zmp
from wpgen.mpc.types import ComTrajectory
from wpgen.params import GRAVITY, MpcParams
from wpgen.planner.types import ContactSchedule, PlanSegment, WalkPlan
from wpgen.robot import load_robot
from wpgen.timing import Timings

ROBOT = load_robot("icub")
PARAMS = MpcParams(**ROBOT.defaults["mpc"])
SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"


def _planner_plan(name: str) -> WalkPlan:
    from wpgen.planner import plan_walk
    from wpgen.scenario import load_scenario, stage_params

    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    return plan_walk(scenario.reference, scenario.duration, stage_params(scenario, ROBOT.defaults)["planner"])


PLANS = {
    "straight": lambda: walk_plan(6, 0.1),
    "turning": lambda: walk_plan(6, 0.12, 0.15),
    "brisk_turning": lambda: walk_plan(6, 0.2, 0.1, step_time=0.7, double_support=0.1),  # the feet bind
    "replanned": replanned_walk,
    "planner_straight": lambda: _planner_plan("straight"),
    "planner_turn_right": lambda: _planner_plan("turn_right"),
    "planner_waypoints": lambda: _planner_plan("turn_left_waypoints"),
}


@pytest.fixture(scope="module", params=sorted(PLANS))
def run(request: pytest.FixtureRequest) -> tuple[WalkPlan, ComTrajectory, Timings]:
    plan = PLANS[request.param]()
    timings = Timings()
    return plan, track_zmp(plan, PARAMS, ROBOT.soles, timings=timings), timings


def _physical_margin(schedule: ContactSchedule, k: int, point: np.ndarray, contacts: tuple[bool, bool]) -> float:
    """Signed distance of a point to the hull of the physical soles in contact (scipy hull: independent code)."""
    corners = [ROBOT.soles[side].corners_world(*pose[k, [0, 1, 3]])
               for side, pose, on in (("left", schedule.lfoot, contacts[0]), ("right", schedule.rfoot, contacts[1]))
               if on]
    hull = scipy.spatial.ConvexHull(np.vstack(corners))
    return float(-np.max(hull.equations[:, :2] @ point + hull.equations[:, 2]))


def test_zmp_is_inside_the_physical_sole_polygon_at_every_sample(run) -> None:
    plan, com, _ = run
    s = plan.schedule
    margins = np.array([_physical_margin(s, k, com.zmp[k], (s.lfoot_contact[k], s.rfoot_contact[k]))
                        for k in range(len(s))])
    assert com.stats["slack"]["samples"] == 0
    assert margins.min() >= PARAMS.zmp_margin - 1e-6, f"worst margin {margins.min() * 1e3:.2f} mm"
    assert com.stats["support_margin"]["min"] == pytest.approx(margins.min(), abs=1e-9)


def test_zmp_stays_inside_between_samples(run) -> None:
    plan, com, _ = run
    s = plan.schedule
    hg = PARAMS.com_height / GRAVITY
    worst = math.inf
    for k in range(len(s) - 1):
        contacts = (s.lfoot_contact[k] and s.lfoot_contact[k + 1], s.rfoot_contact[k] and s.rfoot_contact[k + 1])
        for tau in np.linspace(0.0, 0.01, 6)[1:-1]:  # exact motion under the applied jerk
            c, v, a, j = com.com[k, :2], com.com_vel[k, :2], com.com_acc[k, :2], com.jerk[k]
            position = c + v * tau + a * tau**2 / 2 + j * tau**3 / 6
            zmp = position - hg * (a + j * tau)
            worst = min(worst, _physical_margin(s, k, zmp, contacts))
    assert worst >= 0.5 * PARAMS.zmp_margin, f"worst margin between samples {worst * 1e3:.2f} mm"


def _finite_difference_zmp(com: ComTrajectory, *, exact: bool) -> np.ndarray:
    """c - z/g c'' at samples 1..n-2 from the CoM positions alone: c'' is their central second difference
    at 100 Hz (what check_run.py does), independent of the MPC's acceleration column and matrices.

    With `exact`, the difference is corrected for the jerk held over each period: for a piecewise-cubic c,
    c_{k+1} - 2 c_k + c_{k-1} = dt^2 c''_k + dt^3 / 6 (u_k - u_{k-1}) holds exactly.
    """
    dt, c = 0.01, com.com[:, :2]
    acc = (c[2:] - 2 * c[1:-1] + c[:-2]) / dt**2
    if exact:
        acc -= dt / 6 * (com.jerk[1:-1] - com.jerk[:-2])
    return c[1:-1] - com.com[1:-1, 2:3] / GRAVITY * acc


def test_zmp_column_is_the_table_cart_zmp_of_the_com_columns(run) -> None:
    _, com, _ = run
    assert np.abs(_finite_difference_zmp(com, exact=False) - com.zmp[1:-1]).max() <= 5e-3
    np.testing.assert_allclose(_finite_difference_zmp(com, exact=True), com.zmp[1:-1], atol=1e-9)


def test_com_ends_at_rest_between_the_feet(run) -> None:
    plan, com, _ = run
    s = plan.schedule
    assert np.abs(com.com_vel[-1]).max() < 2e-3
    assert np.abs(com.com_acc[-1]).max() < 2e-2
    centres = [rect.corners_world(*pose[-1, [0, 1, 3]]).mean(axis=0)
               for rect, pose in ((ROBOT.soles["left"], s.lfoot), (ROBOT.soles["right"], s.rfoot))]
    midpoint = (centres[0] + centres[1]) / 2
    assert np.linalg.norm(com.com[-1, :2] - midpoint) < 0.01


def test_one_row_per_plan_sample_at_constant_height(run) -> None:
    plan, com, timings = run
    np.testing.assert_array_equal(com.t, plan.schedule.t)
    assert com.com.shape == (len(plan.schedule), 3) and com.zmp.shape == (len(plan.schedule), 2)
    np.testing.assert_array_equal(com.com[:, 2], PARAMS.com_height)
    np.testing.assert_allclose(com.com[0, :2], plan.schedule.zmp_ref[0])
    assert timings.summary()["mpc"]["count"] == len(plan.schedule) - 1
    assert com.stats["fallbacks"]["count"] == 0 and com.stats["warnings"] == []


def test_a_replan_joins_without_a_jump() -> None:
    plan = replanned_walk()
    com = track_zmp(plan, PARAMS, ROBOT.soles)
    k = int(round(plan.segments[1].t_merge / 0.01))
    jerk_change = np.abs(np.diff(com.jerk[:-1], axis=0))
    assert jerk_change[k - 3:k + 3].max() < 0.5  # [m/s^3 per tick]: smooth through the merge point
    straight = track_zmp(walk_plan(6, 0.1), PARAMS, ROBOT.soles)
    # Before the merge both runs preview the same straight plan: identical motion.
    np.testing.assert_allclose(com.com[:k], straight.com[:k], atol=1e-12)
    assert np.abs(com.com[-1, :2] - straight.com[-1, :2]).max() > 0.05  # the replan turned the walk


def test_preview_control_matches_the_mpc_until_the_feet_bind() -> None:
    """Same weights (eq. 11), with and without eq. 18, on straight walks.

    With 1.3 s steps the polygon never binds and both give nearly the same CoM;
    with 0.7 s steps and 0.1 s double support the preview ZMP leaves the feet,
    the MPC's stays the margin inside.
    """
    runs = {}
    for name, timing in (("nominal", {"step_time": 1.3, "double_support": 0.65}),
                         ("brisk", {"step_time": 0.7, "double_support": 0.1})):
        plan = walk_plan(6, 0.1 if name == "nominal" else 0.2, **timing)
        runs[name] = plan, [track_zmp(plan, dataclasses.replace(PARAMS, kind=kind), ROBOT.soles)
                            for kind in ("mpc", "preview")]
    plan, (mpc, preview) = runs["nominal"]
    assert np.abs(mpc.com - preview.com).max() < 5e-3
    assert min(mpc.stats["support_margin"]["min"], preview.stats["support_margin"]["min"]) > PARAMS.zmp_margin
    plan, (mpc, preview) = runs["brisk"]
    assert mpc.stats["support_margin"]["min"] >= PARAMS.zmp_margin - 1e-6
    assert preview.stats["support_margin"]["samples_outside"] > 0
    assert any("outside the physical support polygon" in w for w in preview.stats["warnings"])
    for com in (mpc, preview):
        error = np.linalg.norm(com.zmp - plan.schedule.zmp_ref, axis=1)
        assert np.sqrt(np.mean(error**2)) < 0.03
        np.testing.assert_allclose(com.com[-1, :2], plan.schedule.zmp_ref[-1], atol=2e-3)
    assert (mpc.stats["kind"], preview.stats["kind"]) == ("mpc", "preview")


def test_an_unreachable_reference_uses_slack_and_is_flagged() -> None:
    plan = walk_plan(4, 0.3, step_time=0.3, double_support=0.02)  # 30 cm steps in 0.3 s, 20 ms double support
    com = track_zmp(plan, PARAMS, ROBOT.soles)
    slack = com.stats["slack"]
    assert slack["samples"] > 0 and slack["max"] > 0.01
    walking = plan.footholds[2].lift_time, plan.footholds[-1].impact_time
    assert walking[0] <= slack["first_t"] <= slack["last_t"] <= walking[1]
    assert slack["max"] == pytest.approx(com.slack.max())
    assert any("unreachable" in w and f"t={slack['first_t']:.2f} s" in w for w in com.stats["warnings"])
    # The reported ZMP is the one of the CoM motion, wherever the slack let it leave the polygon.
    np.testing.assert_allclose(_finite_difference_zmp(com, exact=True), com.zmp[1:-1], atol=1e-9)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ({"kind": "lqr"}, "mpc.kind: 'lqr' is not one of mpc, preview"),
        ({"backend": "cplex"}, "unknown QP backend 'cplex'; available: auto, .*condensed"),
        ({"horizon_samples": 60}, r"mpc.horizon_samples: expected an integer of at least 100 \(1.0 s at 0.01 s\), got 60"),
        ({"jerk_weight": 0.0}, r"mpc.jerk_weight: 0.0 must be > 0"),
        ({"slack_weight": "1.0e6"}, "mpc.slack_weight: expected a number, got '1.0e6'"),
        ({"zmp_margin": -0.01}, "mpc.zmp_margin: -0.01 must be >= 0"),
    ],
)
def test_bad_parameters_are_refused(override: dict, message: str) -> None:
    with pytest.raises(InputError, match=message):
        track_zmp(walk_plan(2), dataclasses.replace(PARAMS, **override), ROBOT.soles)


def test_a_plan_at_another_rate_is_refused() -> None:
    with pytest.raises(InputError, match="sampled every 0.01 s, the MPC runs every 0.005 s"):
        track_zmp(walk_plan(2), PARAMS, ROBOT.soles, dt=0.005)


def test_a_plan_without_support_raises_naming_the_time() -> None:
    plan = walk_plan(2)
    s = plan.schedule
    k = 100
    lcontact, rcontact = s.lfoot_contact.copy(), s.rfoot_contact.copy()
    lcontact[k] = rcontact[k] = False
    broken = dataclasses.replace(s, lfoot_contact=lcontact, rfoot_contact=rcontact)
    bad = WalkPlan(plan.footholds, broken, (PlanSegment(0.0, broken),), "steps")
    with pytest.raises(InfeasibleError, match=r"mpc at t=1\.00 s: no foot in contact"):
        track_zmp(bad, PARAMS, ROBOT.soles)


def test_a_walk_that_cannot_be_balanced_raises_naming_the_time() -> None:
    plan = walk_plan(2)
    s = plan.schedule
    lfoot, rfoot = s.lfoot.copy(), s.rfoot.copy()
    lfoot[300:, 0] += 2.0  # both feet 2 m ahead from t = 3 s: no CoM motion can follow
    rfoot[300:, 0] += 2.0
    teleport = dataclasses.replace(s, lfoot=lfoot, rfoot=rfoot)
    bad = WalkPlan(plan.footholds, teleport, (PlanSegment(0.0, teleport),), "steps")
    with pytest.raises(InfeasibleError, match=r"mpc at t=2\.\d\d s: the CoM is 0\.\d\d m outside the support polygon: "
                       r"the walk cannot be balanced"):
        track_zmp(bad, PARAMS, ROBOT.soles)
