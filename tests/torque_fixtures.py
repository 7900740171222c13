"""A torque-QP reference equal to the robot's current state, shared by the torque QP's tests."""

from __future__ import annotations

import numpy as np

from wpgen.control.dynamics import FEET
from wpgen.control.torque_qp import TorqueQp
from wpgen.control.torque_types import FootReference, TorqueReference


def reference_at(controller: TorqueQp, q: np.ndarray, v: np.ndarray, **changes) -> TorqueReference:
    """A reference equal to the current state (no PD error): CoM, soles, nominal posture; `changes` replace
    fields (e.g. ``com_vel``)."""
    terms = controller.dynamics.compute(q, v)
    depth = np.array([0.0, 0.0, controller.dynamics.depth])
    feet = {}
    for foot in FEET:
        frame = terms.feet[foot]
        yaw = np.arctan2(frame.rotation[1, 0], frame.rotation[0, 0])
        feet[foot] = FootReference(pose=np.array([*(frame.position - depth), yaw]))
    fields = dict(com=terms.com, com_vel=np.zeros(3), com_acc=np.zeros(3), left=feet["left"], right=feet["right"],
                  left_load=0.5, posture=q[7:].copy(), torso_yaw=0.0)
    fields.update(changes)
    return TorqueReference(**fields)
