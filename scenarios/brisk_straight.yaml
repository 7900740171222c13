name: brisk_straight
description: >
  Straight fixed steps at 0.30 m/s (0.21 m in 0.7 s, 0.2 s of double support), the fastest walk whose plan keeps the
  whole-body ZMP inside the soles (momentum correction, README "Whole-body ZMP") and that position control walks
  without falling; the plain table-cart plan's whole-body ZMP leaves the sole by 18 mm and falls at 7.0 s.
robot: icub
duration: 14.0
reference: {kind: steps, count: 14, length: 0.21, duration: 0.7, double_support: 0.2, turn: 0.0}
planner:
  # 0.7 s steps and sqrt(0.21^2 + 0.14^2) = 0.252 m from the stance foot: beyond the IV-B limits, raised for this walk.
  t_min: 0.7
  d_max: 0.26
