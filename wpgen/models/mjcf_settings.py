"""Physics choices of the MuJoCo model that the URDF does not fix, each with its source.

The URDF gives the kinematics, inertias, joint ranges, effort limits (legs) and
joint damping, robot.yaml the joint drives' armature and effort placeholders
(``robot.actuation``, which the torque controller reads too); everything MuJoCo needs
beyond that lives here, so that ``wpgen models build`` is a pure function of the URDF,
robot.yaml and these values.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class MjcfSettings:
    """Simulation settings written into ``icub.xml`` / ``scene.xml``.

    Attributes:
        timestep: Physics step [s]: 1 ms, the period of iCub's joint torque loop (paper I, 1 kHz).
        foot_friction: Sliding friction of the foot boxes [-], the URDF's Gazebo ``mu1 = mu2 = 1``.
        foot_condim: 3 (normal + 2D sliding friction): each box touches the floor at its 4 corners,
            whose tangential forces already resist yaw, so torsional friction (condim 4/6) adds
            nothing but cost.
        foot_solref: (timeconst [s], dampratio [-]) of foot contacts: 5 ms (5 steps, above MuJoCo's
            2-step minimum) and critically damped, stiff enough that 33 kg sink < 0.1 mm.
        foot_solimp: (dmin, dmax, width [m], midpoint, power) of foot contacts; width 1 mm, the
            thickness of the URDF foot box.
        impratio: Frictional-to-normal impedance ratio; 10 with an elliptic cone stops soft-contact
            creep of the standing feet (mujoco PR #3526 docs, mjlab #825).
        camera_offset: Position of the tracking camera relative to the base [m] at t=0 (world axes:
            in front of, to the right of and above the robot, which faces +x).
    """

    timestep: float = 0.001
    foot_friction: float = 1.0
    foot_condim: int = 3
    foot_solref: tuple[float, float] = (0.005, 1.0)
    foot_solimp: tuple[float, float, float, float, float] = (0.95, 0.99, 0.001, 0.5, 2.0)
    impratio: float = 10.0
    camera_offset: tuple[float, float, float] = (1.0, -2.2, 0.3)


__all__ = ["MjcfSettings"]
