"""The robot in MuJoCo: ``icub.xml`` + ``scene.xml`` generated from the URDF, loading, name maps.

``build_mjcf`` (``wpgen models build``) writes ``models/<robot>/<robot>.xml`` (the
robot: free joint on the base, the 23 controlled joints, position and torque
actuators, foot boxes, sole/chest sites, tracking camera, ``stand`` keyframe)
and ``scene.xml`` (floor, light, sky; includes the robot). Both are committed;
they hold mesh *file names* only, resolved at load time by :func:`load_mjcf`
against the installed icub-models package.

Actuators: for every joint a position actuator ``<joint>_position`` (group 0,
robot.yaml ``controller.position_kp`` / ``position_kv``) and a motor
``<joint>_motor`` (group 1, torque [N m]). :func:`use_actuators` disables the
other group through ``model.opt.disableactuator``.

Floor: the URDF sole frames ``l_sole`` / ``r_sole`` sit 10.5 mm above the bottom of
the URDF foot collision boxes (robotology/icub-models#31). wpgen's world puts the
sole frames on z = 0 (CONTRACT.md), so the floor plane is at the height of the box
bottoms, ``z = -0.0105`` m, and a robot standing on it has its soles at z = 0.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import mujoco

from wpgen.errors import ModelError
from wpgen.robot import Robot
from wpgen.sim.mjcf_build import STAND_KEY, floor_height, robot_spec, robot_xml, scene_xml
from wpgen.sim.mjcf_settings import MjcfSettings
from wpgen.sim.mujoco_index import MOTOR_GROUP, POSITION_GROUP, MujocoIndex, mujoco_index, standing_state
from wpgen.sim.urdf_to_mjcf import mesh_dir


def build_mjcf(robot: Robot, out_dir: Path | None = None, settings: MjcfSettings = MjcfSettings()) -> list[Path]:
    """Generate ``<robot>.xml`` and ``scene.xml`` from the robot's URDF (``wpgen models build``).

    Args:
        robot: The robot (URDF, joints, frames, nominal posture, controller defaults).
        out_dir: Where to write; default ``robot.folder``.
        settings: Physics choices not fixed by the URDF.

    Returns:
        The written paths: [robot file, scene file].
    """
    out = Path(out_dir) if out_dir is not None else robot.folder
    out.mkdir(parents=True, exist_ok=True)
    spec = robot_spec(robot, settings)
    robot_file = out / f"{robot.name}.xml"
    scene_file = out / "scene.xml"
    robot_file.write_text(robot_xml(robot, spec))
    scene_file.write_text(scene_xml(robot, robot_file.name, floor_height(robot, spec.compile())))
    return [robot_file, scene_file]


def load_mjcf(robot: Robot, path: Path) -> mujoco.MjModel:
    """Compile an MJCF file of the robot, resolving its mesh file names in the installed package.

    Raises:
        ModelError: if the file is missing or does not compile.
    """
    if not Path(path).is_file():
        raise ModelError(f"MuJoCo model not found: {path} (run `wpgen models build --robot {robot.name}`)")
    folder = mesh_dir(robot)
    try:
        spec = mujoco.MjSpec.from_file(str(path))
        for mesh in spec.meshes:
            # <include> prefixes file names with the included file's folder: keep the bare name.
            installed = folder / Path(mesh.file).name
            if installed.is_file():
                mesh.file = str(installed)
        return spec.compile()
    except ValueError as exc:
        raise ModelError(f"{path}: {exc}") from exc


def load_scene(robot: Robot) -> mujoco.MjModel:
    """The compiled ``models/<robot>/scene.xml`` (robot + floor), meshes from the installed package."""
    return load_mjcf(robot, robot.folder / "scene.xml")


def use_actuators(model: mujoco.MjModel, kind: Literal["position", "torque"]) -> None:
    """Enable only the position actuators or only the motors of ``model`` (``opt.disableactuator``)."""
    groups = {"position": MOTOR_GROUP, "torque": POSITION_GROUP}
    if kind not in groups:
        raise ValueError(f"actuator kind must be 'position' or 'torque', not {kind!r}")
    model.opt.disableactuator = 1 << groups[kind]


__all__ = [
    "STAND_KEY",
    "MujocoIndex",
    "build_mjcf",
    "load_mjcf",
    "load_scene",
    "mujoco_index",
    "standing_state",
    "use_actuators",
]
