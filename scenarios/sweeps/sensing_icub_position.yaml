name: sensing_icub_position
description: >
  Issue 17's seed study, position control: iCub-like sensors (plant.sensors icub), the floating-base estimator
  (controller.state_estimation estimated) and a 10 ms measurement-to-actuation delay, on the 7 public scenarios
  then the unseen walks of scenarios/unseen/ (turns both ways, stop and go, fixed curved steps, a 2-minute walk),
  5 noise seeds each. est_* metrics are the estimator's errors against MuJoCo's ground truth.
base: ../straight.yaml
modes: [position]
set:
  plant.sensors: icub
  controller.state_estimation: estimated
  controller.delay: 10
vary:
  base:
    - ../straight.yaml
    - ../turn_right.yaml
    - ../straight_torque.yaml
    - ../brisk_straight.yaml
    - ../curved_steps.yaml
    - ../joystick_ramp.yaml
    - ../turn_left_waypoints.yaml
    - ../unseen/turn_left.yaml
    - ../unseen/turns_both_ways.yaml
    - ../unseen/stop_and_go.yaml
    - ../unseen/curved_steps_right.yaml
    - ../unseen/long_walk.yaml
  plant.seed: [0, 1, 2, 3, 4]
