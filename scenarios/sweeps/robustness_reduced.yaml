name: robustness_reduced
description: >
  The robustness matrix reduced to what a shared 2-core machine ran in twenty minutes (about 165 s a run): the
  paper's IV-A straight walk, position and torque control, five deterministic knobs at twice the icub value and
  the full icub plant + sensors over 2 seeds (robustness_matrix.yaml is the whole matrix).
scenarios:
  straight: ../straight.yaml
modes: [position, torque]
seeds: 2
metrics: [com_rms, foot_landing_error_max, commands_not_ok, self_collisions, t_fall, torque_clipped_ticks]
cases:
  - {knob: ideal, level: ideal, seeded: false}
  - {knob: delay_ms, level: 20, set: {controller.delay: 20}, seeded: false}
  - {knob: joint_friction, level: 2x, set: {plant.params.friction_hip_pitch: 2.0, plant.params.friction_legs: 2.0, plant.params.friction_torso: 2.0, plant.params.friction_arms: 1.0}, seeded: false}
  - {knob: torque_bandwidth_hz, level: 15, set: {plant.params.torque_bandwidth: 15.0}, seeded: false, modes: [torque]}
  - {knob: floor_friction, level: 0.2, set: {plant.params.floor_friction: 0.2}, seeded: false}
  - {knob: servo_kp_lag, level: 1000/2ms, set: {plant.params.servo_kp: 1000.0, plant.params.servo_lag: 0.002}, seeded: false, modes: [position]}
  - {knob: icub_all, level: icub, set: {plant.preset: icub, plant.sensors: icub}}
