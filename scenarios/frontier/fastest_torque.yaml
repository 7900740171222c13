name: fastest_torque
description: >
  The fastest steady straight walk found in torque control by scenarios/sweeps/speed_torque.yaml (README
  "Sweeps"): 0.21 m steps in 0.5 s with 0.2 s of double support, 0.40 m/s, CoM RMS 1.8 mm (simulate with
  --mode torque; position control falls on 0.5 s steps). 0.24 m steps in 0.5 s put the CoM out of the IK's reach.
robot: icub
duration: 16.0
reference: {kind: steps, count: 14, length: 0.21, duration: 0.5, double_support: 0.2, turn: 0.0}
planner:
  # 0.5 s steps and sqrt(0.21^2 + 0.14^2) = 0.252 m from the stance foot: beyond the IV-B limits, raised for this walk.
  t_min: 0.5
  d_max: 0.3
