name: push_campaign
description: >
  Issue 19's random-push campaign: 50 chest pushes of 0.1 s drawn once (seed 0) at random times (2-12 s),
  horizontal directions and magnitudes (0-100 N), each during the paper's straight steps (IV-A) and its turning
  joystick walk (IV-B): 100 pushes per mode, with the step adjustment off (today), on, and on with recovery steps
  allowed faster (0.6 s) and longer (0.3 m) than the gait's eq. 16-17 limits, and on over two swings with the double
  support between them cut to 0.1 s (recovery steps of 0.4 s and 0.3 m); a push is survived when the robot has not
  fallen 2.5 s later.
set:
  plant.sensors: ideal   # the ideal world (exact state, no delay), as measured before the iCub's default became icub
scenarios:
  straight: ../straight.yaml
  turn_right: ../turn_right.yaml
modes: [position, torque]
cases:
  - {knob: step_adjustment, level: "off", set: {planner.step_adjustment: false}, seeded: false}
  - {knob: step_adjustment, level: "on", set: {planner.step_adjustment: true}, seeded: false}
  - {knob: step_adjustment, level: "on_relaxed", seeded: false,
     set: {planner.step_adjustment: true, planner.step_adjustment_t_min: 0.6, planner.step_adjustment_d_max: 0.3}}
  - {knob: step_adjustment, level: "on_two_steps", seeded: false,
     set: {planner.step_adjustment: true, planner.step_adjustment_steps: 2, planner.step_adjustment_double_support: 0.1,
           planner.step_adjustment_t_min: 0.4, planner.step_adjustment_d_max: 0.3}}
random_pushes: {count: 50, seed: 0, t: [2.0, 12.0], force: [0.0, 100.0], direction: [-180.0, 180.0], duration: 0.1,
                body: chest}
stop_after_push: 2.5
metrics: [com_max, t_fall, commands_not_ok]
