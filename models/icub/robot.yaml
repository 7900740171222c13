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

planner:
  t_min: 1.3              # paper IV-B (a step lasts between 1.3 s and 5.0 s)
  t_max: 5.0              # paper IV-B
  d_max: 0.175            # paper IV-B (swing foot lands within 0.175 m of the stance foot)
  theta_max: 0.17453      # 10 deg, walkingV2Unicycle.ini maxAngleVariation
  w_min: 0.12             # walkingV2Unicycle.ini minWidth
  k_t: 2.5                # walkingV2Unicycle.ini timeWeight
  k_x: 1.0                # walkingV2Unicycle.ini positionWeight
  nominal_width: 0.14     # walkingV2Unicycle.ini nominalWidth (iCub hip width 0.1403 m)
  step_height: 0.02       # walkingV2Unicycle.ini stepHeight
  switch_ratio: 0.5       # switchOverSwingRatio 1.0 -> DS share r/(1+r) = 50 %
  horizon: 6.0            # walkingV2Unicycle.ini plannerHorizon
  # joystick_reach is derived: v_max / unicycle_gain (0.0727 / 0.5 = 0.145 m), so a full press is always the fastest walk the limits allow
  unicycle_gain: 0.5      # wpgen: K of eq. 5, time constant 2 s ~ one step at full speed (the reference's 10 only suits its fixed goal far ahead)
  reference_offset: 0.1   # walkingV2Unicycle.ini referencePosition (0.1, 0)
  min_step_length: 0.05   # walkingV2Unicycle.ini minStepLength
  min_step_turn: 0.08727  # 5 deg, minAngleVariation
  v_max_factor: 0.9       # UFP saturation factors
  omega_max_factor: 0.7
  last_switch_time: 0.8   # lastStepSwitchTime
  swing_apex_ratio: 0.5   # footApexTime
  merge_point_ratio: 0.5  # UFP default mergePointRatio
  zmp_offset_x: 0.0265    # sole rectangle centre
  zmp_offset_y: 0.0
  rest_time: 1.5          # wpgen: standing still after a stop / before the end: ZMP settled, CoM at rest >= 0.5 s despite the 1 s MPC preview
  standing_replan_period: 0.5  # wpgen: while standing the reference is re-read every 0.5 s (the shortest step takes 1.3 s)
  steps_lead_in: 0.5      # wpgen, measured: a steps walk stands 0.5 s first; starting its first switch at t = 0 cannot be balanced with double supports <= 0.25 s

mpc:
  kind: mpc
  backend: auto
  horizon_samples: 100    # walkingV2MPC.ini: 100 samples of 0.01 s
  com_height: 0.52        # CoM height of the nominal posture (0.519 m), see above
  zmp_weight: 5.0e+4      # wpgen, measured: walkingV2MPC.ini ZMP_Weight 500 (with CoMJerk_Weight 1) lets the ZMP lag its reference by 1-2 cm and a walk of 1.18 s steps turning 7 deg diverges sideways (8 cm of slack); 5e4 tracks within 5-10 mm rms and no public or random walk needs slack
  jerk_weight: 1.0        # walkingV2MPC.ini CoMJerk_Weight
  zmp_margin: 0.01        # wpgen choice: 1 cm inside the physical sole
  slack_weight: 1.0e+7    # wpgen, measured: w_s [1/m^2] = 200 x zmp_weight; higher buys the polygon with jerk (an unreachable 0.3 s step then breaks the 5 mm table-cart check), lower lets walks use slack
  slack_linear_weight: 2.0e+5  # wpgen, measured: w_l [1/m], exact penalty (no slack while the edge multipliers of a sample, cost scaled by 1/(2 dt), sum below w_l/2): the largest sum is 1.9e4 on the public scenarios, 5.9e4 on a random walk of 1.18 s steps turning 7 deg

ik:
  backend: placo          # placo QP 0.03-0.05 ms vs 0.40 ms for Pinocchio + clarabel (wpgen/ik/whole_body.py)
  max_iterations: 10      # QP solves per sample; 1.0 on average with the constant-velocity warm start
  tolerance: 1.0e-5       # [m]/[rad] a sample stops iterating when every hard task is this close
  torso_weight: 1.0       # chest upright (soft); WC QP-IK also weighs its chest task above the regularisation
  posture_weight: 0.05    # regularisation toward nominal_posture (soft); chest stays within 2 deg of upright
  com_tolerance: 1.0e-3   # [m] issue 5 accuracy goal; beyond it the IK raises (target unreachable)
  foot_tolerance: 1.0e-3  # [m] issue 5
  yaw_tolerance: 0.01     # [rad] issue 5 (applied to the whole sole rotation error)

controller:
  position_kp: 1000.0     # [N m/rad] wpgen choice: standing error 9 mrad (300 leaves 33 mrad, still oscillating), models/icub/README.md
  position_kv: 30.0       # [N m s/rad] well damped at kp 1000
  com_kp: [60.0, 70.0, 70.0]                          # WBC Kp_CoM
  feet_kp: [75.0, 75.0, 100.0, 500.0, 500.0, 500.0]   # WBC Kp_feet
  torso_weight: 0.1       # WBC w_rot
  torque_weight: 0.1      # WBC w_tau
  force_weight: 0.01      # WBC w_fL = w_fR
  friction: 0.3333        # WBC mu = 1/3
  torsional_friction: 0.01333  # WBC 1/75
  fz_min: 10.0            # WBC f_z,min
  torque_max: 50.0        # WBC tau_max
