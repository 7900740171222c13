"""wpgen: offline walking-pattern generation for humanoid robots.

Implements the three nested loops of Dafarra et al. 2018, "A Control
Architecture with Online Predictive Planning for Position and Torque
Controlled Walking of Humanoid Robots": a unicycle footstep planner, a ZMP
receding-horizon MPC followed by whole-body inverse kinematics, and playback
in MuJoCo under position or torque control.
"""

import os as _os

__version__ = "0.1.0"

# MuJoCo picks its OpenGL platform when it is first imported; without a display only EGL (CPU
# rendering with Mesa) works here, so it is the default before any wpgen module imports mujoco.
if "MUJOCO_GL" not in _os.environ and not (_os.environ.get("DISPLAY") or _os.environ.get("WAYLAND_DISPLAY")):
    _os.environ["MUJOCO_GL"] = "egl"
