"""The unicycle footstep planner (paper II-B, III-A): footholds, phases, feet, load and ZMP reference.

``plan_walk`` runs the receding-horizon planner over a scenario; ``initial_state``, ``replan``
and ``merge_state`` are its steps, for a closed loop that corrects the feet with measurements.
"""

from wpgen.planner.receding import check_planner_params, merge_state, plan_walk
from wpgen.planner.segment import MergeState, Replan, initial_state, replan
from wpgen.planner.types import PHASES, ContactSchedule, Foothold, PlanSegment, WalkPlan

__all__ = [
    "ContactSchedule",
    "Foothold",
    "MergeState",
    "PHASES",
    "PlanSegment",
    "Replan",
    "WalkPlan",
    "check_planner_params",
    "initial_state",
    "merge_state",
    "plan_walk",
    "replan",
]
