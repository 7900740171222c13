"""The MuJoCo models of every robot (iCub, Talos, G1): same robot as Pinocchio's, stand under position control,
committed XML up to date."""

from __future__ import annotations

import copy
import dataclasses
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from wpgen.errors import InputError, ModelError
from wpgen.models import build_mjcf
from wpgen.models.assets import install_assets, mesh_files
from wpgen.params import ControllerParams, build_params
from wpgen.robot import MODELS_DIR, load_robot, read_robot_yaml
from wpgen.sim.mjcf_names import ASSETS_DIR
from wpgen.sim.mujoco_model import (
    STAND_KEY,
    load_mjcf,
    load_scene,
    mujoco_index,
    standing_state,
    use_actuators,
)

N_RANDOM_CONFIGURATIONS = 20
SCENES = sorted(MODELS_DIR.glob("*/scene*.xml"))
ROBOTS = ("icub", "talos", "g1")


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request):
    return load_robot(request.param)


@pytest.fixture(scope="module")
def model(robot):
    return load_scene(robot)


@pytest.fixture(scope="module")
def index(robot, model):
    return mujoco_index(robot, model)


def random_configurations(robot, count: int, seed: int = 0):
    """(Pinocchio q, base position, base quaternion w-x-y-z, joints) within the joint limits."""
    rng = np.random.default_rng(seed)
    lower, upper = robot.model.lowerPositionLimit[7:], robot.model.upperPositionLimit[7:]
    for _ in range(count):
        position = rng.uniform(-1.0, 1.0, 3)
        quat_wxyz = rng.normal(size=4)
        quat_wxyz /= np.linalg.norm(quat_wxyz)
        joints = rng.uniform(lower, upper)
        q = robot.q_from_joints(position, np.roll(quat_wxyz, -1), joints)
        yield q, position, quat_wxyz, joints


def mujoco_state(model, index, position, quat_wxyz, joints) -> mujoco.MjData:
    data = mujoco.MjData(model)
    data.qpos[index.base_qpos : index.base_qpos + 3] = position
    data.qpos[index.base_qpos + 3 : index.base_qpos + 7] = quat_wxyz
    data.qpos[index.qpos] = joints
    mujoco.mj_forward(model, data)
    return data


def rotation_error(R_a: np.ndarray, R_b: np.ndarray) -> float:
    """Angle [rad] of the rotation between two orientations."""
    return float(np.linalg.norm(pin.log3(R_a.T @ R_b)))


def test_model_has_free_base_and_the_controlled_joints(robot, model, index) -> None:
    n = len(robot.joints)  # iCub 23, Talos 22, G1 23
    assert (model.nq, model.nv) == (7 + n, 6 + n)
    assert model.njnt == 1 + n and model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert model.body(model.jnt_bodyid[0]).name == robot.frames.base
    assert sorted(model.joint(j).name for j in range(1, model.njnt)) == sorted(robot.joints)
    assert model.nu == 2 * n
    assert len(set(index.qpos)) == len(set(index.qvel)) == n
    assert model.nbody == 2 + n  # world, base, one body per moving link


def test_total_mass_matches_pinocchio(robot, model) -> None:
    assert model.body_subtreemass[0] == pytest.approx(robot.mass, rel=0.005)


def test_com_and_frames_match_pinocchio_at_random_configurations(robot, model, index) -> None:
    data_pin = robot.model.createData()
    frames = {
        index.sole_sites["left"]: robot.frame_id(robot.frames.left_sole),
        index.sole_sites["right"]: robot.frame_id(robot.frames.right_sole),
        index.chest_site: robot.frame_id(robot.frames.chest),
    }
    for q, position, quat_wxyz, joints in random_configurations(robot, N_RANDOM_CONFIGURATIONS):
        data = mujoco_state(model, index, position, quat_wxyz, joints)
        com_pin = pin.centerOfMass(robot.model, data_pin, q)
        pin.updateFramePlacements(robot.model, data_pin)
        assert np.linalg.norm(data.subtree_com[index.base_body] - com_pin) <= 1e-3
        for site, frame in frames.items():
            T_world_frame = data_pin.oMf[frame]
            assert np.linalg.norm(data.site_xpos[site] - T_world_frame.translation) <= 1e-3, model.site(site).name
            assert rotation_error(data.site_xmat[site].reshape(3, 3), T_world_frame.rotation) <= 1e-3


