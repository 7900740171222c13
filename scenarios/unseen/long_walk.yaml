name: long_walk
description: >
  Unseen walk (issue 17, sensing study): two minutes of joystick walking, straight, gentle turns both ways, a
  stop and a restart, to show the estimator's drift and the controllers' tracking over a long run.
robot: icub
duration: 120.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 2.0, x: 1.0, y: 0.0}
    - {t: 25.0, x: 1.0, y: 0.0}
    - {t: 28.0, x: 1.0, y: 0.4}
    - {t: 45.0, x: 1.0, y: 0.4}
    - {t: 48.0, x: 1.0, y: -0.4}
    - {t: 65.0, x: 1.0, y: -0.4}
    - {t: 67.0, x: 0.0, y: 0.0}
    - {t: 72.0, x: 0.0, y: 0.0}
    - {t: 74.0, x: 0.8, y: 0.0}
    - {t: 100.0, x: 0.8, y: 0.0}
    - {t: 103.0, x: 1.0, y: 0.5}
    - {t: 112.0, x: 1.0, y: 0.5}
    - {t: 114.0, x: 0.0, y: 0.0}
