name: sensing_icub_torque
description: >
  Issue 17's seed study, torque control: iCub-like sensors, the floating-base estimator and a 10 ms delay on the
  torque mode's two paper scenarios (straight_torque, IV-C; turn_right, IV-B), 5 noise seeds each (plant.seed 0-4).
scenarios:
  straight_torque: ../straight_torque.yaml
  turn_right: ../turn_right.yaml
modes: [torque]
seeds: 5
set:
  plant.sensors: icub
  controller.state_estimation: estimated
  controller.delay: 10
