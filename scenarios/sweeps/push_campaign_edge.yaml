name: push_campaign_edge
description: >
  Issue 19's random-push campaign (the same 50 pushes as push_campaign.yaml: 0.1 s on the chest, seed 0, 2-12 s,
  0-100 N, any horizontal direction, during straight and turn_right) in torque control with the step adjustment on,
  the whole sole during a recovery (planner.step_adjustment_sole_margin 0: the MPC's ZMP and the QP's CoP may reach
  the sole's edge) and the torque QP's joint-limit bounds (controller.torque_joint_limits, Del Prete 2018); a push is
  survived when the robot has neither fallen nor got lost 2.5 s later.
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
scenarios:
  straight: ../straight.yaml
  turn_right: ../turn_right.yaml
modes: [torque]
cases:
  - {knob: step_adjustment, level: "on_edge", seeded: false,
     set: {planner.step_adjustment: true, planner.step_adjustment_sole_margin: 0.0, controller.torque_joint_limits: true}}
random_pushes: {count: 50, seed: 0, t: [2.0, 12.0], force: [0.0, 100.0], direction: [-180.0, 180.0], duration: 0.1,
                body: chest}
stop_after_push: 2.5
metrics: [com_max, t_fall, commands_not_ok]
