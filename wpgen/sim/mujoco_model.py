"""The robot in MuJoCo: ``icub.xml`` + ``scene.xml`` generated from the URDF, loading, name maps.

``wpgen.models.build_mjcf`` (``wpgen models build``, not needed at run time) writes ``models/<robot>/<robot>.xml`` (the
robot: free joint on the base, the 23 controlled joints, position and torque
actuators, foot boxes, sole/chest sites, tracking camera, ``stand`` keyframe)
and ``scene.xml`` (floor, light, sky; includes the robot). Both are committed;
they hold mesh *file names* only under ``<compiler meshdir="assets"/>`` (mujoco_menagerie's
layout: plain MuJoCo loads ``scene.xml`` once ``wpgen models assets`` has linked the meshes
into ``models/<robot>/assets/``, which ``make install`` does). :func:`load_mjcf` does not need
that folder: it resolves every mesh file name in the installed package (icub-models, example-robot-data), so an
installed wheel loads the scene as the checkout does.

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
from wpgen.sim.mjcf_names import STAND_KEY, mesh_dir
from wpgen.sim.mujoco_index import MOTOR_GROUP, POSITION_GROUP, MujocoIndex, mujoco_index, standing_state


def load_mjcf(robot: Robot, path: Path) -> mujoco.MjModel:
    """Compile an MJCF file of the robot, resolving its mesh file names in the installed package.

    Raises:
        ModelError: if the file is missing or does not compile.
    """
    return compile_spec(mjcf_spec(robot, path), path)


def mjcf_spec(robot: Robot, path: Path) -> mujoco.MjSpec:
    """The editable spec of an MJCF file of the robot, its mesh file names resolved in the installed package.

    Each mesh becomes the absolute path of the installed file, which MuJoCo takes as it is
    (``meshdir`` and ``assets/`` are not used); a name the package does not hold is left to ``meshdir``.

    Raises:
        ModelError: if the file is missing or not valid MJCF.
    """
    if not Path(path).is_file():
        raise ModelError(f"MuJoCo model not found: {path} (run `wpgen models build --robot {robot.name}`)")
    folder = mesh_dir(robot)
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except ValueError as exc:
        raise ModelError(f"{path}: {exc}") from exc
    included_from = Path(spec.modelfiledir)
    for mesh in spec.meshes:
        # <include> may prefix file names with the model file's folder: keep the name relative to meshdir.
        file = Path(mesh.file)
        if file.is_relative_to(included_from):
            relative = file.relative_to(included_from)
        else:
            relative = Path(file.name) if file.is_absolute() else file
        installed = folder / relative
        if installed.is_file():
            mesh.file = str(installed)
    return spec


def compile_spec(spec: mujoco.MjSpec, path: Path) -> mujoco.MjModel:
    """``spec.compile()``, a failure raised as :class:`ModelError` naming ``path``."""
    try:
        return spec.compile()
    except ValueError as exc:
        raise ModelError(f"{path}: {exc}") from exc


def load_scene(robot: Robot) -> mujoco.MjModel:
    """The compiled ``models/<robot>/scene.xml`` (robot + floor), meshes from the installed package."""
    return load_mjcf(robot, scene_path(robot))


def scene_path(robot: Robot) -> Path:
    """``models/<robot>/scene.xml``: the robot and the floor."""
    return robot.folder / "scene.xml"


def use_actuators(model: mujoco.MjModel, kind: Literal["position", "torque"]) -> None:
    """Enable only the position actuators or only the motors of ``model`` (``opt.disableactuator``)."""
    groups = {"position": MOTOR_GROUP, "torque": POSITION_GROUP}
    if kind not in groups:
        raise ValueError(f"actuator kind must be 'position' or 'torque', not {kind!r}")
    model.opt.disableactuator = 1 << groups[kind]


__all__ = [
    "STAND_KEY",
    "MujocoIndex",
    "compile_spec",
    "load_mjcf",
    "load_scene",
    "mjcf_spec",
    "mujoco_index",
    "scene_path",
    "standing_state",
    "use_actuators",
]
