"""From a timeline to the sampled contact schedule: feet, contacts, load and ZMP reference (paper III-A).

- Swing feet (reference_impl.md section 3): x, y and yaw follow a cubic from lift-off to impact
  with zero velocity at both ends, the yaw turning the short way (wrapped difference); z rises to ``step_height`` at ``swing_apex_ratio`` of the swing
  and lands, with zero vertical velocity at lift-off, apex and landing. A foot is in contact
  (z exactly 0, pose frozen) from its impact sample to its lift-off sample, both included.
- Load: ``left_load`` follows a cubic Hermite during each switch and is held in between;
  a switch starting at a merge point leaves with the rate of the switch it continues.
- ZMP reference: each foot has a local ZMP at ``(zmp_offset_x, zmp_offset_y)`` in its sole frame,
  the y offset pointing towards the other foot; the reference is their load-weighted mean
  ``zmp = w_L p_L + (1 - w_L) p_R``, so it moves from foot to foot during double support and
  sits on the stance foot during a swing.
"""

from __future__ import annotations

import numpy as np

from wpgen.params import PlannerParams
from wpgen.planner.angles import yaw_difference
from wpgen.planner.timeline import FEET, Timeline, Transfer
from wpgen.planner.types import PHASES, ContactSchedule

RATE_EPSILON = 1e-9
"""[1/s] a load changing slower than this is held (stance)."""


def smoothstep(s: np.ndarray) -> np.ndarray:
    """Cubic 3 s^2 - 2 s^3 from 0 to 1 with zero slope at both ends."""
    return s * s * (3.0 - 2.0 * s)


