"""The simulated sensors: per-foot contact wrenches equal MuJoCo's own contact forces, and weigh the robot."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from wpgen.robot import load_robot
from wpgen.sim.measure import Sensors
from wpgen.sim.mujoco_index import mujoco_index, standing_state
from wpgen.sim.mujoco_model import load_scene, use_actuators


def settle(initial_speed: float):
    robot = load_robot("icub")
    model = load_scene(robot)
    use_actuators(model, "position")
    index = mujoco_index(robot, model)
    data = mujoco.MjData(model)
    data.qpos[:] = standing_state(robot, model)
    data.ctrl[index.position_actuators] = robot.nominal_posture
    data.qvel[0] = initial_speed
    for _ in range(200):
        mujoco.mj_step(model, data)
    return robot, model, data, index


@pytest.fixture(scope="module")
def sliding():
    return settle(0.2)  # a little sliding, so the friction forces are not zero


@pytest.fixture(scope="module")
def standing():
    return settle(0.0)


def contact_force_sums(model, data, index):
    """Force and moment about each sole origin, summed over mj_contactForce of the foot's floor contacts."""
    out = {}
    wrench = np.zeros(6)
    for i in range(data.ncon):
        contact = data.contact[i]
        g1, g2 = int(contact.geom1), int(contact.geom2)
        for foot in ("left", "right"):
            geom = index.foot_geoms[foot]
            if {g1, g2} != {geom, index.floor_geom}:
                continue
            mujoco.mj_contactForce(model, data, i, wrench)
            force = contact.frame.reshape(3, 3).T @ wrench[:3] * (1.0 if g1 == index.floor_geom else -1.0)
            lever = contact.pos - data.site_xpos[index.sole_sites[foot]]
            f, t = out.get(foot, (np.zeros(3), np.zeros(3)))
            out[foot] = (f + force, t + np.cross(lever, force))
    return out


@pytest.mark.parametrize("push", [False, True])
def test_foot_wrenches_are_the_contact_forces(sliding, push: bool) -> None:
    robot, model, data, index = sliding
    foot_body = model.geom_bodyid[index.foot_geoms["left"]]
    data.xfrc_applied[foot_body] = [5.0, -3.0, 40.0, 0.5, 0.2, -0.1] if push else 0.0  # not a contact: excluded
    measured = Sensors(model, data, index).foot_contacts()
    data.xfrc_applied[foot_body] = 0.0
    expected = contact_force_sums(model, data, index)
    for foot in ("left", "right"):
        force, torque = expected[foot]
        assert np.allclose(measured[foot].force, force, atol=1e-6)
        assert np.allclose(measured[foot].torque, torque, atol=1e-6)
        assert abs(np.linalg.norm(force[:2])) > 1e-3  # friction is there and was compared


def test_standing_weight_and_centre_of_pressure(standing) -> None:
    robot, model, data, index = standing
    m = Sensors(model, data, index).read()
    assert m.contacts["left"].fz + m.contacts["right"].fz == pytest.approx(robot.mass * 9.81, rel=0.02)
    for foot, sole in (("left", m.lfoot), ("right", m.rfoot)):
        cop = m.contacts[foot].cop
        rect = robot.soles[foot]
        assert rect.x_min < cop[0] - sole[0] < rect.x_max and rect.y_min < cop[1] - sole[1] < rect.y_max
    assert np.linalg.norm(m.cop() - m.com[:2]) < 0.02  # standing: the CoP under the CoM
