"""The plant's own description (issue 18, part A): every perturbation reaches the compiled plant, the controllers'
model stays nominal, draws are seeded, ``ideal`` is today's model, the drives' model behaves as documented,
self-collision is seen, and the ``icub`` plant stands."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from wpgen.errors import InputError
from wpgen.params import field_problems
from wpgen.robot import load_robot
from wpgen.sim.actuator_model import ActuatorModel
from wpgen.sim.measure import Sensors
from wpgen.sim.mujoco_index import mujoco_index, standing_state
from wpgen.sim.mujoco_model import STAND_KEY, load_scene
from wpgen.sim.plant import FallMonitor
from wpgen.sim.plant_groups import plant_groups
from wpgen.sim.plant_model import build_plant_model
from wpgen.sim.plant_params import PlantParams, plant_params
from wpgen.sim.self_collision import leg_contacts

COMPARED = ("body_mass", "body_inertia", "body_ipos", "body_iquat", "dof_armature", "dof_damping", "dof_frictionloss",
            "geom_friction", "geom_size", "geom_pos", "geom_contype", "geom_conaffinity", "actuator_ctrlrange",
            "actuator_forcerange", "actuator_gainprm", "actuator_biasprm", "jnt_actfrcrange", "jnt_range")
"""Compiled arrays the plant's description may touch."""


@pytest.fixture(scope="module")
def robot():
    return load_robot("icub")


@pytest.fixture(scope="module")
def nominal(robot):
    return load_scene(robot)


@pytest.fixture(scope="module")
def icub(robot):
    """The icub plant in both modes, seed 0."""
    return {mode: build_plant_model(robot, mode, plant_params("icub"), 0, preset="icub") for mode in ("position", "torque")}


def group_dofs(robot, model, group: str) -> np.ndarray:
    """dof addresses of the joints of a robot.yaml joint group."""
    joint_group = plant_groups(robot).joint_group
    index = mujoco_index(robot, model)
    return np.array([index.qvel[i] for i, j in enumerate(robot.joints) if joint_group[j] == group])


@pytest.mark.parametrize("mode", ["position", "torque"])
def test_ideal_is_the_model_as_built(robot, nominal, mode) -> None:
    plant = build_plant_model(robot, mode, plant_params("ideal"), 0)
    for name in COMPARED:
        assert np.array_equal(getattr(plant.model, name), getattr(nominal, name)), name
    command = np.linspace(-1.0, 1.0, len(robot.joints))
    plant.actuators.reset(np.zeros(len(robot.joints)))
    assert np.array_equal(plant.actuators.step(command, np.full(len(robot.joints), 100.0)), command)


def test_every_perturbation_reaches_the_compiled_plant(robot, nominal, icub) -> None:
    torque, position = icub["torque"].model, icub["position"].model
    expected = {"hip_pitch": (0.31, 1.0, 40.0), "legs": (0.14, 1.0, 37.0), "torso": (0.14, 1.0, 24.0),
                "arms": (0.08, 0.5, 12.0)}
    ix = mujoco_index(robot, torque)
    for group, (armature, friction, limit) in expected.items():
        dofs = group_dofs(robot, torque, group)
        assert np.allclose(torque.dof_armature[dofs], armature), group
        assert np.allclose(torque.dof_frictionloss[dofs], friction), group
        motors = [ix.motor_actuators[list(ix.qvel).index(d)] for d in dofs]
        assert np.allclose(torque.actuator_ctrlrange[motors], [-limit, limit]), group
    assert not np.array_equal(torque.dof_armature, nominal.dof_armature)
    # Position servos keep the URDF peak limits; the servo gains are the controller's.
    assert np.array_equal(position.actuator_forcerange, nominal.actuator_forcerange)
    assert np.array_equal(position.jnt_actfrcrange, nominal.jnt_actfrcrange)
    assert np.array_equal(position.actuator_gainprm, nominal.actuator_gainprm)
    # Contact: floor friction on the floor and the feet, feet as wide as the visual sole, legs colliding.
    for name in ("floor", "l_foot_0", "r_foot_0"):
        assert torque.geom(name).friction[0] == 0.6
    assert np.allclose(2.0 * torque.geom("l_foot_0").size[:2], [0.199, 0.098], atol=1e-3)
    assert torque.geom("l_foot_0").size[2] == nominal.geom("l_foot_0").size[2]
    assert torque.geom("l_lower_leg_0").contype & torque.geom("r_lower_leg_0").conaffinity
    assert not torque.geom("l_lower_leg_0").contype & torque.geom("l_upper_leg_0").conaffinity
    # Mismatch: masses and CoMs drawn.
    assert not np.allclose(torque.body_mass, nominal.body_mass)
    assert not np.allclose(torque.body_ipos, nominal.body_ipos)
    assert len(icub["torque"].applied["placeholder_inertias"]) == 18


