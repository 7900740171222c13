name: short_walk
description: The regression tests' scenario (tests/test_regress.py) - two 8 cm steps and the closing step, 6.5 s.
robot: icub
duration: 6.5
reference:
  kind: steps
  count: 2
  length: 0.08
  duration: 1.3
  double_support: 0.4
  turn: 0.0
