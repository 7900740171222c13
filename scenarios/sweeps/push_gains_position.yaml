name: push_gains_position
description: >
  Push robustness over the position servo stiffness: the largest lateral (+y) chest push of 0.1 s survived on
  the paper's IV-A steps (straight.yaml) in position control with controller.position_kp 5000 and 20000 N m/rad
  (the default 10000 is push_lateral.yaml), kv held at 200 N m s/rad; mid single (3.62 s) and mid double
  support (4.25 s); bisection to 10 N between 0 and 300 N, each trial simulated until 2.5 s after the push.
base: ../straight.yaml
modes: [position]
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
  pushes: [{t: 3.62, body: chest, force: [0.0, 0.0, 0.0], duration: 0.1}]
vary:
  controller.position_kp: [5000, 20000]
  pushes[0].t: [3.62, 4.25]
search: {kind: bisect, parameter: "pushes[0].force[1]", low: 0, high: 300, tolerance: 10}
stop_after_push: 2.5
metrics: [com_max, t_fall]
