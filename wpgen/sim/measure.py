"""What the simulated robot's sensors report: one physical state read from MuJoCo.

Every quantity of a :class:`Measurement` comes from the same ``qpos`` (kinematics are
recomputed before reading), so forward kinematics of the measured base pose and joints
gives the measured CoM and soles. Contact forces are those of the last physics step
(MuJoCo's constraint forces, ``mj_contactForce``), 1 ms older than the pose at most.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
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
    """

    force: np.ndarray
    torque: np.ndarray
    cop: np.ndarray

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

    The fields a controller reads are those of :class:`wpgen.control.state.RobotState`.

    Attributes:
        t: Simulation time [s].
        base_position: (3,) root link origin [m]; base_quat_wxyz: (4,) its orientation.
        base_velocity: (6,) MuJoCo free-joint velocity: linear (world) [m/s], angular (base frame) [rad/s].
        q: (23,) joint angles in ``robot.joints`` order [rad]; v: (23,) joint speeds [rad/s].
        com: (3,) centre of mass [m]; com_vel: (3,) its velocity [m/s].
        lfoot, rfoot: (4,) sole poses (x, y, z, yaw) [m, m, m, rad], yaw in (-pi, pi].
        lfoot_tilt, rfoot_tilt: (2,) sole roll and pitch [rad] (:func:`sole_tilt`: ZYX Euler angles of the
            sole frame in the world, R = Rz(yaw) Ry(pitch) Rx(roll)); (0, 0) for a sole flat on the floor.
        contacts: {"left": FootContact, "right": FootContact}.
        tau: (23,) joint torques the actuators applied in the last physics step [N m].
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
    lfoot_tilt: np.ndarray = field(default_factory=lambda: np.zeros(2))
    rfoot_tilt: np.ndarray = field(default_factory=lambda: np.zeros(2))

    def cop(self) -> np.ndarray:
        """(2,) centre of pressure of both feet [m] (NaN when neither carries weight)."""
        loaded = [(c.fz, c.cop.tolist()) for c in self.contacts.values() if c.fz > 0.0]
        weight = sum(fz for fz, _ in loaded)
        if not loaded or weight <= 0.0:
            return np.full(2, np.nan)
        # sum(fz cop) / sum(fz) on Python floats: the same operations as on the (2,) arrays
        return np.array([sum(fz * cop[0] for fz, cop in loaded) / weight, sum(fz * cop[1] for fz, cop in loaded) / weight])

    def feet_xy_yaw(self) -> dict[str, tuple[float, float, float]]:
        """Measured sole poses as the planner takes them: {"left": (x, y, yaw), ...} [m, rad]."""
        return {"left": (float(self.lfoot[0]), float(self.lfoot[1]), float(self.lfoot[3])),
                "right": (float(self.rfoot[0]), float(self.rfoot[1]), float(self.rfoot[3]))}


def sole_pose(data: mujoco.MjData, site: int) -> np.ndarray:
    """(x, y, z, yaw) of a site [m, rad]: yaw of its x axis about world z."""
    R = data.site_xmat[site].tolist()  # row-major: R[3 i + j] = R_ij
    return np.array([*data.site_xpos[site].tolist(), math.atan2(R[3], R[0])])


