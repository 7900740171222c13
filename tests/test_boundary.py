"""The boundary a real robot has (issue 17): controllers cannot reach MuJoCo.

``wpgen/control/`` imports neither ``mujoco`` nor ``wpgen.sim``; the controllers are built from the
robot's description alone (robot.yaml + URDF), and that description is what the MJCF build wrote
into the simulated robot (compared here with the compiled scene, the plant's values today).
"""

from __future__ import annotations

import inspect
import json
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from wpgen.control.feedback import ComFeedback
from wpgen.control.model import control_model
from wpgen.control.position import PositionController
from wpgen.control.torque import TorqueController
from wpgen.control.torque_qp import TorqueQp
from wpgen.params import DT, ControllerParams, IkParams, build_params
from wpgen.robot import load_robot
from wpgen.sim.mujoco_model import load_scene, mujoco_index, standing_state

CONTROL_MODULES = ("wpgen.control", "wpgen.control.torque", "wpgen.control.position", "wpgen.control.torque_qp",
                   "wpgen.control.foot_damping")
ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def robot():
    return load_robot("icub")


@pytest.fixture(scope="module")
def scene(robot):
    model = load_scene(robot)
    return model, mujoco_index(robot, model)


@pytest.fixture(scope="module")
def controllers(robot):
    params = build_params(ControllerParams, robot.defaults["controller"])
    feedback = ComFeedback("ik", params.feedback_kc, params.feedback_kd, params.feedback_ki,
                           params.feedback_max_correction, params.feedback_blend, DT)
    return TorqueController(robot, params, IkParams()), PositionController(robot, IkParams(), feedback)


def test_the_control_package_imports_neither_mujoco_nor_the_simulator() -> None:
    code = (f"import json, sys\nimport {', '.join(CONTROL_MODULES)}\n"
            "print(json.dumps(sorted(m for m in sys.modules if m.split('.')[0] == 'mujoco' "
            "or m == 'wpgen.sim' or m.startswith('wpgen.sim.'))))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert json.loads(out.stdout) == []


@pytest.mark.parametrize(("cls", "names"), [
    (TorqueController, ["robot", "params", "ik_params", "dt"]),
    (PositionController, ["robot", "ik_params", "feedback", "dt", "foot_damping"]),
    (TorqueQp, ["robot", "params", "dt", "rebuild"]),
])
def test_controllers_are_built_without_a_mujoco_argument(cls, names) -> None:
    parameters = list(inspect.signature(cls.__init__).parameters.values())[1:]
    assert [p.name for p in parameters] == names
    for p in parameters:
        assert "mujoco" not in str(p.annotation).lower() and "Mj" not in str(p.annotation)


def reachable(root: object) -> list[object]:
    """Every Python object reachable from ``root`` through attributes and containers (not into numpy arrays)."""
    seen, todo, out = set(), [root], []
    while todo:
        obj = todo.pop()
        if id(obj) in seen or isinstance(obj, (np.ndarray, str, bytes, int, float, bool, type(None))):
            continue
        seen.add(id(obj))
        out.append(obj)
        if isinstance(obj, dict):
            todo.extend(obj.keys())
            todo.extend(obj.values())
        elif isinstance(obj, (list, tuple, set, frozenset)):
            todo.extend(obj)
        elif hasattr(obj, "__dict__") and not inspect.ismodule(obj) and not isinstance(obj, type):
            todo.extend(vars(obj).values())
    return out


def test_built_controllers_hold_no_mujoco_object(controllers) -> None:
    for controller in controllers:
        held = [type(o) for o in reachable(controller) if type(o).__module__.split(".")[0] == "mujoco"]
        assert held == [], f"{type(controller).__name__} holds {held}"


def test_the_controller_model_is_what_the_mjcf_build_wrote(robot, scene) -> None:
    mj_model, index = scene
    model = control_model(robot)
    dofs = np.r_[index.base_qvel + np.arange(6), index.qvel]  # MuJoCo's dofs in Pinocchio's v order
    np.testing.assert_array_equal(model.armature, mj_model.dof_armature[dofs])
    np.testing.assert_array_equal(model.damping, mj_model.dof_damping[dofs])
    motors = np.abs(mj_model.actuator_ctrlrange[index.motor_actuators]).min(axis=1)
    joint_force = np.abs(mj_model.jnt_actfrcrange[mj_model.dof_jntid[index.qvel]]).min(axis=1)
    assert mj_model.actuator_ctrllimited[index.motor_actuators].all()
    np.testing.assert_array_equal(model.torque_limits, np.minimum(motors, joint_force))

    data = mujoco.MjData(mj_model)
    data.qpos[:] = standing_state(robot, mj_model)
    mujoco.mj_kinematics(mj_model, data)
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    for foot in ("left", "right"):  # the bottom of the MJCF foot box, in the sole site's axes
        site, geom = index.sole_sites[foot], index.foot_geoms[foot]
        corners = data.geom_xpos[geom] + (signs * mj_model.geom_size[geom]) @ data.geom_xmat[geom].reshape(3, 3).T
        depth = ((corners - data.site_xpos[site]) @ data.site_xmat[site].reshape(3, 3))[:, 2].min()
        assert model.contact_depth == pytest.approx(depth, abs=1e-9)
    R_world_chest = data.site_xmat[index.chest_site].reshape(3, 3)
    np.testing.assert_allclose(model.R_world_chest_upright, R_world_chest, atol=1e-9)
