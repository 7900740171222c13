"""Typed parameter objects, one per stage.

Each field is declared once, with :func:`param`: its default (iCub's, with the source
of the value), unit, description and admissible values. The scenario schema, the JSON
Schema, the README's parameter table and the validation all read them from here. A
robot may override defaults in ``models/<robot>/robot.yaml`` (iCub's sections are empty:
the defaults are its values); a scenario may override any field by name
(``planner: {t_min: 3.0}``). The object actually used is written to ``meta.json``.
Field names of :class:`PlannerParams` are the ones fixed by CONTRACT.md; the others
are wpgen extensions. Rules between fields live with their stage
(``wpgen/planner/rules.py``, ``wpgen/mpc/rules.py``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, TypeVar

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

from wpgen.errors import InputError

DT = 0.01
"""Control period of every stage [s] (100 Hz, paper III-B)."""

GRAVITY = 9.81
"""Gravity [m/s^2] along -z (CONTRACT.md)."""


def param(default: Any, unit: str, description: str, *, bounds: Bounds | None = None,
          choices: tuple[str, ...] | None = None) -> Any:
    """A parameter field: its default, unit, description (with its source) and admissible values, in one place.

    Args:
        default: The default (iCub's; a robot may override it in ``models/<robot>/robot.yaml``).
        unit: SI unit in brackets' notation without brackets ("s", "m", "rad", "1/m^2", "-" for none).
        description: What it is, the paper's equation, and where the value comes from.
        bounds: (lower, upper, lower inclusive); values outside are refused at validation.
        choices: The admissible strings of a text parameter.
    """
    meta = {"unit": unit, "description": description, "bounds": bounds, "choices": choices}
    return field(default=default, metadata=meta)


Bounds = tuple[float, float, bool]
"""(lower, upper, lower inclusive) of a number; the upper bound is inclusive."""


@dataclass(frozen=True)
class PlannerParams:
    """Unicycle footstep planner (paper II-B, III-A, eq. 14-17). Rules between fields: wpgen/planner/rules.py."""

    t_min: float = param(1.3, "s", "eq. 16 shortest step, impact to impact (paper IV-B)", bounds=(0.2, 30.0, True))
    t_max: float = param(5.0, "s", "eq. 16 longest step, impact to impact (paper IV-B)", bounds=(0.2, 60.0, True))
    d_max: float = param(0.175, "m", "eq. 17c max distance of the swing foot's landing from the stance foot (paper IV-B)",
                         bounds=(0.0, 1.0, False))
    theta_max: float = param(0.17453, "rad", "eq. 17d max yaw between the feet (10 deg, walkingV2Unicycle.ini "
                             "maxAngleVariation)", bounds=(0.0, math.pi / 2, False))
    w_min: float = param(0.12, "m", "eq. 17e min lateral offset of the left foot in the right foot's frame "
                         "(walkingV2Unicycle.ini minWidth)", bounds=(0.0, 0.5, True))
    k_t: float = param(2.5, "s^2", "eq. 15 time weight (walkingV2Unicycle.ini timeWeight)", bounds=(0.0, 1e6, True))
    k_x: float = param(1.0, "1/m^2", "eq. 15 position weight (walkingV2Unicycle.ini positionWeight)",
                       bounds=(0.0, 1e6, True))
    nominal_width: float = param(0.14, "m", "eq. 14 distance 2m between the feet (walkingV2Unicycle.ini nominalWidth; "
                                 "iCub hip width 0.1403 m)", bounds=(0.0, 0.5, False))
    step_height: float = param(0.02, "m", "swing apex height (walkingV2Unicycle.ini stepHeight)", bounds=(0.0, 0.2, True))
    switch_ratio: float = param(0.5, "-", "share of a step spent in double support (switchOverSwingRatio 1.0)",
                                bounds=(0.0, 0.95, False))
    horizon: float = param(6.0, "s", "planner horizon T (walkingV2Unicycle.ini plannerHorizon)", bounds=(1.0, 60.0, True))
    joystick_reach: float | None = param(None, "m", "distance of F* from F at a full joystick press; unset: derived, "
                                         "v_max / unicycle_gain, so a full press is the fastest walk the limits allow",
                                         bounds=(0.0, 10.0, False))
    unicycle_gain: float = param(0.5, "1/s", "K of eq. 5, forward (wpgen: time constant 2 s, about one step at full "
                                 "speed; the lateral gain is scaled, see planner/unicycle.py)", bounds=(0.0, 100.0, False))
    reference_offset: float = param(0.1, "m", "d_1 of Fig. 1, F ahead of the unicycle (walkingV2Unicycle.ini "
                                    "referencePosition)", bounds=(0.0, 1.0, False))
    min_step_length: float = param(0.05, "m", "a step shorter than this and turning less than min_step_turn is not "
                                   "taken (walkingV2Unicycle.ini minStepLength)", bounds=(0.0, 0.5, True))
    min_step_turn: float = param(0.08727, "rad", "see min_step_length (5 deg, minAngleVariation)",
                                 bounds=(0.0, 1.0, True))
    v_max_factor: float = param(0.9, "-", "v_max = factor sqrt(d_max^2 - w^2) / t_min (the reference planner's "
                                "saturation)", bounds=(0.0, 1.0, False))
    omega_max_factor: float = param(0.7, "-", "omega_max = factor theta_max / t_min (the reference planner's "
                                    "saturation)", bounds=(0.0, 1.0, False))
    last_switch_time: float = param(0.8, "s", "final double support before standing (lastStepSwitchTime)",
                                    bounds=(0.0, 10.0, False))
    swing_apex_ratio: float = param(0.5, "-", "share of the swing at which the foot reaches step_height (footApexTime)",
                                    bounds=(0.05, 0.95, True))
    merge_point_ratio: float = param(0.5, "-", "position of a merge point inside a double support (mergePointRatio)",
                                     bounds=(0.05, 0.95, True))
    zmp_offset_x: float = param(0.0265, "m", "ZMP reference in the sole frame, x (the sole rectangle's centre)",
                                bounds=(-0.2, 0.2, True))
    zmp_offset_y: float = param(0.0, "m", "ZMP reference in the sole frame, y, towards the other foot",
                                bounds=(-0.1, 0.1, True))
    rest_time: float = param(1.5, "s", "standing still after a stop and before the end (wpgen: ZMP settled, CoM at rest "
                             ">= 0.5 s despite the 1 s MPC preview)", bounds=(0.0, 30.0, True))
    standing_replan_period: float = param(0.5, "s", "while standing the reference is re-read this often (wpgen; the "
                                          "shortest step takes 1.3 s)", bounds=(0.01, 10.0, True))
    steps_lead_in: float = param(0.5, "s", "standing before the first switch of a fixed steps walk (wpgen, measured: "
                                 "a start at t = 0 cannot be balanced with double supports <= 0.25 s)",
                                 bounds=(0.0, 30.0, True))
    step_adjustment: bool = param(False, "-", "push recovery: move the swing foot's foothold and impact when the "
                                  "measured DCM leaves the plan's (Khadiv et al. 2020; wpgen/planner/step_adjustment.py)")
    step_adjustment_threshold: float = param(0.02, "m", "DCM error |xi - xi_nominal| above which the step is adjusted "
                                             "(wpgen, measured on straight: 0.01 m, also never reached unpushed, cut "
                                             "the position-mode double-support -y threshold to 70 N from 103 N)",
                                             bounds=(0.0, 1.0, False))
    step_adjustment_steps: int = param(1, "-", "swings adjusted after the DCM error passes the threshold: the one in "
                                       "progress (or the next) and the ones after it", bounds=(1, 2, True))
    step_adjustment_weight_position: float = param(1.0, "1/m^2", "QP weight on the foothold's move from the plan's",
                                                   bounds=(0.0, 1e6, True))
    step_adjustment_weight_timing: float = param(0.1, "-", "QP weight on tau - tau_nominal, tau = exp(omega T)",
                                                 bounds=(0.0, 1e6, True))
    step_adjustment_weight_offset: float = param(1000.0, "1/m^2", "QP weight on the next DCM offset's error (the "
                                                 "capture; Khadiv et al. 2020 alpha_3)", bounds=(0.0, 1e9, False))
    step_adjustment_min_swing: float = param(0.15, "s", "shortest swing time left after an adjustment (the foot "
                                             "needs time to reach the new foothold)", bounds=(0.01, 5.0, True))
    step_adjustment_lateral_only: bool = param(False, "-", "the adjusted foothold moves only along the landing sole's "
                                               "y axis (its planned forward position kept; the impact time stays free)")
    step_adjustment_double_support: float | None = param(None, "s", "the double support after an adjusted swing "
                                                         "shortened to this (unset: as planned), so that the other "
                                                         "foot steps sooner", bounds=(0.0, 5.0, True))
    step_adjustment_t_min: float | None = param(None, "s", "shortest step a recovery may take (unset: t_min, eq. 16; "
                                                "wpgen: a recovery step may be faster than the gait's)",
                                                bounds=(0.05, 10.0, True))
    step_adjustment_d_max: float | None = param(None, "m", "farthest foothold from the stance foot a recovery may "
                                                "choose (unset: d_max, eq. 17c; wpgen: a recovery step may be longer)",
                                                bounds=(0.01, 2.0, True))
    step_adjustment_sole_margin: float | None = param(None, "m", "while a recovery lasts the MPC's ZMP and the torque "
                                                      "QP's CoP keep this far inside the soles (unset: "
                                                      "mpc.zmp_margin and controller.torque_cop_margin; wpgen: a "
                                                      "push towards the stance foot's side is balanced on its edge)",
                                                      bounds=(0.0, 0.03, True))
    step_adjustment_momentum: bool = param(False, "-", "the DCM the step adjustment compares and captures counts the "
                                           "centroidal angular momentum L the body must shed (measured less the IK "
                                           "reference motion's): xi = c + (c_dot - k (e_z x L) / (m z)) / omega "
                                           "(wpgen/planner/momentum_dcm.py; issue 19: a "
                                           "push the torque QP takes into L never moved c + c_dot / omega past the "
                                           "threshold)")
    step_adjustment_momentum_gain: float = param(1.0, "-", "share k of the angular momentum counted in the momentum "
                                                 "DCM (step_adjustment_momentum; 1: all of it)",
                                                 bounds=(0.0, 2.0, True))


@dataclass(frozen=True)
class MpcParams:
    """ZMP receding-horizon MPC (paper II-C, III-B, eq. 7-11, 18-19). Rules between fields: wpgen/mpc/rules.py."""

    kind: str = param("mpc", "-", "mpc (eq. 19) or preview (Kajita 2003 LQ preview, II-C)", choices=("mpc", "preview"))
    backend: str = param("auto", "-", "QP backend (see wpgen bench mpc); auto: the condensed fast path")
    horizon_samples: int = param(100, "-", "N, preview samples of 10 ms (walkingV2MPC.ini: 1 s); below 1 s the CoM "
                                 "diverges without a terminal cost (the minimum: wpgen/mpc/rules.py)", bounds=(1, 1000, True))
    com_height: float = param(0.52, "m", "constant CoM height of the table-cart model (nominal posture: 0.519 m)",
                              bounds=(0.1, 2.0, True))
    zmp_weight: float = param(5.0e4, "1/m^2", "Q of eq. 11 (wpgen, measured: the paper-era 500 lets the ZMP lag 1-2 cm "
                              "and a turning walk diverge; 5e4 tracks within 5-10 mm rms)", bounds=(0.0, 1e9, False))
    jerk_weight: float = param(1.0, "s^6/m^2", "R of eq. 11 (walkingV2MPC.ini CoMJerk_Weight)", bounds=(0.0, 1e9, False))
    zmp_margin: float = param(0.01, "m", "the ZMP is kept this far inside the sole rectangle (wpgen)",
                              bounds=(0.0, 0.05, True))
    slack_weight: float = param(1.0e7, "1/m^2", "w_s, quadratic penalty of the polygon slack (wpgen, measured: 200 x "
                                "zmp_weight)", bounds=(0.0, 1e12, False))
    slack_linear_weight: float = param(2.0e5, "1/m", "w_l, linear penalty of the polygon slack, exact penalty (wpgen, "
                                       "measured: the largest edge multiplier sum is 5.9e4)", bounds=(0.0, 1e12, True))
    momentum_correction: bool = param(True, "-", "dynamics filter: the whole-body ZMP's shift from the table-cart ZMP "
                                      "(the links' angular momentum) measured on one planning pass is fed to the MPC "
                                      "of the next (wpgen; false: the paper's plain table-cart MPC)")
    momentum_passes: int = param(4, "-", "most planning passes with momentum_correction (wpgen, measured: the public "
                                 "scenarios need 1, 0.25 m/s steps 2, 0.30 m/s steps 4)", bounds=(1, 20, True))
    momentum_margin: float = param(0.005, "m", "the passes stop once the whole-body ZMP is this far inside the soles "
                                   "(wpgen)", bounds=(-0.05, 0.05, True))


@dataclass(frozen=True)
class IkParams:
    """Whole-body inverse kinematics (paper III-B, [IK] of walkingV2Coordinator.ini)."""

    backend: str = param("placo", "-", "IK solver (placo QP 0.03-0.05 ms vs 0.40 ms for Pinocchio + clarabel)",
                         choices=("placo",))
    max_iterations: int = param(10, "-", "QP solves per sample (1.0 on average with the warm start)",
                                bounds=(1, 1000, True))
    tolerance: float = param(1.0e-5, "m", "a sample stops iterating when every hard task is this close ([m] or [rad])",
                             bounds=(0.0, 0.01, False))
    torso_weight: float = param(1.0, "-", "soft task: chest upright", bounds=(0.0, 1e6, True))
    posture_weight: float = param(0.05, "-", "soft task: regularisation toward the nominal posture",
                                  bounds=(0.0, 1e6, True))
    com_tolerance: float = param(1.0e-3, "m", "CoM accuracy demanded; beyond it the IK stops (target unreachable)",
                                 bounds=(0.0, 0.1, False))
    foot_tolerance: float = param(1.0e-3, "m", "sole position accuracy demanded", bounds=(0.0, 0.1, False))
    yaw_tolerance: float = param(0.01, "rad", "sole orientation accuracy demanded (roll, pitch and yaw)",
                                 bounds=(0.0, 1.0, False))


@dataclass(frozen=True)
class ControllerParams:
    """Joint-position control (IK + servos) and the torque QP (paper III-B, III-C; WBC initStateMachineWalking.m)."""

    position_kp: float = param(10000.0, "N m/rad", "MuJoCo position servo stiffness; measured: at 1000 the stance "
                               "joints sag ~20 mrad under load and straight.yaml falls at 4.1 s (research/"
                               "mujoco_walking.md), 10000 walks every public scenario", bounds=(0.0, 1e5, False))
    position_kv: float = param(200.0, "N m s/rad", "position servo damping (lag kv/kp = 20 ms)", bounds=(0.0, 1e4, True))
    feedback: str = param("ik", "-", "position-mode CoM loop (wpgen/control/feedback.py): the IK-level correction; "
                          "resetting the MPC to the measured CoM runs away under servos", choices=("none", "ik", "mpc-blend"))
    feedback_kc: float = param(3.0, "-", "IK-level CoM correction, proportional on c_mpc - c_meas (measured: alone, "
                               "1-2 drive the IK target out of reach at 6-8 s)", bounds=(0.0, 100.0, True))
    feedback_kd: float = param(0.1, "s", "IK-level CoM correction, derivative on v_mpc - v_meas", bounds=(0.0, 10.0, True))
    feedback_ki: float = param(2.0, "1/s", "IK-level CoM correction, integral", bounds=(0.0, 100.0, True))
    estimated_feedback_kc: float = param(0.0, "-", "feedback_kc of a robot's loop: the controllers on the "
                                         "estimate (controller.state_estimation: estimated) or a delay > 0. Measured on brisk_straight with a "
                                         "10 ms delay: on the truth every proportional or integral correction tried "
                                         "(kc 0.3-3, ki 0.5-2) toppled it within 6 s; under icub sensing, seed 0, kc "
                                         "0.5-2 toppled it or (kc 1) left 40 mm of CoM error, while the stance feet's "
                                         "measured poses and kd alone walk it (5 of 5 seeds, where kc 2 / ki 2 fell "
                                         "on all 5)", bounds=(0.0, 100.0, True))
    estimated_feedback_kd: float = param(0.02, "s", "feedback_kd of a robot's loop (as estimated_feedback_kc): the stance-leg odometry's CoM "
                                         "velocity carries the soft contacts' motion, and kd >= 0.05 topples short_walk "
                                         "within 3 s even with ideal sensors (a low-pass of 20-50 ms does not help)",
                                         bounds=(0.0, 10.0, True))
    estimated_feedback_ki: float = param(0.0, "1/s", "feedback_ki of a robot's loop (see estimated_feedback_kc)",
                                         bounds=(0.0, 100.0, True))
    feedback_filter_time: float = param(0.0, "s", "time constant of a first-order low-pass on the IK-level "
                                        "correction's position error (P and I terms; 0: none). Measured (short "
                                        "straight walk, ideal): 10 ms removes the 35-50 Hz double-support force "
                                        "oscillation the correction excites (23.6 -> 5.2 N RMS) at the same CoM "
                                        "RMS; 30 ms topples it", bounds=(0.0, 1.0, True))
    feedback_max_correction: float = param(0.02, "m", "clamp of the IK-level correction (unclamped, a push makes the "
                                           "target jump further than the joint speed limits follow)", bounds=(0.0, 0.2, True))
    foot_damping: bool = param(False, "-", "position mode: an ankle admittance on each stance foot's measured CoP "
                               "(wpgen/control/foot_damping.py, Kajita 2010 / Caron 2019): d theta/dt = K fz (p_meas - "
                               "p_des) x z - theta/T added to the ankle set-points, so that the sole yields instead of "
                               "rolling onto its edge; p_des the MPC's ZMP clamped inside the sole. Measured (defaults below): brisk_straight "
                               "under icub sensing and 10 ms, seeds 0-9, walks 10 (off: 7, seed 4 lost, 6 and 7 fell), "
                               "CoM RMS 7.8-9.1 mm (off 9.3-20.7 for those that walk); the unpushed ideal public walks "
                               "pass wpgen regress (CoP-ZMP RMS 38 -> 26 mm on straight, CoM RMS +0.05 mm); the pushes "
                               "do not change: straight single support +y 31 -> 34 N, -y 44 -> 41 N, double support "
                               "+y 75 -> 78 N, the random-push campaign 68 -> 69 % (step adjustment off), 61 -> 60 % (on)")
    estimated_foot_damping: bool = param(True, "-", "foot_damping of a robot's loop (as estimated_feedback_kc: the "
                                         "controllers on the estimate, or a delay > 0); the ideal world keeps foot_damping "
                                         "(off), its figures unchanged. Measured under icub sensing, the estimator and "
                                         "10 ms: see foot_damping and README \"Ideal vs iCub-like sensing\"")
    foot_damping_gain: float = param(0.003, "rad/(N m s)", "foot damping: admittance K from the CoP's torque error "
                                     "to the sole's roll / pitch rate. The servos' 10000 N m/rad make the CoP loop's "
                                     "time constant 1/(K position_kp): HRP-4's 0.02 (5 ms, below the 10 ms tick) "
                                     "doubled the CoP-ZMP error of a short straight walk; measured on brisk_straight "
                                     "(icub sensing, 10 ms, seeds 0-9, dcm_gain 1.5): 0.002 9 walk, 0.003 10, 0.004 9",
                                     bounds=(0.0, 10.0, True))
    foot_damping_leak: float = param(0.5, "s", "foot damping: time constant with which a regulated foot's ankle "
                                     "offset returns to 0 (0: none kept); measured as the gain: 0.2 s 10 walk, 0.5 10, "
                                     "1.0 9", bounds=(0.0, 100.0, True))
    foot_damping_swing_leak: float = param(0.05, "s", "foot damping: the same while the foot is not regulated "
                                           "(swing, unloaded), so that it lands flat", bounds=(0.0, 100.0, True))
    foot_damping_max_angle: float = param(0.02, "rad", "foot damping: bound of the ankle offset per axis (roll, "
                                          "pitch); 0.02 rad is 200 N m of the servos, beyond any sole's moment (the "
                                          "offsets measured stay below 0.01)", bounds=(0.0, 0.5, True))
    foot_damping_cop_margin: float = param(0.01, "m", "foot damping: the desired CoP is kept this far inside the "
                                           "sole (measured: 0.02 lost 1 of brisk_straight's 10 icub seeds that 0.01 walks)", bounds=(0.0, 0.03, True))
    foot_damping_double_support: bool = param(False, "-", "foot damping in double support too: each foot's desired "
                                              "CoP the point of its sole nearest the MPC's ZMP (Kajita 2010's "
                                              "distribution); off: single support only. Measured: on, brisk_straight "
                                              "under icub sensing is lost on 6 of seeds 0-9 (off: 0)")
    foot_damping_dcm_gain: float = param(1.5, "-", "foot damping: the desired ZMP shifted by this times the DCM "
                                         "error xi_meas - xi_ref, xi = c + c'/omega (0: the MPC's ZMP). Measured "
                                         "(brisk_straight, icub sensing, seeds 0-9, walks of 10): gain 0.004 with 0 "
                                         "4 (the yielding ankles let the CoM drift: 5 lost), 1.0 8, 1.5 9, 2.0 9; gain "
                                         "0.003 with 1.0 6, 1.5 10, 2.0 10",
                                         bounds=(0.0, 10.0, True))
    lost_com_error: float = param(0.05, "m", "a walk is lost (sim_<mode>.json lost: true; the run ends there like a "
                                  "fall) once MuJoCo's horizontal CoM stays farther than this from the planned CoM "
                                  "for lost_time. Measured max horizontal error of the unpushed public scenarios: "
                                  "1.8 mm ideal (both modes), 21 mm position and 1.4 mm torque under icub sensing and "
                                  "10 ms (seed 0), <= 40 mm the noisiest tracked walk (long_walk, seeds 0-4); walks that "
                                  "stood off their plan: brisk_straight torque under icub 50-95 mm for 7 s, 0.4 s "
                                  "steps 0.46 m RMS; 5 cm is the step study's line (report/sensing.py LOST_COM_RMS), "
                                  "a third of iCub's 16 cm sole", bounds=(0.0, 10.0, False))
    lost_time: float = param(1.0, "s", "how long the horizontal CoM error must exceed lost_com_error at every sample "
                             "for the walk to be lost; measured: a recovered push of the campaign spends at most "
                             "0.41 s beyond 5 cm (0.105 m at its peak), the pushes counted survived that stood off "
                             "their plan 1.1-1.9 s of the 2.5 s watched", bounds=(0.0, 1000.0, True))
    feedback_blend: float = param(0.05, "-", "mpc-blend: share of the measured CoM state in the MPC state (0.2 and "
                                  "0.5 run away within 2 s)", bounds=(0.0, 1.0, True))
    physics_timestep: float = param(0.001, "s", "MuJoCo step (1 kHz, iCub's joint loop; the control period stays "
                                    "10 ms)", bounds=(1e-4, 0.01, True))
    torque_qp_period: float = param(0.01, "s", "torque mode: the QP is solved this often on the measured state "
                                    "(the paper: 100 Hz); the MPC and the references stay at 10 ms, the torque is held "
                                    "between QP solves", bounds=(1e-4, 0.01, True))
    torque_qp_backend: str = param("daqp", "-", "torque mode: the QP solver (wpgen/control/qp/; measured on "
                                   "straight_torque's QPs: daqp 0.07 ms, quadprog 0.17, clarabel 0.79 per solve)",
                                   choices=("clarabel", "daqp", "quadprog"))
    settle_time: float = param(0.5, "s", "the robot stands on its initial configuration this long before t = 0",
                               bounds=(0.0, 10.0, True))
    torso_weight: float = param(0.1, "-", "torque QP: weight of the chest orientation task (WBC w_rot)",
                                bounds=(0.0, 1e6, True))
    torque_momentum_weight: float = param(0.0, "-", "torque QP: weight of the centroidal angular momentum task "
                                          "A_g,ang nu_dot = -A'_g,ang nu - K_L L (Herzog et al. 2016, Wensing & Orin "
                                          "2013; wpgen/control/torque_qp.py); 0: no such rows, the QP of before. "
                                          "Measured (kd 10): brisk_straight ideal, the stance feet's yaw turn per stance "
                                          "1.37 -> 0.06 deg mean, the QP's CoP off the toe margin from weight 10, m_z off "
                                          "its bound from 30; wpgen regress passes straight_torque and turn_right at 30 "
                                          "(turn_right cop_zmp_rms 8.9 -> 2.6 mm), fails brisk_straight's cop_zmp_max "
                                          "(107.8 -> 127.3 mm: single samples of a swing foot loaded at its touchdown)",
                                          bounds=(0.0, 1e6, True))
    estimated_torque_momentum_weight: float = param(30.0, "-", "torque_momentum_weight of a robot's loop (as "
                                                    "estimated_feedback_kc: the controllers on the estimate, or a delay "
                                                    "> 0); the ideal world keeps torque_momentum_weight (0), its figures "
                                                    "unchanged. Measured (icub sensing, 10 ms, seeds 0-4): brisk_straight "
                                                    "walks 5 of 5 at 4.0-4.3 mm CoM RMS (off: 1 of 5, 4 lost); turn_right "
                                                    "seed 0 0.63 -> 1.16 mm", bounds=(0.0, 1e6, True))
    torque_momentum_kd: float = param(10.0, "1/s", "torque QP angular momentum task: K_L, the rate at which the "
                                      "centroidal angular momentum L is driven to 0", bounds=(0.0, 1e4, True))
    torque_weight: float = param(0.1, "-", "torque QP: torque regularisation w_tau (WBC)", bounds=(0.0, 1e6, True))
    force_weight: float = param(0.01, "-", "torque QP: w_f of the contact-switching cost (WBC w_fL = w_fR)",
                                bounds=(0.0, 1e6, True))
    friction: float = param(0.3333, "-", "torque QP: friction coefficient mu of the pyramid (WBC 1/3)",
                            bounds=(0.0, 2.0, False))
    torsional_friction: float = param(0.01333, "m", "torque QP: torsional friction bound (WBC 1/75)",
                                      bounds=(0.0, 1.0, True))
    fz_min: float = param(10.0, "N", "torque QP: least normal force of a foot in contact (WBC f_z,min)",
                          bounds=(0.0, 1000.0, True))
    torque_max: float = param(50.0, "N m", "joint torque cap where the URDF gives none (WBC tau_max)",
                              bounds=(0.0, 1000.0, False))
    contact_force_min: float = param(2.0, "N", "torque QP: a foot planned in contact is a contact of the QP once its "
                                     "measured normal force exceeds this (research/mujoco_walking.md: planned AND "
                                     "> 2 N; 20 N left the robot hovering)", bounds=(0.0, 1000.0, True))
    torque_com_kp: float = param(150.0, "1/s^2", "torque QP CoM stiffness (research/mujoco_walking.md: ~150 walked, "
                                 "40 gave 7 mm on turn_right)", bounds=(0.0, 1e5, True))
    torque_com_kd: float = param(24.5, "1/s", "torque QP CoM damping, 2 sqrt(kp)", bounds=(0.0, 1e4, True))
    torque_feet_kp: tuple[float, float, float, float, float, float] = param(
        (1000.0,) * 6, "1/s^2", "torque QP swing foot PD (measured: landing 0.58 mm; WBC's 75-500 gave 1.21 mm)",
        bounds=(0.0, 1e5, True))
    torque_feet_kd: tuple[float, float, float, float, float, float] = param(
        (63.2,) * 6, "1/s", "torque QP swing foot damping, 2 sqrt(kp)", bounds=(0.0, 1e4, True))
    torque_contact_kp: float = param(10.0, "1/s^2", "torque QP foot in contact: rigid plus this small PD to its plan",
                                     bounds=(0.0, 1e4, True))
    torque_contact_kd: float = param(6.3, "1/s", "torque QP foot in contact damping", bounds=(0.0, 1e4, True))
    torque_torso_kp: float = param(100.0, "1/s^2", "torque QP chest SO(3) PD (wpgen choice)", bounds=(0.0, 1e5, True))
    torque_torso_kd: float = param(20.0, "1/s", "torque QP chest damping", bounds=(0.0, 1e4, True))
    torque_posture_kp: float = param(100.0, "1/s^2", "torque QP postural PD towards the IK posture (wpgen choice)",
                                     bounds=(0.0, 1e5, True))
    torque_posture_kd: float = param(20.0, "1/s", "torque QP postural damping", bounds=(0.0, 1e4, True))
    torque_posture_weight: float = param(1.0, "-", "torque QP weight of the postural term (eq. 28, the paper's unit "
                                         "weight)", bounds=(0.0, 1e6, True))
    torque_relaxed_weight: float = param(1.0e3, "-", "torque QP weight of a foot task moved to the cost when its "
                                         "planned contact and measured force disagree", bounds=(0.0, 1e9, True))
    torque_touchdown_depth: float = param(0.002, "m", "a foot planned down but not loaded aims this far below the "
                                          "floor (research: a 20 N contact threshold left it hovering)",
                                          bounds=(0.0, 0.02, True))
    torque_cop_margin: float = param(0.01, "m", "torque QP keeps each foot's CoP this far inside the sole",
                                     bounds=(0.0, 0.03, True))
    torque_joint_limits: bool = param(False, "-", "torque QP: the joints' position limits (URDF) as bounds on their "
                                      "accelerations, a position bound and a viability bound (Del Prete 2018, "
                                      "wpgen/control/joint_limits.py); off: the QP ignores them (a pushed torso "
                                      "rolled into its +-0.52 rad stop, issue 19)")
    torque_joint_braking: float = param(30.0, "rad/s^2", "torque QP joint limits: the deceleration a joint is assumed "
                                        "to have towards its limit (the viability bound: it must stop before it)",
                                        bounds=(0.1, 1e4, True))
    torque_joint_limit_margin: float = param(0.02, "rad", "torque QP joint limits: kept this far inside the URDF "
                                             "range", bounds=(0.0, 0.5, True))
    delay: float | None = param(None, "ms", "measurement-to-actuation delay: the command computed from the "
                                "observation of tick k acts from tick k + delay / period (a whole number of command "
                                "periods: 10 ms, or controller.torque_qp_period in torque mode); unset: derived from "
                                "plant.sensors, DELAY_BY_SENSORS: 0 with ideal (exact, immediate), 10 with icub "
                                "(realism.md: the robot's measurement-to-actuation latency)",
                                bounds=(0.0, 1000.0, True))
    delay_compensation: bool = param(True, "-", "with a delay of d ticks, the position controller's set-points "
                                     "for the sample they act on: the planner and the MPC run d ticks ahead of the "
                                     "plant (the command of observation k targets sample k + 1 + d), the CoM feedback "
                                     "still compares sample k with observation k; false: sample k + 1, acting d ticks "
                                     "late. The torque QP computes torques from the state of sample k (unaffected)")
    state_estimation: str = param("auto", "-", "what the controllers run on: the plant's ground truth, or the "
                                  "floating-base estimate from the observation (wpgen/estimation/); auto: "
                                  "estimated unless plant.sensors is ideal (noisy sensors read by nobody would "
                                  "change nothing)", choices=("auto", "ground_truth", "estimated"))


@dataclass(frozen=True)
class PlantParams:
    """The simulated robot's sensing (``plant:`` section; per-field overrides in ``plant.sensor_params``)."""

    sensors: str = param("icub", "-", "sensor preset (wpgen/sim/sensor_params.py): icub (realism: IMU, F/T, "
                         "encoder noise, biases, 100 Hz IMU and F/T; with it, by default, the estimator and a 10 ms "
                         "delay: the iCub's default since issue 17) or ideal (exact, immediate: every figure before "
                         "issue 17; Talos' and the G1's default, robot.yaml)", choices=("ideal", "icub"))
    seed: int = param(0, "-", "seed of every sensor noise stream and of the plant's draws (link masses, CoMs, "
                      "inertias, torque gains; same seed, same run)", bounds=(0, 2**32 - 1, True))
    preset: str = param("ideal", "-", "plant preset (wpgen/sim/plant_params.py; per-field overrides in "
                        "plant.params): ideal (the MJCF as built, the controllers' own model) or icub (realism: "
                        "joint friction, rotor inertia, torque limits and tracking, link mismatch, floor friction, "
                        "sole, leg self-collision)", choices=("ideal", "icub"))


DELAY_BY_SENSORS: dict[str, float] = {"ideal": 0.0, "icub": 10.0}
"""``controller.delay`` [ms] when the scenario leaves it unset, by ``plant.sensors``: the ideal world is exact and
immediate; the iCub's walking loop runs its YARP devices at 100 Hz, so its command acts one 10 ms tick after the
measurement (realism.md: estimator and F/T filtering add lag on top)."""


def controller_delay(controller: ControllerParams, plant: PlantParams) -> float:
    """The measurement-to-actuation delay of a run [ms]: ``controller.delay``, else :data:`DELAY_BY_SENSORS`."""
    return DELAY_BY_SENSORS[plant.sensors] if controller.delay is None else controller.delay


def state_estimation_of(choice: str, sensors: str) -> str:
    """``controller.state_estimation`` resolved: "auto" is "ground_truth" with ``ideal`` sensors, else "estimated"."""
    if choice != "auto":
        return choice
    return "ground_truth" if sensors == "ideal" else "estimated"


def world_text(controller: ControllerParams, plant: PlantParams) -> str:
    """The run's world in a line: "sensors icub (seed 0), estimated, 10 ms delay, plant ideal"."""
    seed = "" if plant.sensors == "ideal" and plant.preset == "ideal" else f" (seed {plant.seed})"
    return (f"sensors {plant.sensors}{seed}, {state_estimation_of(controller.state_estimation, plant.sensors)}, "
            f"{controller_delay(controller, plant):g} ms delay, plant {plant.preset}")


P = TypeVar("P", bound="DataclassInstance")


def build_params(cls: type[P], defaults: dict[str, Any], overrides: dict[str, Any] | None = None, *, where: str = "") -> P:
    """Build a parameter object from robot defaults and scenario overrides.

    Unknown names raise :class:`InputError` listing the valid ones.
    """
    types = {f.name: field_kind(f) for f in dataclasses.fields(cls)}
    merged: dict[str, Any] = {}
    for source in (defaults or {}), (overrides or {}):
        for key, value in source.items():
            if key not in types:
                raise InputError(f"{where or cls.__name__}: unknown parameter '{key}'; valid: {', '.join(types)}")
            merged[key] = _typed(value, types[key], f"{where or cls.__name__}.{key}")
    return cls(**merged)


def field_kind(f: dataclasses.Field) -> type:
    """The type of a parameter field: that of its default (float for an optional number, default None)."""
    return float if f.default is None else type(f.default)


def _typed(value: Any, kind: type, name: str) -> Any:
    """`value` as a parameter of type `kind` (int accepted for float, list for tuple); InputError otherwise."""
    if kind is bool and isinstance(value, bool):
        return value
    if kind is float and isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if kind is int and isinstance(value, int) and not isinstance(value, bool):
        return value
    if kind is str and isinstance(value, str):
        return value
    if kind is tuple and isinstance(value, (list, tuple)) and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in value
    ):
        return tuple(float(v) for v in value)
    raise InputError(f"{name}: expected {kind.__name__}, got {value!r} ({type(value).__name__})")


