name: push_lateral
description: >
  Push robustness: the largest lateral (+y) chest push of 0.1 s survived while walking the paper's IV-A steps
  (straight.yaml), mid single support (t = 3.62 s) and mid double support (t = 4.25 s), position vs torque
  control; bisection to 10 N between 0 and 300 N, each trial simulated until 2.5 s after the push.
base: ../straight.yaml
modes: [position, torque]
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
  pushes: [{t: 3.62, body: chest, force: [0.0, 0.0, 0.0], duration: 0.1}]
vary:
  pushes[0].t: [3.62, 4.25]
search: {kind: bisect, parameter: "pushes[0].force[1]", low: 0, high: 300, tolerance: 10}
stop_after_push: 2.5
metrics: [com_max, t_fall]
