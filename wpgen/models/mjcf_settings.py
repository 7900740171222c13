"""Physics choices of the MuJoCo model that the URDF does not fix, each with its source.

The URDF gives the kinematics, inertias, joint ranges, effort limits (legs) and
joint damping, robot.yaml the joint drives' armature and effort placeholders
(``robot.actuation``, which the torque controller reads too); everything MuJoCo needs
beyond that lives here, so that ``wpgen models build`` is a pure function of the URDF,
robot.yaml and these values. A robot overrides any of them in the ``mjcf:`` section of its
robot.yaml (:meth:`MjcfSettings.for_robot`), each value with its reason.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from wpgen.errors import RobotDescriptionError

if TYPE_CHECKING:
    from wpgen.robot import Robot


@dataclass(frozen=True)
class MjcfSettings:
    """Simulation settings written into ``<robot>.xml`` / ``scene.xml`` (defaults: iCub's).

    Attributes:
        timestep: Physics step [s]: 1 ms, the period of iCub's joint torque loop (paper I, 1 kHz).
        foot_friction: Sliding friction of the foot geoms [-], the iCub URDF's Gazebo ``mu1 = mu2 = 1``
            (a property of the floor as much as of the sole: the same floor for every robot).
        foot_condim: 3 (normal + 2D sliding friction): each foot touches the floor at 4 points (box
            corners or spheres), whose tangential forces already resist yaw, so torsional friction
            (condim 4/6) adds nothing but cost.
        foot_solref: (timeconst [s], dampratio [-]) of foot contacts: 5 ms (5 steps, above MuJoCo's
            2-step minimum) and critically damped, stiff enough that 33 kg sink < 0.1 mm.
        foot_solimp: (dmin, dmax, width [m], midpoint, power) of foot contacts; width 1 mm: the
            penetration over which the impedance ramps up, small against every robot's foot (iCub's
            foot box is 1 mm thick; Talos' 20 mm, the G1's spheres 5 mm in radius).
        impratio: Frictional-to-normal impedance ratio; 10 with an elliptic cone stops soft-contact
            creep of the standing feet (mujoco PR #3526 docs, mjlab #825).
        camera_offset: Position of the tracking camera relative to the base [m] at t=0 (world axes:
            in front of, to the right of and above the robot, which faces +x); iCub's frames a 1 m
            tall robot, a larger robot sets its own (robot.yaml ``mjcf.camera_offset``).
    """

    timestep: float = 0.001
    foot_friction: float = 1.0
    foot_condim: int = 3
    foot_solref: tuple[float, float] = (0.005, 1.0)
    foot_solimp: tuple[float, float, float, float, float] = (0.95, 0.99, 0.001, 0.5, 2.0)
    impratio: float = 10.0
    camera_offset: tuple[float, float, float] = (1.0, -2.2, 0.3)

    @classmethod
    def from_section(cls, section: Any, where: str = "robot.yaml") -> MjcfSettings:
        """The defaults with a robot.yaml ``mjcf:`` mapping's values in place of theirs.

        Raises:
            RobotDescriptionError: not a mapping, an unknown key (the valid ones named), a value of the wrong shape.
        """
        if section is None:
            return cls()
        if not isinstance(section, dict):
            raise RobotDescriptionError(f"{where}: mjcf must be a mapping of settings")
        fields = {f.name: f for f in dataclasses.fields(cls)}
        unknown = sorted(set(section) - set(fields))
        if unknown:
            raise RobotDescriptionError(f"{where}: unknown mjcf settings {unknown}; valid: {sorted(fields)}")
        values: dict[str, Any] = {}
        defaults = cls()
        for key, value in section.items():
            default = getattr(defaults, key)
            try:
                if isinstance(default, tuple):
                    if not isinstance(value, (list, tuple)) or len(value) != len(default):
                        raise ValueError(f"a list of {len(default)} numbers")
                    values[key] = tuple(float(v) for v in value)
                elif isinstance(default, int):
                    values[key] = int(value)
                else:
                    values[key] = float(value)
            except (TypeError, ValueError) as exc:
                raise RobotDescriptionError(f"{where}: mjcf.{key} = {value!r}: expected {exc}") from exc
        return dataclasses.replace(defaults, **values)

    @classmethod
    def for_robot(cls, robot: Robot) -> MjcfSettings:
        """The settings of `robot`: the defaults and its robot.yaml ``mjcf:`` section."""
        from wpgen.robot import read_robot_yaml

        spec = read_robot_yaml(robot.name, robot.folder.parent)
        return cls.from_section(spec.get("mjcf"), where=str(robot.folder / "robot.yaml"))


__all__ = ["MjcfSettings"]
