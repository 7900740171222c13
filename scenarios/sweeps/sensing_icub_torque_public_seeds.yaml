name: sensing_icub_torque_public_seeds
description: >
  Issue 17's seed study, torque control on every public scenario: iCub-like sensors, the floating-base estimator and
  a 10 ms delay (the robot's loop: the torque QP's angular momentum task on, controller.estimated_torque_momentum_weight),
  5 noise seeds each (plant.seed 0-4).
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
