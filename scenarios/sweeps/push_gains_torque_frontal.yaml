name: push_gains_torque_frontal
description: >
  Push robustness over the torque QP's CoM stiffness: the largest frontal (+x, from behind) chest push of 0.1 s survived on
  the paper's IV-A steps (straight.yaml) in torque control with controller.torque_com_kp 60 and 400 1/s^2 (the
  default 150 is push_frontal.yaml), the damping held at 24.5 1/s; mid single (3.62 s) and mid double support
  (4.25 s); bisection to 10 N between 0 and 300 N, each trial simulated until 2.5 s after the push.
base: ../straight.yaml
modes: [torque]
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
  pushes: [{t: 3.62, body: chest, force: [0.0, 0.0, 0.0], duration: 0.1}]
vary:
  controller.torque_com_kp: [60, 400]
  pushes[0].t: [3.62, 4.25]
search: {kind: bisect, parameter: "pushes[0].force[0]", low: 0, high: 300, tolerance: 10}
stop_after_push: 2.5
metrics: [com_max, t_fall]