def field_problems(params: Any, where: str) -> list[tuple[str, str]]:
    """(field, message) for every field of a parameter object outside its declared type, bounds or choices.

    The same declarations give the scenario schema's constraints, so a scenario and a direct caller of a
    stage are refused by one rule. Fields declared without :func:`param` metadata are not checked.
    """
    problems = []
    for f in dataclasses.fields(params):
        meta, value, name = f.metadata, getattr(params, f.name), f"{where}.{f.name}"
        if "unit" not in meta or (value is None and f.default is None):
            continue
        kind = field_kind(f)
        unit = "" if meta["unit"] == "-" else f" [{meta['unit']}]"
        if kind is bool:
            if not isinstance(value, bool):
                problems.append((name, f"expected true or false, got {value!r}"))
            continue
        if kind is str:
            if not isinstance(value, str) or (meta["choices"] and value not in meta["choices"]):
                choices = f"one of {', '.join(meta['choices'])}" if meta["choices"] else "a string"
                problems.append((name, f"'{value}' is not {choices}" if isinstance(value, str) else
                                       f"expected {choices}, got {value!r}"))
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)) or (kind is int and not isinstance(value, int)):
            problems.append((name, f"expected {'an integer' if kind is int else 'a number'}, got {value!r}"))
            continue
        if meta["bounds"] is None:
            continue
        low, high, inclusive = meta["bounds"]
        if not (value >= low if inclusive else value > low):
            problems.append((name, f"{value} must be {'>=' if inclusive else '>'} {low:g}{unit}"))
        elif value > high:
            problems.append((name, f"{value} must be <= {high:g}{unit}"))
    return problems


