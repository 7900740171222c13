"""The robot: Pinocchio model of the controlled joints, frames, soles, defaults.

A robot is a folder ``models/<name>/`` holding ``robot.yaml`` (joints, frames,
nominal posture, stage defaults) and the MuJoCo files built from the same URDF.
The URDF itself comes from an installed package (``icub-models`` for iCub,
``example-robot-data`` for Talos and the Unitree G1: :mod:`wpgen.urdf_source`),
never from a hand-written copy.

In the checkout (and its editable install) the robot folders are ``models/`` beside the
package; a wheel carries a copy in ``wpgen/_data/models/`` (setup.py), found the same way.
"""

from __future__ import annotations

import functools
import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from wpgen.actuation import Actuation, read_actuation
from wpgen.errors import ModelError, RobotDescriptionError, UnknownRobotError
from wpgen.params import ControllerParams, build_params
from wpgen.robot_feet import SoleRectangle, foot_points, sole_rectangle
from wpgen.urdf_source import OffsetFrame, UrdfSource, link_names, offset_frame, urdf_source, urdf_tree, without_meshes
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


BASE_FORWARD = {"+x": 0.0, "-x": math.pi}
"""robot.yaml ``frames.base_forward``: the base axis the robot faces -> base yaw [rad] of the robot facing world +x."""


@dataclass(frozen=True)
class RobotFrames:
    """Frame and geometry names of robot.yaml ``frames`` (URDF links, or frames added by an offset).

    Attributes:
        base: The URDF root link (the free joint's body).
        left_sole, right_sole: Sole frames: x forward, z up, origin on the contact surface's plane or above it.
        chest: Link whose orientation the IK keeps upright (pushes act on it too).
        left_foot, right_foot: Pinocchio names (``<link>_<k>``) of the collision primitives each foot touches
            the floor with: one box (iCub, Talos) or several spheres (G1).
        base_forward: ``+x`` or ``-x``: the base axis the robot faces (iCub's root_link x axis points backwards).
    """

    base: str
    left_sole: str
    right_sole: str
    chest: str
    left_foot: tuple[str, ...]
    right_foot: tuple[str, ...]
    base_forward: str = "+x"

    @property
    def left_foot_box(self) -> str:
        """The first contact geometry of the left foot (the box, for a one-box foot)."""
        return self.left_foot[0]

    @property
    def right_foot_box(self) -> str:
        """The first contact geometry of the right foot (the box, for a one-box foot)."""
        return self.right_foot[0]

    def foot(self, side: str) -> tuple[str, ...]:
        """The contact geometries of foot `side` ("left" or "right")."""
        return self.left_foot if side == "left" else self.right_foot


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
        collision_model: Pinocchio collision model of ``model``: primitive shapes only (the feet), no meshes.
        actuation: Joint drives (armature, damping, torque limits) from robot.yaml ``actuation`` and the URDF.
        source: Where the URDF and its meshes are installed.
        added_frames: Frames robot.yaml defines by a parent link and an offset (added to the URDF text).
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
    source: UrdfSource | None = field(default=None, repr=False)
    added_frames: tuple[OffsetFrame, ...] = ()

    @property
    def mass(self) -> float:
        """Total mass [kg]."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    @property
    def base_yaw(self) -> float:
        """Yaw [rad] of the base of a robot facing world +x: 0, or pi for a base whose x axis points backwards."""
        return BASE_FORWARD[self.frames.base_forward]

    @property
    def mesh_root(self) -> Path:
        """Folder the MJCF's mesh file names are relative to (the installed package's mesh folder)."""
        if self.source is None:
            raise ModelError(f"robot '{self.name}' has no URDF source")
        return self.source.mesh_root

    def urdf_root(self) -> ET.Element:
        """The URDF as every stage reads it: the package's file plus ``added_frames`` (a fresh tree)."""
        return urdf_tree(self.urdf_path, self.added_frames)

    def description(self) -> dict[str, Any]:
        """What an independent check needs to rebuild this model (meta.json ``robot_description``).

        The URDF's package, version and file, the controlled joints (every other joint locked at 0 rad),
        the frames (a frame robot.yaml adds: its parent link and offset [m]) and the feet's contact geometries.
        """
        spec = read_robot_yaml(self.name, self.folder.parent).get("urdf") or {}
        frames = self.frames
        return {
            "urdf": {**{k: v for k, v in spec.items() if isinstance(v, str)},
                     "label": self.source.label if self.source else None},
            "locked_joints_at": 0.0,
            "frames": {"base": frames.base, "base_forward": frames.base_forward, "left_sole": frames.left_sole,
                       "right_sole": frames.right_sole, "chest": frames.chest, "left_foot": list(frames.left_foot),
                       "right_foot": list(frames.right_foot)},
            "added_frames": [{"name": f.name, "parent": f.parent, "offset": list(f.offset)} for f in self.added_frames],
            "nominal_posture": dict(zip(self.joints, self.nominal_posture.tolist())),
        }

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
    source = urdf_source(spec.get("urdf"))
    return source.urdf, source.package_dir


