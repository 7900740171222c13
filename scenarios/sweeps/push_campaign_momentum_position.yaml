name: push_campaign_momentum_position
description: >
  Issue 19's random-push campaign (the same 50 pushes as push_campaign.yaml, during straight and turn_right) in
  position control with the step adjustment on (push_campaign.yaml's "on" case) and the momentum DCM
  (planner.step_adjustment_momentum: the DCM the adjustment compares and captures counts the centroidal angular
  momentum, wpgen/planner/momentum_dcm.py), in the ideal world (plant.sensors named); a push is survived when the
  robot has neither fallen nor got lost 2.5 s later.
scenarios:
  straight: ../straight.yaml
  turn_right: ../turn_right.yaml
modes: [position]
cases:
  - {knob: step_adjustment, level: "on_momentum", seeded: false,
     set: {planner.step_adjustment: true, planner.step_adjustment_momentum: true, plant.sensors: ideal}}
random_pushes: {count: 50, seed: 0, t: [2.0, 12.0], force: [0.0, 100.0], direction: [-180.0, 180.0], duration: 0.1,
                body: chest}
stop_after_push: 2.5
metrics: [com_max, t_fall, commands_not_ok]
