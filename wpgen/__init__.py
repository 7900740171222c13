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

# One BLAS thread: wpgen's matrices are small (tens of rows), where threads cost more than they give, and a
# threaded BLAS sums in an order that depends on the thread count, so the same walk gave different bits from
# `wpgen simulate` (the machine's cores) and from `wpgen sweep` (Dask's workers run one thread each): 1e-10
# apart on a walk that tracks well, 31 against 62-107 mm on one that does not (brisk_straight in torque mode
# under icub sensing). Set before numpy is first imported; a value the user exports is kept.
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_name, "1")
