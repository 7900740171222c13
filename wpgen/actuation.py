"""The robot's joint drives, from its description (robot.yaml ``actuation`` + URDF): armature, damping, limits.

One source read by both the MJCF build (:mod:`wpgen.models.mjcf_build` writes these values
into ``models/<robot>/<robot>.xml``) and the torque controller (:mod:`wpgen.control.model`),
so the controller's model is the robot's description, never read back from the simulator
(whose plant may differ on purpose).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wpgen.errors import ModelError

BASE_NV = 6
"""Velocity dimension of the free-flyer base: the joints' dofs of a Pinocchio model start there."""


@dataclass(frozen=True, eq=False)
class Actuation:
    """Joint drives in ``robot.joints`` order.

    Attributes:
        armature: (23,) reflected rotor inertia added to each joint [kg m^2] (robot.yaml ``actuation.armature``).
        damping: (23,) viscous damping [N m s/rad]: the joint feels ``-damping * qdot`` (URDF ``<dynamics damping>``).
        effort_limit: (23,) symmetric torque limit [N m]: the URDF effort, or ``controller.torque_max`` where the
            URDF gives a placeholder (at or above ``actuation.effort_placeholder``) or nothing.
    """

    armature: np.ndarray
    damping: np.ndarray
    effort_limit: np.ndarray


def read_actuation(section: dict[str, Any] | None, model: Any, torque_max: float, where: str) -> Actuation:
    """The drives of the joints of a Pinocchio ``model`` (free flyer first) from robot.yaml's ``actuation`` section.

    Args:
        section: robot.yaml ``actuation``: ``armature`` [kg m^2], ``effort_placeholder`` [N m].
        model: Pinocchio model built from the URDF (damping and effort limits per dof).
        torque_max: ``controller.torque_max`` of the robot [N m], for placeholder efforts.
        where: The robot.yaml path, for errors.

    Raises:
        ModelError: naming a missing or non-numeric key of the section.
    """
    values = {}
    for key in ("armature", "effort_placeholder"):
        value = (section or {}).get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ModelError(f"{where}: actuation.{key} must be a number, got {value!r}")
        values[key] = float(value)
    n_joints = model.nv - BASE_NV
    urdf_effort = np.asarray(model.effortLimit[BASE_NV:], float)
    placeholder = ~np.isfinite(urdf_effort) | (urdf_effort >= values["effort_placeholder"]) | (urdf_effort <= 0.0)
    effort = np.where(placeholder, torque_max, urdf_effort)
    return Actuation(
        armature=read_only(np.full(n_joints, values["armature"])),
        damping=read_only(np.asarray(model.damping[BASE_NV:], float)),
        effort_limit=read_only(effort),
    )


def read_only(array: np.ndarray) -> np.ndarray:
    """A float copy of ``array`` that cannot be written to."""
    out = np.array(array, dtype=float)
    out.setflags(write=False)
    return out


__all__ = ["BASE_NV", "Actuation", "read_actuation"]
