name: turn_left
description: >
  Unseen walk (issue 17, sensing study): turn_right.yaml mirrored, joystick forward then a left turn held for
  12 s, then a stop; no controller parameter was tuned on it.
robot: icub
duration: 30.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 1.0, x: 1.0, y: 0.0}
    - {t: 8.0, x: 1.0, y: 0.0}
    - {t: 10.0, x: 1.0, y: 0.6}
    - {t: 22.0, x: 1.0, y: 0.6}
    - {t: 23.0, x: 0.0, y: 0.0}