def test_joint_space_inertia_matches_pinocchio(robot, model, index) -> None:
    """The 23x23 joint block of the mass matrix (armature removed): every link inertia as in the URDF."""
    data_pin = robot.model.createData()
    for q, position, quat_wxyz, joints in random_configurations(robot, 5, seed=1):
        data = mujoco_state(model, index, position, quat_wxyz, joints)
        M = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, M)
        M_joints = M[np.ix_(index.qvel, index.qvel)] - np.diag(model.dof_armature[index.qvel])
        M_pin = pin.crba(robot.model, data_pin, q)[6:, 6:]
        M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
        assert np.abs(M_joints - M_pin).max() <= 1e-4 * np.abs(M_pin).max()


def test_foot_geometry_equals_the_urdf_collision_primitives(robot, model, index) -> None:
    """iCub's and Talos' foot boxes, the G1's four spheres per foot: the URDF's, in place."""
    q, position, quat_wxyz, joints = next(random_configurations(robot, 1, seed=2))
    data = mujoco_state(model, index, position, quat_wxyz, joints)
    data_pin = robot.model.createData()
    pin.forwardKinematics(robot.model, data_pin, q)
    geometry_data = pin.GeometryData(robot.collision_model)
    pin.updateGeometryPlacements(robot.model, data_pin, robot.collision_model, geometry_data)
    for side in ("left", "right"):
        assert len(index.foot_geom_sets[side]) == len(robot.frames.foot(side))
        for geom, name in zip(index.foot_geom_sets[side], robot.frames.foot(side)):
            gid = robot.collision_model.getGeometryId(name)
            T_world_geom = geometry_data.oMg[gid]
            shape = robot.collision_model.geometryObjects[gid].geometry
            if model.geom_type[geom] == mujoco.mjtGeom.mjGEOM_BOX:
                assert np.allclose(model.geom_size[geom], shape.halfSide)
            else:
                assert model.geom_type[geom] == mujoco.mjtGeom.mjGEOM_SPHERE
                assert model.geom_size[geom][0] == shape.radius
            assert np.linalg.norm(data.geom_xpos[geom] - T_world_geom.translation) <= 1e-6
            assert rotation_error(data.geom_xmat[geom].reshape(3, 3), T_world_geom.rotation) <= 1e-5


def test_foot_contacts_are_elliptic_and_only_the_floor_touches_the_robot(model, index) -> None:
    assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC and model.opt.impratio >= 10
    robot_geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] != 0]
    for g in robot_geoms:
        assert model.geom_contype[g] == 0, model.geom(g).name  # never collides with another robot geom
    for geom in index.all_foot_geoms():
        assert model.geom_conaffinity[geom] & model.geom_contype[index.floor_geom]
        assert model.geom_condim[geom] == 3 and model.geom_priority[geom] > model.geom_priority[index.floor_geom]


