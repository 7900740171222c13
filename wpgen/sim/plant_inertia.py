"""Plausible inertias for the URDF links that carry a placeholder (``plant.inertia_preset: plausible``).

iCubGazeboV2_5 gives 18 links (hip_3, ankle_2, neck, shoulders, elbows, wrists, hands) the rotational inertia
0.01 I kg m^2, a Gazebo workaround (realism: their CAD values are ~1e-4). Each such link gets instead the
inertia of a uniform solid box of its URDF mass whose sides are the extent of its collision geometry, about its
URDF CoM, axes along its MuJoCo body. The MJCF fuses welded links into one body per moving link, summing
their inertias exactly; since the placeholder is isotropic (its products, the CAD values up to 5e-5, are kept), the fused body's inertia changes by
``box - 0.01 I`` per placeholder link, whatever the link's orientation, while its mass and CoM stay.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

PLACEHOLDER_INERTIA = 0.01
"""The URDF's placeholder inertia [kg m^2]: ixx = iyy = izz = 0.01 (realism)."""

PRODUCT_TOLERANCE = 1e-4
"""Largest product of inertia [kg m^2] of a placeholder (the URDF's reach 5e-5, the CAD values: they are kept)."""


@dataclass(frozen=True)
class LinkBox:
    """The box standing in for one placeholder link.

    Attributes:
        link: URDF link name.
        body: MuJoCo body it is fused into.
        mass: The link's URDF mass [kg].
        sides: (3,) box sides along the body's axes [m] (the extent of the link's collision geoms).
        inertia: (3,) the box's principal inertia about its centre [kg m^2].
    """

    link: str
    body: str
    mass: float
    sides: np.ndarray
    inertia: np.ndarray

    def to_dict(self) -> dict[str, object]:
        return {"link": self.link, "body": self.body, "mass": self.mass, "sides": self.sides.tolist(),
                "inertia": self.inertia.tolist()}


def placeholder_links(urdf_path: Path) -> dict[str, float]:
    """The URDF links whose inertia is the placeholder, with their mass [kg]."""
    out = {}
    for link in ET.parse(urdf_path).getroot().iter("link"):
        inertia, mass = link.find("inertial/inertia"), link.find("inertial/mass")
        if inertia is None or mass is None:
            continue
        values = {k: float(v) for k, v in inertia.attrib.items()}
        diagonal = [values.get(k, 0.0) for k in ("ixx", "iyy", "izz")]
        products = [values.get(k, 0.0) for k in ("ixy", "ixz", "iyz")]
        if all(d == PLACEHOLDER_INERTIA for d in diagonal) and max(map(abs, products)) <= PRODUCT_TOLERANCE:
            out[str(link.get("name"))] = float(mass.get("value", "nan"))
    return out


def link_boxes(model: mujoco.MjModel, links: dict[str, float]) -> list[LinkBox]:
    """The box of each link of ``links`` (name -> mass) from its collision geoms ``<link>_<k>`` in a compiled model.

    A link without a collision geom in the model is left out.
    """
    geoms_of: dict[str, list[int]] = {}
    for geom in range(model.ngeom):
        name = model.geom(geom).name
        link, _, k = name.rpartition("_")
        if link in links and k.isdigit():
            geoms_of.setdefault(link, []).append(geom)
    boxes = []
    for link, geoms in geoms_of.items():
        points = np.vstack([geom_points_in_body(model, g) for g in geoms])
        sides = points.max(axis=0) - points.min(axis=0)
        mass = links[link]
        a, b, c = sides**2
        inertia = mass / 12.0 * np.array([b + c, a + c, a + b])
        body = model.body(int(model.geom_bodyid[geoms[0]])).name
        boxes.append(LinkBox(link, body, mass, sides, inertia))
    return boxes


def geom_points_in_body(model: mujoco.MjModel, geom: int) -> np.ndarray:
    """(n, 3) points bounding a geom in its body's frame [m]: a mesh's vertices, else its local AABB's corners."""
    if model.geom_type[geom] == mujoco.mjtGeom.mjGEOM_MESH:
        mesh = model.geom_dataid[geom]
        start = model.mesh_vertadr[mesh]
        local = model.mesh_vert[start : start + model.mesh_vertnum[mesh]]
    else:
        centre, half = model.geom_aabb[geom, :3], model.geom_aabb[geom, 3:]
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        local = centre + signs * half
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, model.geom_quat[geom])
    return local @ rotation.reshape(3, 3).T + model.geom_pos[geom]


__all__ = ["PLACEHOLDER_INERTIA", "PRODUCT_TOLERANCE", "LinkBox", "link_boxes", "placeholder_links"]