def transfer_profile(transfer: Transfer, k: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Load and its rate [1/s] at samples k inside a transfer (cubic Hermite, zero final rate).

    The initial rate is scaled to at most three times the mean rate of the transfer, which keeps the
    cubic monotone: the load never leaves [0, 1] and never overshoots its target.
    """
    span = transfer.end - transfer.start
    length = span * dt
    change = transfer.load_end - transfer.load_start
    s = (k - transfer.start) / span
    if abs(change) < 1e-12:
        return np.full(s.shape, transfer.load_start), np.zeros(s.shape)
    a = float(np.clip(transfer.rate_start * length / change, 0.0, 3.0))  # normalised initial slope
    shape = smoothstep(s) + a * s * (1.0 - s) ** 2
    slope = 6.0 * s * (1.0 - s) + a * (1.0 - s) * (1.0 - 3.0 * s)
    return transfer.load_start + change * shape, change / length * slope


def load_profile(timeline: Timeline, k: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """``left_load`` and its rate [1/s] at global samples k (held between transfers)."""
    load = np.full(k.shape, timeline.initial_load, dtype=float)
    rate = np.zeros(k.shape)
    for transfer in timeline.transfers:
        inside = (k >= transfer.start) & (k <= transfer.end)
        load[k > transfer.end] = transfer.load_end
        rate[k > transfer.end] = 0.0
        load[inside], rate[inside] = transfer_profile(transfer, k[inside], dt)
    return load, rate


def swing_height(s: np.ndarray, step_height: float, apex_ratio: float) -> np.ndarray:
    """Swing-foot z [m] at normalised swing time s in [0, 1]: up to step_height at apex_ratio, then down."""
    rising = s <= apex_ratio
    up = smoothstep(np.clip(s / apex_ratio, 0.0, 1.0))
    down = 1.0 - smoothstep(np.clip((s - apex_ratio) / (1.0 - apex_ratio), 0.0, 1.0))
    return step_height * np.where(rising, up, down)


def feet_trajectories(timeline: Timeline, params: PlannerParams) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per foot: (n, 4) sole poses (x, y, z, yaw) and (n,) contact flags over the timeline's samples."""
    k = np.arange(timeline.start, timeline.end + 1)
    out: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for foot in FEET:
        start = timeline.feet[foot]
        pose = np.tile([start.x, start.y, 0.0, start.yaw], (k.size, 1))
        contact = np.ones(k.size, dtype=bool)
        for step in (s for s in timeline.steps if s.foot == foot):
            pose[k >= step.impact] = [step.target.x, step.target.y, 0.0, step.target.yaw]
            swing = (k > step.lift) & (k < step.impact)
            s = (k[swing] - step.lift) / (step.impact - step.lift)
            blend = smoothstep(s)[:, None]
            begin = np.array([step.start.x, step.start.y, step.start.yaw])
            change = np.array([step.target.x - step.start.x, step.target.y - step.start.y,
                               yaw_difference(step.target.yaw, step.start.yaw)])  # the yaw turns the short way
            planar = begin + change * blend
            pose[swing] = np.column_stack(
                (planar[:, 0], planar[:, 1], swing_height(s, params.step_height, params.swing_apex_ratio), planar[:, 2])
            )
            contact[swing] = False
        out[foot] = (pose, contact)
    return out


def local_zmp(pose: np.ndarray, inward_sign: float, params: PlannerParams) -> np.ndarray:
    """(n, 2) world position of a foot's local ZMP (zmp_offset_x, inward_sign * zmp_offset_y) in its sole frame."""
    c, s = np.cos(pose[:, 3]), np.sin(pose[:, 3])
    ox, oy = params.zmp_offset_x, inward_sign * params.zmp_offset_y
    return np.column_stack((pose[:, 0] + c * ox - s * oy, pose[:, 1] + s * ox + c * oy))


def left_phase(contact: np.ndarray, rate: np.ndarray) -> np.ndarray:
    """Phase codes of the left foot (PHASES): swing off the ground, else switch-in/out while its load moves."""
    phase = np.full(contact.shape, PHASES["stance"], dtype=np.int8)
    phase[rate > RATE_EPSILON] = PHASES["switch_in"]
    phase[rate < -RATE_EPSILON] = PHASES["switch_out"]
    phase[~contact] = PHASES["swing"]
    return phase


def interpolate(timeline: Timeline, params: PlannerParams, dt: float) -> ContactSchedule:
    """Sample a timeline every dt from its start to its end (inclusive)."""
    k = np.arange(timeline.start, timeline.end + 1)
    feet = feet_trajectories(timeline, params)
    (lfoot, lcontact), (rfoot, rcontact) = feet["left"], feet["right"]
    load, rate = load_profile(timeline, k, dt)
    zmp = load[:, None] * local_zmp(lfoot, -1.0, params) + (1.0 - load[:, None]) * local_zmp(rfoot, 1.0, params)
    return ContactSchedule(
        t=k * dt,
        lfoot=lfoot,
        rfoot=rfoot,
        lfoot_contact=lcontact,
        rfoot_contact=rcontact,
        left_load=load,
        zmp_ref=zmp,
        phase=left_phase(lcontact, rate),
    )


def slice_schedule(schedule: ContactSchedule, first: int, stop: int) -> ContactSchedule:
    """Rows [first, stop) of a schedule."""
    part = slice(first, stop)
    return ContactSchedule(
        t=schedule.t[part],
        lfoot=schedule.lfoot[part],
        rfoot=schedule.rfoot[part],
        lfoot_contact=schedule.lfoot_contact[part],
        rfoot_contact=schedule.rfoot_contact[part],
        left_load=schedule.left_load[part],
        zmp_ref=schedule.zmp_ref[part],
        phase=None if schedule.phase is None else schedule.phase[part],
    )


def concatenate(parts: list[ContactSchedule]) -> ContactSchedule:
    """Schedules one after the other (the stitched receding-horizon plan)."""
    return ContactSchedule(
        t=np.concatenate([p.t for p in parts]),
        lfoot=np.concatenate([p.lfoot for p in parts]),
        rfoot=np.concatenate([p.rfoot for p in parts]),
        lfoot_contact=np.concatenate([p.lfoot_contact for p in parts]),
        rfoot_contact=np.concatenate([p.rfoot_contact for p in parts]),
        left_load=np.concatenate([p.left_load for p in parts]),
        zmp_ref=np.concatenate([p.zmp_ref for p in parts]),
        phase=np.concatenate([p.phase for p in parts]) if all(p.phase is not None for p in parts) else None,
    )


__all__ = [
    "concatenate",
    "feet_trajectories",
    "interpolate",
    "load_profile",
    "local_zmp",
    "slice_schedule",
    "smoothstep",
    "swing_height",
    "transfer_profile",
]