def test_effort_limits_come_from_the_urdf_or_torque_max(robot, model, index) -> None:
    torque_max = build_params(ControllerParams, robot.defaults["controller"]).torque_max
    pin_model = robot.model
    effort = {pin_model.names[j]: pin_model.effortLimit[pin_model.joints[j].idx_v] for j in range(2, pin_model.njoints)}
    placeholder = read_robot_yaml(robot.name)["actuation"]["effort_placeholder"]
    for k, name in enumerate(robot.joints):
        expected = effort[name] if effort[name] < placeholder else torque_max
        assert model.actuator_ctrlrange[index.motor_actuators[k]] == pytest.approx([-expected, expected])
        assert model.actuator_forcerange[index.position_actuators[k]] == pytest.approx([-expected, expected])
        assert model.jnt_actfrcrange[model.dof_jntid[index.qvel[k]]] == pytest.approx([-expected, expected])
    legs = [effort[n] for n in robot.joints if "hip" in n or "knee" in n or "ankle" in n or n.startswith("leg_")]
    low, high = {"icub": (37.0, 55.5), "talos": (100.0, 300.0), "g1": (35.0, 139.0)}[robot.name]  # URDF efforts [N m]
    assert min(legs) == low and max(legs) == high


def test_standing_state_puts_soles_flat_on_the_ground_facing_x(robot, model, index) -> None:
    data = mujoco.MjData(model)
    data.qpos[:] = standing_state(robot, model)
    mujoco.mj_kinematics(model, data)
    soles = [index.sole_sites[side] for side in ("left", "right")]
    for site in soles:
        assert abs(data.site_xpos[site][2]) <= 1e-4
        assert rotation_error(data.site_xmat[site].reshape(3, 3), np.eye(3)) <= 1e-6
    assert np.allclose(data.site_xpos[soles].mean(axis=0)[:2], 0.0, atol=1e-9)
    assert data.site_xpos[soles[0]][1] > data.site_xpos[soles[1]][1]  # left foot at +y
    assert np.allclose(data.qpos[index.qpos], robot.nominal_posture)
    key = model.key(STAND_KEY)
    assert np.allclose(key.qpos, data.qpos, atol=1e-5)
    assert np.allclose(key.ctrl[index.position_actuators], robot.nominal_posture)


def step_without_warnings(model, data, seconds: float, on_step=None) -> None:
    for _ in range(round(seconds / model.opt.timestep)):
        if on_step is not None:
            on_step(data)
        mujoco.mj_step(model, data)
    warnings = {mujoco.mjtWarning(i).name: w.number for i, w in enumerate(data.warning) if w.number}
    assert not warnings, f"MuJoCo warnings: {warnings}"


def test_robot_stands_2s_under_position_control(robot, model, index) -> None:
    model = copy.copy(model)
    use_actuators(model, "position")
    data = mujoco.MjData(model)
    data.qpos[:] = standing_state(robot, model)
    data.ctrl[index.position_actuators] = robot.nominal_posture
    mujoco.mj_forward(model, data)
    base_height_start = data.qpos[index.base_qpos + 2]
    soles_start = data.site_xpos[list(index.sole_sites.values())].copy()
    lowest = [base_height_start]
    touching: set[str] = set()

    def record(data: mujoco.MjData) -> None:
        lowest[0] = min(lowest[0], data.qpos[index.base_qpos + 2])
        for contact in data.contact[: data.ncon]:
            touching.update({model.geom(contact.geom1).name, model.geom(contact.geom2).name})

    step_without_warnings(model, data, 2.0, record)
    assert lowest[0] > 0.98 * base_height_start  # within 2 %
    assert touching == {"floor", *robot.frames.left_foot, *robot.frames.right_foot}  # nothing else touches the floor
    slip = np.linalg.norm(data.site_xpos[list(index.sole_sites.values())] - soles_start, axis=1)
    assert slip.max() <= 1e-3  # [m] the feet do not creep


def test_torque_mode_disables_the_position_actuators(robot, model, index) -> None:
    model = copy.copy(model)
    use_actuators(model, "torque")
    data = mujoco.MjData(model)
    data.qpos[:] = standing_state(robot, model)
    data.ctrl[index.position_actuators] = 0.0  # far from the posture: would pull hard if enabled
    data.ctrl[index.motor_actuators] = 1.0
    mujoco.mj_forward(model, data)
    assert np.allclose(data.qfrc_actuator[index.qvel], 1.0)
    use_actuators(model, "position")
    mujoco.mj_forward(model, data)
    assert not np.allclose(data.qfrc_actuator[index.qvel], 0.0)
    assert np.allclose(data.actuator_force[index.motor_actuators], 0.0)


