name: timing_torque
description: >
  Timing sensitivity of torque control: CoM RMS, landing error and real-time factor over the MuJoCo physics
  timestep from 2 kHz to 200 Hz (1 kHz is the default; the control period stays 10 ms) on the paper's IV-A steps (straight.yaml).
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
base: ../straight.yaml
modes: [torque]
vary:
  controller.physics_timestep: [0.0005, 0.001, 0.002, 0.005]
metrics: [com_rms, com_max, foot_landing_error_max, foot_landing_yaw_error_max, cop_zmp_rms, real_time_factor, t_fall]
