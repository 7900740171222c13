name: robustness_reduced_turn
description: >
  The robustness matrix reduced further for the paper's IV-B turn_right walk (joystick, 30 s): ideal, the
  10 ms delay that topples position mode on straight, and the full icub plant + sensors over 2 seeds.
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
scenarios:
  turn_right: ../turn_right.yaml
modes: [position, torque]
seeds: 2
metrics: [com_rms, foot_landing_error_max, commands_not_ok, self_collisions, t_fall, torque_clipped_ticks]
cases:
  - {knob: ideal, level: ideal, seeded: false}
  - {knob: delay_ms, level: 10, set: {controller.delay: 10}, seeded: false}
  - {knob: icub_all, level: icub, set: {plant.preset: icub, plant.sensors: icub, controller.delay: 0}}
