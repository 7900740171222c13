"""The robot: Pinocchio model of the 23 controlled joints, frames, soles, defaults.

A robot is a folder ``models/<name>/`` holding ``robot.yaml`` (joints, frames,
nominal posture, stage defaults) and the MuJoCo files built from the same URDF.
The URDF itself comes from an installed package (``icub-models`` for iCub),
never from a hand-written copy.

In the checkout (and its editable install) the robot folders are ``models/`` beside the
package; a wheel carries a copy in ``wpgen/_data/models/`` (setup.py), found the same way.
"""

from __future__ import annotations

import functools
import importlib
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from wpgen.actuation import Actuation, read_actuation
from wpgen.errors import ModelError, UnknownRobotError
from wpgen.params import ControllerParams, build_params
from wpgen.yaml12 import safe_load

PACKAGED_MODELS_DIR = Path(__file__).resolve().parent / "_data" / "models"
"""The robot folders inside an installed wheel (copied from ``models/`` at build time by setup.py)."""

SOURCE_MODELS_DIR = Path(__file__).resolve().parent.parent / "models"
"""The robot folders of the checkout (source tree, editable install)."""


def _models_dir() -> Path:
    """Where the robots are: the wheel's packaged copy when there is one, else ``models/`` of the checkout."""
    return PACKAGED_MODELS_DIR if PACKAGED_MODELS_DIR.is_dir() else SOURCE_MODELS_DIR


MODELS_DIR = _models_dir()
"""Folder holding one sub-folder per robot (``models/`` of the checkout, or the copy a wheel ships)."""

ROBOT_NAME_PATTERN = re.compile(r"^[a-z0-9_-]+$")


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
        c, s = math.cos(yaw), math.sin(yaw)
        rot = np.array([[c, -s], [s, c]])
        return self.corners() @ rot.T + np.array([x, y])

    def shrunk(self, margin: float) -> "SoleRectangle":
        """The rectangle moved `margin` [m] inwards on every side."""
        return SoleRectangle(self.x_min + margin, self.x_max - margin, self.y_min + margin, self.y_max - margin)

    def to_dict(self) -> dict[str, float]:
        return {"x_min": self.x_min, "x_max": self.x_max, "y_min": self.y_min, "y_max": self.y_max}


@dataclass(frozen=True)
class RobotFrames:
    base: str
    left_sole: str
    right_sole: str
    chest: str
    left_foot_box: str
    right_foot_box: str


