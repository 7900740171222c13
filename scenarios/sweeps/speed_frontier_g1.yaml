name: speed_frontier_g1
description: >
  The G1's walking speed frontier in both modes (issue 20), the iCub's speed_position.yaml / speed_torque.yaml scaled
  to the G1 (lengths x s = 1.28, times x sqrt(s) = 1.13, the CoM height ratio 0.663 / 0.519): fixed straight steps
  from 0.15 m to 0.3 m (iCub's 0.1-0.24 m x 1.28) in 0.6-0.8 s (iCub's 0.5-0.7 s x 1.13) with 0.2 s of double
  support, the step limits raised as the iCub's (t_min 0.55 s = 0.5 s x 1.13; d_max 0.4 m, beyond
  sqrt(0.3^2 + 0.237^2) = 0.38 m). A variant counts when it walks the whole way without falling and CoM RMS <= 1 cm.
base: ../robots/g1_straight.yaml
modes: [position, torque]
set:
  duration: 12.0
  reference: {kind: steps, count: 10, length: 0.15, duration: 0.8, double_support: 0.2, turn: 0.0}
  planner.t_min: 0.55
  planner.d_max: 0.4
vary:
  reference.duration: [0.6, 0.7, 0.8]
  reference.length: [0.15, 0.2, 0.25, 0.3]
metrics: [speed, com_rms, com_max, foot_landing_error_max, cop_zmp_rms, t_fall, real_time_factor]
require: {com_rms: {max: 0.01}}
