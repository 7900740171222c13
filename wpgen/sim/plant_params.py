"""The simulated robot's own description (``plant:``): drives, torque tracking, model mismatch, contact; presets.

Declared with :func:`wpgen.params.param` like every stage's parameters (and like the sensors',
``wpgen/sim/sensor_params.py``), so the integrator hooks them into the scenario schema as they are
(``plant.preset: icub`` picks a preset, ``plant.params: {...}`` overrides fields). Unlike the sensors, the
field defaults are the ``ideal`` preset, because the ideal plant is defined by the MJCF as built
(``wpgen models build``), not by numbers: a field left unset (None) keeps the built model's value, a zero
adds nothing, so ``ideal`` is today's plant exactly. ``icub`` sets every field to the real robot's value.
:func:`wpgen.sim.plant_model.build_plant_model` applies them when a run starts; the controllers keep the
nominal model (``Robot.actuation``, ``robot.model``).

Per joint group fields are named ``<quantity>_<group>`` for the groups of :data:`GROUPS`, which
robot.yaml's ``joint_groups`` maps to joint names. Sources: ``/work/shared/research/realism.md`` (cited as
"realism"); where it says "not found" the value is a choice, said so.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from wpgen.errors import InputError
from wpgen.params import build_params, param

GROUPS = ("hip_pitch", "legs", "torso", "arms")
"""Joint groups sharing drive values (robot.yaml ``joint_groups``): the hip pitch joints (150:1 drives), the
other leg joints (100:1), the torso, the arms."""


@dataclass(frozen=True)
class PlantParams:
    """The plant's description (``wpgen/sim/plant_model.py``); defaults: the ``ideal`` preset (the MJCF as built)."""

    armature_hip_pitch: float | None = param(None, "kg m^2", "reflected rotor inertia of the hip pitch joints; "
                                             "unset: as built (robot.yaml actuation.armature); icub 0.31 (realism: "
                                             "rotor + harmonic drive at 150:1)", bounds=(0.0, 10.0, True))
    armature_legs: float | None = param(None, "kg m^2", "reflected rotor inertia of the other leg joints; unset: "
                                        "as built; icub 0.14 (realism: 100:1)", bounds=(0.0, 10.0, True))
    armature_torso: float | None = param(None, "kg m^2", "reflected rotor inertia of the torso joints; unset: as "
                                         "built; icub 0.14 (not found: the legs' 100:1 value, chosen)",
                                         bounds=(0.0, 10.0, True))
    armature_arms: float | None = param(None, "kg m^2", "reflected rotor inertia of the arm joints; unset: as built; "
                                        "icub 0.08 (realism)", bounds=(0.0, 10.0, True))
    damping_hip_pitch: float | None = param(None, "N m s/rad", "viscous joint damping of the hip pitch joints; "
                                            "unset: as built (the URDF's 1.0, which icub-models calls arbitrary; no "
                                            "identified value found, icub keeps it)", bounds=(0.0, 100.0, True))
    damping_legs: float | None = param(None, "N m s/rad", "viscous damping of the other leg joints; unset: as built",
                                       bounds=(0.0, 100.0, True))
    damping_torso: float | None = param(None, "N m s/rad", "viscous damping of the torso joints; unset: as built",
                                        bounds=(0.0, 100.0, True))
    damping_arms: float | None = param(None, "N m s/rad", "viscous damping of the arm joints; unset: as built",
                                       bounds=(0.0, 100.0, True))
    friction_hip_pitch: float = param(0.0, "N m", "Coulomb joint friction (MuJoCo frictionloss) of the hip pitch "
                                      "joints; icub 1.0 (realism: not found, sweep 0.5-2; chosen low in that range)",
                                      bounds=(0.0, 20.0, True))
    friction_legs: float = param(0.0, "N m", "Coulomb friction of the other leg joints; icub 1.0 (as the hip pitch)",
                                 bounds=(0.0, 20.0, True))
    friction_torso: float = param(0.0, "N m", "Coulomb friction of the torso joints; icub 1.0 (as the legs)",
                                  bounds=(0.0, 20.0, True))
    friction_arms: float = param(0.0, "N m", "Coulomb friction of the arm joints; icub 0.5 (chosen: smaller "
                                 "motors and drives than the legs')", bounds=(0.0, 20.0, True))
    torque_limit_hip_pitch: float | None = param(None, "N m", "torque mode: largest torque of the hip pitch motors "
                                                 "(never above the URDF peak); unset: as built (URDF peak 55.5); icub "
                                                 "40 (realism: maintainers' advice for torque control, legs 40)",
                                                 bounds=(0.0, 1000.0, False))
    torque_limit_legs: float | None = param(None, "N m", "torque mode: largest torque of the other leg motors (never "
                                            "above the URDF peak 37); unset: as built; icub 40 (realism), so 37 applies",
                                            bounds=(0.0, 1000.0, False))
    torque_limit_torso: float | None = param(None, "N m", "torque mode: largest torque of the torso motors; unset: "
                                             "as built (controller.torque_max 50); icub 24 (realism)",
                                             bounds=(0.0, 1000.0, False))
    torque_limit_arms: float | None = param(None, "N m", "torque mode: largest torque of the arm motors; unset: as "
                                            "built (50); icub 12 (realism)", bounds=(0.0, 1000.0, False))
    velocity_limits: bool = param(False, "-", "enforce the joint velocity limits (URDF: legs 5.1-7.64 rad/s): torque "
                                  "mode by the motors' torque-speed envelope, position mode by a rate limit of the "
                                  "servo set-point (wpgen/sim/actuator_model.py); icub true")
    velocity_limit_default: float = param(3.49, "rad/s", "velocity limit of the joints whose URDF gives a "
                                          "placeholder (torso and arms: 50000): realism, maintainers advise <= 200 "
                                          "deg/s peak", bounds=(0.0, 100.0, False))
    velocity_limit_band: float = param(0.2, "-", "torque mode: share of a joint's velocity limit below it over "
                                       "which the motor's torque in the direction of motion fades to zero, and "
                                       "beyond it turns into braking (chosen: the envelope's slope, torque limit / "
                                       "(band x limit), stays explicit-stable at 1 ms)", bounds=(0.01, 1.0, True))
    torque_bandwidth: float = param(0.0, "Hz", "torque mode: the applied torque follows the command through a "
                                    "first-order lag of this bandwidth (time constant 1/(2 pi f)); 0: exact; icub 30 "
                                    "(not found: iCub's joint torque loop runs at 1 kHz on the boards on estimated "
                                    "torques; a 5 ms lag, chosen)", bounds=(0.0, 1000.0, True))
    torque_gain_error: float = param(0.0, "-", "torque mode: each joint applies its (lagged) command times a gain "
                                     "drawn uniformly in [1 - e, 1 + e] per run (seeded); icub 0.1 (not found: the "
                                     "paper names joint-torque estimation the torque mode's bottleneck; 10 % chosen)",
                                     bounds=(0.0, 0.5, True))
    servo_kp: float | None = param(None, "N m/rad", "position mode: the joint servos' stiffness; unset: "
                                   "controller.position_kp (10000, as today); icub unset (realism: kp 1000 falls; "
                                   "iCub's effective joint stiffness not found; the sweep covers 1000-10000)",
                                   bounds=(0.0, 1e5, False))
    servo_kv: float | None = param(None, "N m s/rad", "position mode: the joint servos' damping; unset: "
                                   "controller.position_kv (200)", bounds=(0.0, 1e4, True))
    servo_lag: float = param(0.0, "s", "position mode: time constant of a first-order lag between the commanded and "
                             "the servoed set-point (the boards' loop behind the motor dynamics); icub 0.002 (issue "
                             "18: a few ms; not found, chosen)", bounds=(0.0, 0.1, True))
    mass_scale_sigma: float = param(0.0, "-", "each link's mass times 1 + sigma x a standard normal draw cut at 2 "
                                    "sigma (seeded); its inertia scales with it; icub 0.05 (not found: CAD vs weighed "
                                    "parts, chosen)", bounds=(0.0, 0.4, True))
    com_offset_sigma: float = param(0.0, "m", "each link's CoM moved by sigma x a standard normal draw per axis "
                                    "(link frame, cut at 2 sigma, seeded); icub 0.005 (not found, chosen)",
                                    bounds=(0.0, 0.05, True))
    inertia_scale_sigma: float = param(0.0, "-", "each link's rotational inertia times a further 1 + sigma x a "
                                       "standard normal draw cut at 2 sigma (seeded); icub 0.1 (not found, chosen)",
                                       bounds=(0.0, 0.4, True))
    inertia_preset: str = param("urdf", "-", "urdf: the URDF's inertias; plausible: the 18 links whose URDF "
                                "inertia is the 0.01 kg m^2 placeholder (a Gazebo workaround, realism) get that of a "
                                "uniform solid box of their mass and collision extents; icub plausible",
                                choices=("urdf", "plausible"))
    floor_friction: float | None = param(None, "-", "sliding friction between the feet and the floor (the QP keeps "
                                         "its own controller.friction); unset: as built (1.0, the URDF's Gazebo mu); "
                                         "icub 0.6 (realism: rubber sole on a floor 0.5-0.8, the lower part chosen)",
                                         bounds=(0.0, 5.0, False))
    foot_geometry: str = param("urdf", "-", "contact box of each foot: urdf, the URDF collision box 0.16 x 0.072 m "
                               "(the controllers' sole rectangle); sole, the visual sole's extent 0.199 x 0.098 m "
                               "(realism); icub sole", choices=("urdf", "sole"))
    self_collision: bool = param(False, "-", "the legs collide with each other (robot.yaml leg_links: thighs, shanks, "
                                 "feet), not with their own links; icub true (realism: legs can hit each other in "
                                 "tight turns and lateral steps)")


