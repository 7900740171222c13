name: turns_both_ways
description: >
  Unseen walk (issue 17, sensing study): joystick forward, a right turn, straight again, a left turn, then a
  stop; the turn reverses within two steps.
robot: icub
duration: 36.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 1.0, x: 1.0, y: 0.0}
    - {t: 6.0, x: 1.0, y: 0.0}
    - {t: 7.0, x: 1.0, y: -0.7}
    - {t: 14.0, x: 1.0, y: -0.7}
    - {t: 16.0, x: 1.0, y: 0.7}
    - {t: 24.0, x: 1.0, y: 0.7}
    - {t: 26.0, x: 1.0, y: 0.0}
    - {t: 30.0, x: 1.0, y: 0.0}
    - {t: 31.0, x: 0.0, y: 0.0}
