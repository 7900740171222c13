name: speed_torque
description: >
  Walking speed frontier in torque control (stack-of-tasks QP): fixed straight steps from 0.1 m to 0.21 m and
  from 0.5 s to 0.7 s (0.2 s double support), step limits raised (t_min 0.5 s, d_max 0.3 m). A variant counts
  when it walks the whole way without falling and CoM RMS <= 1 cm.
base: ../brisk_straight.yaml
modes: [torque]
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
  duration: 16.0
  planner.t_min: 0.5
  planner.d_max: 0.3
vary:
  reference.duration: [0.5, 0.6, 0.7]
  reference.length: [0.1, 0.15, 0.21, 0.24]
metrics: [speed, com_rms, com_max, foot_landing_error_max, cop_zmp_rms, t_fall, real_time_factor]
require: {com_rms: {max: 0.01}}
