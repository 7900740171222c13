"""Test set-up: headless rendering before any test module imports mujoco."""

import wpgen  # noqa: F401  (sets MUJOCO_GL=egl where no display exists, before mujoco is imported)
