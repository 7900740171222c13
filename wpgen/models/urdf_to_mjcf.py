"""URDF -> MuJoCo body tree with only the controlled joints (first step of ``wpgen models build``).

MuJoCo parses the package URDF itself. wpgen changes only two things in the text:
every revolute joint outside ``robot.joints`` becomes ``fixed`` (its child is
welded at 0 rad, as in Pinocchio's reduced model), and a compiler option keeps
the visual meshes. Massless sensor links and welded links are then fused
into their parents (``MjSpec.fuse_static``, which sums the inertias exactly),
and the ``<frame>`` wrappers that fusion leaves behind are folded into the
poses of their children, so the tree holds one body per moving link.

Frames that wpgen needs (the soles, the chest) become sites before the fusion,
and every collision geometry is named as in Pinocchio (``<link>_<k>``), so the
foot geometries keep the names of robot.yaml (iCub's boxes ``l_foot_0`` / ``r_foot_0``).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import mujoco
import numpy as np

from wpgen.errors import ModelError
from wpgen.robot import Robot
from wpgen.sim.mjcf_names import FREE_JOINT, MESH_SUBDIR, mesh_dir

SITE_FRAMES = ("left_sole", "right_sole", "chest")
"""``robot.frames`` fields that get a site of the same name as the frame."""


def urdf_for_mujoco(robot: Robot) -> str:
    """The robot's URDF text with non-controlled joints fixed and MuJoCo compiler options.

    Returns:
        URDF text for ``mujoco.MjSpec.from_string``: the frames robot.yaml adds (:meth:`Robot.urdf_root`),
        joints of ``robot.joints`` revolute, every other revolute joint ``fixed`` (locked at 0 rad), each mesh
        named by its path relative to ``robot.mesh_root`` (:func:`relative_mesh_file`), and a
        ``<mujoco><compiler/>`` element that keeps the visual meshes, keeps those relative paths and leaves
        the fusion of static bodies to :func:`fused_tree`.
    """
    root = robot.urdf_root()
    revolute = {j.get("name"): j for j in root.findall("joint") if j.get("type") in ("revolute", "continuous")}
    missing = [name for name in robot.joints if name not in revolute]
    if missing:
        raise ModelError(f"{robot.urdf_path}: controlled joints missing or not revolute: {missing}")
    for name, joint in revolute.items():
        if name not in robot.joints:
            joint.set("type", "fixed")
    for joint in root.findall("joint"):
        for mimic in joint.findall("mimic"):  # a mimic of a locked joint: welded as well
            joint.remove(mimic)
    for mesh in root.iter("mesh"):
        mesh.set("filename", relative_mesh_file(robot, mesh.get("filename", "")))
    extension = ET.SubElement(root, "mujoco")
    ET.SubElement(extension, "compiler", discardvisual="false", fusestatic="false", strippath="false")
    return ET.tostring(root, encoding="unicode")


def relative_mesh_file(robot: Robot, uri: str) -> str:
    """A URDF mesh URI (``package://<package>/<path>``) as a path relative to ``robot.mesh_root``.

    iCub's meshes are bare file names (its mesh folder is flat); Talos' keep their sub-folder
    (``torso/base_link.STL`` and ``gripper/base_link.STL`` are different meshes).

    Raises:
        ModelError: a URI that is not ``package://`` or lies outside the mesh folder.
    """
    if not uri.startswith("package://"):
        raise ModelError(f"{robot.urdf_path}: mesh '{uri}' is not a package:// URI")
    path = robot.package_dir / uri.removeprefix("package://")
    try:
        return path.relative_to(robot.mesh_root).as_posix()
    except ValueError:
        raise ModelError(f"{robot.urdf_path}: mesh '{uri}' lies outside the mesh folder {robot.mesh_root}") from None


def name_collision_geoms(spec: mujoco.MjSpec) -> None:
    """Name each collision geom ``<link>_<k>`` (k-th collision of the link), as Pinocchio does."""
    for body in spec.bodies:
        colliding = [g for g in body.geoms if g.contype or g.conaffinity]
        for k, geom in enumerate(colliding):
            geom.name = f"{body.name}_{k}"


def add_frame_sites(spec: mujoco.MjSpec, robot: Robot) -> None:
    """A site at the origin of each URDF link named in :data:`SITE_FRAMES`, named like the link."""
    for field_name in SITE_FRAMES:
        link = getattr(robot.frames, field_name)
        body = spec.body(link)
        if body is None:
            raise ModelError(f"{robot.urdf_path}: no link '{link}' for frame {field_name}")
        body.add_site(name=link, size=[0.005, 0.005, 0.005], group=4)


def fused_tree(robot: Robot) -> mujoco.MjSpec:
    """MuJoCo spec of the robot: a free joint on the base, the controlled joints, nothing else.

    Returns:
        A spec whose bodies are the moving links only (static links fused, inertias summed),
        with sites at the sole and chest frames and named collision geoms. ``spec.meshdir`` is
        :func:`mesh_dir`, an absolute path of this machine that
        :func:`wpgen.sim.mjcf_build.robot_xml` leaves out of the written file.
    """
    spec = mujoco.MjSpec.from_string(urdf_for_mujoco(robot))
    spec.meshdir = str(mesh_dir(robot))
    name_collision_geoms(spec)
    add_frame_sites(spec, robot)
    base = spec.body(robot.frames.base)
    if base is None:
        raise ModelError(f"{robot.urdf_path}: no base link '{robot.frames.base}'")
    base.add_freejoint(name=FREE_JOINT)
    spec.fuse_static()
    flat = mujoco.MjSpec.from_string(flatten_frames(spec.to_xml()))
    flat.meshdir = spec.meshdir
    return flat


def flatten_frames(mjcf: str) -> str:
    """MJCF text with every ``<frame>`` folded into the poses of its children.

    ``MjSpec.fuse_static`` turns each fused body into a ``<frame>``; this composes the
    frame pose with each child's ``pos`` / ``quat`` (the only orientation form the URDF
    importer writes) and moves the children up, dropping empty frames.
    """
    root = ET.fromstring(mjcf)
    while (found := next(((p, f) for p in root.iter() for f in p if f.tag == "frame"), None)) is not None:
        fold_frame(*found)
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode")


def fold_frame(parent: ET.Element, frame: ET.Element) -> None:
    """Replace ``frame`` (a child of ``parent``) by its children, poses composed with the frame's."""
    index = list(parent).index(frame)
    parent.remove(frame)
    p_parent_frame, q_parent_frame = element_pose(frame)
    for offset, child in enumerate(frame):
        if any(child.get(a) for a in ("euler", "axisangle", "xyaxes", "zaxis", "fromto")):
            raise ModelError(f"cannot fold a frame into <{child.tag}> with a non-quaternion orientation")
        p_frame_child, q_frame_child = element_pose(child)
        q_parent_child = np.zeros(4)
        mujoco.mju_mulQuat(q_parent_child, q_parent_frame, q_frame_child)
        p_parent_child = np.zeros(3)
        mujoco.mju_rotVecQuat(p_parent_child, p_frame_child, q_parent_frame)
        set_pose(child, p_parent_frame + p_parent_child, q_parent_child)
        parent.insert(index + offset, child)


def element_pose(element: ET.Element) -> tuple[np.ndarray, np.ndarray]:
    """(pos [m], unit quaternion w-x-y-z) of an MJCF element, identity when absent."""
    pos = np.array([float(v) for v in element.get("pos", "0 0 0").split()])
    quat = np.array([float(v) for v in element.get("quat", "1 0 0 0").split()])
    return pos, quat / np.linalg.norm(quat)


def set_pose(element: ET.Element, pos: np.ndarray, quat: np.ndarray) -> None:
    """Write pos / quat on an MJCF element, omitting identity values."""
    for key in ("pos", "quat"):
        element.attrib.pop(key, None)
    if np.any(np.abs(pos) > 1e-12):
        element.set("pos", " ".join(repr(float(v)) for v in pos))
    if np.any(np.abs(quat - [1.0, 0.0, 0.0, 0.0]) > 1e-12):
        element.set("quat", " ".join(repr(float(v)) for v in quat))


__all__ = ["FREE_JOINT", "MESH_SUBDIR", "fused_tree", "mesh_dir", "relative_mesh_file", "urdf_for_mujoco"]
