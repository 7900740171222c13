name: sensing_icub_torque_public
description: >
  Issue 17's default rule: torque control on every public scenario under iCub-like sensing, the floating-base
  estimator and a 10 ms delay (noise seed 0); ideal sensing on the same walks beside it.
scenarios:
  brisk_straight: ../brisk_straight.yaml
  curved_steps: ../curved_steps.yaml
  joystick_ramp: ../joystick_ramp.yaml
  straight: ../straight.yaml
  straight_torque: ../straight_torque.yaml
  turn_left_waypoints: ../turn_left_waypoints.yaml
  turn_right: ../turn_right.yaml
modes: [torque]
cases:
  - {knob: sensing, level: ideal, seeded: false}
  - {knob: sensing, level: icub, set: {plant.sensors: icub, controller.state_estimation: estimated, controller.delay: 10}}
seeds: 1
metrics: [com_rms, foot_landing_error_max, commands_not_ok, t_fall, est_base_drift_per_m, est_com_rms]
