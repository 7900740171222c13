"""How the position-mode loop is closed on the measured CoM (``--feedback none|ik|mpc-blend``).

Measured on this model (``../shared/research/mujoco_walking.md``, confirmed by ``wpgen simulate``):
resetting the MPC state to the measured CoM every tick (the paper's literal reading) runs away
within 1.4-2.9 s under position servos: they lag the command by about kv/kp and sag under load,
and the table-cart MPC amplifies a fixed commanded-vs-measured offset about 1/(omega dt) ~ 23x.
What works is to keep the MPC on its own prediction and correct the IK's CoM target:

    c_ik(k+1) = c_mpc(k+1) + clamp(kc e + kd e' + ki int e,  max_correction),   e = c_mpc(k) - c_meas(k)

on the MPC's axes x and y (the table-cart height is constant; a z correction from the servos'
vertical vibration made the IK targets jump out of reach within 0.1 s).

- ``none``: open-loop playback of the IK joints (c_ik = c_mpc).
- ``ik``: the correction above (default).
- ``mpc-blend``: the paper's reset, softened: the MPC solves from (1 - a) chi_mpc + a chi_meas
  (CoM position and velocity), a = ``feedback_blend``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from wpgen.errors import InputError

FEEDBACK_KINDS = ("none", "ik", "mpc-blend")
"""Values of ``--feedback``."""


@dataclass
class ComFeedback:
    """The CoM feedback of one run (holds the integral of the IK-level correction).

    Attributes:
        kind: One of FEEDBACK_KINDS.
        kc: Proportional gain [-] on e = c_mpc - c_meas.
        kd: Derivative gain [s] on e' = v_mpc - v_meas.
        ki: Integral gain [1/s].
        max_correction: Clamp of the correction's norm [m] (a push must not make the target jump
            further than the IK's joint speed limits follow in a tick).
        blend: Share a of the measured CoM state in the MPC state (mpc-blend).
        dt: Control period [s].
    """

    kind: str = "ik"
    kc: float = 3.0
    kd: float = 0.1
    ki: float = 2.0
    max_correction: float = 0.02
    blend: float = 0.05
    dt: float = 0.01
    filter_time: float = 0.0
    integral: np.ndarray = field(default_factory=lambda: np.zeros(3))
    _filtered: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.kind not in FEEDBACK_KINDS:
            raise InputError(f"--feedback: '{self.kind}' is not one of {', '.join(FEEDBACK_KINDS)}")

    def mpc_state(self, chi_mpc: np.ndarray, com_meas: np.ndarray, com_vel_meas: np.ndarray) -> np.ndarray | None:
        """The state (3, 2) the MPC should solve from, or None for its own prediction."""
        if self.kind != "mpc-blend":
            return None
        chi = np.array(chi_mpc, float)
        chi[0] = (1.0 - self.blend) * chi[0] + self.blend * com_meas[:2]
        chi[1] = (1.0 - self.blend) * chi[1] + self.blend * com_vel_meas[:2]
        return chi

    def ik_target(self, com_next: np.ndarray, com_now: np.ndarray, com_vel_now: np.ndarray,
                  com_meas: np.ndarray, com_vel_meas: np.ndarray) -> np.ndarray:
        """The IK's CoM target (3,) [m] for the next sample, from the MPC's CoM now and next and the measured CoM."""
        if self.kind != "ik":
            return np.asarray(com_next, float)
        error = np.zeros(3)  # x and y, the MPC's axes; the CoM height is held by the IK alone
        error[:2] = np.asarray(com_now[:2]) - com_meas[:2]
        rate = np.zeros(3)
        rate[:2] = np.asarray(com_vel_now[:2]) - com_vel_meas[:2]
        if self.filter_time > 0.0:  # the position error's low-pass (the rate's term left as it is)
            if self._filtered is None:
                self._filtered = error
            else:
                alpha = self.dt / (self.filter_time + self.dt)
                self._filtered = self._filtered + alpha * (error - self._filtered)
            error = self._filtered.copy()
        self.integral = self.integral + error * self.dt
        if self.ki > 0.0:  # anti-windup: the integral alone never exceeds the clamp
            bound = self.max_correction / self.ki
            norm = math.sqrt(self.integral.dot(self.integral))  # np.linalg.norm's own formula, without its overhead
            if norm > bound:
                self.integral *= bound / norm
        correction = self.kc * error + self.kd * rate + self.ki * self.integral
        norm = math.sqrt(correction.dot(correction))
        if norm > self.max_correction:
            correction *= self.max_correction / norm
        return np.asarray(com_next, float) + correction


__all__ = ["FEEDBACK_KINDS", "ComFeedback"]