def urdf_without_meshes(urdf: Path | ET.Element, *, keep_primitive_collisions: bool = True) -> str:
    """The URDF text (a file, or a tree such as :meth:`Robot.urdf_root`) without visuals and mesh collisions."""
    root = urdf if isinstance(urdf, ET.Element) else ET.parse(urdf).getroot()
    return without_meshes(root, keep_primitive_collisions=keep_primitive_collisions)


def read_frames(section: Any, where: str) -> tuple[RobotFrames, tuple[OffsetFrame, ...]]:
    """robot.yaml ``frames``: the names, and the frames given by a parent link and an offset.

    Raises:
        RobotDescriptionError: a missing key, a malformed entry, an unknown ``base_forward``.
    """
    if not isinstance(section, dict):
        raise RobotDescriptionError(f"{where}: frames must be a mapping")
    added = []
    names: dict[str, Any] = {}
    for key in ("base", "left_sole", "right_sole", "chest"):
        value = section.get(key)
        if isinstance(value, dict):
            frame = offset_frame(key, value, f"{where}: frames.{key}")
            added.append(frame)
            value = frame.name
        if not isinstance(value, str):
            raise RobotDescriptionError(f"{where}: frames.{key} must name a URDF link (or give parent and offset)")
        names[key] = value
    for side in ("left", "right"):
        geoms = section.get(f"{side}_foot_geoms", section.get(f"{side}_foot_box"))
        geoms = [geoms] if isinstance(geoms, str) else geoms
        if not isinstance(geoms, list) or not geoms or not all(isinstance(g, str) for g in geoms):
            raise RobotDescriptionError(f"{where}: frames.{side}_foot_box (one name) or frames.{side}_foot_geoms "
                                        "(a list) must name the foot's collision geometries (<link>_<k>)")
        names[f"{side}_foot"] = tuple(geoms)
    forward = section.get("base_forward", "+x")
    if forward not in BASE_FORWARD:
        raise RobotDescriptionError(f"{where}: frames.base_forward must be one of {', '.join(BASE_FORWARD)}, "
                                    f"got {forward!r}")
    unknown = set(section) - {"base", "left_sole", "right_sole", "chest", "base_forward", "left_foot_box",
                              "right_foot_box", "left_foot_geoms", "right_foot_geoms"}
    if unknown:
        raise RobotDescriptionError(f"{where}: unknown frames entries {sorted(unknown)}")
    return RobotFrames(base_forward=forward, **names), tuple(added)


def check_names(spec: dict[str, Any], root: ET.Element, frames: RobotFrames, where: str) -> None:
    """Every joint and frame robot.yaml names exists in the URDF (the message lists the valid names).

    Raises:
        RobotDescriptionError: an unknown or non-revolute joint, an unknown link.
    """
    revolute = [str(j.get("name")) for j in root.iter("joint") if j.get("type") in ("revolute", "continuous")]
    joints = spec.get("joints")
    if not isinstance(joints, list) or not joints:
        raise RobotDescriptionError(f"{where}: joints must be a list of the URDF's revolute joints")
    for section, names in (("joints", joints), ("nominal_posture", list(spec.get("nominal_posture") or {}))):
        unknown = [j for j in names if j not in revolute]
        if unknown:
            raise RobotDescriptionError(f"{where}: {section} names joints not revolute in the URDF: {unknown}; "
                                        f"valid: {', '.join(revolute)}")
    not_controlled = [j for j in (spec.get("nominal_posture") or {}) if j not in joints]
    if not_controlled:
        raise RobotDescriptionError(f"{where}: nominal_posture names joints that are not controlled: {not_controlled}")
    links = link_names(root)
    for key in ("base", "left_sole", "right_sole", "chest"):
        name = getattr(frames, key)
        if name not in links:
            raise RobotDescriptionError(f"{where}: frames.{key}: no link '{name}' in the URDF; "
                                        f"valid: {', '.join(links)}")


