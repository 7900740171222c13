"""The closed loop over any plant (issue 17; today's loop is ``wpgen/sim/runner.py``). So far: the delay line."""
