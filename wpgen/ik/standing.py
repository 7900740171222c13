"""A standing configuration: both soles on given poses and the CoM on a given point."""

from __future__ import annotations

import numpy as np

from wpgen.ik.whole_body import WholeBodyIk
from wpgen.params import IkParams, build_params
from wpgen.robot import Robot


def standing_configuration(
    robot: Robot, lfoot: np.ndarray, rfoot: np.ndarray, com_world: np.ndarray, params: IkParams | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Settle the IK from the nominal posture onto the soles and the CoM (e.g. the simulator's start).

    This is the same solve as sample 0 of :func:`wpgen.ik.solve_trajectory`, so
    for the first sample's targets both give the same configuration.

    Args:
        robot: The robot.
        lfoot, rfoot: Sole poses (x, y, z, yaw) in the world [m, m, m, rad].
        com_world: CoM position in the world [m].
        params: IK parameters; the robot's ``ik`` defaults when None.

    Returns:
        (base_position [m], base_quat_wxyz, joint angles in ``robot.joints`` order [rad]).

    Raises:
        UnreachableTargetError: The soles and CoM cannot be reached together (t = 0 in the message).
    """
    if params is None:
        params = build_params(IkParams, robot.defaults.get("ik", {}), where="ik")
    ik = WholeBodyIk(robot, params)
    lfoot, rfoot = np.asarray(lfoot, dtype=float), np.asarray(rfoot, dtype=float)
    ik.reset(lfoot, rfoot)
    ik.solve(lfoot, rfoot, np.asarray(com_world, dtype=float), 0.0, settle=True)
    return ik.configuration()


__all__ = ["standing_configuration"]
