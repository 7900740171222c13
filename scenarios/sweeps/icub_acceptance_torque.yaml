name: icub_acceptance_torque
description: >
  Issue 18's acceptance, torque control: the full icub world (plant.preset icub, plant.sensors icub with the
  floating-base estimator, a 10 ms delay) on the torque mode's paper scenarios (straight_torque, turn_right), 10
  seeds each. Goal 0 falls, acceptance >= 9 of 10 seeds each; 0 self-collisions.
scenarios:
  straight_torque: ../straight_torque.yaml
  turn_right: ../turn_right.yaml
modes: [torque]
seeds: 10
metrics: [com_rms, foot_landing_error_max, commands_not_ok, self_collisions, t_fall, torque_clipped_ticks]
set:
  plant.preset: icub
  plant.sensors: icub
  controller.state_estimation: estimated
  controller.delay: 10