def sole_tilt(data: mujoco.MjData, site: int) -> np.ndarray:
    """(roll, pitch) of a site [rad]: the ZYX Euler angles of its frame in the world, R = Rz(yaw) Ry(pitch) Rx(roll).

    Roll turns the sole about its own x axis (forward: rolling onto the inner or outer edge), pitch about
    the y axis once the roll is removed (positive: toes down, heel up); both are 0 for a sole flat on the floor.
    """
    R = data.site_xmat[site].tolist()  # row-major: R[3 i + j] = R_ij
    return np.array([math.atan2(R[7], R[8]), math.asin(max(-1.0, min(1.0, -R[6])))])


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
        self._foot_bodies = {foot: int(model.geom_bodyid[index.foot_geoms[foot]]) for foot in ("left", "right")}
        self._root = int(model.body_rootid[index.base_body])
        self._floor_z = float(model.geom_pos[index.floor_geom, 2]) if index.floor_geom >= 0 else 0.0
        # (floor, geom) and (geom, floor) for every geom but the feet: a fall, checked at every physics step
        feet = {index.floor_geom, *index.all_foot_geoms()}
        others = [g for g in range(model.ngeom) if g not in feet] if index.floor_geom >= 0 else []
        self._fall_pairs = frozenset([(index.floor_geom, g) for g in others] + [(g, index.floor_geom) for g in others])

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
        """Per-foot contact force, moment about the sole origin and CoP on the floor.

        The floor's wrench on each foot body is MuJoCo's ``cfrc_ext`` (``mj_rnePostConstraint``: the
        contact forces of the last step about the root subtree's CoM, world axes), less any external
        force applied to that body; it equals the sum of ``mj_contactForce`` over the foot's contacts
        (tested). The CoP is the point of the floor plane where the wrench's horizontal moment vanishes.
        """
        m, d, ix = self.model, self.data, self.index
        mujoco.mj_rnePostConstraint(m, d)
        ref = d.subtree_com[self._root]
        ref_x, ref_y, ref_z = ref.tolist()
        pushes = bool(d.xfrc_applied.any())
        out = {}
        for foot, body in self._foot_bodies.items():  # on Python floats: numpy's per-call cost exceeds the work
            tx, ty, tz, fx, fy, fz = d.cfrc_ext[body].tolist()
            if pushes and self._pushed(body):  # xfrc_applied acts at the body's CoM: remove it, it is no contact
                ax, ay, az, px, py, pz = d.xfrc_applied[body][[3, 4, 5, 0, 1, 2]].tolist()
                lx, ly, lz = (d.xipos[body] - ref).tolist()
                fx, fy, fz = fx - px, fy - py, fz - pz
                tx, ty, tz = tx - ax - (ly * pz - lz * py), ty - ay - (lz * px - lx * pz), tz - az - (lx * py - ly * px)
            sx, sy, sz = d.site_xpos[ix.sole_sites[foot]].tolist()
            rx, ry, rz = ref_x - sx, ref_y - sy, ref_z - sz  # moment about the sole origin: + (ref - sole) x f
            mx, my, mz = tx + ry * fz - rz * fy, ty + rz * fx - rx * fz, tz + rx * fy - ry * fx
            if fz > 1e-9:
                h = self._floor_z - sz
                cop = np.array([sx + (h * fx - my) / fz, sy + (mx + h * fy) / fz])
            else:
                cop = np.array([math.nan, math.nan])
            out[foot] = FootContact(force=np.array([fx, fy, fz]), torque=np.array([mx, my, mz]), cop=cop)
        return out

    def _pushed(self, body: int) -> bool:
        return bool(self.data.xfrc_applied[body].any())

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
            q=d.qpos[ix.qpos],  # index arrays: these are copies
            v=d.qvel[ix.qvel],
            com=d.subtree_com[ix.base_body].copy(),
            com_vel=self._jac_com.dot(d.qvel),
            lfoot=sole_pose(d, ix.sole_sites["left"]),
            rfoot=sole_pose(d, ix.sole_sites["right"]),
            contacts=self.foot_contacts(),
            tau=d.qfrc_actuator[ix.qvel],
            lfoot_tilt=sole_tilt(d, ix.sole_sites["left"]),
            rfoot_tilt=sole_tilt(d, ix.sole_sites["right"]),
        )

    def floor_touched(self) -> bool:
        """A body other than the feet touches the floor in the current contacts (a few microseconds: called after
        every physics step by :class:`~wpgen.sim.plant.FallMonitor`)."""
        if self.data.ncon == 0:
            return False
        return not self._fall_pairs.isdisjoint(map(tuple, self.data.contact.geom.tolist()))

    def floor_touchers(self) -> np.ndarray:
        """Body ids other than the feet that touch the floor in the current (last step's) contacts."""
        _, _, others = self._floor_contacts()
        others = others[~np.isin(others, self.index.all_foot_geoms())]
        return self.model.geom_bodyid[others] if others.size else others

    def body_names(self, bodies: Any) -> list[str]:
        """Sorted unique names of MuJoCo body ids."""
        return sorted({mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_BODY, int(b)) or str(b) for b in bodies})

    def touching_floor(self) -> list[str]:
        """Names of the bodies other than the feet that touch the floor (a fall), from the last step's contacts."""
        return self.body_names(self.floor_touchers())


__all__ = ["CONTACT_FORCE_MIN", "FootContact", "Measurement", "Sensors", "sole_pose", "sole_tilt"]
