# Unitree G1 (29 DoF, g1_29dof_rev_1_0.urdf from the example-robot-data package) for wpgen.
# Every number carries its source or reason. Units: SI, angles in rad.
# Scaling from iCub: s = CoM height ratio 0.663 / 0.519 = 1.28 for lengths, sqrt(s) = 1.13 for times (dynamic similarity
# of the linear inverted pendulum: the same Froude number, so speeds scale with sqrt(s)).
name: g1
urdf:
  package: example-robot-data   # pip example-robot-data 6.0.0 (BSD-2-Clause wheel; G1 files BSD-3-Clause, Unitree)
  path: g1_description/urdf/g1_29dof_rev_1_0.urdf
  meshes: g1_description/meshes

frames:
  base: pelvis                  # URDF root link
  base_forward: +x              # the pelvis x axis points forwards (checked at load against the soles)
  # The URDF has no sole frame: the ankle roll link carries four contact spheres (radius 0.005 m, centres 0.03 m below
  # its origin), so the sole frame is the ankle roll link moved down to the spheres' bottom, 0.035 m, under the ankle
  # axis as iCub's and Talos' are. Added to the URDF text as a massless link on a fixed joint (wpgen/urdf_source.py).
  left_sole: {parent: left_ankle_roll_link, offset: [0.0, 0.0, -0.035]}
  right_sole: {parent: right_ankle_roll_link, offset: [0.0, 0.0, -0.035]}
  chest: torso_link             # the upper body, after waist yaw, roll and pitch
  # The four contact spheres of each foot (URDF collision primitives, Pinocchio names <link>_<k>), kept as spheres in
  # the MJCF (as MuJoCo Menagerie's g1.xml does): rear pair at x = -0.05, y = +-0.025; front pair at x = 0.12, y = +-0.03.
  left_foot_geoms: [left_ankle_roll_link_0, left_ankle_roll_link_1, left_ankle_roll_link_2, left_ankle_roll_link_3]
  right_foot_geoms: [right_ankle_roll_link_0, right_ankle_roll_link_1, right_ankle_roll_link_2, right_ankle_roll_link_3]

# 23 controlled joints, as iCub's: legs 2x6, waist 3 (yaw, roll, pitch), arms 2x4 (shoulder 3 + elbow). Locked at 0 rad:
# the wrists (3 per arm), as iCub's wrists are.
joints:
  - left_hip_pitch_joint
  - left_hip_roll_joint
  - left_hip_yaw_joint
  - left_knee_joint
  - left_ankle_pitch_joint
  - left_ankle_roll_joint
  - right_hip_pitch_joint
  - right_hip_roll_joint
  - right_hip_yaw_joint
  - right_knee_joint
  - right_ankle_pitch_joint
  - right_ankle_roll_joint
  - waist_yaw_joint
  - waist_roll_joint
  - waist_pitch_joint
  - left_shoulder_pitch_joint
  - left_shoulder_roll_joint
  - left_shoulder_yaw_joint
  - left_elbow_joint
  - right_shoulder_pitch_joint
  - right_shoulder_roll_joint
  - right_shoulder_yaw_joint
  - right_elbow_joint

# Sole rectangle in each sole frame [m]: the largest rectangle inside the four spheres' contact points (0.17 x 0.05 m;
# the rear pair is 0.05 m apart, the front 0.06 m, so y is the rear pair's). Recomputed from the URDF at load.
sole_rectangle:
  left:  {x_min: -0.05, x_max: 0.12, y_min: -0.025, y_max: 0.025}
  right: {x_min: -0.05, x_max: 0.12, y_min: -0.025, y_max: 0.025}

# Nominal standing posture. Legs: knees bent 0.70 rad (wpgen's choice) so that the CoM is 0.663 m above the soles, 0.95
# of its 0.703 m straight-leg height as iCub's 0.519 of 0.546; hip pitch -0.31 rad puts the CoM 3.5 cm ahead of the sole
# frames, over the rectangle's centre; ankle pitch = -(hip + knee) keeps the soles flat (the URDF's hip-roll and knee
# frames tilt by -+0.1749 rad and cancel). Arms: MuJoCo Menagerie's g1.xml "stand" keyframe (shoulder pitch 0.2, roll
# +-0.2, elbow 1.28: forearms down, clear of the hips).
nominal_posture:
  left_hip_pitch_joint: -0.31
  left_knee_joint: 0.70
  left_ankle_pitch_joint: -0.39
  right_hip_pitch_joint: -0.31
  right_knee_joint: 0.70
  right_ankle_pitch_joint: -0.39
  left_shoulder_pitch_joint: 0.2
  left_shoulder_roll_joint: 0.2
  left_elbow_joint: 1.28
  right_shoulder_pitch_joint: 0.2
  right_shoulder_roll_joint: -0.2
  right_elbow_joint: 1.28

