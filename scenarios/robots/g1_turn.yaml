name: g1_turn
description: >
  Joystick walk of the g1 (issue 20) as turn_right.yaml: forward, then keep walking while turning right, then stop.
robot: g1
duration: 30.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 1.0, x: 1.0, y: 0.0}
    - {t: 8.0, x: 1.0, y: 0.0}
    - {t: 10.0, x: 1.0, y: -0.6}
    - {t: 22.0, x: 1.0, y: -0.6}
    - {t: 23.0, x: 0.0, y: 0.0}
