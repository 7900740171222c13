name: timing_qp_torque
description: >
  Timing sensitivity of torque control over the QP rate: the stack-of-tasks QP solved every 10 ms (the paper's
  100 Hz), 5, 2 and 1 ms on the measured state, the MPC and the references at 10 ms, physics at 1 kHz, on the
  paper's IV-A steps (straight.yaml).
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
base: ../straight.yaml
modes: [torque]
vary:
  controller.torque_qp_period: [0.01, 0.005, 0.002, 0.001]
metrics: [com_rms, com_max, foot_landing_error_max, foot_landing_yaw_error_max, cop_zmp_rms, real_time_factor, t_fall]