def test_mujoco_index_names_what_is_missing(robot, model) -> None:
    renamed = dataclasses.replace(robot, frames=dataclasses.replace(robot.frames, chest="no_such_link"))
    with pytest.raises(ModelError, match="has no body 'no_such_link'"):
        mujoco_index(renamed, model)


def test_missing_mjcf_says_how_to_build_it(robot, tmp_path) -> None:
    with pytest.raises(ModelError, match=f"run `wpgen models build --robot {robot.name}`"):
        load_mjcf(robot, tmp_path / "scene.xml")


@pytest.mark.parametrize("scene", SCENES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_every_scene_loads_and_steps_without_warnings(scene: Path) -> None:
    """Menagerie-style smoke test: 0.1 s of random controls within the control ranges."""
    robot = load_robot(scene.parent.name)
    model = load_mjcf(robot, scene)
    data = mujoco.MjData(model)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, 0)
    rng = np.random.default_rng(0)
    low, high = model.actuator_ctrlrange.T

    def random_controls(data: mujoco.MjData) -> None:
        data.ctrl[:] = rng.uniform(low, high)

    step_without_warnings(model, data, 0.1, random_controls)


def test_committed_mjcf_is_what_models_build_generates(robot, tmp_path) -> None:
    """Nobody hand-edits icub.xml / scene.xml: the compiled models are identical."""
    written = build_mjcf(robot, tmp_path)
    assert [p.name for p in written] == [f"{robot.name}.xml", "scene.xml"]
    fresh = load_mjcf(robot, tmp_path / "scene.xml")
    committed = load_mjcf(robot, robot.folder / "scene.xml")
    for path in written:
        text = path.read_text()
        assert str(robot.package_dir) not in text and str(robot.folder) not in text  # no machine paths
    assert committed.names == fresh.names, "names differ: run `wpgen models build`"
    # meshdir and the mesh file names do not show in the compiled models (load_mjcf resolves the meshes)
    files = mjcf_files_section(robot.folder / f"{robot.name}.xml")
    assert files == mjcf_files_section(tmp_path / f"{robot.name}.xml"), "compiler/meshes differ: run `wpgen models build`"
    assert files[0].get("meshdir") == ASSETS_DIR and files[1]
    # relative to assets/ beside the XML: iCub's bare names, Talos' with their package sub-folder (torso/base_link.STL)
    assert all(not Path(file).is_absolute() and ".." not in Path(file).parts for _, file in files[1])
    if robot.name in ("icub", "g1"):
        assert all("/" not in file for _, file in files[1])
    for name in dir(fresh):
        value = getattr(fresh, name)
        if isinstance(value, np.ndarray) and value.dtype.kind in "fiub":
            np.testing.assert_allclose(
                getattr(committed, name), value, rtol=1e-9, atol=1e-12, err_msg=f"{name}: run `wpgen models build`"
            )


def mjcf_files_section(path: Path) -> tuple[dict[str, str], list[tuple[str, str]]]:
    """(compiler attributes, [(mesh name, file)]) of an MJCF file: what the compiled model does not show."""
    import xml.etree.ElementTree as ET

    root = ET.parse(path).getroot()
    compiler = root.find("compiler")
    meshes = sorted((m.get("name", ""), m.get("file", "")) for m in root.iter("mesh"))
    return (dict(compiler.attrib) if compiler is not None else {}), meshes


