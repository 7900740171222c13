"""MJCF generation from the URDF (``wpgen models build``): build time only, never on the simulation's path.

``build_mjcf`` writes ``models/<robot>/<robot>.xml`` and ``scene.xml``; the simulator loads the committed
files (:mod:`wpgen.sim.mujoco_model`). :mod:`wpgen.models.assets` (``wpgen models assets``, run by
``make install``) links the meshes they name into ``models/<robot>/assets/`` for plain MuJoCo.
"""

from __future__ import annotations

from pathlib import Path

from wpgen.models.mjcf_build import floor_height, robot_spec, robot_xml, scene_xml
from wpgen.models.mjcf_settings import MjcfSettings
from wpgen.robot import Robot


def build_mjcf(robot: Robot, out_dir: Path | None = None, settings: MjcfSettings | None = None) -> list[Path]:
    """Generate ``<robot>.xml`` and ``scene.xml`` from the robot's URDF (``wpgen models build``).

    Args:
        robot: The robot (URDF, joints, frames, nominal posture, controller defaults).
        out_dir: Where to write; default ``robot.folder``.
        settings: Physics choices not fixed by the URDF; default the robot's (:meth:`MjcfSettings.for_robot`).

    Returns:
        The written paths: [robot file, scene file].
    """
    out = Path(out_dir) if out_dir is not None else robot.folder
    out.mkdir(parents=True, exist_ok=True)
    spec = robot_spec(robot, settings if settings is not None else MjcfSettings.for_robot(robot))
    robot_file = out / f"{robot.name}.xml"
    scene_file = out / "scene.xml"
    robot_file.write_text(robot_xml(robot, spec))
    scene_file.write_text(scene_xml(robot, robot_file.name, floor_height(robot, spec.compile())))
    return [robot_file, scene_file]


__all__ = ["MjcfSettings", "build_mjcf"]
