name: speed_frontier_talos
description: >
  Talos' walking speed frontier in both modes (issue 20), the iCub's speed_position.yaml / speed_torque.yaml scaled
  to Talos (lengths x s = 1.69, times x sqrt(s) = 1.30, the CoM height ratio 0.877 / 0.519): fixed straight steps
  from 0.2 m (TSID's Talos walk: 0.2 m every 1.2 s) to 0.35 m in 0.8-1.2 s with 0.25 s of double support (iCub's 0.2 s
  x 1.30), the step limits raised as the iCub's (t_min 0.65 s = 0.5 s x 1.30; d_max 0.42 m, beyond
  sqrt(0.35^2 + 0.17^2) = 0.39 m). A variant counts when it walks the whole way without falling and CoM RMS <= 1 cm.
base: ../robots/talos_straight.yaml
modes: [position, torque]
set:
  duration: 16.5
  reference: {kind: steps, count: 10, length: 0.2, duration: 1.2, double_support: 0.25, turn: 0.0}
  planner.t_min: 0.65
  planner.d_max: 0.42
vary:
  reference.duration: [0.8, 1.0, 1.2]
  reference.length: [0.2, 0.25, 0.3, 0.35]
metrics: [speed, com_rms, com_max, foot_landing_error_max, cop_zmp_rms, t_fall, real_time_factor]
require: {com_rms: {max: 0.01}}
