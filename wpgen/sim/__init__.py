"""The iCub in MuJoCo: the scene, the sensors, the plant, the closed-loop runner, pictures.

MuJoCo picks its OpenGL platform when it is first imported: headless machines need EGL
(``MUJOCO_GL=egl``, CPU rendering with Mesa), so it is the default here when no display exists.
"""

import os

if "MUJOCO_GL" not in os.environ and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
    os.environ["MUJOCO_GL"] = "egl"
