"""Support polygons of the planned contacts as half-planes (the Z(t), z(t) of eq. 18).

At each sample the ZMP must lie in the sole rectangle of the stance foot
(single support) or in the convex hull of both rectangles (double support),
each rectangle shrunk by a margin. A polygon is stored as at most
``MAX_EDGES`` half-planes ``n . p <= b`` with unit outward normals n, so that
``b - n . p`` is the distance of p to the edge line [m]; unused rows have a
zero normal and ``PAD_OFFSET`` and can never be violated. The fixed row count
gives every QP backend a fixed sparsity.

The hull of rectangles shrunk by m lies at least m inside the hull of the
physical rectangles (a convex combination of points m inside their own
rectangle is m inside the hull), so the margin carries over to double support.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wpgen.errors import InfeasibleError
from wpgen.robot import SoleRectangle

MAX_EDGES = 8
"""Half-planes per sample: the hull of two rectangles has at most 8 edges."""

PAD_OFFSET = 1.0
"""Offset [m] of the padding rows (zero normal): 0 . p <= 1 always holds."""


@dataclass(frozen=True, eq=False)
class SupportPolygons:
    """Support polygon of every sample of a schedule.

    Attributes:
        normals: (L, MAX_EDGES, 2) unit outward edge normals, world (zero on padding rows).
        offsets: (L, MAX_EDGES) ``n . p <= offset`` inside [m].
    """

    normals: np.ndarray
    offsets: np.ndarray

    def __len__(self) -> int:
        return int(self.offsets.shape[0])

    def take(self, index: np.ndarray) -> "SupportPolygons":
        """The polygons of the samples `index` (an integer array)."""
        return SupportPolygons(self.normals[index], self.offsets[index])

    def holding_shifted(self, shift: np.ndarray) -> "SupportPolygons":
        """The polygons of the points p such that p and p + shift (L, 2) [m] both lie inside.

        Both polygons of a sample share their normals, so their intersection keeps them with
        the offsets min(b, b - n . shift): no extra rows (padding rows, n = 0, stay inert).
        """
        pushed = np.einsum("kri,ki->kr", self.normals, shift)
        return SupportPolygons(self.normals, self.offsets - np.maximum(pushed, 0.0))

    def margin(self, zmp: np.ndarray) -> np.ndarray:
        """(L,) signed distance of each (L, 2) point to its polygon's nearest edge line, >0 inside [m]."""
        return np.min(self.offsets - np.einsum("kri,ki->kr", self.normals, zmp), axis=1)


def convex_hull(points: np.ndarray) -> np.ndarray:
    """(V, 2) vertices of the convex hull of (P, 2) points, counter-clockwise (monotone chain)."""
    pts = sorted({(float(x), float(y)) for x, y in points})

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    upper: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 1e-15:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 1e-15:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def polygon_halfplanes(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Padded half-planes of a counter-clockwise convex polygon.

    Returns:
        normals (MAX_EDGES, 2) unit outward normals and offsets (MAX_EDGES,) [m].
    """
    normals = np.zeros((MAX_EDGES, 2))
    offsets = np.full(MAX_EDGES, PAD_OFFSET)
    edges = np.roll(vertices, -1, axis=0) - vertices
    outward = np.column_stack([edges[:, 1], -edges[:, 0]]) / np.linalg.norm(edges, axis=1)[:, None]
    count = len(vertices)
    normals[:count] = outward
    offsets[:count] = np.einsum("vi,vi->v", outward, vertices)
    return normals, offsets


def sustained_contacts(contact: np.ndarray) -> np.ndarray:
    """Contacts held over both sampling intervals around each sample.

    A foot that lands or lifts between two samples supports the ZMP only on
    part of the interval; counting it only where it is in contact at the
    sample and at both neighbours keeps the ZMP inside the support polygon
    between samples too (the ZMP moves along a near-straight chord in 10 ms).

    Args:
        contact: (L,) bool, foot in contact at each sample.
    """
    held = contact.copy()
    held[1:] &= contact[:-1]
    held[:-1] &= contact[1:]
    return held


def support_polygons(
    t: np.ndarray,
    lfoot: np.ndarray,
    rfoot: np.ndarray,
    lfoot_contact: np.ndarray,
    rfoot_contact: np.ndarray,
    soles: dict[str, SoleRectangle],
    margin: float,
) -> SupportPolygons:
    """Support polygon of each sample: the rectangles of the feet in contact, shrunk by `margin`.

    Args:
        t: (L,) sample times [s] (for error messages).
        lfoot, rfoot: (L, 4) sole poses (x, y, z, yaw), world [m, rad].
        lfoot_contact, rfoot_contact: (L,) bool.
        soles: Sole rectangle per foot, in the sole frame [m].
        margin: Distance the ZMP keeps from the physical edges [m].

    Raises:
        InfeasibleError: A sample with no foot in contact, or a margin that empties a sole.
    """
    shrunk = {side: rect.shrunk(margin) for side, rect in soles.items()}
    for side, rect in shrunk.items():
        if rect.x_min >= rect.x_max or rect.y_min >= rect.y_max:
            raise InfeasibleError("mpc", float(t[0]), f"zmp_margin {margin * 1e3:.1f} mm leaves no {side} sole area")
    # The feet of each sample keyed by their pose rounded to 1e-9 (rounded for all samples at once: a replan's
    # schedule has thousands of samples and a few dozen distinct polygons, each computed once, then gathered).
    rounded = {side: np.round(np.asarray(pose)[:, [0, 1, 3]], 9).tolist() for side, pose in (("left", lfoot),
                                                                                              ("right", rfoot))}
    contact = {"left": np.asarray(lfoot_contact, bool).tolist(), "right": np.asarray(rfoot_contact, bool).tolist()}
    poses = {"left": lfoot, "right": rfoot}
    ids: dict[tuple, int] = {}
    polygons: list[tuple[np.ndarray, np.ndarray]] = []
    index = []
    for k in range(len(t)):
        sides = [side for side in ("left", "right") if contact[side][k]]
        if not sides:
            raise InfeasibleError("mpc", float(t[k]), "no foot in contact: the ZMP has no support polygon")
        key = tuple((side, *rounded[side][k]) for side in sides)
        if key not in ids:
            corners = np.vstack([shrunk[side].corners_world(poses[side][k][0], poses[side][k][1], poses[side][k][3])
                                 for side in sides])
            ids[key] = len(polygons)
            polygons.append(polygon_halfplanes(convex_hull(corners)))
        index.append(ids[key])
    if not polygons:
        return SupportPolygons(np.zeros((0, MAX_EDGES, 2)), np.zeros((0, MAX_EDGES)))
    rows = np.array(index, dtype=np.intp)
    normals = np.stack([n for n, _ in polygons])[rows]
    offsets = np.stack([b for _, b in polygons])[rows]
    return SupportPolygons(normals, offsets)


__all__ = [
    "MAX_EDGES",
    "PAD_OFFSET",
    "SupportPolygons",
    "convex_hull",
    "polygon_halfplanes",
    "support_polygons",
    "sustained_contacts",
]
