name: robustness_reduced
description: >
  The robustness matrix reduced to what a shared 2-core machine ran in about 15 minutes: the paper's IV-A
  straight walk, position and torque control, the main knobs at the icub value and (delay, floor friction,
  servo) twice it, joint friction and torque bandwidth at twice the icub value only, 2 seeds where randomness
  enters (robustness_matrix.yaml is the whole matrix).
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
scenarios:
  straight: ../straight.yaml
modes: [position, torque]
seeds: 2
metrics: [com_rms, foot_landing_error_max, commands_not_ok, self_collisions, t_fall, torque_clipped_ticks]
cases:
  - {knob: ideal, level: ideal, seeded: false}
  - {knob: sensor_noise, level: icub, set: {plant.sensors: icub, controller.delay: 0}}
  - {knob: delay_ms, level: 10, set: {controller.delay: 10}, seeded: false}
  - {knob: delay_ms, level: 20, set: {controller.delay: 20}, seeded: false}
  - {knob: joint_friction, level: 2x, set: {plant.params.friction_hip_pitch: 2.0, plant.params.friction_legs: 2.0, plant.params.friction_torso: 2.0, plant.params.friction_arms: 1.0}, seeded: false}
  - {knob: torque_bandwidth_hz, level: 15, set: {plant.params.torque_bandwidth: 15.0}, seeded: false, modes: [torque]}
  - {knob: torque_limits, level: icub, set: {plant.params.torque_limit_hip_pitch: 40.0, plant.params.torque_limit_legs: 40.0, plant.params.torque_limit_torso: 24.0, plant.params.torque_limit_arms: 12.0}, seeded: false, modes: [torque]}
  - {knob: mass_com_mismatch, level: 1x, set: {plant.params.mass_scale_sigma: 0.05, plant.params.com_offset_sigma: 0.005, plant.params.inertia_scale_sigma: 0.1}}
  - {knob: floor_friction, level: 0.6, set: {plant.params.floor_friction: 0.6}, seeded: false}
  - {knob: floor_friction, level: 0.2, set: {plant.params.floor_friction: 0.2}, seeded: false}
  - {knob: servo_kp_lag, level: 10000/2ms, set: {plant.params.servo_kp: 10000.0, plant.params.servo_lag: 0.002}, seeded: false, modes: [position]}
  - {knob: servo_kp_lag, level: 1000/2ms, set: {plant.params.servo_kp: 1000.0, plant.params.servo_lag: 0.002}, seeded: false, modes: [position]}
  - {knob: icub_all, level: icub, set: {plant.preset: icub, plant.sensors: icub, controller.delay: 0}}
