name: curved_steps_right
description: >
  Unseen walk (issue 17, sensing study): fixed 10 cm steps turning 8 degrees each to the right (curved_steps.yaml
  turns 5 degrees left with 8 cm steps).
robot: icub
duration: 22.0
reference:
  kind: steps
  count: 12
  length: 0.10
  duration: 1.3
  double_support: 0.65
  turn: -0.1396
