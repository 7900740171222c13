"""The feet's contact geometry from the URDF's collision primitives: contact points, sole rectangle, depth.

A foot touches the floor through one box (iCub, Talos) or a few spheres (the Unitree G1: four). Each
primitive gives its lowest points in the sole frame: a box its four bottom corners, a sphere the point
below its centre. From them come the sole rectangle the planner and the MPC keep the ZMP in, and the
height of the contact surface below the sole frame (the torque QP's contact points, the MJCF's floor).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wpgen.errors import ModelError


@dataclass(frozen=True)
class SoleRectangle:
    """Sole rectangle in the sole frame [m] (x forward, y left)."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def corners(self) -> np.ndarray:
        """(4, 2) corners, counter-clockwise, in the sole frame [m]."""
        return np.array(
            [[self.x_min, self.y_min], [self.x_max, self.y_min], [self.x_max, self.y_max], [self.x_min, self.y_max]]
        )

    def corners_world(self, x: float, y: float, yaw: float) -> np.ndarray:
        """(4, 2) corners in the world for a sole at (x, y) with yaw [rad]."""
        c, s = np.cos(yaw), np.sin(yaw)
        rot = np.array([[c, -s], [s, c]])
        return self.corners() @ rot.T + np.array([x, y])

    def shrunk(self, margin: float) -> "SoleRectangle":
        """The rectangle moved `margin` [m] inwards on every side."""
        return SoleRectangle(self.x_min + margin, self.x_max - margin, self.y_min + margin, self.y_max - margin)

    def to_dict(self) -> dict[str, float]:
        return {"x_min": self.x_min, "x_max": self.x_max, "y_min": self.y_min, "y_max": self.y_max}


BOX_CORNER_SIGNS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)


def foot_points(model: Any, collision_model: Any, sole: str, geoms: tuple[str, ...], q: np.ndarray | None = None
                ) -> np.ndarray:
    """(n, 3) lowest points of the foot's collision primitives in the sole frame [m].

    Boxes give their four lowest corners (along the sole's z), spheres the point below their centre.

    Raises:
        ModelError: a geometry the collision model lacks (naming the valid ones), or neither a box nor a sphere.
    """
    import pinocchio as pin

    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model) if q is None else q)
    gdata = pin.GeometryData(collision_model)
    pin.updateGeometryPlacements(model, data, collision_model, gdata)
    T_world_sole = data.oMf[model.getFrameId(sole)]
    names = [g.name for g in collision_model.geometryObjects]
    points = []
    for name in geoms:
        if name not in names:
            raise ModelError(f"no collision geometry '{name}' in the URDF; valid: {', '.join(names) or '(none)'}")
        gid = collision_model.getGeometryId(name)
        T_sole_geom = T_world_sole.actInv(gdata.oMg[gid])
        shape = collision_model.geometryObjects[gid].geometry
        centre = np.asarray(T_sole_geom.translation)
        if hasattr(shape, "halfSide"):
            corners = centre + (BOX_CORNER_SIGNS * np.asarray(shape.halfSide)) @ np.asarray(T_sole_geom.rotation).T
            points.extend(corners[np.argsort(corners[:, 2])[:4]])
        elif hasattr(shape, "radius") and type(shape).__name__ == "Sphere":
            points.append(centre - np.array([0.0, 0.0, float(shape.radius)]))
        else:
            raise ModelError(f"foot collision geometry '{name}' is a {type(shape).__name__}; a box or spheres expected")
    return np.array(points)


def sole_rectangle(points: np.ndarray) -> SoleRectangle:
    """The largest axis-aligned rectangle inside the contact points' outline [m].

    Each side is the innermost of the points beyond the centre on that side: a box's four corners give the
    box, and the G1's trapezoid of spheres (rear pair 5 cm apart, front pair 6 cm) gives the rectangle
    inside it, never a corner the foot cannot push on.
    """
    xy = np.asarray(points)[:, :2]
    centre = 0.5 * (xy.min(axis=0) + xy.max(axis=0))
    lower = [float(xy[xy[:, k] < centre[k], k].max()) if np.any(xy[:, k] < centre[k]) else float(centre[k])
             for k in (0, 1)]
    upper = [float(xy[xy[:, k] > centre[k], k].min()) if np.any(xy[:, k] > centre[k]) else float(centre[k])
             for k in (0, 1)]
    return SoleRectangle(lower[0], upper[0], lower[1], upper[1])


__all__ = ["SoleRectangle", "foot_points", "sole_rectangle"]
