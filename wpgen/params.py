"""Typed parameter objects, one per stage.

Each field is declared once, with :func:`param`: its default (iCub's, with the source
of the value), unit, description and admissible values. The scenario schema, the JSON
Schema, the README's parameter table and the validation all read them from here. A
robot may override defaults in ``models/<robot>/robot.yaml`` (iCub's sections are empty:
the defaults are its values); a scenario may override any field by name
(``planner: {t_min: 3.0}``). The object actually used is written to ``meta.json``.
Field names of :class:`PlannerParams` are the ones fixed by CONTRACT.md; the others
are wpgen extensions. Rules between fields live with their stage
(``wpgen/planner/rules.py``, ``wpgen/mpc/rules.py``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, TypeVar

from wpgen.errors import InputError

DT = 0.01
"""Control period of every stage [s] (100 Hz, paper III-B)."""

GRAVITY = 9.81
"""Gravity [m/s^2] along -z (CONTRACT.md)."""


def param(default: Any, unit: str, description: str, *, bounds: Bounds | None = None,
          choices: tuple[str, ...] | None = None) -> Any:
    """A parameter field: its default, unit, description (with its source) and admissible values, in one place.

    Args:
        default: The default (iCub's; a robot may override it in ``models/<robot>/robot.yaml``).
        unit: SI unit in brackets' notation without brackets ("s", "m", "rad", "1/m^2", "-" for none).
        description: What it is, the paper's equation, and where the value comes from.
        bounds: (lower, upper, lower inclusive); values outside are refused at validation.
        choices: The admissible strings of a text parameter.
    """
    meta = {"unit": unit, "description": description, "bounds": bounds, "choices": choices}
    return field(default=default, metadata=meta)


Bounds = tuple[float, float, bool]
"""(lower, upper, lower inclusive) of a number; the upper bound is inclusive."""


@dataclass(frozen=True)
class PlannerParams:
    """Unicycle footstep planner (paper II-B, III-A, eq. 14-17). Rules between fields: wpgen/planner/rules.py."""

    t_min: float = param(1.3, "s", "eq. 16 shortest step, impact to impact (paper IV-B)", bounds=(0.2, 30.0, True))
    t_max: float = param(5.0, "s", "eq. 16 longest step, impact to impact (paper IV-B)", bounds=(0.2, 60.0, True))
    d_max: float = param(0.175, "m", "eq. 17c max distance of the swing foot's landing from the stance foot (paper IV-B)",
                         bounds=(0.0, 1.0, False))
    theta_max: float = param(0.17453, "rad", "eq. 17d max yaw between the feet (10 deg, walkingV2Unicycle.ini "
                             "maxAngleVariation)", bounds=(0.0, math.pi / 2, False))
    w_min: float = param(0.12, "m", "eq. 17e min lateral offset of the left foot in the right foot's frame "
                         "(walkingV2Unicycle.ini minWidth)", bounds=(0.0, 0.5, True))
    k_t: float = param(2.5, "s^2", "eq. 15 time weight (walkingV2Unicycle.ini timeWeight)", bounds=(0.0, 1e6, True))
    k_x: float = param(1.0, "1/m^2", "eq. 15 position weight (walkingV2Unicycle.ini positionWeight)",
                       bounds=(0.0, 1e6, True))
    nominal_width: float = param(0.14, "m", "eq. 14 distance 2m between the feet (walkingV2Unicycle.ini nominalWidth; "
                                 "iCub hip width 0.1403 m)", bounds=(0.0, 0.5, False))
    step_height: float = param(0.02, "m", "swing apex height (walkingV2Unicycle.ini stepHeight)", bounds=(0.0, 0.2, True))
    switch_ratio: float = param(0.5, "-", "share of a step spent in double support (switchOverSwingRatio 1.0)",
                                bounds=(0.0, 0.95, False))
    horizon: float = param(6.0, "s", "planner horizon T (walkingV2Unicycle.ini plannerHorizon)", bounds=(1.0, 60.0, True))
    joystick_reach: float | None = param(None, "m", "distance of F* from F at a full joystick press; unset: derived, "
                                         "v_max / unicycle_gain, so a full press is the fastest walk the limits allow",
                                         bounds=(0.0, 10.0, False))
    unicycle_gain: float = param(0.5, "1/s", "K of eq. 5, forward (wpgen: time constant 2 s, about one step at full "
                                 "speed; the lateral gain is scaled, see planner/unicycle.py)", bounds=(0.0, 100.0, False))
    reference_offset: float = param(0.1, "m", "d_1 of Fig. 1, F ahead of the unicycle (walkingV2Unicycle.ini "
                                    "referencePosition)", bounds=(0.0, 1.0, False))
    min_step_length: float = param(0.05, "m", "a step shorter than this and turning less than min_step_turn is not "
                                   "taken (walkingV2Unicycle.ini minStepLength)", bounds=(0.0, 0.5, True))
    min_step_turn: float = param(0.08727, "rad", "see min_step_length (5 deg, minAngleVariation)",
                                 bounds=(0.0, 1.0, True))
    v_max_factor: float = param(0.9, "-", "v_max = factor sqrt(d_max^2 - w^2) / t_min (the reference planner's "
                                "saturation)", bounds=(0.0, 1.0, False))
    omega_max_factor: float = param(0.7, "-", "omega_max = factor theta_max / t_min (the reference planner's "
                                    "saturation)", bounds=(0.0, 1.0, False))
    last_switch_time: float = param(0.8, "s", "final double support before standing (lastStepSwitchTime)",
                                    bounds=(0.0, 10.0, False))
    swing_apex_ratio: float = param(0.5, "-", "share of the swing at which the foot reaches step_height (footApexTime)",
                                    bounds=(0.05, 0.95, True))
    merge_point_ratio: float = param(0.5, "-", "position of a merge point inside a double support (mergePointRatio)",
                                     bounds=(0.05, 0.95, True))
    zmp_offset_x: float = param(0.0265, "m", "ZMP reference in the sole frame, x (the sole rectangle's centre)",
                                bounds=(-0.2, 0.2, True))
    zmp_offset_y: float = param(0.0, "m", "ZMP reference in the sole frame, y, towards the other foot",
                                bounds=(-0.1, 0.1, True))
    rest_time: float = param(1.5, "s", "standing still after a stop and before the end (wpgen: ZMP settled, CoM at rest "
                             ">= 0.5 s despite the 1 s MPC preview)", bounds=(0.0, 30.0, True))
    standing_replan_period: float = param(0.5, "s", "while standing the reference is re-read this often (wpgen; the "
                                          "shortest step takes 1.3 s)", bounds=(0.01, 10.0, True))
    steps_lead_in: float = param(0.5, "s", "standing before the first switch of a fixed steps walk (wpgen, measured: "
                                 "a start at t = 0 cannot be balanced with double supports <= 0.25 s)",
                                 bounds=(0.0, 30.0, True))


@dataclass(frozen=True)
class MpcParams:
    """ZMP receding-horizon MPC (paper II-C, III-B, eq. 7-11, 18-19). Rules between fields: wpgen/mpc/rules.py."""

    kind: str = param("mpc", "-", "mpc (eq. 19) or preview (Kajita 2003 LQ preview, II-C)", choices=("mpc", "preview"))
    backend: str = param("auto", "-", "QP backend (see wpgen bench mpc); auto: the condensed fast path")
    horizon_samples: int = param(100, "-", "N, preview samples of 10 ms (walkingV2MPC.ini: 1 s); below 1 s the CoM "
                                 "diverges without a terminal cost (the minimum: wpgen/mpc/rules.py)", bounds=(1, 1000, True))
    com_height: float = param(0.52, "m", "constant CoM height of the table-cart model (nominal posture: 0.519 m)",
                              bounds=(0.1, 2.0, True))
    zmp_weight: float = param(5.0e4, "1/m^2", "Q of eq. 11 (wpgen, measured: the paper-era 500 lets the ZMP lag 1-2 cm "
                              "and a turning walk diverge; 5e4 tracks within 5-10 mm rms)", bounds=(0.0, 1e9, False))
    jerk_weight: float = param(1.0, "s^6/m^2", "R of eq. 11 (walkingV2MPC.ini CoMJerk_Weight)", bounds=(0.0, 1e9, False))
    zmp_margin: float = param(0.01, "m", "the ZMP is kept this far inside the sole rectangle (wpgen)",
                              bounds=(0.0, 0.05, True))
    slack_weight: float = param(1.0e7, "1/m^2", "w_s, quadratic penalty of the polygon slack (wpgen, measured: 200 x "
                                "zmp_weight)", bounds=(0.0, 1e12, False))
    slack_linear_weight: float = param(2.0e5, "1/m", "w_l, linear penalty of the polygon slack, exact penalty (wpgen, "
                                       "measured: the largest edge multiplier sum is 5.9e4)", bounds=(0.0, 1e12, True))
    momentum_correction: bool = param(True, "-", "dynamics filter: the whole-body ZMP's shift from the table-cart ZMP "
                                      "(the links' angular momentum) measured on one planning pass is fed to the MPC "
                                      "of the next (wpgen; false: the paper's plain table-cart MPC)")
    momentum_passes: int = param(4, "-", "most planning passes with momentum_correction (wpgen, measured: the public "
                                 "scenarios need 1, 0.25 m/s steps 2, 0.30 m/s steps 4)", bounds=(1, 20, True))
    momentum_margin: float = param(0.005, "m", "the passes stop once the whole-body ZMP is this far inside the soles "
                                   "(wpgen)", bounds=(-0.05, 0.05, True))


@dataclass(frozen=True)
class IkParams:
    """Whole-body inverse kinematics (paper III-B, [IK] of walkingV2Coordinator.ini)."""

    backend: str = param("placo", "-", "IK solver (placo QP 0.03-0.05 ms vs 0.40 ms for Pinocchio + clarabel)",
                         choices=("placo",))
    max_iterations: int = param(10, "-", "QP solves per sample (1.0 on average with the warm start)",
                                bounds=(1, 1000, True))
    tolerance: float = param(1.0e-5, "m", "a sample stops iterating when every hard task is this close ([m] or [rad])",
                             bounds=(0.0, 0.01, False))
    torso_weight: float = param(1.0, "-", "soft task: chest upright", bounds=(0.0, 1e6, True))
    posture_weight: float = param(0.05, "-", "soft task: regularisation toward the nominal posture",
                                  bounds=(0.0, 1e6, True))
    com_tolerance: float = param(1.0e-3, "m", "CoM accuracy demanded; beyond it the IK stops (target unreachable)",
                                 bounds=(0.0, 0.1, False))
    foot_tolerance: float = param(1.0e-3, "m", "sole position accuracy demanded", bounds=(0.0, 0.1, False))
    yaw_tolerance: float = param(0.01, "rad", "sole orientation accuracy demanded (roll, pitch and yaw)",
                                 bounds=(0.0, 1.0, False))


@dataclass(frozen=True)
class ControllerParams:
    """Joint-position and torque-QP controllers (paper III-C; WBC initStateMachineWalking.m)."""

    position_kp: float = 10000.0  # [N m/rad] MuJoCo position actuator stiffness
    position_kv: float = 200.0  # [N m s/rad] damping
    feedback: str = "ik"  # position mode CoM loop: none | ik | mpc-blend (wpgen.control.feedback)
    feedback_kc: float = 3.0  # [-] IK-level CoM correction, proportional on c_mpc - c_meas
    feedback_kd: float = 0.1  # [s] derivative on v_mpc - v_meas
    feedback_ki: float = 2.0  # [1/s] integral
    feedback_max_correction: float = 0.02  # [m] clamp of the correction
    feedback_blend: float = 0.05  # [-] share of the measured CoM state in the MPC state (mpc-blend)
    physics_timestep: float = 0.001  # [s] MuJoCo step (the control period stays DT)
    settle_time: float = 0.5  # [s] the robot stands on its initial configuration this long before t = 0
    com_kp: tuple[float, float, float] = (60.0, 70.0, 70.0)  # [1/s^2] CoM task PD (WBC Kp_CoM)
    feet_kp: tuple[float, float, float, float, float, float] = (75.0, 75.0, 100.0, 500.0, 500.0, 500.0)
    torso_weight: float = 0.1  # w_rot
    torque_weight: float = 0.1  # w_tau
    force_weight: float = 0.01  # w_f of the load-switching cost
    friction: float = 1.0 / 3.0  # mu, static friction coefficient
    torsional_friction: float = 1.0 / 75.0
    fz_min: float = 10.0  # [N] minimum normal force of a foot in contact
    torque_max: float = 50.0  # [N m] joint torque saturation
    # Torque QP (wpgen/control/torque_qp.py); sources and measurements in models/icub/robot.yaml.
    torque_com_kp: float = 150.0  # [1/s^2] CoM task stiffness
    torque_com_kd: float = 24.5  # [1/s] CoM task damping (2 sqrt(kp): critically damped)
    torque_feet_kp: tuple[float, float, float, float, float, float] = (1000.0,) * 6  # [1/s^2] swing foot PD
    torque_feet_kd: tuple[float, float, float, float, float, float] = (63.2,) * 6  # [1/s] 2 sqrt(kp)
    torque_contact_kp: float = 10.0  # [1/s^2] small PD of a foot in contact towards its planned pose
    torque_contact_kd: float = 6.3  # [1/s]
    torque_torso_kp: float = 100.0  # [1/s^2] chest orientation (SO(3) PD)
    torque_torso_kd: float = 20.0  # [1/s]
    torque_posture_kp: float = 100.0  # [1/s^2] postural task
    torque_posture_kd: float = 20.0  # [1/s]
    torque_posture_weight: float = 1.0  # weight of the postural task in the cost
    torque_relaxed_weight: float = 1.0e3  # weight of a high-priority task moved to the cost
    torque_touchdown_depth: float = 0.002  # [m] a foot planned down but not loaded is aimed this far below its plan
    torque_cop_margin: float = 0.01  # [m] the CoP is kept this far inside the sole rectangle


P = TypeVar("P")


def build_params(cls: type[P], defaults: dict[str, Any], overrides: dict[str, Any] | None = None, *, where: str = "") -> P:
    """Build a parameter object from robot defaults and scenario overrides.

    Unknown names raise :class:`InputError` listing the valid ones.
    """
    types = {f.name: field_kind(f) for f in dataclasses.fields(cls)}
    merged: dict[str, Any] = {}
    for source in (defaults or {}), (overrides or {}):
        for key, value in source.items():
            if key not in types:
                raise InputError(f"{where or cls.__name__}: unknown parameter '{key}'; valid: {', '.join(types)}")
            merged[key] = _typed(value, types[key], f"{where or cls.__name__}.{key}")
    return cls(**merged)  # type: ignore[call-arg]


def field_kind(f: dataclasses.Field) -> type:
    """The type of a parameter field: that of its default (float for an optional number, default None)."""
    return float if f.default is None else type(f.default)


def _typed(value: Any, kind: type, name: str) -> Any:
    """`value` as a parameter of type `kind` (int accepted for float, list for tuple); InputError otherwise."""
    if kind is bool and isinstance(value, bool):
        return value
    if kind is float and isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if kind is int and isinstance(value, int) and not isinstance(value, bool):
        return value
    if kind is str and isinstance(value, str):
        return value
    if kind is tuple and isinstance(value, (list, tuple)) and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in value
    ):
        return tuple(float(v) for v in value)
    raise InputError(f"{name}: expected {kind.__name__}, got {value!r} ({type(value).__name__})")


def field_problems(params: Any, where: str) -> list[tuple[str, str]]:
    """(field, message) for every field of a parameter object outside its declared type, bounds or choices.

    The same declarations give the scenario schema's constraints, so a scenario and a direct caller of a
    stage are refused by one rule. Fields declared without :func:`param` metadata are not checked.
    """
    problems = []
    for f in dataclasses.fields(params):
        meta, value, name = f.metadata, getattr(params, f.name), f"{where}.{f.name}"
        if "unit" not in meta or (value is None and f.default is None):
            continue
        kind = field_kind(f)
        unit = "" if meta["unit"] == "-" else f" [{meta['unit']}]"
        if kind is bool:
            if not isinstance(value, bool):
                problems.append((name, f"expected true or false, got {value!r}"))
            continue
        if kind is str:
            if not isinstance(value, str) or (meta["choices"] and value not in meta["choices"]):
                choices = f"one of {', '.join(meta['choices'])}" if meta["choices"] else "a string"
                problems.append((name, f"'{value}' is not {choices}" if isinstance(value, str) else
                                       f"expected {choices}, got {value!r}"))
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)) or (kind is int and not isinstance(value, int)):
            problems.append((name, f"expected {'an integer' if kind is int else 'a number'}, got {value!r}"))
            continue
        if meta["bounds"] is None:
            continue
        low, high, inclusive = meta["bounds"]
        if not (value >= low if inclusive else value > low):
            problems.append((name, f"{value} must be {'>=' if inclusive else '>'} {low:g}{unit}"))
        elif value > high:
            problems.append((name, f"{value} must be <= {high:g}{unit}"))
    return problems


def parameter_table(cls: type, stage: str) -> str:
    """The README's Markdown table of a stage's parameters: name, default, unit, admissible values, description."""
    rows = [f"| `{stage}.` | default | unit | admissible | what (source) |", "|---|---|---|---|---|"]
    for f in dataclasses.fields(cls):
        meta = f.metadata
        if isinstance(f.default, bool):
            admissible = "true / false"
        elif meta["choices"]:
            admissible = " / ".join(meta["choices"])
        elif meta["bounds"]:
            low, high, inclusive = meta["bounds"]
            admissible = f"{'[' if inclusive else '('}{low:g}, {high:g}]"
        else:
            admissible = ""
        default = "derived" if f.default is None else str(f.default).lower() if isinstance(f.default, bool) else f"{f.default:g}" if isinstance(f.default, float) else str(f.default)
        rows.append(f"| `{f.name}` | {default} | {meta['unit']} | {admissible} | {meta['description']} |")
    return "\n".join(rows)


def to_dict(params: Any) -> dict[str, Any]:
    """JSON-ready dict of a parameter dataclass (tuples become lists)."""
    out = dataclasses.asdict(params)
    return {k: list(v) if isinstance(v, tuple) else v for k, v in out.items()}


__all__ = [
    "DT",
    "GRAVITY",
    "ControllerParams",
    "IkParams",
    "MpcParams",
    "PlannerParams",
    "build_params",
    "field_kind",
    "field_problems",
    "param",
    "parameter_table",
    "to_dict",
]
