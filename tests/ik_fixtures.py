"""A synthetic walk (feet and CoM) built by hand for the IK tests (independent of the planner and the MPC).

No planner and no MPC: fixed-timing steps along a unicycle arc, smooth swing
arcs, and a CoM that follows a Gaussian-smoothed ZMP-like reference (stance
sole centre in single support, a linear transfer in double support) at a
constant height. It is kinematically plausible, not dynamically planned, which
is all the IK needs: it must reproduce whatever CoM and feet it is given.
"""

from __future__ import annotations

import math

import numpy as np

from wpgen.mpc.types import ComTrajectory
from wpgen.params import DT, GRAVITY
from wpgen.planner.types import ContactSchedule

SIDE_SIGN = {"left": 1.0, "right": -1.0}


def smoothstep(s: np.ndarray) -> np.ndarray:
    """3 s^2 - 2 s^3 on [0, 1]: zero slope at both ends."""
    s = np.clip(s, 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


def foot_places(steps: int, step_length: float, turn: float, width: float) -> list[tuple[str, np.ndarray]]:
    """Initial feet, then (swing side, landing pose (x, y, z, yaw)) of each step, ending feet together.

    Step j moves the swing foot beside body pose j of a unicycle that advances
    `step_length` [m] and turns `turn` [rad] per step; the right foot swings first.
    """
    body = [np.zeros(3)]
    for _ in range(steps):
        x, y, yaw = body[-1]
        yaw += turn
        body.append(np.array([x + step_length * math.cos(yaw), y + step_length * math.sin(yaw), yaw]))

    def place(side: str, pose: np.ndarray) -> np.ndarray:
        x, y, yaw = pose
        offset = SIDE_SIGN[side] * width / 2.0
        return np.array([x - offset * math.sin(yaw), y + offset * math.cos(yaw), 0.0, yaw])

    places = [("left", place("left", body[0])), ("right", place("right", body[0]))]
    sides = ["right", "left"]
    for j in range(1, steps + 1):
        places.append((sides[(j - 1) % 2], place(sides[(j - 1) % 2], body[j])))
    places.append((sides[steps % 2], place(sides[steps % 2], body[steps])))
    return places


def swing_arc(
    elapsed: np.ndarray, duration: float, start: np.ndarray, landing: np.ndarray, height: float
) -> np.ndarray:
    """(N, 4) sole poses of a flat swing from `start` to `landing` (x, y, z, yaw), held at `landing` after.

    Horizontal position and yaw follow a smoothstep; the height 16 h s^2 (1 - s)^2
    peaks at `height` [m] mid-swing and leaves and meets the ground with zero speed.
    """
    s = np.clip(elapsed / duration, 0.0, 1.0)
    blend = smoothstep(s)
    yaw_delta = (landing[3] - start[3] + math.pi) % (2.0 * math.pi) - math.pi
    out = np.empty((elapsed.shape[0], 4))
    out[:, :2] = start[:2] + blend[:, None] * (landing[:2] - start[:2])
    out[:, 2] = height * 16.0 * s**2 * (1.0 - s) ** 2
    out[:, 3] = start[3] + blend * yaw_delta
    return out


def synthetic_walk(
    steps: int = 4,
    *,
    step_length: float = 0.1,
    turn: float = 0.0,
    width: float = 0.14,
    step_height: float = 0.02,
    single_support: float = 0.6,
    double_support: float = 0.6,
    com_height: float = 0.52,
    com_forward: float = 0.0265,
    sway: float = 0.8,
    smoothing: float = 0.12,
    dt: float = DT,
) -> tuple[ContactSchedule, ComTrajectory]:
    """Feet and CoM of a walk of `steps` steps plus a closing step, standing still before and after.

    Args:
        steps: Steps forward (a final step brings the feet together) [-].
        step_length: Body advance per step [m].
        turn: Yaw change per step [rad].
        width: Distance between the sole origins [m].
        step_height: Swing apex [m].
        single_support, double_support: Phase durations [s].
        com_height: CoM height above the ground [m].
        com_forward: CoM reference ahead of the sole origin, in the sole frame [m].
        sway: Share of the way from the feet midpoint to the stance sole the CoM reference moves [-].
        smoothing: Standard deviation of the Gaussian filter turning the reference into the CoM [s].
        dt: Sample period [s].

    Returns:
        The contact schedule and the CoM trajectory, sampled every `dt` from t = 0.
    """
    places = foot_places(steps, step_length, turn, width)
    feet = {"left": places[0][1].copy(), "right": places[1][1].copy()}
    n_steps = len(places) - 2
    hold = 4.0 * smoothing  # standing still at both ends, so that the smoothed CoM starts and ends at rest
    duration = hold + n_steps * (double_support + single_support) + double_support + hold
    t = np.arange(int(round(duration / dt)) + 1) * dt
    n = t.shape[0]
    pose = {"left": np.tile(feet["left"], (n, 1)), "right": np.tile(feet["right"], (n, 1))}
    contact = {"left": np.ones(n, dtype=bool), "right": np.ones(n, dtype=bool)}
    left_load = np.full(n, 0.5)

    def sole_point(foot: np.ndarray) -> np.ndarray:
        return foot[:2] + com_forward * np.array([math.cos(foot[3]), math.sin(foot[3])])

    def support_point(stance: str | None) -> np.ndarray:
        mid = 0.5 * (sole_point(feet["left"]) + sole_point(feet["right"]))
        return mid if stance is None else mid + sway * (sole_point(feet[stance]) - mid)

    previous, previous_load = support_point(None), 0.5
    reference = np.tile(previous, (n, 1))
    t_phase = hold
    for side, landing in places[2:]:
        stance = "left" if side == "right" else "right"
        target, target_load = support_point(stance), 1.0 if stance == "left" else 0.0
        ds = (t >= t_phase - 1e-9) & (t < t_phase + double_support - 1e-9)
        s = (t[ds] - t_phase) / double_support
        reference[ds] = previous + s[:, None] * (target - previous)
        left_load[ds] = previous_load + s * (target_load - previous_load)
        t_lift = t_phase + double_support
        ss = (t >= t_lift - 1e-9) & (t < t_lift + single_support - 1e-9)
        reference[ss], left_load[ss], contact[side][ss] = target, target_load, False
        later = t >= t_lift - 1e-9
        pose[side][later] = swing_arc(t[later] - t_lift, single_support, feet[side], landing, step_height)
        feet[side] = landing.copy()
        previous, previous_load = target, target_load
        t_phase = t_lift + single_support
    final = t >= t_phase - 1e-9
    s = np.clip((t[final] - t_phase) / double_support, 0.0, 1.0)
    reference[final] = previous + s[:, None] * (support_point(None) - previous)
    left_load[final] = previous_load + s * (0.5 - previous_load)

    com = np.empty((n, 3))
    com[:, :2] = gaussian_smooth(reference, smoothing / dt)
    com[:, 2] = com_height
    com_vel = np.gradient(com, dt, axis=0)
    com_acc = np.gradient(com_vel, dt, axis=0)
    zmp = com[:, :2] - com_height / GRAVITY * com_acc[:, :2]
    schedule = ContactSchedule(
        t=t,
        lfoot=pose["left"],
        rfoot=pose["right"],
        lfoot_contact=contact["left"],
        rfoot_contact=contact["right"],
        left_load=left_load,
        zmp_ref=reference,
    )
    trajectory = ComTrajectory(t=t, com=com, com_vel=com_vel, com_acc=com_acc, zmp=zmp, slack=np.zeros(n))
    return schedule, trajectory


def gaussian_smooth(signal: np.ndarray, sigma_samples: float) -> np.ndarray:
    """Each column of `signal` (N, m) filtered by a Gaussian of `sigma_samples`, ends held constant."""
    half = int(math.ceil(4.0 * sigma_samples))
    kernel = np.exp(-0.5 * (np.arange(-half, half + 1) / sigma_samples) ** 2)
    kernel /= kernel.sum()
    padded = np.pad(signal, ((half, half), (0, 0)), mode="edge")
    return np.stack([np.convolve(padded[:, i], kernel, mode="valid") for i in range(signal.shape[1])], axis=1)


__all__ = ["foot_places", "gaussian_smooth", "smoothstep", "swing_arc", "synthetic_walk"]
