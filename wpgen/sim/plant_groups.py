"""Which joints and links the plant's description addresses together: robot.yaml ``joint_groups``, ``leg_links``,
``sole_meshes``.

Read by :mod:`wpgen.sim.plant_model` only; the controllers never see them.
"""

from __future__ import annotations

from dataclasses import dataclass

from wpgen.errors import ModelError
from wpgen.robot import Robot, read_robot_yaml
from wpgen.sim.plant_params import GROUPS

SIDES = ("left", "right")


@dataclass(frozen=True)
class PlantGroups:
    """Attributes:
    joint_group: Group name (one of :data:`wpgen.sim.plant_params.GROUPS`) of each joint of ``robot.joints``.
    leg_links: Body names of each leg ("left", "right") that collide with the other leg ({}: not described).
    sole_meshes: Mesh name of the visual sole of each foot ("left", "right") ({}: not described).
    """

    joint_group: dict[str, str]
    leg_links: dict[str, tuple[str, ...]]
    sole_meshes: dict[str, str]


def plant_groups(robot: Robot) -> PlantGroups:
    """The robot's joint groups, leg links and sole meshes from its robot.yaml.

    Raises:
        ModelError: A group other than GROUPS, a joint in no group or in two, an unknown joint, a missing side.
    """
    spec = read_robot_yaml(robot.name, robot.folder.parent)
    where = f"{robot.folder / 'robot.yaml'}"
    groups = spec.get("joint_groups") or {}
    if set(groups) != set(GROUPS):
        raise ModelError(f"{where}: joint_groups must name exactly the groups {', '.join(GROUPS)}, got {sorted(groups)}")
    joint_group: dict[str, str] = {}
    for group, joints in groups.items():
        for joint in joints:
            if joint not in robot.joints:
                raise ModelError(f"{where}: joint_groups.{group} names '{joint}', not a controlled joint")
            if joint in joint_group:
                raise ModelError(f"{where}: joint '{joint}' is in joint_groups {joint_group[joint]} and {group}")
            joint_group[joint] = group
    missing = [j for j in robot.joints if j not in joint_group]
    if missing:
        raise ModelError(f"{where}: joints in no joint_groups entry: {missing}")
    sides = {}
    for key in ("leg_links", "sole_meshes"):  # optional: needed only by self_collision / foot_geometry "sole"
        section = spec.get(key) or {}
        if section and set(section) != set(SIDES):
            raise ModelError(f"{where}: {key} must have the keys left and right, got {sorted(section)}")
        sides[key] = section
    return PlantGroups(
        joint_group={j: joint_group[j] for j in robot.joints},
        leg_links={side: tuple(sides["leg_links"][side]) for side in SIDES} if sides["leg_links"] else {},
        sole_meshes={side: str(sides["sole_meshes"][side]) for side in SIDES} if sides["sole_meshes"] else {},
    )


__all__ = ["SIDES", "PlantGroups", "plant_groups"]