@pytest.mark.parametrize("name", ["icub", "talos"])  # a flat mesh folder and one with sub-folders (the G1's is flat)
def test_plain_mujoco_loads_the_scene_after_the_set_up(name: str) -> None:
    """`make install` runs `wpgen models assets`; then MuJoCo alone loads models/<robot>/scene.xml, meshes included."""
    robot = load_robot(name)
    model = load_scene(robot)
    assets = install_assets(robot.name)  # what the set-up does (idempotent; models/*/assets/ is ignored by git)
    assert assets.folder == robot.folder / ASSETS_DIR
    assert list(assets.files) == mesh_files(robot.folder / f"{robot.name}.xml")
    # one file per mesh, but for a mirrored mesh (Talos' right leg: the left's file with scale="1 -1 1")
    assert len(assets.files) <= model.nmesh == len(mjcf_files_section(robot.folder / f"{robot.name}.xml")[1])
    plain = mujoco.MjModel.from_xml_path(str(robot.folder / "scene.xml"))
    assert plain.names == model.names
    for name in ("mesh_vert", "mesh_face", "body_mass", "geom_size", "actuator_gainprm", "key_qpos"):
        np.testing.assert_array_equal(getattr(plain, name), getattr(model, name), err_msg=name)


@pytest.mark.parametrize("name", ["icub", "talos"])  # a flat mesh folder and one with sub-folders (the G1's is flat)
def test_assets_are_refreshed_and_can_be_copies(name: str, tmp_path) -> None:
    robot = load_robot(name)
    for name in (f"{robot.name}.xml", "scene.xml"):
        (tmp_path / name).write_bytes((robot.folder / name).read_bytes())
    with pytest.raises(ValueError, match="Error opening file"):  # what a MuJoCo user met before the set-up
        mujoco.MjModel.from_xml_path(str(tmp_path / "scene.xml"))
    (tmp_path / ASSETS_DIR).mkdir()
    first = mesh_files(tmp_path / f"{robot.name}.xml")[0]
    (tmp_path / ASSETS_DIR / first).parent.mkdir(parents=True, exist_ok=True)
    (tmp_path / ASSETS_DIR / first).symlink_to(tmp_path / "removed-venv" / first)  # dangling, as after `make clean`
    linked = install_assets(robot.name, tmp_path)
    assert not linked.copied and all((linked.folder / f).is_symlink() for f in linked.files)
    assert mujoco.MjModel.from_xml_path(str(tmp_path / "scene.xml")).nmesh >= len(linked.files)  # mirrored meshes share
    copied = install_assets(robot.name, tmp_path, copy=True)
    assert copied.copied and not any((copied.folder / f).is_symlink() for f in copied.files)
    assert all((copied.folder / f).read_bytes() == (copied.source / f).read_bytes() for f in copied.files)
    assert not [p for p in copied.folder.rglob(".*")]  # no temporary left


def test_assets_of_a_folder_without_mjcf_is_bad_input(tmp_path) -> None:
    with pytest.raises(InputError, match="no such MJCF file"):
        install_assets("icub", tmp_path)


def test_robot_yaml_mjcf_section_overrides_the_defaults_and_names_unknown_settings() -> None:
    """robot.yaml ``mjcf:`` sets a robot's own MuJoCo settings (Talos' camera); a typo is named with the valid keys."""
    from wpgen.errors import RobotDescriptionError
    from wpgen.models.mjcf_settings import MjcfSettings
    from wpgen.robot import load_robot

    assert MjcfSettings.for_robot(load_robot("icub")) == MjcfSettings()
    talos = MjcfSettings.for_robot(load_robot("talos"))
    assert talos.camera_offset == (1.7, -3.7, 0.5) and talos.foot_friction == MjcfSettings().foot_friction
    with pytest.raises(RobotDescriptionError, match=r"unknown mjcf settings \['friction'\]; valid: .*foot_friction"):
        MjcfSettings.from_section({"friction": 0.6})
    with pytest.raises(RobotDescriptionError, match="mjcf.camera_offset"):
        MjcfSettings.from_section({"camera_offset": [1.0, 2.0]})
