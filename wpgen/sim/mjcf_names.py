"""What the simulator needs to know of the generated MJCF (``wpgen models build``): names and mesh location."""

from __future__ import annotations

from pathlib import Path

from wpgen.errors import ModelError
from wpgen.robot import Robot

MESH_SUBDIR = Path("iCub") / "meshes" / "simmechanics"
"""Folder of the iCub meshes inside ``robot.package_dir`` (``package://iCub/meshes/simmechanics/...``); a robot's own
mesh folder is ``robot.mesh_root`` (robot.yaml ``urdf.meshes``)."""

ASSETS_DIR = "assets"
"""``<compiler meshdir>`` of the generated MJCF: the robot folder's ``assets/`` (mujoco_menagerie's layout).

The meshes are not committed; ``wpgen models assets`` links them there from the installed package, so
that plain MuJoCo (``mujoco.MjModel.from_xml_path``, ``python -m mujoco.viewer``) loads the scene.
wpgen's own loader does not need the folder: it resolves every mesh in the installed package.
"""

FREE_JOINT = "root"
"""Name of the free joint of the base body."""

STAND_KEY = "stand"
"""Keyframe of the robot standing in the nominal posture."""

CAMERA = "track"
"""The tracking camera (follows the CoM)."""


def mesh_dir(robot: Robot) -> Path:
    """Installed folder holding the robot's mesh files (resolves the mesh file names of the MJCF)."""
    folder = robot.mesh_root
    if not folder.is_dir():
        package = robot.source.package if robot.source else "its package"
        raise ModelError(f"mesh folder not found: {folder} (is {package} installed?)")
    return folder


__all__ = ["ASSETS_DIR", "CAMERA", "FREE_JOINT", "MESH_SUBDIR", "STAND_KEY", "mesh_dir"]