def foot_geometry(model: Any, collision: Any, frames: RobotFrames, where: str) -> dict[str, SoleRectangle]:
    """Sole rectangles from the URDF's foot collision primitives, in each sole frame [m]."""
    out = {}
    for side, sole in (("left", frames.left_sole), ("right", frames.right_sole)):
        try:
            out[side] = sole_rectangle(foot_points(model, collision, sole, frames.foot(side)))
        except ModelError as exc:
            raise RobotDescriptionError(f"{where}: frames.{side}_foot: {exc}") from None
    return out


def sole_rectangles_from_urdf(model: Any, collision_model: Any, frames: RobotFrames) -> dict[str, SoleRectangle]:
    """Sole rectangles from the URDF foot collision primitives, in each sole frame [m]."""
    return foot_geometry(model, collision_model, frames, "robot.yaml")


def check_base_forward(model: Any, frames: RobotFrames, posture: np.ndarray, where: str) -> None:
    """The soles of the nominal posture face ``frames.base_forward`` (within 45 deg), or RobotDescriptionError."""
    import pinocchio as pin

    data = model.createData()
    q = pin.neutral(model)
    q[7:] = posture
    pin.framesForwardKinematics(model, data, q)
    x_sole = data.oMf[model.getFrameId(frames.left_sole)].rotation[:, 0]
    facing = "+x" if x_sole[0] > 0 else "-x"
    if abs(x_sole[0]) < math.cos(math.pi / 4) or facing != frames.base_forward:
        raise RobotDescriptionError(f"{where}: frames.base_forward is {frames.base_forward}, but in the nominal "
                                    "posture "
                                    f"the left sole's x axis is {np.round(x_sole, 3).tolist()} in the base frame")


@functools.lru_cache(maxsize=4)
def load_robot(name: str = "icub", models_dir: Path | None = None) -> Robot:
    """Load robot `name` from ``models/<name>/robot.yaml`` and its package URDF.

    Args:
        name: The robot folder's name.
        models_dir: The robot folders; default :data:`MODELS_DIR` (read when called).

    Raises:
        UnknownRobotError: no such robot folder.
        RobotDescriptionError: robot.yaml names a joint, link or geometry the URDF lacks (listing the valid
            names), or is malformed (exit code 2 through the CLI).
    """
    import pinocchio as pin

    models_dir = MODELS_DIR if models_dir is None else models_dir
    folder = robot_folder(name, models_dir)
    where = str(folder / "robot.yaml")
    spec = read_robot_yaml(name, models_dir)
    source = urdf_source(spec.get("urdf"), where)
    frames, added = read_frames(spec.get("frames"), where)
    root = urdf_tree(source.urdf, added)
    check_names(spec, root, frames, where)
    joints = tuple(spec["joints"])
    text = without_meshes(root)
    full = pin.buildModelFromXML(text, pin.JointModelFreeFlyer())
    full_collision = pin.buildGeomFromUrdfString(full, text, pin.GeometryType.COLLISION)
    full_joint_names = list(full.names)
    lock = [full.getJointId(n) for n in full_joint_names[2:] if n not in joints]
    q_lock = pin.neutral(full)  # every locked joint at 0 rad
    model, collision = pin.buildReducedModel(full, full_collision, lock, q_lock)
    # Every q array of wpgen follows the model's joint order (Pinocchio's, the kinematic tree's); for iCub
    # it is robot.yaml's order, which lists the joints tree-first.
    joints_in_model = tuple(model.names[j] for j in range(2, model.njoints))
    posture = np.zeros(len(joints_in_model))
    for jname, value in (spec.get("nominal_posture") or {}).items():
        posture[joints_in_model.index(jname)] = float(value)
    soles = foot_geometry(model, collision, frames, where)
    check_base_forward(model, frames, posture, where)
    defaults = {k: dict(spec.get(k) or {}) for k in ("planner", "mpc", "ik", "controller", "plant")}
    torque_max = build_params(ControllerParams, defaults["controller"], where="controller").torque_max
    actuation = read_actuation(spec.get("actuation"), model, torque_max, where)
    return Robot(
        name=name,
        folder=folder,
        urdf_path=source.urdf,
        package_dir=source.package_dir,
        joints=joints_in_model,
        frames=frames,
        soles=soles,
        nominal_posture=posture,
        defaults=defaults,
        model=model,
        collision_model=collision,
        actuation=actuation,
        source=source,
        added_frames=added,
    )


__all__ = [
    "BASE_FORWARD",
    "MODELS_DIR",
    "Robot",
    "RobotFrames",
    "SoleRectangle",
    "available_robots",
    "load_robot",
    "read_robot_yaml",
    "urdf_location",
    "urdf_without_meshes",
]
