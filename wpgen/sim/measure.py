"""What the simulated robot's sensors report: one physical state read from MuJoCo.

Every quantity of a :class:`Measurement` comes from the same ``qpos`` (kinematics are
recomputed before reading), so forward kinematics of the measured base pose and joints
gives the measured CoM and soles. Contact forces are those of the last physics step
(MuJoCo's constraint forces, ``mj_contactForce``), 1 ms older than the pose at most.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from wpgen.sim.mujoco_index import MujocoIndex

CONTACT_FORCE_MIN = 2.0
"""Normal force [N] above which a foot counts as on the ground (research: planned contact AND > 2 N)."""


@dataclass(frozen=True)
class FootContact:
    """The floor's action on one foot, summed over its contact points (world frame).

    Attributes:
        force: (3,) total force [N].
        torque: (3,) total moment about the sole frame origin [N m].
        cop: (2,) centre of pressure on the floor [m] (NaN when the foot carries nothing).
        points: Number of contact points.
    """

    force: np.ndarray
    torque: np.ndarray
    cop: np.ndarray
    points: int

    @property
    def fz(self) -> float:
        """Normal force [N]."""
        return float(self.force[2])

    @property
    def loaded(self) -> bool:
        return self.fz > CONTACT_FORCE_MIN


@dataclass(frozen=True)
class Measurement:
    """The robot's state at one instant (world frame, CONTRACT.md conventions).

    Attributes:
        t: Simulation time [s].
        base_position: (3,) root link origin [m]; base_quat_wxyz: (4,) its orientation.
        base_velocity: (6,) MuJoCo free-joint velocity: linear (world) [m/s], angular (base frame) [rad/s].
        q: (23,) joint angles in ``robot.joints`` order [rad]; v: (23,) joint speeds [rad/s].
        com: (3,) centre of mass [m]; com_vel: (3,) its velocity [m/s].
        lfoot, rfoot: (4,) sole poses (x, y, z, yaw) [m, m, m, rad], yaw in (-pi, pi].
        contacts: {"left": FootContact, "right": FootContact}.
        tau: (23,) joint torques the actuators applied in the last physics step [N m].
        qpos, qvel: The whole MuJoCo state (for controllers that convert it, e.g. to Pinocchio's).
    """

    t: float
    base_position: np.ndarray
    base_quat_wxyz: np.ndarray
    base_velocity: np.ndarray
    q: np.ndarray
    v: np.ndarray
    com: np.ndarray
    com_vel: np.ndarray
    lfoot: np.ndarray
    rfoot: np.ndarray
    contacts: dict[str, FootContact]
    tau: np.ndarray
    qpos: np.ndarray
    qvel: np.ndarray

    def cop(self) -> np.ndarray:
        """(2,) centre of pressure of both feet [m] (NaN when neither carries weight)."""
        weights = [c.fz for c in self.contacts.values() if c.fz > 0.0]
        if not weights or sum(weights) <= 0.0:
            return np.full(2, np.nan)
        total = sum(c.fz * c.cop for c in self.contacts.values() if c.fz > 0.0)
        return np.asarray(total) / sum(weights)

    def feet_xy_yaw(self) -> dict[str, tuple[float, float, float]]:
        """Measured sole poses as the planner takes them: {"left": (x, y, yaw), ...} [m, rad]."""
        return {"left": (float(self.lfoot[0]), float(self.lfoot[1]), float(self.lfoot[3])),
                "right": (float(self.rfoot[0]), float(self.rfoot[1]), float(self.rfoot[3]))}


def sole_pose(data: mujoco.MjData, site: int) -> np.ndarray:
    """(x, y, z, yaw) of a site [m, rad]: yaw of its x axis about world z."""
    R = data.site_xmat[site].reshape(3, 3)
    return np.array([*data.site_xpos[site], math.atan2(R[1, 0], R[0, 0])])


class Sensors:
    """Reads :class:`Measurement` from a MuJoCo model and data (one object per simulation).

    Args:
        model, data: The compiled scene and its data.
        index: Name maps of the robot in ``model``.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, index: MujocoIndex) -> None:
        self.model = model
        self.data = data
        self.index = index
        self._jac_com = np.zeros((3, model.nv))
        self._elliptic = model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC

    def _floor_contacts(self) -> tuple[Any, np.ndarray, np.ndarray]:
        """(``data.contact``, indices of its floor contacts, the other geom of each)."""
        d = self.data
        contact = d.contact
        if d.ncon == 0:
            return contact, np.zeros(0, int), np.zeros(0, int)
        geoms = contact.geom
        floor = self.index.floor_geom
        rows = np.flatnonzero((geoms[:, 0] == floor) | (geoms[:, 1] == floor))
        pair = geoms[rows]
        others = np.where(pair[:, 0] == floor, pair[:, 1], pair[:, 0])
        return contact, rows, others

    def foot_contacts(self) -> dict[str, FootContact]:
        """Per-foot contact force, moment about the sole origin and CoP from the floor contacts.

        Contact forces in the contact frame are ``mj_contactForce``'s; with the model's elliptic cone
        they are the normal and friction rows of ``efc_force`` at each contact's address, read
        for all contacts at once.
        """
        m, d = self.model, self.data
        contact, rows, others = self._floor_contacts()
        empty = FootContact(np.zeros(3), np.zeros(3), np.full(2, np.nan), 0)
        if rows.size == 0:
            return {"left": empty, "right": empty}
        local = np.zeros((rows.size, 3))
        if self._elliptic:
            address = contact.efc_address[rows]
            sliding = contact.dim[rows] >= 3
            local[:, 0] = d.efc_force[address]
            local[sliding, 1] = d.efc_force[address[sliding] + 1]
            local[sliding, 2] = d.efc_force[address[sliding] + 2]
        else:
            wrench = np.zeros(6)
            for j, i in enumerate(rows):
                mujoco.mj_contactForce(m, d, int(i), wrench)
                local[j] = wrench[:3]
        frames = contact.frame[rows].reshape(-1, 3, 3)  # rows: normal, tangent 1, tangent 2 (world)
        forces = np.einsum("kji,kj->ki", frames, local)  # the force of geom1 on geom2, world
        forces[contact.geom[rows, 0] != self.index.floor_geom] *= -1.0  # the floor's action on the foot
        points = contact.pos[rows]
        out = {}
        for foot in ("left", "right"):
            mine = others == self.index.foot_geoms[foot]
            if not mine.any():
                out[foot] = empty
                continue
            f, p = forces[mine], points[mine]
            lever = p - d.site_xpos[self.index.sole_sites[foot]]
            torque = np.array([  # sum of lever x force, written out (np.cross costs 60 us here)
                lever[:, 1] @ f[:, 2] - lever[:, 2] @ f[:, 1],
                lever[:, 2] @ f[:, 0] - lever[:, 0] @ f[:, 2],
                lever[:, 0] @ f[:, 1] - lever[:, 1] @ f[:, 0],
            ])
            weights = np.maximum(f[:, 2], 0.0)
            total = weights.sum()
            cop = (weights @ p[:, :2]) / total if total > 1e-9 else np.full(2, np.nan)
            out[foot] = FootContact(force=f.sum(axis=0), torque=torque, cop=cop, points=int(mine.sum()))
        return out

    def read(self) -> Measurement:
        """The current state; recomputes kinematics and the CoM of the current ``qpos`` first."""
        m, d, ix = self.model, self.data, self.index
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_jacSubtreeCom(m, d, self._jac_com, ix.base_body)
        b = ix.base_qpos
        return Measurement(
            t=float(d.time),
            base_position=d.qpos[b : b + 3].copy(),
            base_quat_wxyz=d.qpos[b + 3 : b + 7].copy(),
            base_velocity=d.qvel[ix.base_qvel : ix.base_qvel + 6].copy(),
            q=d.qpos[ix.qpos].copy(),
            v=d.qvel[ix.qvel].copy(),
            com=d.subtree_com[ix.base_body].copy(),
            com_vel=self._jac_com @ d.qvel,
            lfoot=sole_pose(d, ix.sole_sites["left"]),
            rfoot=sole_pose(d, ix.sole_sites["right"]),
            contacts=self.foot_contacts(),
            tau=d.qfrc_actuator[ix.qvel].copy(),
            qpos=d.qpos.copy(),
            qvel=d.qvel.copy(),
        )

    def touching_floor(self) -> list[str]:
        """Names of the bodies other than the feet that touch the floor (a fall), from the last step's contacts."""
        _, _, others = self._floor_contacts()
        feet = (self.index.foot_geoms["left"], self.index.foot_geoms["right"])
        others = others[(others != feet[0]) & (others != feet[1])]
        if others.size == 0:
            return []
        bodies = self.model.geom_bodyid[others]
        return sorted({mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_BODY, int(b)) or str(b) for b in bodies})


__all__ = ["CONTACT_FORCE_MIN", "FootContact", "Measurement", "Sensors", "sole_pose"]
