name: push_campaign_foot_damping
description: >
  push_campaign.yaml's 50 chest pushes of 0.1 s (seed 0, 2-12 s, 0-100 N, any horizontal direction) during straight
  and turn_right, position mode, with the foot damping on (controller.foot_damping, wpgen/control/foot_damping.py) and
  the step adjustment off and on; the foot damping off is push_campaign.yaml's position rows (its walks are
  byte-identical). Measured 2026-12-22 (one worker): survived 69 / 100 (off 68) without step adjustment, 60 / 100
  (off 61) with it.
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
scenarios:
  straight: ../straight.yaml
  turn_right: ../turn_right.yaml
modes: [position]
cases:
  - {knob: step_adjustment, level: "off", set: {planner.step_adjustment: false, controller.foot_damping: true},
     seeded: false}
  - {knob: step_adjustment, level: "on", set: {planner.step_adjustment: true, controller.foot_damping: true},
     seeded: false}
random_pushes: {count: 50, seed: 0, t: [2.0, 12.0], force: [0.0, 100.0], direction: [-180.0, 180.0], duration: 0.1,
                body: chest}
stop_after_push: 2.5
metrics: [com_max, t_fall, commands_not_ok]
