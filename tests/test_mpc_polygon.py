"""Support polygons as half-planes (eq. 18): rectangles, hulls, margins, contacts held between samples."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wpgen.errors import InfeasibleError
from wpgen.mpc.polygon import convex_hull, polygon_halfplanes, support_polygons, sustained_contacts
from wpgen.robot import load_robot

SOLES = load_robot("icub").soles


def _polygons(lfoot, rfoot, lcontact, rcontact, margin):
    lfoot, rfoot = np.atleast_2d(lfoot), np.atleast_2d(rfoot)
    n = len(lfoot)
    return support_polygons(np.arange(n) * 0.01, lfoot, rfoot, np.asarray(lcontact), np.asarray(rcontact),
                            SOLES, margin)


def test_single_support_is_the_shrunk_rectangle_rotated_with_the_foot() -> None:
    yaw = 0.4
    pose = np.array([0.3, 0.1, 0.0, yaw])
    polygons = _polygons(pose, pose, [True], [False], margin=0.01)
    rect = SOLES["left"]
    shrunk = rect.shrunk(0.01).corners_world(0.3, 0.1, yaw)
    np.testing.assert_allclose(polygons.margin(shrunk), 0.0, atol=1e-12)
    physical = rect.corners_world(0.3, 0.1, yaw)
    np.testing.assert_allclose(polygons.margin(physical), -0.01, atol=1e-12)
    centre = np.array([[0.3 + 0.0265 * math.cos(yaw) - 0.005 * math.sin(yaw),
                        0.1 + 0.0265 * math.sin(yaw) + 0.005 * math.cos(yaw)]])
    np.testing.assert_allclose(polygons.margin(centre), 0.036 - 0.01, atol=1e-12)


def test_double_support_is_the_hull_of_both_feet() -> None:
    left, right = np.array([0.1, 0.07, 0.0, 0.2]), np.array([0.0, -0.07, 0.0, -0.1])
    polygons = _polygons(left, right, [True], [True], margin=0.0)
    corners = np.vstack([SOLES["left"].corners_world(0.1, 0.07, 0.2), SOLES["right"].corners_world(0.0, -0.07, -0.1)])
    margins = polygons.margin(corners)
    assert margins.min() >= -1e-12
    assert np.sum(np.abs(margins) < 1e-12) >= 4  # the hull's vertices are feet corners
    between = np.array([[0.05, 0.0]])  # between the feet: outside both soles, inside their hull
    assert polygons.margin(between)[0] > 0.02


def test_hull_of_shrunk_feet_keeps_the_margin_from_the_physical_hull() -> None:
    rng = np.random.default_rng(1)
    margin = 0.01
    for _ in range(20):
        left = np.array([*rng.uniform(-0.1, 0.1, 2) + [0, 0.08], 0.0, rng.uniform(-0.3, 0.3)])
        right = np.array([*rng.uniform(-0.1, 0.1, 2) - [0, 0.08], 0.0, rng.uniform(-0.3, 0.3)])
        inner = _polygons(left, right, [True], [True], margin)
        outer = _polygons(left, right, [True], [True], 0.0)
        vertices = convex_hull(np.vstack([SOLES["left"].shrunk(margin).corners_world(*left[[0, 1, 3]]),
                                          SOLES["right"].shrunk(margin).corners_world(*right[[0, 1, 3]])]))
        weights = rng.dirichlet(np.ones(len(vertices)), size=200)
        points = weights @ vertices  # random points of the constrained polygon
        assert inner.margin(points).min() >= -1e-12
        assert outer.margin(points).min() >= margin - 1e-12


def test_halfplanes_are_padded_to_a_fixed_row_count() -> None:
    normals, offsets = polygon_halfplanes(SOLES["left"].corners())
    assert normals.shape == (8, 2) and offsets.shape == (8,)
    np.testing.assert_allclose(np.linalg.norm(normals[:4], axis=1), 1.0)
    assert np.all(normals[4:] == 0.0) and np.all(offsets[4:] > 0.0)


def test_a_foot_counts_only_when_in_contact_on_both_sides_of_a_sample() -> None:
    contact = np.array([True, True, False, False, True, True, True])
    np.testing.assert_array_equal(sustained_contacts(contact), [True, False, False, False, False, True, True])


def test_a_sample_without_contact_raises_naming_its_time() -> None:
    pose = np.zeros((3, 4))
    with pytest.raises(InfeasibleError, match=r"mpc at t=0\.01 s: no foot in contact"):
        _polygons(pose, pose, [True, False, True], [False, False, True], margin=0.01)


def test_a_margin_wider_than_the_sole_raises() -> None:
    pose = np.zeros(4)
    with pytest.raises(InfeasibleError, match="zmp_margin 40.0 mm leaves no left sole area"):
        _polygons(pose, pose, [True], [True], margin=0.04)
