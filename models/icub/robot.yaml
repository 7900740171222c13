# iCub (iCubGazeboV2_5 from the icub-models package) for wpgen.
# Every number carries its source. Units: SI, angles in rad.
name: icub
urdf:
  package: icub_models          # python package that ships the URDF and meshes (CC BY-SA 4.0)
  model: iCubGazeboV2_5         # icub_models.get_model_file(model)

frames:
  base: root_link               # URDF root link; its x axis points backwards (the robot faces -x of its base)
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

# Stage defaults: iCub's values, each with its source, are the defaults of wpgen/params.py (one source; the README's
# parameter table lists them). A section here overrides them for this robot; iCub needs no override.
planner: {}
mpc: {}
ik: {}

controller:
  position_kp: 10000.0    # [N m/rad] measured (research/mujoco_walking.md, wpgen simulate): at kp 1000 the stance joints sag ~20 mrad under load and straight.yaml falls at 4.1 s; 10000 walks every public scenario
  position_kv: 200.0      # [N m s/rad] with kp 10000: servo lag kv/kp = 20 ms, well damped
  feedback: ik            # position-mode CoM loop (wpgen/control/feedback.py): the IK-level correction; the MPC reset runs away with servos
  feedback_kc: 3.0        # [-] measured: kc alone (1-2) drives the IK target out of reach at 6-8 s; with kd it tracks to ~0.5 mm
  feedback_kd: 0.1        # [s]
  feedback_ki: 2.0        # [1/s]
  feedback_max_correction: 0.02  # [m] unclamped, a push makes the target jump more than the joint speed limits follow
  feedback_blend: 0.05    # [-] mpc-blend: 0.2 and 0.5 run away within 2 s; 0.05 is the largest share that walks
  physics_timestep: 0.001 # [s] 1 kHz, iCub's joint loop; 2 ms is ~1.6x faster and costs ~1 mm of CoM accuracy
  settle_time: 0.5        # [s] standing on the initial configuration before the clock starts
  com_kp: [60.0, 70.0, 70.0]                          # WBC Kp_CoM
  feet_kp: [75.0, 75.0, 100.0, 500.0, 500.0, 500.0]   # WBC Kp_feet
  torso_weight: 0.1       # WBC w_rot
  torque_weight: 0.1      # WBC w_tau
  force_weight: 0.01      # WBC w_fL = w_fR
  friction: 0.3333        # WBC mu = 1/3
  torsional_friction: 0.01333  # WBC 1/75
  fz_min: 10.0            # WBC f_z,min
  torque_max: 50.0        # WBC tau_max
  # Torque QP (wpgen/control/torque_qp.py). Measured with wpgen.control.bench_torque.play_run on
  # straight.yaml (QP at 100 Hz, physics 1 kHz): CoM RMS 0.15 mm, landing 0.58 mm mean, no fallback.
  torque_com_kp: 150.0    # [1/s^2] research/mujoco_walking.md: CoM gain ~150 walked (40 gave 7 mm on turn_right)
  torque_com_kd: 24.5     # [1/s] 2 sqrt(kp), critically damped
  torque_feet_kp: [1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0]  # [1/s^2] swing; measured: landing 0.58 mm (WBC's 75-500: 1.21 mm)
  torque_feet_kd: [63.2, 63.2, 63.2, 63.2, 63.2, 63.2]  # [1/s] 2 sqrt(kp)
  torque_contact_kp: 10.0  # [1/s^2] foot in contact: rigid (zero acceleration) plus this small PD to the plan
  torque_contact_kd: 6.3   # [1/s]
  torque_torso_kp: 100.0   # [1/s^2] chest SO(3) PD (wpgen choice)
  torque_torso_kd: 20.0    # [1/s]
  torque_posture_kp: 100.0  # [1/s^2] postural PD towards the IK posture (wpgen choice)
  torque_posture_kd: 20.0  # [1/s]
  torque_posture_weight: 1.0  # the paper's unit weight of the postural term (eq. 28)
  torque_relaxed_weight: 1000.0  # a foot task whose planned contact and measured force disagree, in the cost
  torque_touchdown_depth: 0.002  # [m] research/mujoco_walking.md: land aiming 2 mm below the floor
  torque_cop_margin: 0.01  # [m] research/mujoco_walking.md minimal QP: CoP in the sole shrunk by 1 cm
