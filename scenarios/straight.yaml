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
