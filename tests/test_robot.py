"""The robots for planning (iCub, Talos, G1): joints, sole rectangles from the URDF, nominal posture, robot.yaml errors.

iCub's 23 joints as in the paper, then every robot's figures, its robot.yaml errors (named with the URDF's valid
names, exit code 2) and a short planned walk of Talos and the G1 within every stage's checks.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from wpgen.errors import RobotDescriptionError, UnknownRobotError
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


# --- every robot: Talos and the Unitree G1 beside iCub (issue 20) -------------------------------------------------

ROBOTS = ("icub", "talos", "g1")
EXPECTED = {  # (controlled joints, mass [kg], nominal CoM height [m], sole rectangle x and y sizes [m])
    "icub": (23, 33.06, 0.519, 0.16, 0.072),
    "talos": (22, 90.27, 0.877, 0.21, 0.13),
    "g1": (23, 33.34, 0.663, 0.17, 0.05),
}


def nominal_com_in_sole(robot) -> tuple[np.ndarray, pin.SE3, pin.SE3]:
    """(CoM from the soles' midpoint in the left sole frame [m], left sole, right sole) in the nominal posture."""
    data = robot.model.createData()
    q = pin.neutral(robot.model)
    q[7:] = robot.nominal_posture
    com = pin.centerOfMass(robot.model, data, q)
    pin.updateFramePlacements(robot.model, data)
    lsole, rsole = data.oMf[robot.frame_id(robot.frames.left_sole)], data.oMf[robot.frame_id(robot.frames.right_sole)]
    return lsole.rotation.T @ (com - (lsole.translation + rsole.translation) / 2), lsole, rsole


@pytest.mark.parametrize("name", ROBOTS)
def test_every_robot_loads_with_its_figures(name: str) -> None:
    robot = load_robot(name)
    joints, mass, height, length, width = EXPECTED[name]
    assert len(robot.joints) == joints and robot.model.nq == 7 + joints
    assert robot.mass == pytest.approx(mass, abs=0.01)
    spec = read_robot_yaml(name)
    for side in ("left", "right"):
        rect = robot.soles[side]
        assert (rect.x_max - rect.x_min, rect.y_max - rect.y_min) == pytest.approx((length, width), abs=1e-6)
        for key, value in rect.to_dict().items():
            assert value == pytest.approx(spec["sole_rectangle"][side][key], abs=1e-6), (side, key)
    com, lsole, rsole = nominal_com_in_sole(robot)
    assert np.allclose(lsole.rotation, rsole.rotation, atol=1e-6)
    assert com[2] == pytest.approx(height, abs=0.001)
    assert com[2] == pytest.approx(build_params(MpcParams, robot.defaults["mpc"]).com_height, abs=0.005)
    rect = robot.soles["left"]
    assert abs(com[0] - (rect.x_min + rect.x_max) / 2) < 0.01  # over the sole rectangle's centre
    planner = build_params(PlannerParams, robot.defaults["planner"])
    width = (lsole.rotation.T @ (lsole.translation - rsole.translation))[1]
    assert width == pytest.approx(planner.nominal_width, abs=0.001)
    assert planner.zmp_offset_x == pytest.approx((rect.x_min + rect.x_max) / 2, abs=0.001)


def test_base_forward_is_a_property_of_the_robot() -> None:
    assert load_robot("icub").base_yaw == pytest.approx(np.pi)
    assert load_robot("talos").base_yaw == 0.0 and load_robot("g1").base_yaw == 0.0


def test_g1_sole_frame_is_added_below_the_ankle_and_seen_by_every_stage() -> None:
    robot = load_robot("g1")
    assert [f.name for f in robot.added_frames] == ["left_sole", "right_sole"]
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, pin.neutral(robot.model))
    ankle, sole = data.oMf[robot.frame_id("left_ankle_roll_link")], data.oMf[robot.frame_id("left_sole")]
    T_ankle_sole = ankle.actInv(sole)
    assert np.allclose(T_ankle_sole.translation, [0.0, 0.0, -0.035]) and np.allclose(T_ankle_sole.rotation, np.eye(3))
    from wpgen.ik.model import placo_robot

    wrapper = placo_robot(robot)
    assert "left_sole" in [wrapper.model.frames[i].name for i in range(wrapper.model.nframes)]


# --- robot.yaml errors: named, with the URDF's valid names, exit code 2 ------------------------------------------


def broken_robot(tmp_path, name: str, edit) -> Path:
    """A models folder holding a copy of robot `name`'s robot.yaml changed by `edit` (a function of the dict)."""
    import yaml

    folder = tmp_path / "models" / f"broken_{name}"
    folder.mkdir(parents=True)
    spec = read_robot_yaml(name)
    edit(spec)
    (folder / "robot.yaml").write_text(yaml.safe_dump(spec))
    return tmp_path / "models"


@pytest.mark.parametrize(("edit", "message"), [
    (lambda s: s["joints"].__setitem__(0, "leg_left_9_joint"),
     r"joints not revolute in the URDF: \['leg_left_9_joint'\]; valid: torso_1_joint, torso_2_joint, head_1_joint"),
    (lambda s: s["nominal_posture"].__setitem__("knee", 0.3),
     r"nominal_posture names joints .*\['knee'\]; valid: .*leg_left_4_joint"),
    (lambda s: s["frames"].__setitem__("chest", "torso_3_link"),
     r"frames.chest: no link 'torso_3_link' in the URDF; valid: .*torso_2_link"),
    (lambda s: s["frames"].__setitem__("left_foot_box", "leg_left_6_link_1"),
     r"frames.left_foot: no collision geometry 'leg_left_6_link_1' in the URDF; valid: .*leg_left_6_link_0"),
    (lambda s: s["frames"].__setitem__("base_forward", "-x"),
     r"base_forward is -x, but .* left sole's x axis is \[1.0, 0.0, 0.0\]"),
    (lambda s: s["urdf"].__setitem__("package", "talos_models"),
     r"unsupported URDF package 'talos_models'; supported: icub_models, example-robot-data"),
])
def test_robot_yaml_errors_name_the_valid_names(tmp_path, edit, message: str) -> None:
    models = broken_robot(tmp_path, "talos", edit)
    with pytest.raises(RobotDescriptionError, match=message):
        load_robot("broken_talos", models)


