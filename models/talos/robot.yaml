# Talos (PAL Robotics; talos_reduced_box.urdf from the example-robot-data package) for wpgen.
# Every number carries its source or reason. Units: SI, angles in rad.
# Scaling from iCub: s = CoM height ratio 0.877 / 0.519 = 1.69 for lengths, sqrt(s) = 1.30 for times (dynamic similarity
# of the linear inverted pendulum: the same Froude number, so speeds scale with sqrt(s)).
name: talos
urdf:
  package: example-robot-data   # pip example-robot-data 6.0.0 (BSD-2-Clause wheel; Talos files Apache-2.0, PAL Robotics)
  # talos_reduced_box, not talos_reduced: the two differ only in the feet's collision geometry (diffed), where _box has
  # one 0.21 x 0.13 x 0.02 m box per foot instead of the ankle's mesh. A box gives the sole rectangle, the contact
  # depth and four-corner contacts exactly as iCub's foot box does; the mesh's convex hull would be the whole ankle.
  path: talos_data/robots/talos_reduced_box.urdf
  meshes: talos_data/meshes     # the MJCF names meshes relative to it (arm/, gripper/, head/, torso/, v2/)

frames:
  base: base_link               # URDF root link (the pelvis)
  base_forward: +x              # base_link's x axis points forwards (checked at load against the soles)
  left_sole: left_sole_link     # URDF frame 0.107 m below the ankle roll axis (leg_left_sole_fix_joint)
  right_sole: right_sole_link
  chest: torso_2_link           # the upper torso, after torso yaw (torso_1) and pitch (torso_2)
  # URDF foot collision boxes (0.21 x 0.13 x 0.02 m, centre 0.1 m below the ankle): the sole rectangles come from them
  left_foot_box: leg_left_6_link_0
  right_foot_box: leg_right_6_link_0

# 22 controlled joints: legs 2x6 (1 hip yaw, 2 hip roll, 3 hip pitch, 4 knee, 5 ankle pitch, 6 ankle roll), torso 2
# (yaw, pitch), arms 2x4 (shoulder 3 + elbow), as iCub's 23 (which has a third torso joint). Locked at 0 rad: the wrists
# (arm_*_5..7), the grippers and the head, as iCub's wrists and neck are.
joints:
  - leg_left_1_joint
  - leg_left_2_joint
  - leg_left_3_joint
  - leg_left_4_joint
  - leg_left_5_joint
  - leg_left_6_joint
  - leg_right_1_joint
  - leg_right_2_joint
  - leg_right_3_joint
  - leg_right_4_joint
  - leg_right_5_joint
  - leg_right_6_joint
  - torso_1_joint
  - torso_2_joint
  - arm_left_1_joint
  - arm_left_2_joint
  - arm_left_3_joint
  - arm_left_4_joint
  - arm_right_1_joint
  - arm_right_2_joint
  - arm_right_3_joint
  - arm_right_4_joint

# Sole rectangle in each sole frame [m], from the URDF foot boxes (half sides 0.105 x 0.065, centred under the ankle).
# Recomputed from the URDF at load (tests/test_robot.py checks these numbers).
sole_rectangle:
  left:  {x_min: -0.105, x_max: 0.105, y_min: -0.065, y_max: 0.065}
  right: {x_min: -0.105, x_max: 0.105, y_min: -0.065, y_max: 0.065}

# Nominal standing posture: PAL's "half_sitting" (example-robot-data talos.srdf group_state), the reference posture
# of Talos' walking stacks, with the ankle rolls at 0 instead of -0.001708 (a 1.7 mrad calibration offset that would tilt
# both soles). Hip pitch + ankle pitch = -knee: flat soles. With it the CoM is 0.877 m above the soles (0.928 m with
# straight legs: 0.945 of it, as iCub's 0.519 of 0.546) and 6 mm ahead of the sole frames (the rectangle's centre is 0).
nominal_posture:
  leg_left_3_joint: -0.411354
  leg_left_4_joint: 0.859395
  leg_left_5_joint: -0.448041
  leg_right_3_joint: -0.411354
  leg_right_4_joint: 0.859395
  leg_right_5_joint: -0.448041
  torso_2_joint: 0.006761
  arm_left_1_joint: 0.25847
  arm_left_2_joint: 0.173046
  arm_left_3_joint: -0.0002
  arm_left_4_joint: -0.525366
  arm_right_1_joint: -0.25847
  arm_right_2_joint: -0.173046
  arm_right_3_joint: 0.0002
  arm_right_4_joint: -0.525366

