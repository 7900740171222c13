name: tracking_zigzag
description: >
  Waypoint tracking with faster step limits: how far the unicycle's point F lags the drawn zigzag path F*
  (path_error_max), how long eq. 5 saturates, and whether the walk holds in position control.
base: ../tracking/zigzag.yaml
modes: [plan, position]
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
  planner.d_max: 0.2
vary:
  planner.t_min: [1.3, 1.0, 0.8, 0.6, 0.5]
  planner.theta_max: [0.17453, 0.35, 0.5]
metrics: [path_error_max, path_error_rms, saturated_share, speed, com_rms, foot_landing_error_max, t_fall]
