"""Typed parameter objects, one per stage.

Robot defaults live in ``models/<robot>/robot.yaml``; a scenario may override
any field by name (``planner: {t_min: 3.0}``). The object actually used is
written to ``meta.json``. Field names of :class:`PlannerParams` are the ones
fixed by CONTRACT.md; the others are wpgen extensions.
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


@dataclass(frozen=True)
class PlannerParams:
    """Unicycle footstep planner (paper II-B, III-A, eq. 14-17)."""

    t_min: float = 1.3  # [s] eq. 16 lower bound of a step duration (impact to impact)
    t_max: float = 5.0  # [s] eq. 16 upper bound
    d_max: float = 0.175  # [m] eq. 17c max distance of the swing foot from the stance foot
    theta_max: float = math.radians(10.0)  # [rad] eq. 17d max relative yaw of the feet
    w_min: float = 0.12  # [m] eq. 17e min lateral offset of the left foot in the right foot frame
    k_t: float = 2.5  # [s^2] eq. 15 time weight
    k_x: float = 1.0  # [1/m^2] eq. 15 position weight
    nominal_width: float = 0.14  # [m] distance 2m between the feet (eq. 14)
    step_height: float = 0.02  # [m] swing apex height
    switch_ratio: float = 0.5  # [-] share of a step spent in double support
    horizon: float = 6.0  # [s] planner horizon T
    joystick_reach: float | None = None  # [m] F* from F at full joystick; None: v_max / unicycle_gain (a full press is the fastest walk)
    unicycle_gain: float = 0.5  # [1/s] K of eq. 5 (forward; the lateral gain is scaled, see planner/unicycle.py)
    reference_offset: float = 0.1  # [m] d_1 of Fig. 1 (F ahead of the unicycle)
    min_step_length: float = 0.05  # [m] a step shorter than this (and turning less than min_step_turn) is not taken
    min_step_turn: float = math.radians(5.0)  # [rad]
    v_max_factor: float = 0.9  # [-] v_max = factor * sqrt(d_max^2 - w^2) / t_min
    omega_max_factor: float = 0.7  # [-] omega_max = factor * theta_max / t_min
    last_switch_time: float = 0.8  # [s] duration of the final double support before standing
    swing_apex_ratio: float = 0.5  # [-] share of the swing at which the foot reaches step_height
    merge_point_ratio: float = 0.5  # [-] position of the merge point inside a double support
    zmp_offset_x: float = 0.0265  # [m] ZMP reference in the sole frame, x (sole rectangle centre)
    zmp_offset_y: float = 0.0  # [m] ZMP reference in the sole frame, y (towards the inside foot edge > 0 for the left)
    rest_time: float = 1.5  # [s] standing still after a stop (and before the scenario ends) so the CoM comes to rest
    standing_replan_period: float = 0.5  # [s] while standing, the planner re-reads the reference this often
    steps_lead_in: float = 0.5  # [s] standing before the first switch of a fixed `steps` walk


@dataclass(frozen=True)
class MpcParams:
    """ZMP receding-horizon MPC (paper II-C, III-B, eq. 7-11, 18-19)."""

    kind: str = "mpc"  # "mpc" (eq. 19) or "preview" (Kajita 2003 LQ preview, II-C)
    backend: str = "auto"  # QP backend name; see `wpgen bench mpc`
    horizon_samples: int = 100  # [-] N, 1 s at 10 ms (the paper's value)
    com_height: float = 0.52  # [m] constant CoM height above the ground (table-cart model)
    zmp_weight: float = 5.0e4  # Q of eq. 11 [1/m^2] (the paper-era 500 lets walks diverge; robot.yaml explains)
    jerk_weight: float = 1.0  # R of eq. 11 [s^6/m^2]
    zmp_margin: float = 0.01  # [m] the ZMP is kept this far inside the sole rectangle
    slack_weight: float = 1.0e7  # w_s, quadratic penalty of the polygon slack [1/m^2]
    slack_linear_weight: float = 2.0e5  # w_l, linear penalty of the polygon slack [1/m] (exact penalty)


@dataclass(frozen=True)
class IkParams:
    """Whole-body inverse kinematics (paper III-B, [IK] of walkingV2Coordinator.ini)."""

    backend: str = "placo"
    max_iterations: int = 10  # per sample
    tolerance: float = 1.0e-5  # [m] / [rad] convergence of the high-priority tasks
    torso_weight: float = 1.0  # low-priority chest upright orientation
    posture_weight: float = 0.05  # low-priority posture regularisation
    com_tolerance: float = 1.0e-3  # [m] accuracy demanded of the result (error if exceeded)
    foot_tolerance: float = 1.0e-3  # [m]
    yaw_tolerance: float = 0.01  # [rad] applied to the whole sole orientation error (roll, pitch and yaw)


@dataclass(frozen=True)
class ControllerParams:
    """Joint-position and torque-QP controllers (paper III-C; WBC initStateMachineWalking.m)."""

    position_kp: float = 1000.0  # [N m/rad] MuJoCo position actuator stiffness
    position_kv: float = 30.0  # [N m s/rad] damping
    com_kp: tuple[float, float, float] = (60.0, 70.0, 70.0)  # [1/s^2] CoM task PD (WBC Kp_CoM)
    feet_kp: tuple[float, float, float, float, float, float] = (75.0, 75.0, 100.0, 500.0, 500.0, 500.0)
    torso_weight: float = 0.1  # w_rot
    torque_weight: float = 0.1  # w_tau
    force_weight: float = 0.01  # w_f of the load-switching cost
    friction: float = 1.0 / 3.0  # mu, static friction coefficient
    torsional_friction: float = 1.0 / 75.0
    fz_min: float = 10.0  # [N] minimum normal force of a foot in contact
    torque_max: float = 50.0  # [N m] joint torque saturation


P = TypeVar("P")


def field_names(cls: type) -> list[str]:
    """Names of the fields of a parameter dataclass, in declaration order."""
    return [f.name for f in dataclasses.fields(cls)]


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
    "field_names",
    "to_dict",
]
