name: robustness_matrix
description: >
  The robustness matrix (issue 18): each knob of the plant and the sensing alone, from ideal to twice the icub
  value, and the full icub plant + sensors, on the paper's scenarios (IV-A straight, IV-B turn_right, IV-C
  straight_torque) and a turning walk (turn_left_waypoints), position and torque control, 10 seeds where
  randomness enters (sensor noise, drawn link mismatch, torque gains; the other cases run seed 0 only). The cases
  are wpgen.sweep.robustness.robustness_cases() (a test keeps them the same); `wpgen report` of the sweep folder
  draws one heatmap per metric and the table of the largest level of each knob that walks every seed.
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
scenarios:
  straight: ../straight.yaml
  turn_right: ../turn_right.yaml
  straight_torque: ../straight_torque.yaml
  turn_left_waypoints: ../turn_left_waypoints.yaml
modes: [position, torque]
seeds: 10
metrics: [com_rms, foot_landing_error_max, commands_not_ok, self_collisions, t_fall, torque_clipped_ticks]
cases:
  - {knob: ideal, level: ideal, seeded: false}
  - {knob: sensor_noise, level: icub, set: {plant.sensors: icub, controller.delay: 0}}
  - {knob: sensor_noise, level: 2x, set: {plant.sensors: icub, controller.delay: 0, plant.sensor_params.encoder_noise: 0.0002, plant.sensor_params.joint_velocity_noise: 0.02, plant.sensor_params.joint_torque_noise: 1.0, plant.sensor_params.imu_orientation_offset: 0.0174532925, plant.sensor_params.imu_orientation_noise: 0.0034906585, plant.sensor_params.imu_yaw_offset: 0.6, plant.sensor_params.imu_yaw_drift: 0.002, plant.sensor_params.gyro_noise_density: 0.0034906585, plant.sensor_params.gyro_bias: 0.01, plant.sensor_params.gyro_bias_walk: 0.0002, plant.sensor_params.acc_noise_density: 0.004, plant.sensor_params.acc_bias: 0.04, plant.sensor_params.acc_bias_walk: 0.002, plant.sensor_params.ft_force_noise: 0.5, plant.sensor_params.ft_torque_noise: 0.01, plant.sensor_params.ft_force_offset: 4.0, plant.sensor_params.ft_torque_offset: 0.1}}
  - {knob: delay_ms, level: 10, set: {controller.delay: 10}, seeded: false}
  - {knob: delay_ms, level: 20, set: {controller.delay: 20}, seeded: false}
  - {knob: joint_friction, level: 1x, set: {plant.params.friction_hip_pitch: 1.0, plant.params.friction_legs: 1.0, plant.params.friction_torso: 1.0, plant.params.friction_arms: 0.5}, seeded: false}
  - {knob: joint_friction, level: 2x, set: {plant.params.friction_hip_pitch: 2.0, plant.params.friction_legs: 2.0, plant.params.friction_torso: 2.0, plant.params.friction_arms: 1.0}, seeded: false}
  - {knob: armature, level: 1x, set: {plant.params.armature_hip_pitch: 0.31, plant.params.armature_legs: 0.14, plant.params.armature_torso: 0.14, plant.params.armature_arms: 0.08}, seeded: false}
  - {knob: armature, level: 2x, set: {plant.params.armature_hip_pitch: 0.62, plant.params.armature_legs: 0.28, plant.params.armature_torso: 0.28, plant.params.armature_arms: 0.16}, seeded: false}
  - {knob: torque_bandwidth_hz, level: 60, set: {plant.params.torque_bandwidth: 60.0}, seeded: false, modes: [torque]}
  - {knob: torque_bandwidth_hz, level: 30, set: {plant.params.torque_bandwidth: 30.0}, seeded: false, modes: [torque]}
  - {knob: torque_bandwidth_hz, level: 15, set: {plant.params.torque_bandwidth: 15.0}, seeded: false, modes: [torque]}
  - {knob: torque_gain_error, level: 0.1, set: {plant.params.torque_gain_error: 0.1}, modes: [torque]}
  - {knob: torque_gain_error, level: 0.2, set: {plant.params.torque_gain_error: 0.2}, modes: [torque]}
  - {knob: torque_limits, level: icub, set: {plant.params.torque_limit_hip_pitch: 40.0, plant.params.torque_limit_legs: 40.0, plant.params.torque_limit_torso: 24.0, plant.params.torque_limit_arms: 12.0}, seeded: false, modes: [torque]}
  - {knob: mass_com_mismatch, level: 1x, set: {plant.params.mass_scale_sigma: 0.05, plant.params.com_offset_sigma: 0.005, plant.params.inertia_scale_sigma: 0.1}}
  - {knob: mass_com_mismatch, level: 2x, set: {plant.params.mass_scale_sigma: 0.1, plant.params.com_offset_sigma: 0.01, plant.params.inertia_scale_sigma: 0.2}}
  - {knob: inertia_preset, level: plausible, set: {plant.params.inertia_preset: plausible}, seeded: false}
  - {knob: floor_friction, level: 0.6, set: {plant.params.floor_friction: 0.6}, seeded: false}
  - {knob: floor_friction, level: 0.4, set: {plant.params.floor_friction: 0.4}, seeded: false}
  - {knob: floor_friction, level: 0.2, set: {plant.params.floor_friction: 0.2}, seeded: false}
  - {knob: foot_sole, level: sole, set: {plant.params.foot_geometry: sole}, seeded: false}
  - {knob: servo_kp_lag, level: 10000/2ms, set: {plant.params.servo_kp: 10000.0, plant.params.servo_lag: 0.002}, seeded: false, modes: [position]}
  - {knob: servo_kp_lag, level: 5000/2ms, set: {plant.params.servo_kp: 5000.0, plant.params.servo_lag: 0.002}, seeded: false, modes: [position]}
  - {knob: servo_kp_lag, level: 2000/2ms, set: {plant.params.servo_kp: 2000.0, plant.params.servo_lag: 0.002}, seeded: false, modes: [position]}
  - {knob: servo_kp_lag, level: 1000/2ms, set: {plant.params.servo_kp: 1000.0, plant.params.servo_lag: 0.002}, seeded: false, modes: [position]}
  - {knob: servo_kp_lag, level: 10000/4ms, set: {plant.params.servo_kp: 10000.0, plant.params.servo_lag: 0.004}, seeded: false, modes: [position]}
  - {knob: icub_plant, level: icub, set: {plant.preset: icub}}
  - {knob: icub_all, level: icub, set: {plant.preset: icub, plant.sensors: icub, controller.delay: 0}}