def parameter_table(cls: type, stage: str) -> str:
    """The README's Markdown table of a stage's parameters: name, default, unit, admissible values, description."""
    rows = [f"| `{stage}.` | default | unit | admissible | what (source) |", "|---|---|---|---|---|"]
    for f in dataclasses.fields(cls):
        meta = f.metadata
        if isinstance(f.default, bool):
            admissible = "true / false"
        elif meta["choices"]:
            admissible = " / ".join(meta["choices"])
        elif meta["bounds"]:
            low, high, inclusive = meta["bounds"]
            admissible = f"{'[' if inclusive else '('}{low:g}, {high:g}]"
        else:
            admissible = ""
        default = "derived" if f.default is None else str(f.default).lower() if isinstance(f.default, bool) else f"{f.default:g}" if isinstance(f.default, float) else str(f.default)
        rows.append(f"| `{f.name}` | {default} | {meta['unit']} | {admissible} | {meta['description']} |")
    return "\n".join(rows)


def to_dict(params: Any) -> dict[str, Any]:
    """JSON-ready dict of a parameter dataclass (tuples become lists)."""
    out = dataclasses.asdict(params)
    return {k: list(v) if isinstance(v, tuple) else v for k, v in out.items()}


__all__ = [
    "DELAY_BY_SENSORS",
    "DT",
    "GRAVITY",
    "ControllerParams",
    "IkParams",
    "MpcParams",
    "PlantParams",
    "PlannerParams",
    "build_params",
    "controller_delay",
    "field_kind",
    "field_problems",
    "param",
    "parameter_table",
    "state_estimation_of",
    "to_dict",
    "world_text",
]
