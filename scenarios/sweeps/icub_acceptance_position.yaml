name: icub_acceptance_position
description: >
  Issue 18's acceptance, position control: the full icub world (plant.preset icub: joint friction, rotor inertia,
  torque limits, drawn link mismatch, floor friction, sole, leg self-collision; plant.sensors icub with the
  floating-base estimator; a 10 ms delay) on the 7 public scenarios, 10 seeds each (plant.seed 0-9 draws both the
  plant's mismatch and the sensor noise). Goal 0 falls, acceptance >= 9 of 10 seeds each; 0 self-collisions.
scenarios:
  straight: ../straight.yaml
  turn_right: ../turn_right.yaml
  straight_torque: ../straight_torque.yaml
  brisk_straight: ../brisk_straight.yaml
  curved_steps: ../curved_steps.yaml
  joystick_ramp: ../joystick_ramp.yaml
  turn_left_waypoints: ../turn_left_waypoints.yaml
modes: [position]
seeds: 10
metrics: [com_rms, foot_landing_error_max, commands_not_ok, self_collisions, t_fall]
set:
  plant.preset: icub
  plant.sensors: icub
  controller.state_estimation: estimated
  controller.delay: 10
