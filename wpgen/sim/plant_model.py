"""The simulated robot as a run starts: the scene as built, with the plant's description applied (``plant:``).

:func:`build_plant_model` loads ``models/<robot>/scene.xml`` as an editable ``mujoco.MjSpec`` (the file
``wpgen models build`` generated, meshes resolved as :func:`wpgen.sim.mujoco_model.load_scene` does), applies
every field of :class:`wpgen.sim.plant_params.PlantParams` that differs from "as built", compiles, and returns
the model with the drives' model (:class:`wpgen.sim.actuator_model.ActuatorModel`), the leg collision counter
(:class:`wpgen.sim.self_collision.SelfCollisionMonitor`) and everything applied (``sim_<mode>.json``,
``plant``). The controllers keep the nominal model: ``Robot`` is only read.

Seeded draws (``seed``) use one random stream per quantity (link masses, CoMs, inertias, torque gains), so
changing one sigma leaves the other draws as they were.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any, Literal

import mujoco
import numpy as np

from wpgen.actuation import BASE_NV
from wpgen.errors import ModelError
from wpgen.params import ControllerParams, build_params, to_dict
from wpgen.robot import Robot
from wpgen.sim.actuator_model import ActuatorModel
from wpgen.sim.mujoco_index import FLOOR, MOTOR_SUFFIX, POSITION_SUFFIX, mujoco_index
from wpgen.sim.mujoco_model import compile_spec, mjcf_spec, scene_path, use_actuators
from wpgen.sim.plant_groups import SIDES, PlantGroups, plant_groups
from wpgen.sim.plant_inertia import PLACEHOLDER_INERTIA, link_boxes, placeholder_links
from wpgen.sim.plant_params import PlantParams
from wpgen.sim.self_collision import SelfCollisionMonitor

TRUNCATION = 2.0
"""Normal draws are cut at this many standard deviations (chosen: a mass scale stays positive for sigma <= 0.4)."""

VELOCITY_PLACEHOLDER = 1000.0
"""URDF joint velocities at or above this [rad/s] are placeholders (torso and arms say 50000)."""

LEG_BITS = {"left": 1 << 1, "right": 1 << 2}
"""contype / conaffinity bit of each leg with ``self_collision``: a leg geom has its own bit in contype and the
other leg's in conaffinity (besides bit 0, the floor's), so it touches the other leg and the floor only."""

STREAMS = {"mass": 1, "com": 2, "inertia": 3, "torque_gain": 4}
"""Random stream of each drawn quantity: ``np.random.default_rng((seed, stream))``."""


@dataclass(frozen=True, eq=False)
class BuiltPlant:
    """A plant ready to run.

    Attributes:
        model: The compiled scene, ``mode``'s actuators enabled, the physics timestep set.
        actuators: The drives between command and ``data.ctrl``; call ``reset`` at the start, ``step`` every
            physics step.
        self_collisions: Counter of collisions between the legs; call ``step(data)`` after every physics step.
        applied: What was applied (JSON-ready): preset, seed, parameters, per joint and per link values.
    """

    model: mujoco.MjModel
    actuators: ActuatorModel
    self_collisions: SelfCollisionMonitor
    applied: dict[str, Any]


def build_plant_model(robot: Robot, mode: Literal["position", "torque"], params: PlantParams, seed: int, *,
                      preset: str = "", controller: ControllerParams | None = None) -> BuiltPlant:
    """The plant of ``robot`` in ``mode`` described by ``params``, draws from ``seed``.

    Args:
        robot: The robot (read only: the controllers' nominal model stays as it is).
        mode: "position" or "torque": which actuators are enabled and which drive values apply.
        params: The plant's description (:func:`wpgen.sim.plant_params.plant_params`).
        seed: Seed of the drawn mismatch (link masses, CoMs, inertias, torque gains), >= 0.
        preset: The preset ``params`` came from, for the record.
        controller: Servo gains (``position_kp`` / ``position_kv``, used where ``servo_kp`` / ``servo_kv`` are
            unset) and ``physics_timestep``; default: the robot's controller defaults.

    Raises:
        ModelError: The scene is missing or does not compile, or robot.yaml's plant sections are invalid.
    """
    controller = controller or build_params(ControllerParams, robot.defaults["controller"], where="controller")
    groups = plant_groups(robot)
    path = scene_path(robot)
    spec = mjcf_spec(robot, path)
    nominal = nominal_scene(robot)
    spec.option.timestep = controller.physics_timestep
    set_drives(spec, robot, groups, params, mode, controller)
    links = set_links(spec, robot, nominal, params, seed)
    feet = set_feet(spec, robot, nominal, groups, params)
    leg_geoms = set_self_collision(spec, nominal, groups, params)
    model = compile_spec(spec, path)
    use_actuators(model, mode)
    index = mujoco_index(robot, model)
    torque_limit = np.minimum(model.actuator_ctrlrange[index.motor_actuators, 1],
                              model.jnt_actfrcrange[model.dof_jntid[index.qvel], 1])
    velocity_limit = joint_velocity_limits(robot, params) if params.velocity_limits else None
    gain = (np.random.default_rng((seed, STREAMS["torque_gain"])).uniform(
        1.0 - params.torque_gain_error, 1.0 + params.torque_gain_error, len(robot.joints))
        if mode == "torque" and params.torque_gain_error > 0.0 else np.ones(len(robot.joints)))
    time_constant = (params.servo_lag if mode == "position" else
                     1.0 / (2.0 * np.pi * params.torque_bandwidth) if params.torque_bandwidth > 0.0 else 0.0)
    actuators = ActuatorModel(mode, model.opt.timestep, float(time_constant), gain, velocity_limit, torque_limit,
                              params.velocity_limit_band)
    left, right = (tuple(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in leg_geoms[s]) for s in SIDES)
    monitor = SelfCollisionMonitor(model.ngeom, left, right)
    applied = {
        "preset": preset,
        "seed": seed,
        "mode": mode,
        "params": to_dict(params),
        "joints": joint_record(robot, model, groups, mode, torque_limit, velocity_limit, gain),
        "links": {name: {**draw, "mass": float(model.body_mass[model.body(name).id]),
                         "com": model.body_ipos[model.body(name).id].tolist(),
                         "inertia": model.body_inertia[model.body(name).id].tolist()}
                  for name, draw in links["draws"].items()},
        "total_mass": float(sum(model.body_mass[1:])),
        "placeholder_inertias": links["boxes"],
        "floor_friction": float(model.geom_friction[index.floor_geom, 0]),
        "feet": feet,
        "self_collision": {side: list(leg_geoms[side]) if params.self_collision else [] for side in SIDES},
        "actuators": ({"servo_kp": float(model.actuator_gainprm[index.position_actuators[0], 0]),
                       "servo_kv": float(-model.actuator_biasprm[index.position_actuators[0], 2]),
                       "servo_lag": params.servo_lag}
                      if mode == "position" else
                      {"torque_bandwidth": params.torque_bandwidth, "time_constant": float(time_constant)}),
    }
    return BuiltPlant(model, actuators, monitor, applied)


@functools.lru_cache(maxsize=4)
def nominal_scene(robot: Robot) -> mujoco.MjModel:
    """The scene as built, compiled once per robot: read (mesh vertices, geom poses, names), never changed."""
    path = scene_path(robot)
    return compile_spec(mjcf_spec(robot, path), path)


def joint_record(robot: Robot, model: mujoco.MjModel, groups: PlantGroups, mode: str, torque_limit: np.ndarray,
                 velocity_limit: np.ndarray | None, gain: np.ndarray) -> dict[str, dict[str, Any]]:
    """Per joint, read back from the compiled model: group, armature [kg m^2], damping [N m s/rad], frictionloss and
    torque limit [N m] (torque mode: the motor's; position mode: the servo's URDF peak), velocity limit [rad/s] or
    None, and in torque mode the drawn torque gain [-]."""
    dofs = mujoco_index(robot, model).qvel
    out = {}
    for i, name in enumerate(robot.joints):
        dof = int(dofs[i])
        peak = float(model.jnt_actfrcrange[model.dof_jntid[dof], 1])
        out[name] = {
            "group": groups.joint_group[name],
            "armature": float(model.dof_armature[dof]),
            "damping": float(model.dof_damping[dof]),
            "frictionloss": float(model.dof_frictionloss[dof]),
            "torque_limit": float(torque_limit[i]) if mode == "torque" else peak,
            "velocity_limit": None if velocity_limit is None else float(velocity_limit[i]),
        }
        if mode == "torque":
            out[name]["torque_gain"] = float(gain[i])
    return out


def set_drives(spec: mujoco.MjSpec, robot: Robot, groups: PlantGroups, params: PlantParams,
               mode: str, controller: ControllerParams) -> None:
    """Armature, damping, friction per joint group; torque mode: the motors' limits; position mode: servo gains."""
    kp = controller.position_kp if params.servo_kp is None else params.servo_kp
    kv = controller.position_kv if params.servo_kv is None else params.servo_kv
    for name in robot.joints:
        group = groups.joint_group[name]
        joint = spec.joint(name)
        armature = getattr(params, f"armature_{group}")
        if armature is not None:
            joint.armature = armature
        damping = getattr(params, f"damping_{group}")
        if damping is not None:
            coefficients = np.array(joint.damping)  # [0] is the linear (viscous) coefficient
            coefficients[0] = damping
            joint.damping = coefficients
        joint.frictionloss = getattr(params, f"friction_{group}")
        limit = getattr(params, f"torque_limit_{group}")
        if mode == "torque" and limit is not None:
            peak = float(joint.actfrcrange[1])
            spec.actuator(name + MOTOR_SUFFIX).ctrlrange = [-min(limit, peak), min(limit, peak)]
        servo = spec.actuator(name + POSITION_SUFFIX)
        gains, bias = np.array(servo.gainprm), np.array(servo.biasprm)
        gains[0], bias[1], bias[2] = kp, -kp, -kv
        servo.gainprm, servo.biasprm = gains, bias


def set_links(spec: mujoco.MjSpec, robot: Robot, nominal: mujoco.MjModel, params: PlantParams,
              seed: int) -> dict[str, Any]:
    """Placeholder inertias replaced (``inertia_preset``), then every body's mass, CoM and inertia drawn.

    Returns:
        ``draws``: per body its mass scale, CoM offset [m] (body frame) and inertia scale; ``boxes``: the
        placeholder links' boxes (:class:`wpgen.sim.plant_inertia.LinkBox` as dicts).
    """
    bodies = [nominal.body(b).name for b in range(1, nominal.nbody)]
    n = len(bodies)
    mass_scale = 1.0 + params.mass_scale_sigma * truncated_normal((seed, STREAMS["mass"]), n)
    com_offset = params.com_offset_sigma * truncated_normal((seed, STREAMS["com"]), (n, 3))
    inertia_scale = 1.0 + params.inertia_scale_sigma * truncated_normal((seed, STREAMS["inertia"]), n)
    boxes = link_boxes(nominal, placeholder_links(robot.urdf_path)) if params.inertia_preset == "plausible" else []
    added = {name: np.zeros((3, 3)) for name in bodies}
    for box in boxes:
        added[box.body] += np.diag(box.inertia) - PLACEHOLDER_INERTIA * np.eye(3)
    draws = {}
    for i, name in enumerate(bodies):
        body = spec.body(name)
        if boxes and np.any(added[name]):
            body.inertia, body.iquat = principal(full_inertia(body) + added[name])
        scale = mass_scale[i] * inertia_scale[i]
        if scale != 1.0:
            body.inertia = np.asarray(body.inertia) * scale
        if mass_scale[i] != 1.0:
            body.mass = body.mass * mass_scale[i]
        if np.any(com_offset[i]):
            body.ipos = np.asarray(body.ipos) + com_offset[i]
        draws[name] = {"mass_scale": float(mass_scale[i]), "com_offset": com_offset[i].tolist(),
                       "inertia_scale": float(inertia_scale[i])}
    return {"draws": draws, "boxes": [box.to_dict() for box in boxes]}


def truncated_normal(seed: tuple[int, int], shape: int | tuple[int, int]) -> np.ndarray:
    """Standard normal draws of one stream, each cut to [-TRUNCATION, TRUNCATION]."""
    return np.clip(np.random.default_rng(seed).standard_normal(shape), -TRUNCATION, TRUNCATION)


def full_inertia(body: mujoco.MjsBody) -> np.ndarray:
    """(3, 3) inertia of a spec body about its CoM in the body frame [kg m^2] (from diaginertia and iquat)."""
    rotation = rotation_of(np.asarray(body.iquat, float) / np.linalg.norm(body.iquat))
    return rotation @ np.diag(body.inertia) @ rotation.T


def principal(inertia: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(principal moments (3,) [kg m^2], quaternion w-x-y-z of the principal axes in the body frame)."""
    moments, axes = np.linalg.eigh(inertia)
    if np.linalg.det(axes) < 0:
        axes[:, 2] *= -1.0
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, axes.ravel())
    return moments, quat


def set_feet(spec: mujoco.MjSpec, robot: Robot, nominal: mujoco.MjModel, groups: PlantGroups,
             params: PlantParams) -> dict[str, Any]:
    """Floor friction (floor and foot geoms: the foot's priority makes its coefficient the contact's) and the
    foot boxes (``foot_geometry``); returns each foot box's sides [m] and centre (body frame) [m]."""
    boxes = {"left": robot.frames.left_foot_box, "right": robot.frames.right_foot_box}
    if params.floor_friction is not None:
        for name in (FLOOR, *boxes.values()):
            geom = spec.geom(name)
            friction = np.array(geom.friction)
            friction[0] = params.floor_friction
            geom.friction = friction
    out = {}
    for side in SIDES:
        geom = spec.geom(boxes[side])
        if params.foot_geometry == "sole":
            if side not in groups.sole_meshes:
                raise ModelError(f"plant.params.foot_geometry: 'sole' needs robot.yaml sole_meshes for {robot.name}")
            low, high = sole_extent(nominal, boxes[side], groups.sole_meshes[side])
            centre = np.array([(low[0] + high[0]) / 2.0, (low[1] + high[1]) / 2.0, 0.0])
            geom.pos = np.asarray(geom.pos) + rotation_of(geom.quat) @ centre
            geom.size = [(high[0] - low[0]) / 2.0, (high[1] - low[1]) / 2.0, geom.size[2]]
        out[side] = {"sides": [2.0 * float(geom.size[0]), 2.0 * float(geom.size[1])], "centre": list(map(float, geom.pos))}
    return out


def sole_extent(nominal: mujoco.MjModel, box: str, mesh: str) -> tuple[np.ndarray, np.ndarray]:
    """(min, max) corners of a sole mesh's vertices in the frame of the foot box ``box`` [m] (compiled model)."""
    box_id = mujoco.mj_name2id(nominal, mujoco.mjtObj.mjOBJ_GEOM, box)
    mesh_id = mujoco.mj_name2id(nominal, mujoco.mjtObj.mjOBJ_MESH, mesh)
    geom = next(g for g in range(nominal.ngeom) if nominal.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH
                and nominal.geom_dataid[g] == mesh_id)
    start = nominal.mesh_vertadr[mesh_id]
    vertices = nominal.mesh_vert[start : start + nominal.mesh_vertnum[mesh_id]]
    in_body = vertices @ rotation_of(nominal.geom_quat[geom]).T + nominal.geom_pos[geom]
    in_box = (in_body - nominal.geom_pos[box_id]) @ rotation_of(nominal.geom_quat[box_id])
    return in_box.min(axis=0), in_box.max(axis=0)


def rotation_of(quat: np.ndarray) -> np.ndarray:
    """(3, 3) rotation matrix of a w-x-y-z quaternion."""
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, np.asarray(quat, float))
    return rotation.reshape(3, 3)


def set_self_collision(spec: mujoco.MjSpec, nominal: mujoco.MjModel, groups: PlantGroups,
                       params: PlantParams) -> dict[str, tuple[str, ...]]:
    """With ``self_collision``, the leg geoms' bits (:data:`LEG_BITS`); returns the colliding geoms of each leg."""
    legs: dict[str, tuple[str, ...]] = {}
    for side in SIDES:
        if side not in groups.leg_links:  # not described: no leg geoms to watch (and none to make collide)
            if params.self_collision:
                raise ModelError("plant.params.self_collision needs robot.yaml leg_links for this robot")
            legs[side] = ()
            continue
        bodies = {mujoco.mj_name2id(nominal, mujoco.mjtObj.mjOBJ_BODY, b) for b in groups.leg_links[side]}
        legs[side] = tuple(nominal.geom(g).name for g in range(nominal.ngeom) if nominal.geom_bodyid[g] in bodies
                           and (nominal.geom_contype[g] or nominal.geom_conaffinity[g]))
    if params.self_collision:
        for side, other in zip(SIDES, SIDES[::-1], strict=True):
            for name in legs[side]:
                geom = spec.geom(name)
                geom.contype = geom.contype | LEG_BITS[side]
                geom.conaffinity = geom.conaffinity | LEG_BITS[other]
    return legs


def joint_velocity_limits(robot: Robot, params: PlantParams) -> np.ndarray:
    """(23,) URDF velocity limits [rad/s], ``velocity_limit_default`` where the URDF gives a placeholder."""
    urdf = np.asarray(robot.model.velocityLimit[BASE_NV:], float)
    placeholder = ~np.isfinite(urdf) | (urdf >= VELOCITY_PLACEHOLDER) | (urdf <= 0.0)
    return np.where(placeholder, params.velocity_limit_default, urdf)


__all__ = ["LEG_BITS", "STREAMS", "TRUNCATION", "VELOCITY_PLACEHOLDER", "BuiltPlant", "build_plant_model"]