@dataclass(frozen=True, eq=False)
class Robot:
    """A robot ready for planning: reduced Pinocchio model and its metadata.

    Attributes:
        name: Folder name under models/.
        folder: The robot folder.
        urdf_path: The URDF (from the installed package).
        package_dir: Folder that resolves ``package://`` mesh URIs.
        joints: The controlled joints, in the order of every ``q`` array of wpgen.
        frames: Frame names.
        soles: Sole rectangle per foot ("left", "right"), in the sole frame.
        nominal_posture: Joint angles [rad] of the nominal standing posture, in ``joints`` order.
        defaults: Stage defaults from robot.yaml ("planner", "mpc", "ik", "controller", "plant").
        model: Pinocchio model with a free-flyer root and only ``joints`` (others locked at 0 rad).
        collision_model: Pinocchio collision model of ``model``: primitive shapes only (the foot boxes), no meshes.
        actuation: Joint drives (armature, damping, torque limits) from robot.yaml ``actuation`` and the URDF.
    """

    name: str
    folder: Path
    urdf_path: Path
    package_dir: Path
    joints: tuple[str, ...]
    frames: RobotFrames
    soles: dict[str, SoleRectangle]
    nominal_posture: np.ndarray
    defaults: dict[str, dict[str, Any]]
    model: Any = field(repr=False)
    collision_model: Any = field(repr=False)
    actuation: Actuation = field(repr=False)

    @property
    def mass(self) -> float:
        """Total mass [kg]."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    def q_from_joints(self, base_position: np.ndarray, base_quat_xyzw: np.ndarray, joints: np.ndarray) -> np.ndarray:
        """Pinocchio configuration from a base pose (world) and joint angles in ``joints`` order."""
        q = np.empty(self.model.nq)
        q[:3] = base_position
        q[3:7] = base_quat_xyzw
        q[7:] = joints
        return q

    def frame_id(self, name: str) -> int:
        fid = self.model.getFrameId(name)
        if fid >= self.model.nframes:
            raise ModelError(f"robot '{self.name}' has no frame '{name}'")
        return fid


def available_robots(models_dir: Path = MODELS_DIR) -> list[str]:
    """Names of the robot folders (those holding a robot.yaml)."""
    if not models_dir.is_dir():
        return []
    return sorted(p.name for p in models_dir.iterdir() if (p / "robot.yaml").is_file())


def robot_folder(name: str, models_dir: Path = MODELS_DIR) -> Path:
    """The folder of robot `name`, refusing names that would escape models/."""
    if not isinstance(name, str) or not ROBOT_NAME_PATTERN.match(name):
        raise UnknownRobotError(str(name), available_robots(models_dir))
    folder = models_dir / name
    if not (folder / "robot.yaml").is_file():
        raise UnknownRobotError(name, available_robots(models_dir))
    return folder


def read_robot_yaml(name: str, models_dir: Path = MODELS_DIR) -> dict[str, Any]:
    """The parsed robot.yaml of robot `name`."""
    path = robot_folder(name, models_dir) / "robot.yaml"
    try:
        spec = safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ModelError(f"{path}: not valid YAML: {exc}") from exc
    if not isinstance(spec, dict):
        raise ModelError(f"{path}: expected a mapping")
    return spec


def urdf_location(spec: dict[str, Any]) -> tuple[Path, Path]:
    """(URDF path, package dir) of a robot.yaml ``urdf`` section."""
    package = spec["urdf"]["package"]
    if package != "icub_models":
        raise ModelError(f"unsupported URDF package '{package}'; supported: icub_models")
    module = importlib.import_module(package)
    urdf = Path(module.get_model_file(spec["urdf"]["model"]))
    share = Path(module.get_models_path()).parent.parent
    if not urdf.is_file():
        raise ModelError(f"URDF not found: {urdf}")
    return urdf, share


def urdf_without_meshes(urdf_path: Path, *, keep_primitive_collisions: bool = True) -> str:
    """The URDF text without visuals and without mesh collision geometry.

    Planning needs joints, frames, inertias and the foot collision boxes only;
    dropping the meshes spares parsing some hundred STL files (1.7 s for iCub).
    Primitive collision shapes (the foot boxes) keep their place, hence their
    Pinocchio names ``<link>_<index>``, as long as no mesh precedes them in their link.
    """
    import xml.etree.ElementTree as ET

    root = ET.parse(urdf_path).getroot()
    for link in root.iter("link"):
        for element in link.findall("visual"):
            link.remove(element)
        for element in link.findall("collision"):
            if not keep_primitive_collisions or element.find("geometry/mesh") is not None:
                link.remove(element)
    return ET.tostring(root, encoding="unicode")


def sole_rectangles_from_urdf(model: Any, collision_model: Any, frames: RobotFrames) -> dict[str, SoleRectangle]:
    """Sole rectangles from the URDF foot collision boxes, in each sole frame [m]."""
    import pinocchio as pin

    data = model.createData()
    q = pin.neutral(model)
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    gdata = pin.GeometryData(collision_model)
    pin.updateGeometryPlacements(model, data, collision_model, gdata)
    out: dict[str, SoleRectangle] = {}
    for side, sole, box in (("left", frames.left_sole, frames.left_foot_box), ("right", frames.right_sole, frames.right_foot_box)):
        T_world_sole = data.oMf[model.getFrameId(sole)]
        gid = collision_model.getGeometryId(box)
        if gid >= len(collision_model.geometryObjects):
            raise ModelError(f"no collision geometry '{box}' in the URDF")
        T_sole_box = T_world_sole.actInv(gdata.oMg[gid])
        half = np.asarray(collision_model.geometryObjects[gid].geometry.halfSide)
        # Box axes may be flipped w.r.t. the sole; take the extent of the box in the sole x-y plane.
        extent = np.abs(T_sole_box.rotation) @ half
        c = T_sole_box.translation
        out[side] = SoleRectangle(
            float(c[0] - extent[0]), float(c[0] + extent[0]), float(c[1] - extent[1]), float(c[1] + extent[1])
        )
    return out


@functools.lru_cache(maxsize=4)
def load_robot(name: str = "icub", models_dir: Path = MODELS_DIR) -> Robot:
    """Load robot `name` from ``models/<name>/robot.yaml`` and its package URDF."""
    import pinocchio as pin

    folder = robot_folder(name, models_dir)
    spec = read_robot_yaml(name, models_dir)
    urdf, share = urdf_location(spec)
    frames = RobotFrames(**spec["frames"])
    joints = tuple(spec["joints"])
    text = urdf_without_meshes(urdf)
    full = pin.buildModelFromXML(text, pin.JointModelFreeFlyer())
    full_collision = pin.buildGeomFromUrdfString(full, text, pin.GeometryType.COLLISION)
    full_joint_names = list(full.names)
    unknown = [j for j in joints if j not in full_joint_names]
    if unknown:
        raise ModelError(f"robot.yaml joints not in the URDF: {unknown}")
    lock = [full.getJointId(n) for n in full_joint_names[2:] if n not in joints]
    q_lock = pin.neutral(full)  # every locked joint at 0 rad
    model, collision = pin.buildReducedModel(full, full_collision, lock, q_lock)
    # Every q array of wpgen follows the model's joint order (Pinocchio's, the kinematic tree's); for iCub
    # it is robot.yaml's order, which lists the joints tree-first.
    joints_in_model = tuple(model.names[j] for j in range(2, model.njoints))
    posture = np.zeros(len(joints_in_model))
    for jname, value in (spec.get("nominal_posture") or {}).items():
        if jname not in joints_in_model:
            raise ModelError(f"nominal_posture names unknown joint '{jname}'")
        posture[joints_in_model.index(jname)] = float(value)
    soles = sole_rectangles_from_urdf(model, collision, frames)
    defaults = {k: dict(spec.get(k) or {}) for k in ("planner", "mpc", "ik", "controller", "plant")}
    torque_max = build_params(ControllerParams, defaults["controller"], where="controller").torque_max
    actuation = read_actuation(spec.get("actuation"), model, torque_max, str(folder / "robot.yaml"))
    return Robot(
        name=name,
        folder=folder,
        urdf_path=urdf,
        package_dir=share,
        joints=joints_in_model,
        frames=frames,
        soles=soles,
        nominal_posture=posture,
        defaults=defaults,
        model=model,
        collision_model=collision,
        actuation=actuation,
    )


__all__ = [
    "MODELS_DIR",
    "Robot",
    "RobotFrames",
    "SoleRectangle",
    "available_robots",
    "load_robot",
    "read_robot_yaml",
    "urdf_without_meshes",
]
