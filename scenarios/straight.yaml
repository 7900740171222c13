name: straight
description: >
  The paper's first experiment (IV-A, Fig. 3): a fixed sequence of straight steps, 14 cm long, each lasting
  1.25 s of which 0.65 s in double support.
robot: icub
duration: 20.0
reference:
  kind: steps
  count: 10
  length: 0.14
  duration: 1.25
  double_support: 0.65
  turn: 0.0
planner:
  # The paper's IV-A sequence predates the IV-B step limits (robot defaults t_min 1.3 s, d_max 0.175 m): with
  # 14 cm between consecutive footholds each swing lands sqrt(0.14^2 + 0.14^2) = 0.198 m from the stance foot,
  # and a step lasts 1.25 s. The limits are raised for this walk only, as the experiment did.
  t_min: 1.25
  d_max: 0.2