def test_plausible_inertias_replace_the_placeholders_only(robot, nominal) -> None:
    plant = build_plant_model(robot, "torque", plant_params("ideal", {"inertia_preset": "plausible"}), 0)
    boxes = plant.applied["placeholder_inertias"]
    assert {box["link"] for box in boxes} >= {"r_hip_3", "l_ankle_2", "neck_1", "r_shoulder_1", "l_hand"}
    assert len(boxes) == 18
    model = plant.model
    for body in range(1, model.nbody):
        name = model.body(body).name
        own = [box for box in boxes if box["body"] == name]
        # The trace is invariant under rotation: each placeholder's 3 x 0.01 leaves, its box's trace comes in.
        expected = nominal.body_inertia[body].sum() - 0.03 * len(own) + sum(sum(box["inertia"]) for box in own)
        assert model.body_inertia[body].sum() == pytest.approx(expected, rel=1e-5), name
        assert model.body_mass[body] == nominal.body_mass[body]
        assert np.array_equal(model.body_ipos[body], nominal.body_ipos[body])
    shoulder = next(box for box in boxes if box["link"] == "r_shoulder_1")
    assert max(shoulder["inertia"]) < 1e-3 and 0.02 < min(shoulder["sides"]) < 0.1


def test_the_record_holds_every_value(icub) -> None:
    applied = icub["torque"].applied
    assert applied["preset"] == "icub" and applied["seed"] == 0
    assert applied["params"]["floor_friction"] == 0.6
    assert applied["joints"]["l_hip_pitch"] == pytest.approx(
        {"group": "hip_pitch", "armature": 0.31, "damping": 1.0, "frictionloss": 1.0, "torque_limit": 40.0,
         "velocity_limit": 5.1, "torque_gain": applied["joints"]["l_hip_pitch"]["torque_gain"]})
    assert applied["joints"]["torso_yaw"]["velocity_limit"] == pytest.approx(3.49)
    assert set(applied["links"]["chest"]) == {"mass_scale", "com_offset", "inertia_scale", "mass", "com", "inertia"}
    assert applied["actuators"]["time_constant"] == pytest.approx(1.0 / (2.0 * math.pi * 30.0))
    assert icub["position"].applied["actuators"] == {"servo_kp": 10000.0, "servo_kv": 200.0, "servo_lag": 0.002}


def test_a_field_override_changes_that_field_only(robot, nominal) -> None:
    plant = build_plant_model(robot, "position", plant_params("ideal", {"friction_arms": 2.0, "servo_kp": 5000}), 0)
    arms = group_dofs(robot, plant.model, "arms")
    assert np.allclose(plant.model.dof_frictionloss[arms], 2.0)
    others = np.setdiff1d(np.arange(plant.model.nv), arms)
    assert np.array_equal(plant.model.dof_frictionloss[others], nominal.dof_frictionloss[others])
    servos = mujoco_index(robot, plant.model).position_actuators
    assert np.all(plant.model.actuator_gainprm[servos, 0] == 5000.0)
    assert np.all(plant.model.actuator_biasprm[servos, 1] == -5000.0)
    with pytest.raises(InputError, match="unknown parameter"):
        plant_params("icub", {"friction_legz": 1.0})
    with pytest.raises(InputError, match="ideal, icub"):
        plant_params("real")


