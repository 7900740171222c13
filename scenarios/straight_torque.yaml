name: straight_torque
description: >
  Joystick straight walk for the torque-controlled experiment (paper IV-C, Fig. 7-8): the minimum step time had to
  be raised to 3 s (the maximum stays 5 s) with the same maximum step length.
robot: icub
duration: 30.0
reference:
  kind: joystick
  keyframes:
    - {t: 0.0, x: 0.0, y: 0.0}
    - {t: 1.0, x: 1.0, y: 0.0}
    - {t: 20.0, x: 1.0, y: 0.0}
    - {t: 21.0, x: 0.0, y: 0.0}
planner:
  t_min: 3.0              # joystick_reach follows: v_max falls to 0.0315 m/s, and a full press still reaches it
