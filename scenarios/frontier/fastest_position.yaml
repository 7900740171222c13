name: fastest_position
description: >
  The fastest steady straight walk found in position control by scenarios/sweeps/speed_position.yaml
  (README "Sweeps"): 0.24 m steps in 0.6 s with 0.15 s of double support, 0.38 m/s, CoM RMS 1.0 mm. Its
  neighbours show what limits it: 0.27 m steps put the CoM out of the IK's reach, 0.5 s steps fall, and so does
  0.2 s of double support at this length.
robot: icub
duration: 16.0
reference: {kind: steps, count: 14, length: 0.24, duration: 0.6, double_support: 0.15, turn: 0.0}
planner:
  # 0.6 s steps and sqrt(0.24^2 + 0.14^2) = 0.278 m from the stance foot: beyond the IV-B limits, raised for this walk.
  t_min: 0.5
  d_max: 0.32
