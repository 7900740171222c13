name: square
description: >
  A square path a user draws for F* (0.8 m sides, 40 s, then held): with the paper's step limits (IV-B) the robot
  lags it (scenarios/sweeps/tracking.yaml raises them).
robot: icub
duration: 50.0
reference:
  kind: waypoints
  points:
    - {t: 0.0, x: 0.1, y: 0.0}
    - {t: 10.0, x: 0.9, y: 0.0}
    - {t: 20.0, x: 0.9, y: 0.8}
    - {t: 30.0, x: 0.1, y: 0.8}
    - {t: 40.0, x: 0.1, y: 0.0}
