"""Collisions between the legs, counted after every physics step (``self_collisions`` in the metrics).

With ``plant.self_collision`` the leg links of robot.yaml ``leg_links`` collide with the other leg's
(:func:`wpgen.sim.plant_model.build_plant_model` sets their contype / conaffinity bits); without it the legs
pass through each other and nothing is counted. One collision is a run of consecutive physics steps with at
least one contact between a left and a right leg geom: a swing foot brushing the stance ankle for 30 ms
counts once.
"""

from __future__ import annotations

from collections.abc import Iterable

import mujoco
import numpy as np

LEFT, RIGHT = 1, 2
"""Side codes of the leg geoms in :attr:`SelfCollisionMonitor.side`; 0: any other geom."""


def leg_contacts(side: np.ndarray, data: mujoco.MjData) -> int:
    """Number of the current contacts between a left and a right leg geom (``side``: code per geom id)."""
    if data.ncon == 0:
        return 0
    pairs = side[data.contact.geom[: data.ncon]]
    return int(np.count_nonzero(pairs[:, 0] * pairs[:, 1] == LEFT * RIGHT))


class SelfCollisionMonitor:
    """Counts the collisions between the legs; call :meth:`step` after each ``mj_step``.

    Args:
        ngeom: ``model.ngeom``.
        left: Geom ids of the left leg.
        right: Geom ids of the right leg.

    Attributes:
        count: Collisions since the last reset (runs of steps in contact).
        steps: Physics steps spent with the legs in contact.
        first_time: Simulation time [s] of the first contact, or None.
    """

    def __init__(self, ngeom: int, left: Iterable[int], right: Iterable[int]) -> None:
        self.side = np.zeros(ngeom, dtype=int)
        self.side[list(left)] = LEFT
        self.side[list(right)] = RIGHT
        self.reset()

    def reset(self) -> None:
        """Forget every collision (e.g. after settling)."""
        self.count = 0
        self.steps = 0
        self.first_time: float | None = None
        self._touching = False

    def step(self, data: mujoco.MjData) -> None:
        """Look at the contacts of the physics step just taken."""
        touching = leg_contacts(self.side, data) > 0
        if touching:
            self.steps += 1
            if not self._touching:
                self.count += 1
                if self.first_time is None:
                    self.first_time = float(data.time)
        self._touching = touching

    def summary(self) -> dict[str, object]:
        """``self_collisions`` for the metrics: count, physics steps in contact, time of the first [s]."""
        return {"count": self.count, "steps": self.steps, "first_time": self.first_time}


__all__ = ["LEFT", "RIGHT", "SelfCollisionMonitor", "leg_contacts"]
