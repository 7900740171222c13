name: sensing_slip_gate_torque
description: >
  Issue 17: torque control on every public scenario under iCub-like sensing, the floating-base estimator and a 10 ms
  delay, 5 noise seeds each, with the estimator's yaw slip gate (controller.estimator.slip_yaw_gate 1 mrad +
  slip_yaw_walk 2 mrad/sqrt(s)); without it: the same file with the two keys removed.
scenarios:
  brisk_straight: ../brisk_straight.yaml
  curved_steps: ../curved_steps.yaml
  joystick_ramp: ../joystick_ramp.yaml
  straight: ../straight.yaml
  straight_torque: ../straight_torque.yaml
  turn_left_waypoints: ../turn_left_waypoints.yaml
  turn_right: ../turn_right.yaml
modes: [torque]
seeds: 5
set:
  plant.sensors: icub
  controller.state_estimation: estimated
  controller.delay: 10
  controller.estimator.slip_yaw_gate: 0.001
  controller.estimator.slip_yaw_walk: 0.002
