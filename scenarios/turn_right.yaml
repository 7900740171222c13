name: turn_right
description: Walk forward with the joystick, then keep walking while turning right (the paper's Fig. 5, IV-B).
robot: icub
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