# Joint drives (written into talos.xml and read by the torque controller). Damping from the URDF: 0 on the legs, 1.0 N m
# s/rad on torso and arms. Effort limits from the URDF: hip yaw and ankle roll 100, hip roll/pitch and ankle pitch 160,
# knee 300, torso 78, shoulder 44.64 / 22.32 / 17.86, elbow 17.86 N m.
actuation:
  # Reflected rotor inertia [kg m^2]: talos.srdf rotor_params give every joint a rotor inertia of 1e-5 kg m^2 and a gear
  # ratio of 100 (Pinocchio's rotorInertia / rotorGearRatio): n^2 J = 1e4 * 1e-5 = 0.1.
  armature: 0.1
  # No URDF effort is a placeholder (the largest is the knee's 300 N m): the threshold is iCub's, never reached.
  effort_placeholder: 1000.0

# MuJoCo settings that differ from the defaults (wpgen/models/mjcf_settings.py, iCub's, each with its source).
mjcf:
  # The tracking camera at iCub's (1.0, -2.2, 0.3) m x s = 1.69: the same framing of a robot 1.69 times as tall.
  camera_offset: [1.7, -3.7, 0.5]

planner:
  t_min: 1.7                # iCub's 1.3 s x sqrt(s) (TSID's Talos walk steps every 1.2 s; we stay at iCub's pace)
  t_max: 6.5                # iCub's 5 s x sqrt(s)
  horizon: 8.0              # planner horizon, > t_max as iCub's 6 s > 5 s
  d_max: 0.25               # forward reach sqrt(d_max^2 - w^2) = 0.179 m = iCub's 0.105 m x s (TSID's Talos: 0.2 m steps)
  nominal_width: 0.17       # hip joints 0.17 m apart (leg_*_1_joint at y = +-0.085): the legs are parallel when standing
  w_min: 0.15               # 0.88 x nominal as iCub's 0.12 / 0.14; leaves 2 cm between the 0.13 m wide foot boxes
  step_height: 0.035        # iCub's 0.02 m x s, rounded
  reference_offset: 0.17    # iCub's 0.1 m x s
  min_step_length: 0.085    # iCub's 0.05 m x s
  zmp_offset_x: 0.0         # the sole rectangle's centre: the box is centred under the ankle
  last_switch_time: 1.0     # iCub's 0.8 s x sqrt(s), rounded
mpc:
  com_height: 0.877         # CoM height of the nominal posture (TSID's Talos walk: 0.88 m)
  horizon_samples: 130      # 1.3 s = iCub's 1 s preview x sqrt(s): the same number of pendulum time constants
ik: {}                      # iCub's weights and tolerances (dimensionless ratios and accuracies, not robot sizes)
controller:
  # Position servo stiffness scaled with the gravity torque m g h the legs hold: (90.3 kg x 0.877 m) / (33.1 kg x 0.519 m)
  # = 4.6 x iCub's 10000 N m/rad, so the stance joints sag as little as iCub's (standing: 1.2 mrad at 46000, 5.5 at 10000).
  position_kp: 46000.0
  position_kv: 920.0        # kv / kp = 20 ms as iCub's 200 / 10000
  # The torque QP bounds each joint by min(URDF effort, torque_max); iCub's 50 N m (WBC's tau_max) would cap this robot's
  # legs far below their URDF efforts (measured on Talos: knees saturated at 50 N m, fell at 0.7 s). At the largest URDF
  # effort (the knee's 300 N m) it leaves every URDF effort in force; no effort is a placeholder, so the MJCF is unchanged.
  torque_max: 300.0

# Joint groups of the plant's description (wpgen/sim/plant_params.py: per-group friction, armature, limits);
# leg_1..6 = hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll (talos_reduced.urdf). leg_links and
# sole_meshes are not described yet (plant.self_collision and foot_geometry "sole" need them).
joint_groups:
  hip_pitch: [leg_left_3_joint, leg_right_3_joint]
  legs: [leg_left_1_joint, leg_left_2_joint, leg_left_4_joint, leg_left_5_joint, leg_left_6_joint,
         leg_right_1_joint, leg_right_2_joint, leg_right_4_joint, leg_right_5_joint, leg_right_6_joint]
  torso: [torso_1_joint, torso_2_joint]
  arms: [arm_left_1_joint, arm_left_2_joint, arm_left_3_joint, arm_left_4_joint, arm_right_1_joint, arm_right_2_joint,
         arm_right_3_joint, arm_right_4_joint]

# Sensing: the ideal world (exact state, no delay). The iCub's default, plant.sensors icub, models the iCub's IMU
# and feet F/T sensors by their URDF frames (wpgen/robot_sensors.py), which this URDF does not have; so this robot's
# controllers run on MuJoCo's exact state (wpgen/params.py PlantParams).
plant:
  sensors: ideal
