"""The closed loop above the plant (``wpgen/sim/``) and the controllers (``wpgen/control/``): the tick
(:mod:`wpgen.loop.closed_loop`), its log and metrics, the delay line, pushes, and the run folder around it (session)."""
