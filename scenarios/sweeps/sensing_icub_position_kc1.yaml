name: sensing_icub_position_kc1
description: >
  Issue 17's seed study, position control: iCub-like sensors (plant.sensors icub), the floating-base estimator
  (controller.state_estimation estimated) and a 10 ms measurement-to-actuation delay, on the 7 public scenarios
  then the unseen walks of scenarios/unseen/ (turns both ways, stop and go, fixed curved steps, a 2-minute walk),
  5 noise seeds each (seeds: plant.seed 0-4). est_* metrics are the estimator's errors against MuJoCo's ground truth.
  This copy of sensing_icub_position.yaml adds a proportional CoM correction to the robot's loop
  (controller.estimated_feedback_kc 1, default 0): README "Ideal vs iCub-like sensing", seed study.
scenarios:
  straight: ../straight.yaml
  turn_right: ../turn_right.yaml
  straight_torque: ../straight_torque.yaml
  brisk_straight: ../brisk_straight.yaml
  curved_steps: ../curved_steps.yaml
  joystick_ramp: ../joystick_ramp.yaml
  turn_left_waypoints: ../turn_left_waypoints.yaml
  turn_left: ../unseen/turn_left.yaml
  turns_both_ways: ../unseen/turns_both_ways.yaml
  stop_and_go: ../unseen/stop_and_go.yaml
  curved_steps_right: ../unseen/curved_steps_right.yaml
  long_walk: ../unseen/long_walk.yaml
modes: [position]
seeds: 5
set:
  plant.sensors: icub
  controller.state_estimation: estimated
  controller.delay: 10
  controller.estimated_feedback_kc: 1.0