# Joint drives (written into g1.xml and read by the torque controller). The URDF has no damping (0). Effort limits from
# the URDF: hip pitch/yaw and waist yaw 88, hip roll and knee 139, ankles and waist roll/pitch 35, arms 25 N m.
actuation:
  # Reflected rotor inertia [kg m^2]: MuJoCo Menagerie's g1.xml gives every joint armature 0.01 (the URDF has none).
  armature: 0.01
  # No URDF effort is a placeholder (the largest is 139 N m): the threshold is iCub's, never reached.
  effort_placeholder: 1000.0

# MuJoCo settings that differ from the defaults (wpgen/models/mjcf_settings.py, iCub's, each with its source).
# Foot friction stays at the default 1.0 (the floor's, the same for every robot; Menagerie's G1 uses 0.6, a generic
# floor): kept so that the three robots walk on one floor (not measured at 0.6).
mjcf:
  # The tracking camera at iCub's (1.0, -2.2, 0.3) m x s = 1.28: the same framing of a robot 1.28 times as tall.
  camera_offset: [1.3, -2.8, 0.4]

planner:
  t_min: 1.5                # iCub's 1.3 s x sqrt(s)
  t_max: 5.7                # iCub's 5 s x sqrt(s)
  horizon: 7.0              # planner horizon, > t_max as iCub's 6 s > 5 s
  d_max: 0.27               # forward reach sqrt(d_max^2 - w^2) = 0.129 m ~ iCub's 0.105 m x s (0.134)
  nominal_width: 0.237      # the soles are 0.237 m apart with the legs parallel (hip pitch joints at y = +-0.064, hip
                            # roll links 0.052 m further out)
  w_min: 0.20               # 0.85 x nominal as iCub's 0.12 / 0.14
  step_height: 0.025        # iCub's 0.02 m x s, rounded
  reference_offset: 0.13    # iCub's 0.1 m x s
  min_step_length: 0.065    # iCub's 0.05 m x s
  zmp_offset_x: 0.035       # the sole rectangle's centre, 3.5 cm ahead of the ankle
  last_switch_time: 0.9     # iCub's 0.8 s x sqrt(s)
mpc:
  com_height: 0.663         # CoM height of the nominal posture
  horizon_samples: 115      # 1.15 s = iCub's 1 s preview x sqrt(s): the same number of pendulum time constants
  # The whole-body ZMP passes stop this far inside the soles: iCub's 5 mm scaled by the soles' half-widths (0.025 / 0.036
  # m). Measured: a short walk reaches 3.9 mm after 3 passes, and a 4th pass falls back to -1.2 mm (0.005 is never met).
  momentum_margin: 0.0035
ik: {}                      # iCub's weights and tolerances (dimensionless ratios and accuracies, not robot sizes)
controller:
  # Position servo stiffness scaled with the gravity torque m g h the legs hold: (33.3 kg x 0.663 m) / (33.1 kg x 0.519 m)
  # = 1.3 x iCub's 10000 N m/rad.
  position_kp: 13000.0
  # Measured (issue 20): the feet rock on their spheres in position mode (tilt up to 30 mrad, the CoP on a sole edge half
  # the time): the servo's torque per rad is large against the tipping moment of the 5 cm wide sole (m g w / kp = 0.6
  # mrad, iCub's and Talos' 1.2). At 6500 (1.2 mrad) fixed 0.15 m steps in 0.7 s walk that fall at 13000, but the 30 s
  # walks land 7 mm off their footholds (3.4 mm here) with CoM RMS 1.9-2.0 mm (1.2-1.3): kept at 13000. Softer ankles
  # alone (per-joint servo gains) would be the next step; the plant has one kp for every joint.
  position_kv: 260.0        # kv / kp = 20 ms as iCub's 200 / 10000
  # The torque QP bounds each joint by min(URDF effort, torque_max); iCub's 50 N m (WBC's tau_max) would cap this robot's
  # legs far below their URDF efforts (measured on Talos: knees saturated at 50 N m, fell at 0.7 s). At the largest URDF
  # effort (hip roll's and knee's 139 N m) it leaves every URDF effort in force; no effort is a placeholder, so the MJCF is unchanged.
  torque_max: 139.0

# Joint groups of the plant's description (wpgen/sim/plant_params.py: per-group friction, armature, limits).
# leg_links and sole_meshes are not described yet (plant.self_collision and foot_geometry "sole" need them).
joint_groups:
  hip_pitch: [left_hip_pitch_joint, right_hip_pitch_joint]
  legs: [left_hip_roll_joint, left_hip_yaw_joint, left_knee_joint, left_ankle_pitch_joint, left_ankle_roll_joint,
         right_hip_roll_joint, right_hip_yaw_joint, right_knee_joint, right_ankle_pitch_joint, right_ankle_roll_joint]
  torso: [waist_yaw_joint, waist_roll_joint, waist_pitch_joint]
  arms: [left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint, left_elbow_joint,
         right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint, right_elbow_joint]

# Sensing: the ideal world (exact state, no delay). The iCub's default, plant.sensors icub, models the iCub's IMU
# and feet F/T sensors by their URDF frames (wpgen/robot_sensors.py), which this URDF does not have; so this robot's
# controllers run on MuJoCo's exact state (wpgen/params.py PlantParams).
plant:
  sensors: ideal
