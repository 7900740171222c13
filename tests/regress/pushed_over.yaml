name: pushed_over
description: Standing, then shoved sideways far beyond what the controller can absorb - the robot falls (tests/test_regress.py).
robot: icub
duration: 3.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
pushes:
  - {t: 0.5, body: chest, force: [0, 600, 0], duration: 0.3}