def test_g1_offset_frame_with_an_unknown_parent_is_named(tmp_path) -> None:
    models = broken_robot(tmp_path, "g1", lambda s: s["frames"]["left_sole"].__setitem__("parent", "left_foot_link"))
    with pytest.raises(RobotDescriptionError, match="frame 'left_sole': no link 'left_foot_link' in .*valid: pelvis, "):
        load_robot("broken_g1", models)


def test_a_robot_yaml_error_exits_2_through_the_cli(tmp_path, monkeypatch) -> None:
    from typer.testing import CliRunner

    import wpgen.robot
    from wpgen.cli import app

    models = broken_robot(tmp_path, "talos", lambda s: s["joints"].__setitem__(0, "leg_left_9_joint"))
    monkeypatch.setattr(wpgen.robot, "MODELS_DIR", models)
    result = CliRunner().invoke(app, ["models", "build", "--robot", "broken_talos", "--out", str(tmp_path / "out")])
    assert result.exit_code == 2, result.output
    assert "leg_left_9_joint" in result.output and "valid: torso_1_joint" in result.output


# --- wpgen plan of a short walk for Talos and the G1 passes the stages' own checks ------------------------------

SHORT_WALK = """
name: {name}_short
robot: {name}
duration: 7.0
reference:
  kind: joystick
  keyframes:
    - {{t: 0.0, x: 0.0, y: 0.0}}
    - {{t: 0.5, x: 1.0, y: 0.0}}
    - {{t: 2.5, x: 0.0, y: 0.0}}
"""


@pytest.mark.parametrize("name", ["talos", "g1"])
def test_short_straight_walk_plans_within_every_check(name: str) -> None:
    from wpgen.pipeline import meta_dict, plan_scenario, trajectory_frame
    from wpgen.scenario.validation import parse_scenario

    result = plan_scenario(parse_scenario(SHORT_WALK.format(name=name)))
    robot, meta = result.robot, meta_dict(result)
    planner = result.params["planner"]
    mpc, ik, multibody = meta["solver"]["mpc"], meta["solver"]["ik"], meta["solver"]["multibody_zmp"]
    assert meta["planner_stats"]["steps"] >= 2 and result.plan.stats["steps"] == meta["planner_stats"]["steps"]
    assert meta["planner_stats"]["swing_length_max"] <= 2 * planner.d_max
    assert mpc["support_margin"]["samples_outside"] == 0 and mpc["support_margin"]["min"] > 0
    assert multibody["samples_outside"] == 0
    tolerance = result.params["ik"]
    assert ik["max"]["com"] <= tolerance.com_tolerance
    assert max(ik["max"]["lfoot"], ik["max"]["rfoot"]) <= tolerance.foot_tolerance
    assert ik["joint_limit_margin_min"] >= 0 and ik["joint_speed_limit_ratio_max"] <= 1
    assert meta["robot_description"]["frames"]["left_sole"] == robot.frames.left_sole
    # The planned joints put the CoM and the soles where the MPC and the planner said (Pinocchio FK, 1 mm).
    frame = trajectory_frame(result)
    data = robot.model.createData()
    for k in range(0, len(frame), 25):
        row = frame.iloc[k]
        q = robot.q_from_joints(row[["base_x", "base_y", "base_z"]].to_numpy(float),
                                row[["base_qx", "base_qy", "base_qz", "base_qw"]].to_numpy(float),
                                row[[f"q_{j}" for j in robot.joints]].to_numpy(float))
        com = pin.centerOfMass(robot.model, data, q)
        pin.updateFramePlacements(robot.model, data)
        assert np.linalg.norm(com - row[["com_x", "com_y", "com_z"]].to_numpy(float)) <= 1e-3
        sole = data.oMf[robot.frame_id(robot.frames.left_sole)].translation
        assert np.linalg.norm(sole - row[["lfoot_x", "lfoot_y", "lfoot_z"]].to_numpy(float)) <= 1e-3


STAGE_PACKAGES = ("planner", "mpc", "ik", "control", "dynamics", "sim", "loop", "estimation")
"""Stages that must take everything robot-specific from :class:`wpgen.robot.Robot` (issue 20)."""


def test_no_icub_name_is_written_into_the_stages() -> None:
    """No string constant of the stages is one of iCub's URDF joint or link names (robot.yaml's, and the sensors').

    ``chest`` is left out: it is also the name of a frame role (``robot.frames.chest``) and of the IK's residual
    (the push search defaults to ``robot.frames.chest``).
    """
    import ast

    import wpgen

    spec = read_robot_yaml("icub")
    names = set(spec["joints"]) | {v for k, v in spec["frames"].items() if isinstance(v, str) and k != "base_forward"}
    names |= {"root_link_ems_gyro_eb5", "l_foot_ft_sensor", "r_foot_ft_sensor"}
    names -= {"chest"}
    root = Path(wpgen.__file__).parent
    found = []
    for package in STAGE_PACKAGES:
        for path in sorted((root / package).rglob("*.py")):
            for node in ast.walk(ast.parse(path.read_text())):
                if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value in names:
                    found.append(f"{path.relative_to(root)}:{node.lineno} {node.value!r}")
    assert not found, found