def test_building_the_plant_leaves_the_controllers_model_nominal(robot, icub) -> None:
    before = [np.array(a) for a in (robot.actuation.armature, robot.actuation.damping, robot.actuation.effort_limit)]
    masses = [inertia.mass for inertia in robot.model.inertias]
    coms = [np.array(inertia.lever) for inertia in robot.model.inertias]
    rotational = [np.array(inertia.inertia) for inertia in robot.model.inertias]
    build_plant_model(robot, "torque", plant_params("icub", {"mass_scale_sigma": 0.3}), 3)
    after = (robot.actuation.armature, robot.actuation.damping, robot.actuation.effort_limit)
    assert all(np.array_equal(b, a) for b, a in zip(before, after, strict=True))
    assert robot.actuation.armature[0] == 0.05
    assert [inertia.mass for inertia in robot.model.inertias] == masses
    assert all(np.array_equal(np.array(i.lever), c) for i, c in zip(robot.model.inertias, coms, strict=True))
    assert all(np.array_equal(np.array(i.inertia), r) for i, r in zip(robot.model.inertias, rotational, strict=True))


def test_the_seed_decides_the_draws(robot, icub) -> None:
    again = build_plant_model(robot, "torque", plant_params("icub"), 0)
    other = build_plant_model(robot, "torque", plant_params("icub"), 1)
    first = icub["torque"]
    for name in ("body_mass", "body_ipos", "body_inertia"):
        assert np.array_equal(getattr(again.model, name), getattr(first.model, name)), name
        assert not np.allclose(getattr(other.model, name), getattr(first.model, name)), name
    assert np.array_equal(again.actuators.gain, first.actuators.gain)
    assert not np.allclose(other.actuators.gain, first.actuators.gain)
    assert np.all(np.abs(first.actuators.gain - 1.0) <= 0.1)
    # One stream per quantity: a CoM sigma alone moves the CoMs exactly as in the full preset, masses stay.
    com_only = build_plant_model(robot, "torque", plant_params("ideal", {"com_offset_sigma": 0.005}), 0)
    offsets = [first.applied["links"][b]["com_offset"] for b in first.applied["links"]]
    assert [com_only.applied["links"][b]["com_offset"] for b in first.applied["links"]] == offsets
    assert np.array_equal(com_only.model.body_mass, load_scene(robot).body_mass)


def test_legs_crossing_collide_and_standing_legs_do_not(robot, icub) -> None:
    plant = icub["position"]
    model, data = plant.model, mujoco.MjData(plant.model)
    index = mujoco_index(robot, model)
    stand = standing_state(robot, model)
    crossed = stand.copy()
    for joint in ("l_hip_roll", "r_hip_roll"):
        crossed[index.qpos[robot.joints.index(joint)]] = -0.3  # both thighs swung towards the other leg
    monitor = plant.self_collisions
    monitor.reset()
    for qpos, touching in ((stand, False), (crossed, True), (crossed, True), (stand, False), (crossed, True)):
        data.qpos[:] = qpos
        mujoco.mj_forward(model, data)
        assert (leg_contacts(monitor.side, data) > 0) == touching
        monitor.step(data)
    assert monitor.summary() == {"count": 2, "steps": 3, "first_time": 0.0}
    # Without self-collision the crossed legs pass through each other.
    ideal = build_plant_model(robot, "position", plant_params("ideal"), 0)
    data = mujoco.MjData(ideal.model)
    data.qpos[:] = crossed
    mujoco.mj_forward(ideal.model, data)
    assert leg_contacts(ideal.self_collisions.side, data) == 0


def test_the_torque_lag_is_first_order() -> None:
    tau = 0.005
    drives = ActuatorModel("torque", 0.001, tau, np.ones(2), None, np.full(2, 40.0), 0.2)
    drives.reset(np.zeros(2))
    applied = [drives.step(np.array([10.0, -10.0]), np.zeros(2)) for _ in range(20)]
    assert applied[4] == pytest.approx([10.0 * (1.0 - math.exp(-1.0)), -10.0 * (1.0 - math.exp(-1.0))])
    assert applied[19][0] == pytest.approx(10.0 * (1.0 - math.exp(-4.0)))
    gains = ActuatorModel("torque", 0.001, 0.0, np.array([0.9, 1.1]), None, np.full(2, 40.0), 0.2)
    assert gains.step(np.array([10.0, 10.0]), np.zeros(2)) == pytest.approx([9.0, 11.0])


