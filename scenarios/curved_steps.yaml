name: curved_steps
description: A fixed sequence of 8 cm steps turning 5 degrees each (reference kind steps, curved).
robot: icub
duration: 20.0
reference:
  kind: steps
  count: 10
  length: 0.08
  duration: 1.3
  double_support: 0.65
  turn: 0.0873