ICUB: dict[str, Any] = {
    "armature_hip_pitch": 0.31, "armature_legs": 0.14, "armature_torso": 0.14, "armature_arms": 0.08,
    "friction_hip_pitch": 1.0, "friction_legs": 1.0, "friction_torso": 1.0, "friction_arms": 0.5,
    "torque_limit_hip_pitch": 40.0, "torque_limit_legs": 40.0, "torque_limit_torso": 24.0, "torque_limit_arms": 12.0,
    "velocity_limits": True,
    "torque_bandwidth": 30.0, "torque_gain_error": 0.1,
    "servo_lag": 0.002,
    "mass_scale_sigma": 0.05, "com_offset_sigma": 0.005, "inertia_scale_sigma": 0.1, "inertia_preset": "plausible",
    "floor_friction": 0.6, "foot_geometry": "sole", "self_collision": True,
}
"""Overrides of the ``icub`` preset (each value's source: the field's description)."""

PLANT_PRESETS: dict[str, dict[str, Any]] = {"ideal": {}, "icub": ICUB}
"""``plant.preset`` presets: field overrides of :class:`PlantParams` (whose defaults are ``ideal``)."""


def plant_params(preset: str = "ideal", overrides: dict[str, Any] | None = None) -> PlantParams:
    """The parameters of a preset, with field overrides (e.g. from a scenario).

    Raises:
        InputError: An unknown preset (listing the valid ones) or field.
    """
    if preset not in PLANT_PRESETS:
        raise InputError(f"plant.preset: '{preset}' is not one of {', '.join(PLANT_PRESETS)}")
    return build_params(PlantParams, PLANT_PRESETS[preset], overrides, where="plant.params")


__all__ = ["GROUPS", "ICUB", "PLANT_PRESETS", "PlantParams", "plant_params"]
