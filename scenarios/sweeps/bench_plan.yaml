name: bench_plan
description: >
  Benchmark of the sweep machinery: 16 plan-only variants of the paper's IV-A steps (step length x double
  support); run with --workers 1 and --workers 2 to measure the parallel speed-up.
base: ../straight.yaml
modes: [plan]
vary:
  reference.length: [0.08, 0.1, 0.12, 0.14]
  reference.double_support: [0.35, 0.45, 0.55, 0.65]
