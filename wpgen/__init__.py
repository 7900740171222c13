"""wpgen: offline walking-pattern generation for humanoid robots.

Implements the three nested loops of Dafarra et al. 2018, "A Control
Architecture with Online Predictive Planning for Position and Torque
Controlled Walking of Humanoid Robots": a unicycle footstep planner, a ZMP
receding-horizon MPC followed by whole-body inverse kinematics, and playback
in MuJoCo under position or torque control.
"""

__version__ = "0.1.0"
