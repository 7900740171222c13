name: speed_frontier_talos_fast
description: >
  Beyond speed_frontier_talos.yaml, where every variant walked (up to 0.35 m in 0.8 s, 0.40 m/s): 0.35-0.45 m steps
  (iCub's 0.21-0.27 m x 1.69) in 0.65-0.8 s (iCub's 0.5-0.6 s x 1.30), t_min lowered to 0.65 s and d_max raised to
  0.5 m (beyond sqrt(0.45^2 + 0.17^2) = 0.48 m). A variant counts when it walks the whole way without falling and
  CoM RMS <= 1 cm.
base: ../robots/talos_straight.yaml
modes: [position, torque]
set:
  duration: 14.0
  reference: {kind: steps, count: 10, length: 0.35, duration: 0.8, double_support: 0.25, turn: 0.0}
  planner.t_min: 0.65
  planner.d_max: 0.5
vary:
  reference.duration: [0.65, 0.8]
  reference.length: [0.35, 0.4, 0.45]
metrics: [speed, com_rms, com_max, foot_landing_error_max, cop_zmp_rms, t_fall, real_time_factor]
require: {com_rms: {max: 0.01}}
