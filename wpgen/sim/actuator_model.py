"""What the joint drives make of a command, one physics step at a time: ``applied = actuators.step(command, qvel)``.

The plant calls :meth:`ActuatorModel.step` before every ``mj_step`` and writes the result into ``data.ctrl``
(position mode: the position actuators' set-points [rad]; torque mode: the motors' torques [N m]); MuJoCo
then clamps to the actuators' ranges as always. Built by :func:`wpgen.sim.plant_model.build_plant_model`
from ``plant.*`` (wpgen/sim/plant_params.py). With the ``ideal`` preset ``step`` returns the command itself.

Torque mode: a first-order lag of bandwidth ``torque_bandwidth`` (exact discretisation: the step response
reaches 1 - 1/e = 63 % after 1 / (2 pi f)), a per-joint gain, then, with velocity limits, the motor's
torque-speed envelope: the torque that pushes a joint further in its direction of motion fades linearly from
the torque limit at ``(1 - band) v_max`` to zero at ``v_max`` and becomes braking beyond (a damping of
``limit / (band v_max)``), as a voltage-saturated DC motor's does; braking torque stays available. The joint
cannot be driven past its limit, only pushed past it by outside forces against that braking.

Position mode: a first-order lag of time constant ``servo_lag`` on the set-point, then, with velocity
limits, the set-point moves at most ``v_max dt`` per step (the boards' position-direct mode follows its
reference no faster than the joint's limit). MuJoCo's position servo computes its force from the current
joint state, so the lag acts on the reference, not inside the PD loop; the servo, overdamped at kv 200,
then stays at or below the reference's speed.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np


class ActuatorModel:
    """The drives of the 23 joints (``robot.joints`` order) between command and applied value.

    Args:
        mode: "position" (commands are set-points [rad]) or "torque" (torques [N m]).
        dt: Physics step [s] (one call of :meth:`step`).
        time_constant: Lag time constant [s]: ``servo_lag`` or ``1 / (2 pi torque_bandwidth)``; 0: no lag.
        gain: (23,) torque mode: applied torque per commanded torque [-] (1: exact).
        velocity_limit: (23,) joint velocity limits [rad/s], or None (not enforced).
        torque_limit: (23,) torque mode: the motors' torque limits [N m] (the envelope's height).
        band: Torque mode: share of ``velocity_limit`` over which the envelope fades (``velocity_limit_band``).
    """

    def __init__(self, mode: Literal["position", "torque"], dt: float, time_constant: float, gain: np.ndarray,
                 velocity_limit: np.ndarray | None, torque_limit: np.ndarray, band: float) -> None:
        self.mode = mode
        self.dt = dt
        self.alpha = None if time_constant == 0.0 else 1.0 - math.exp(-dt / time_constant)
        self.gain = np.asarray(gain, float)
        self.exact_gain = bool(np.all(self.gain == 1.0))
        self.velocity_limit = None if velocity_limit is None else np.asarray(velocity_limit, float)
        self.torque_limit = np.asarray(torque_limit, float)
        self.band = band
        self._lagged = np.zeros(len(self.gain))
        self._out = np.zeros(len(self.gain))

    def reset(self, value: np.ndarray) -> None:
        """Start at rest on ``value``: the lag's state and the last set-point (position: [rad], torque: [N m]).

        Without it both start at zero: a position-mode lag or rate limit would first drive every joint to 0 rad.
        """
        self._lagged = np.array(value, float)
        self._out = np.array(value, float)

    def step(self, command: np.ndarray, qvel: np.ndarray) -> np.ndarray:
        """The value applied during the coming physics step for ``command`` (23,), at joint velocities ``qvel`` (23,)
        [rad/s]."""
        if self.alpha is None:
            lagged = np.asarray(command, float)
        else:
            self._lagged = self._lagged + self.alpha * (np.asarray(command, float) - self._lagged)
            lagged = self._lagged
        if self.mode == "position":
            if self.velocity_limit is None:
                return lagged
            reach = self.velocity_limit * self.dt  # the set-point moves at most v_max dt per step
            self._out = self._out + np.clip(lagged - self._out, -reach, reach)
            return self._out
        out = lagged if self.exact_gain else self.gain * lagged
        return out if self.velocity_limit is None else self._envelope(out, np.asarray(qvel, float), self.velocity_limit)

    def _envelope(self, tau: np.ndarray, qvel: np.ndarray, v_max: np.ndarray) -> np.ndarray:
        """``tau`` inside the torque-speed envelope at ``qvel``: [-limit f(-qvel), limit f(qvel)], f falling from 1 at
        (1 - band) v_max through 0 at v_max to -1 beyond."""
        width = self.band * v_max
        upper = self.torque_limit * np.clip((v_max - qvel) / width, -1.0, 1.0)
        lower = -self.torque_limit * np.clip((v_max + qvel) / width, -1.0, 1.0)
        return np.clip(tau, lower, upper)


__all__ = ["ActuatorModel"]
