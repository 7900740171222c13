"""What the simulator needs to know of the generated MJCF (``wpgen models build``): names and mesh location."""

from __future__ import annotations

from pathlib import Path

from wpgen.errors import ModelError
from wpgen.robot import Robot

MESH_SUBDIR = Path("iCub") / "meshes" / "simmechanics"
"""Folder of the iCub meshes inside ``robot.package_dir`` (``package://iCub/meshes/simmechanics/...``)."""

FREE_JOINT = "root"
"""Name of the free joint of the base body."""

STAND_KEY = "stand"
"""Keyframe of the robot standing in the nominal posture."""

CAMERA = "track"
"""The tracking camera (follows the CoM)."""


def mesh_dir(robot: Robot) -> Path:
    """Installed folder holding the robot's mesh files (resolves the mesh file names of the MJCF)."""
    folder = robot.package_dir / MESH_SUBDIR
    if not folder.is_dir():
        raise ModelError(f"mesh folder not found: {folder} (is icub-models installed?)")
    return folder


__all__ = ["CAMERA", "FREE_JOINT", "MESH_SUBDIR", "STAND_KEY", "mesh_dir"]
