name: joystick_ramp
description: >
  Slow ramps of the joystick from rest to a full press and back: step length and timing follow how far the
  joystick is pressed (paper III-A, the argument against fixed step duration or length).
robot: icub
duration: 40.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 15.0, x: 1.0, y: 0.0}
    - {t: 30.0, x: 0.0, y: 0.0}
