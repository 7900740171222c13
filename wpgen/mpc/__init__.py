"""ZMP receding-horizon MPC (paper II-C, III-B, eq. 7-11, 18-19) and the LQ preview baseline.

``track_zmp`` turns a :class:`~wpgen.planner.types.WalkPlan` into a
:class:`ComTrajectory` (``wpgen.bench.mpc`` times every QP backend on one walk).
"""

from wpgen.mpc.backends import available_backends
from wpgen.mpc.types import ComTrajectory
from wpgen.mpc.zmp_mpc import track_zmp

__all__ = ["ComTrajectory", "available_backends", "track_zmp"]
