name: turn_left_waypoints
description: Follow a world-frame path for F* that goes ahead and then bends to the left (reference kind waypoints).
robot: icub
duration: 40.0
reference:
  kind: waypoints
  points:
    - {t: 0.0, x: 0.1, y: 0.0}
    - {t: 12.0, x: 0.8, y: 0.0}
    - {t: 28.0, x: 1.4, y: 0.6}
