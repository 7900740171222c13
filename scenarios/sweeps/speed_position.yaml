name: speed_position
description: >
  Walking speed frontier in position control: fixed straight steps around brisk_straight (0.21 m in 0.7 s),
  varying the step duration, the double support and the step length, with the step limits raised (t_min 0.5 s,
  d_max 0.32 m). A variant counts when it walks the whole way without falling and CoM RMS <= 1 cm.
base: ../brisk_straight.yaml
modes: [position]
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
  duration: 16.0
  planner.t_min: 0.5
  planner.d_max: 0.32
vary:
  reference.duration: [0.5, 0.6, 0.7]
  reference.double_support: [0.15, 0.2]
  reference.length: [0.21, 0.24, 0.27]
metrics: [speed, com_rms, com_max, foot_landing_error_max, cop_zmp_rms, t_fall, real_time_factor]
require: {com_rms: {max: 0.01}}
