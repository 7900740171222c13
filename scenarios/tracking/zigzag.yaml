name: zigzag
description: >
  A zigzag path a user draws for F* (0.3 m to each side every 0.6 m, 30 s, then held): with the paper's step
  limits (IV-B) the robot lags it (scenarios/sweeps/tracking.yaml raises them).
robot: icub
duration: 40.0
reference:
  kind: waypoints
  points:
    - {t: 0.0, x: 0.1, y: 0.0}
    - {t: 6.0, x: 0.7, y: 0.3}
    - {t: 12.0, x: 1.3, y: -0.3}
    - {t: 18.0, x: 1.9, y: 0.3}
    - {t: 24.0, x: 2.5, y: -0.3}
    - {t: 30.0, x: 3.1, y: 0.0}
