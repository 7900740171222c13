"""The iCub model for planning: 23 joints, sole rectangles from the URDF, nominal posture, safe robot names."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wpgen.errors import UnknownRobotError
from wpgen.params import ControllerParams, IkParams, MpcParams, PlannerParams, build_params
from wpgen.robot import load_robot, read_robot_yaml, robot_folder


@pytest.fixture(scope="module")
def robot():
    return load_robot("icub")


def test_23_joints_as_in_the_paper(robot) -> None:
    assert len(robot.joints) == 23
    assert robot.model.nq == 7 + 23 and robot.model.nv == 6 + 23
    legs = [j for j in robot.joints if "hip" in j or "knee" in j or "ankle" in j]
    arms = [j for j in robot.joints if "shoulder" in j or "elbow" in j]
    torso = [j for j in robot.joints if j.startswith("torso")]
    assert (len(legs), len(arms), len(torso)) == (12, 8, 3)


def test_sole_rectangle_matches_robot_yaml(robot) -> None:
    spec = read_robot_yaml("icub")["sole_rectangle"]
    for side in ("left", "right"):
        for key, value in robot.soles[side].to_dict().items():
            assert value == pytest.approx(spec[side][key], abs=1e-6), (side, key)


def test_nominal_posture_stands_flat_with_com_over_the_soles(robot) -> None:
    data = robot.model.createData()
    q = pin.neutral(robot.model)
    q[7:] = robot.nominal_posture
    com = pin.centerOfMass(robot.model, data, q)
    pin.updateFramePlacements(robot.model, data)
    lsole = data.oMf[robot.frame_id("l_sole")]
    rsole = data.oMf[robot.frame_id("r_sole")]
    assert np.allclose(lsole.rotation, rsole.rotation, atol=1e-6)
    # soles flat: their z axis is the base z axis
    assert lsole.rotation[:, 2] @ np.array([0, 0, 1]) == pytest.approx(1.0, abs=1e-4)
    mid = (lsole.translation + rsole.translation) / 2
    height = com[2] - mid[2]
    assert height == pytest.approx(build_params(MpcParams, robot.defaults["mpc"]).com_height, abs=0.005)
    forward = lsole.rotation.T @ (com - mid)  # in the sole frame: x forward
    rect = robot.soles["left"]
    assert rect.x_min < forward[0] < rect.x_max


def test_defaults_build_every_stage(robot) -> None:
    for cls, stage in ((PlannerParams, "planner"), (MpcParams, "mpc"), (IkParams, "ik"), (ControllerParams, "controller")):
        build_params(cls, robot.defaults[stage])


def test_paper_planner_defaults(robot) -> None:
    p = build_params(PlannerParams, robot.defaults["planner"])
    assert (p.t_min, p.t_max, p.d_max) == (1.3, 5.0, 0.175)


@pytest.mark.parametrize("name", ["../icub", "icub/../icub", "/etc", "ICUB", "nao", ""])
def test_bad_robot_names(name: str) -> None:
    with pytest.raises(UnknownRobotError, match="available: g1, icub, talos"):
        robot_folder(name)
