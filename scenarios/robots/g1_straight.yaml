name: g1_straight
description: >
  Joystick straight walk of the g1 (issue 20): a full forward press held, then released; the robot's own step limits
  (models/g1/robot.yaml) give the pace.
robot: g1
duration: 30.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 1.0, x: 1.0, y: 0.0}
    - {t: 20.0, x: 1.0, y: 0.0}
    - {t: 21.0, x: 0.0, y: 0.0}
