# iCub (iCubGazeboV2_5 from the icub-models package) for wpgen.
# Every number carries its source. Units: SI, angles in rad.
name: icub
urdf:
  package: icub_models          # python package that ships the URDF and meshes (CC BY-SA 4.0)
  model: iCubGazeboV2_5         # icub_models.get_model_file(model)

frames:
  base: root_link               # URDF root link
  base_forward: -x              # root_link's x axis points backwards: the robot faces -x of its base (checked at load)
  left_sole: l_sole
  right_sole: r_sole
  chest: chest
  # URDF collision boxes of the feet: the sole rectangles below are taken from them
  left_foot_box: l_foot_0
  right_foot_box: r_foot_0

# The 23 joints the paper controls: legs 2x6, torso 3, arms 2x4. Every other URDF joint is locked at 0 rad.
joints:
  - l_hip_pitch
  - l_hip_roll
  - l_hip_yaw
  - l_knee
  - l_ankle_pitch
  - l_ankle_roll
  - r_hip_pitch
  - r_hip_roll
  - r_hip_yaw
  - r_knee
  - r_ankle_pitch
  - r_ankle_roll
  - torso_pitch
  - torso_roll
  - torso_yaw
  - l_shoulder_pitch
  - l_shoulder_roll
  - l_shoulder_yaw
  - l_elbow
  - r_shoulder_pitch
  - r_shoulder_roll
  - r_shoulder_yaw
  - r_elbow

# Sole rectangle in each sole frame [m], from the URDF collision boxes l_foot_0 / r_foot_0
# (half sides 0.08 x 0.036, centre 0.0265 ahead of the sole origin, 0.005 outwards).
# Regenerated and checked against the URDF by `wpgen models build` and tests/test_robot.py.
sole_rectangle:
  left:  {x_min: -0.0535, x_max: 0.1065, y_min: -0.031, y_max: 0.041}
  right: {x_min: -0.0535, x_max: 0.1065, y_min: -0.041, y_max: 0.031}

# Nominal standing posture. Legs: the knee and ankle angles of the paper-era IK regularisation posture
# (walkingV2Coordinator.ini [IK] jointRegularization: knees -45.2 deg, ankles -26.5 deg), with the hip pitch
# chosen so that the sole is flat (hip = ankle - knee). Arms: slightly forward and away from the body so that
# they clear the torso and hips. With this posture the CoM is 0.519 m above the soles and 2.7 cm ahead of the
# sole frames, i.e. over the centre of the sole rectangles (2.65 cm): mpc.com_height = 0.52 m keeps the knees
# bent by about 45 deg while walking (far from the straight-knee singularity of the 0.546 m straight-leg CoM).
nominal_posture:
  l_hip_pitch: 0.327
  l_knee: -0.789
  l_ankle_pitch: -0.462
  r_hip_pitch: 0.327
  r_knee: -0.789
  r_ankle_pitch: -0.462
  l_shoulder_pitch: -0.15
  l_shoulder_roll: 0.4
  l_elbow: 0.6
  r_shoulder_pitch: -0.15
  r_shoulder_roll: 0.4
  r_elbow: 0.6

# Joint drives: what `wpgen models build` writes into icub.xml and what the torque controller assumes, from this one
# description (the controller never reads them back from the simulator, whose plant may differ on purpose).
# Damping comes from the URDF (<dynamics damping="1"/>, 1.0 N m s/rad), effort limits from the URDF too.
actuation:
  # Reflected rotor inertia added to every controlled joint [kg m^2]. iCub's joints have ~100:1 harmonic drives whose
  # input-side inertia is 0.054e-4 kg m^2 (robotology/whole-body-controllers#49), with the motor rotor of the same
  # order: n^2 J ~ 0.05-0.1 kg m^2. The lower value; any non-zero value removes the jitter of light links (mujoco#1904).
  armature: 0.05
  # URDF efforts at or above this [N m] are placeholders (arms, torso and head say 50000) and are replaced by
  # controller.torque_max (50 N m); the legs' URDF efforts (55.5 N m hip pitch, 37 N m the others) are kept.
  effort_placeholder: 1000.0

# The plant's own description (wpgen/sim/plant_model.py, parameters in wpgen/sim/plant_params.py): what the
# simulated robot is made of beyond the controllers' model. Joint groups share drive values (armature, friction,
# torque limits): the hip pitch joints have 150:1 drives, the other leg joints 100:1 (research/realism.md).
joint_groups:
  hip_pitch: [l_hip_pitch, r_hip_pitch]
  legs: [l_hip_roll, l_hip_yaw, l_knee, l_ankle_pitch, l_ankle_roll, r_hip_roll, r_hip_yaw, r_knee, r_ankle_pitch,
         r_ankle_roll]
  torso: [torso_pitch, torso_roll, torso_yaw]
  arms: [l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow, r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw,
         r_elbow]
# The moving links below the hip yaw (thighs, shanks, feet): with plant.self_collision each leg's collide with the
# other leg's, not with their own (a swing leg cannot pass through the stance leg).
leg_links:
  left: [l_upper_leg, l_lower_leg, l_ankle_1, l_ankle_2]
  right: [r_upper_leg, r_lower_leg, r_ankle_1, r_ankle_2]
# The visual sole meshes: plant.foot_geometry "sole" widens each foot box to their extent (0.199 x 0.098 m).
sole_meshes:
  left: sim_sea_2-5_l_sole_prt-binary
  right: sim_sea_2-5_r_sole_prt-binary

# Stage defaults: iCub's values, each with its source, are the defaults of wpgen/params.py (one source; the README's
# parameter table lists them). A section here overrides them for this robot; iCub needs no override.
planner: {}
mpc: {}
ik: {}

controller: {}  # defaults and their sources: wpgen/params.py ControllerParams
# sensing: wpgen/params.py PlantParams (sensors icub by default: with it the estimator and a 10 ms delay; seed);
# per-field sensor values in plant.sensor_params
# (wpgen/sim/sensor_params.py SensorParams, whose defaults are the icub preset)
plant: {}