def test_the_built_torque_lag_has_the_bandwidth(robot) -> None:
    bandwidth = 1.0 / (2.0 * math.pi * 0.005)
    plant = build_plant_model(robot, "torque", plant_params("ideal", {"torque_bandwidth": bandwidth}), 0)
    n = len(robot.joints)
    plant.actuators.reset(np.zeros(n))
    applied = [plant.actuators.step(np.ones(n), np.zeros(n)) for _ in range(5)]
    assert applied[-1] == pytest.approx(np.full(n, 1.0 - math.exp(-1.0)))


def joint_speed_run(robot, plant, joint: str, command, seconds: float) -> float:
    """Largest |velocity| [rad/s] of `joint` of the robot floating without gravity, every other joint commanded
    as at the start; ``command(t)``: the joint's set-point [rad] or torque [N m]."""
    model, data = plant.model, mujoco.MjData(plant.model)
    model.opt.gravity[:] = 0.0
    index = mujoco_index(robot, model)
    data.qpos[:] = standing_state(robot, model)
    data.qpos[index.base_qpos + 2] = 2.0
    mujoco.mj_forward(model, data)
    i = robot.joints.index(joint)
    position = plant.actuators.mode == "position"
    base = data.qpos[index.qpos].copy() if position else np.zeros(len(robot.joints))
    plant.actuators.reset(base)
    actuators = index.position_actuators if position else index.motor_actuators
    fastest = 0.0
    for _ in range(int(round(seconds / model.opt.timestep))):
        target = base.copy()
        target[i] = command(data.time)
        data.ctrl[actuators] = plant.actuators.step(target, data.qvel[index.qvel])
        mujoco.mj_step(model, data)
        fastest = max(fastest, abs(float(data.qvel[index.qvel[i]])))
    return fastest


def test_the_velocity_limit_holds(robot) -> None:
    limited = plant_params("icub", {"mass_scale_sigma": 0.0, "com_offset_sigma": 0.0, "inertia_scale_sigma": 0.0})
    torque = build_plant_model(robot, "torque", limited, 0)
    v_max = torque.applied["joints"]["l_elbow"]["velocity_limit"]
    gain = torque.applied["joints"]["l_elbow"]["torque_gain"]
    top = joint_speed_run(robot, torque, "l_elbow", lambda t: 12.0 / gain, 0.2)
    assert 0.9 * v_max < top <= 1.01 * v_max
    free = build_plant_model(robot, "torque", plant_params("icub", {"velocity_limits": False}), 0)
    assert joint_speed_run(robot, free, "l_elbow", lambda t: 12.0, 0.2) > 1.5 * v_max
    position = build_plant_model(robot, "position", limited, 0)
    top = joint_speed_run(robot, position, "l_elbow", lambda t: 1.5, 0.4)
    assert 0.9 * v_max < top <= 1.01 * v_max


def test_the_icub_plant_stands_on_its_servos(robot, icub) -> None:
    plant = icub["position"]
    model, data = plant.model, mujoco.MjData(plant.model)
    index = mujoco_index(robot, model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(STAND_KEY).id)
    mujoco.mj_forward(model, data)
    stand = data.qpos[index.qpos].copy()
    plant.actuators.reset(stand)
    falls = FallMonitor(Sensors(model, data, index), float(data.qpos[index.base_qpos + 2]))
    plant.self_collisions.reset()
    for _ in range(1000):
        data.ctrl[index.position_actuators] = plant.actuators.step(stand, data.qvel[index.qvel])
        mujoco.mj_step(model, data)
        falls.step()
        plant.self_collisions.step(data)
    assert falls.reason() is None
    assert plant.self_collisions.count == 0
    assert np.abs(data.qpos[index.qpos] - stand).max() < 0.01
    assert np.linalg.norm(data.qvel) < 0.05


def test_params_are_declared_for_every_group_and_the_presets_valid() -> None:
    for preset in ("ideal", "icub"):
        assert field_problems(plant_params(preset), "plant") == []
    assert field_problems(plant_params("icub", {"floor_friction": -1.0}), "plant") != []
    names = {f for f in PlantParams.__dataclass_fields__}
    for group in ("hip_pitch", "legs", "torso", "arms"):
        for quantity in ("armature", "damping", "friction", "torque_limit"):
            assert f"{quantity}_{group}" in names
