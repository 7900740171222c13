"""``wpgen simulate``: the architecture of paper Fig. 4 in a closed loop with MuJoCo, behind a robot's boundary.

Every 10 ms tick: the controllers' state (the floating-base estimate from the last observation, or
MuJoCo's exact state under ``controller.state_estimation: ground_truth``), the planner and the MPC
(:class:`~wpgen.architecture.PlanningLoop`, with the chosen feedback, replanning from the state's feet when
the controller asks), the whole-body controller's command through the delay line
(:class:`~wpgen.loop.delay.DelayLine`: the command of observation k acts from tick k + d) and the plant for
one command period (``controller.substeps`` periods a tick). The plant answers with an
:class:`~wpgen.observation.Observation` (its sensor model, ``plant.sensors``); its exact state
(:meth:`~wpgen.sim.plant.MujocoPlant.truth`) goes to the log and the metrics only. The settling before t = 0
runs on the truth. The log has one row per plan sample (CONTRACT.md, simulation output,
:class:`~wpgen.loop.log.SimLog`): the true state at t_k, the references of sample k, the estimate.

Timings (``sim_<mode>.json`` ``timings``, :data:`wpgen.timing.MODULES`), each booked where it runs:
``planner`` (per replan), ``mpc`` (per tick), ``ik`` (position: the IK of the set-points), ``ik_posture``
(torque: the IK of the QP's posture reference), ``qp_model`` (torque: the dynamics terms, eq. 12) and
``qp`` (the rest of each torque QP solve: tasks, assembly, clarabel; once per QP period, so twice per
tick at ``controller.torque_qp_period`` 5 ms), ``estimation`` (the estimator, once per command period),
``measure`` (the sensors' reading and logging), ``physics`` (MuJoCo steps only) and ``tick`` (the whole
10 ms iteration).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections import deque
from dataclasses import dataclass
from typing import Any, Callable, Literal, cast

import numpy as np
import pandas as pd

from wpgen.architecture import BodyReferences, PlanningLoop
from wpgen.control.base import Controller
from wpgen.control.centroidal_momentum import CentroidalMomentum
from wpgen.control.feedback import ComFeedback
from wpgen.control.foot_damping import FootDampingGains
from wpgen.control.position import PositionController
from wpgen.errors import InfeasibleError, InputError
from wpgen.estimation import FloatingBaseEstimator
from wpgen.loop.delay import DelayLine, delay_ticks
from wpgen.loop.estimator_metrics import estimator_metrics
from wpgen.loop.log import STATUS_CODES, SimLog
from wpgen.loop.lost import LostDetector
from wpgen.loop.metrics import sim_metrics
from wpgen.params import DT, controller_delay, state_estimation_of, to_dict
from wpgen.robot import Robot, load_robot
from wpgen.robot_sensors import FOOT_FT_FRAMES, IMU_FRAME
from wpgen.scenario import Scenario, stage_params
from wpgen.scenario.validation import estimator_settings, plant_settings, sensor_settings
from wpgen.sim.plant import MujocoPlant
from wpgen.timing import Timings

MODES = ("position", "torque")
"""Values of ``--mode``."""

ProgressCallback = Callable[[float, float], None]
"""Called with (simulated time [s], real-time factor so far)."""


@dataclass
class SimResult:
    """What one simulation produced (``sim_<mode>.parquet`` and ``sim_<mode>.json``)."""

    frame: pd.DataFrame
    info: dict[str, Any]
    plan: Any = None


class Sensing:
    """What the controllers see of the plant in one run: the sensors, the seed, the estimate or the truth, the delay.

    Args:
        scenario, robot, params: The run's (``plant`` and ``controller`` stages).
        period: The controller's command period [s] (the delay is a whole number of them).

    Raises:
        InputError: ``controller.delay`` not a whole number of periods.
    """

    def __init__(self, scenario: Scenario, robot: Robot, params: dict[str, Any], period: float) -> None:
        plant, cparams = params["plant"], params["controller"]
        self.preset, self.seed = plant.sensors, plant.seed
        self.sensors = sensor_settings(scenario, robot.defaults)
        self.plant_preset = plant.preset
        self.plant = plant_settings(scenario, robot.defaults)
        """The plant's description (``plant.preset`` and ``plant.params``; the same seed draws it)."""
        self.estimation = state_estimation_of(cparams.state_estimation, self.preset)
        self.estimator = estimator_settings(scenario, robot.defaults)
        """The floating-base estimator's settings (``controller.estimator``)."""
        self.estimates = self.estimation == "estimated" or self.preset != "ideal"
        """The estimator runs (the log's ``est_*`` columns): whenever the sensors are not ideal or the controllers
        run on it; with ideal sensors on the ground truth (the default) it is left out (0.3 ms a tick, measured)."""
        self.delay = controller_delay(cparams, plant)
        self.ticks = delay_ticks(self.delay * 1e-3, period)
        sensed = self.estimates or self.preset != "ideal"  # the sensor model and the estimator read these frames
        missing = [f for f in (IMU_FRAME, *FOOT_FT_FRAMES.values()) if not robot.model.existFrame(f)] if sensed else []
        if missing:
            raise InputError(f"plant.sensors '{self.preset}' / controller.state_estimation '{self.estimation}' "
                             f"need the robot's IMU and feet F/T frames (iCub's, wpgen/robot_sensors.py): robot "
                             f"'{robot.name}' has no frame {', '.join(repr(f) for f in missing)}; for robot "
                             f"'{robot.name}' use plant.sensors: ideal (--sensors ideal) and "
                             "controller.state_estimation: ground_truth")

    def info(self) -> dict[str, Any]:
        """The ``sim_<mode>.json`` keys: ``sensors`` (preset and every value), ``seed``, ``delay`` [ms],
        ``delay_periods``, ``state_estimation``, ``estimator_params`` (every value, when the estimator runs)."""
        info = {"sensors": {"preset": self.preset, **to_dict(self.sensors)}, "seed": self.seed, "delay": self.delay,
                "delay_periods": self.ticks, "state_estimation": self.estimation}
        if self.estimates:
            info["estimator_params"] = to_dict(self.estimator)
        return info


def foot_damping_gains(cparams: Any, robots_loop: bool = False) -> FootDampingGains | None:
    """The position controller's ankle admittance from ``controller.foot_damping_*`` (None: off): ``foot_damping``
    on the ground truth, ``estimated_foot_damping`` in a robot's loop (on the estimate, or with a delay)."""
    if not (cparams.estimated_foot_damping if robots_loop else cparams.foot_damping):
        return None
    return FootDampingGains(gain=cparams.foot_damping_gain, leak=cparams.foot_damping_leak,
                            swing_leak=cparams.foot_damping_swing_leak, max_angle=cparams.foot_damping_max_angle,
                            cop_margin=cparams.foot_damping_cop_margin,
                            double_support=cparams.foot_damping_double_support, dcm_gain=cparams.foot_damping_dcm_gain)


def simulate(
    scenario: Scenario,
    mode: str = "position",
    *,
    feedback: str | None = None,
    zmp_shift: np.ndarray | None = None,
    on_progress: ProgressCallback | None = None,
    should_stop: Callable[[], bool] | None = None,
) -> SimResult:
    """Walk `scenario` in MuJoCo with planner, MPC and whole-body controller in the loop.

    Args:
        scenario: The scenario (its ``controller`` overrides and ``pushes`` apply).
        mode: "position" (IK + position servos) or "torque" (torque QP + motors).
        feedback: CoM loop, one of FEEDBACK_KINDS: position mode default ``controller.feedback``; torque mode
            "none" (default: the MPC on its own prediction, the QP tracks it) or "mpc-blend".
        zmp_shift: (N, 2) whole-body minus table-cart ZMP [m] per sample of the offline plan (issue 13). It decides
            whether the MPC's momentum correction runs: where it is non-zero (the offline plan's first pass left
            the whole-body ZMP less than ``mpc.momentum_margin`` inside the soles) the loop computes the shift
            from its own plan at every replan (``PlanningLoop(plan_shift=True)``), which keeps it in step with the
            walk when replanning moves the step timing; it is not read by sample. None: with
            ``mpc.momentum_correction`` the scenario is planned offline first to decide.
        on_progress: Called every 0.5 s of simulated time.
        should_stop: Polled every tick; True ends the run early (``completed: false``).

    Returns:
        The table and the JSON of the run. A fall ends the run with ``fell: true`` and ``t_fall``; a walk that
        stands but no longer follows its plan (:mod:`wpgen.loop.lost`: the true horizontal CoM farther than
        ``controller.lost_com_error`` [m] from the planned CoM for ``controller.lost_time`` [s]) ends it with
        ``lost: true``, ``t_lost`` and ``lost_reason``.

    Raises:
        InputError: Unknown mode or feedback, an unknown push body.
        InfeasibleError: The planner or the MPC failed (names the time).
    """
    if mode not in MODES:
        raise InputError(f"--mode: '{mode}' is not one of {', '.join(MODES)}")
    robot = load_robot(scenario.robot)
    params = stage_params(scenario, robot.defaults)
    cparams = params["controller"]
    feedback_kind = (feedback or cparams.feedback) if mode == "position" else (feedback or "none")
    if mode == "torque" and feedback_kind == "ik":
        raise InputError("--feedback ik corrects the IK's CoM target, which torque mode does not use; "
                         "torque mode takes none (default) or mpc-blend")
    # a robot's loop (on the estimate, or with a delay) takes the estimated_feedback_* gains
    robots_loop = (state_estimation_of(cparams.state_estimation, params["plant"].sensors) == "estimated"
                   or controller_delay(cparams, params["plant"]) > 0.0)
    kc, kd, ki = ((cparams.estimated_feedback_kc, cparams.estimated_feedback_kd, cparams.estimated_feedback_ki)
                  if robots_loop else (cparams.feedback_kc, cparams.feedback_kd, cparams.feedback_ki))
    com_feedback = ComFeedback(feedback_kind, kc, kd, ki, cparams.feedback_max_correction,
                               cparams.feedback_blend, DT, cparams.feedback_filter_time)
    timings = Timings()
    controller: Controller
    damping = foot_damping_gains(cparams, robots_loop) if mode == "position" else None
    if mode == "position":
        controller = PositionController(robot, params["ik"], com_feedback, foot_damping=damping)
    else:
        from wpgen.control.torque import TorqueController

        torque_params = (dataclasses.replace(cparams, torque_momentum_weight=cparams.estimated_torque_momentum_weight)
                         if robots_loop else cparams)  # a robot's loop regulates the angular momentum
        controller = TorqueController(robot, torque_params, params["ik"])
    sensing = Sensing(scenario, robot, params, controller.period)
    plant = MujocoPlant(robot, cast(Literal["position", "torque"], mode), cparams, controller.period, sensing.sensors,
                        sensing.seed, timings, plant=sensing.plant, preset=sensing.plant_preset)
    for push in scenario.pushes:
        plant.add_push(push.t, push.body, push.force, push.duration)
    if zmp_shift is None and params["mpc"].momentum_correction:
        from wpgen.pipeline import plan_scenario

        zmp_shift = plan_scenario(scenario).com.zmp_shift
    shifted = zmp_shift is not None and bool(np.any(zmp_shift))
    planner = params["planner"]
    momentum = CentroidalMomentum(robot, DT) if planner.step_adjustment and planner.step_adjustment_momentum else None
    loop = PlanningLoop(scenario, robot, params, timings=timings, foot_motion=controller.foot_motion, plan_shift=shifted,
                        recovery_from_measured=mode == "torque")
    estimator = FloatingBaseEstimator(robot, sensing.estimator, controller.period) if sensing.estimates else None
    return _run(scenario, robot, params, loop, plant, controller, estimator, sensing, com_feedback, timings,
                on_progress, should_stop, shifted, momentum)


def _run(scenario: Scenario, robot: Robot, params: dict[str, Any], loop: PlanningLoop, plant: MujocoPlant,
         controller: Controller, estimator: FloatingBaseEstimator | None, sensing: Sensing, com_feedback: ComFeedback,
         timings: Timings, on_progress: ProgressCallback | None, should_stop: Callable[[], bool] | None,
         shifted: bool = False, momentum: CentroidalMomentum | None = None) -> SimResult:
    """The loop of both modes (one controller interface, :class:`~wpgen.control.base.Controller`). Position: the
    IK's set-points for sample k+1, interpolated over the period. Torque: the QP's torques from the references and
    the state of sample k, held over the period; the planner replans at merge points from the state's feet
    (paper III-A end, Fig. 8). `momentum`: the state's angular momentum less the reference motion's goes to the
    push recovery's DCM (``planner.step_adjustment_momentum``)."""
    log = SimLog(robot.joints)
    refs = loop.references(0)
    start = controller.start(refs)
    plant.start(start.base_position, start.base_quat_wxyz, start.q, params["controller"].settle_time,
                hold=lambda truth: controller.hold(refs, truth))
    estimated = sensing.estimation == "estimated"
    estimate = estimator.reset(plant.observe(), refs.lfoot, refs.rfoot) if estimator is not None else None
    state: Any = estimate if estimated else plant.truth()
    delay = DelayLine(sensing.ticks, controller.hold(refs, state) if sensing.ticks else start)
    # the planner and the MPC run this many ticks ahead of the plant (controller.delay_compensation)
    lead = sensing.ticks if params["controller"].delay_compensation and controller.leads_delay else 0
    ahead: deque[BodyReferences] = deque()  # the samples planned ahead of the plant, oldest first
    planned = 0  # the last sample planned
    fell_reason: str | None = None
    t_fall: float | None = None
    lost = LostDetector(params["controller"].lost_com_error, params["controller"].lost_time)
    failure: str | None = None
    interrupted = False
    wall_start = time.perf_counter()
    next_report = 0.0
    status, com_target, q_ref = 0, start.com_target, start.q_ref
    zmp_of = loop.mpc.model.zmp  # the planned ZMP C chi (eq. 7) of a sample's references

    def planned_zmp(r: BodyReferences) -> np.ndarray:
        return zmp_of(np.stack([r.com[:2], r.com_vel[:2], r.com_acc[:2]]))

    def act(command: Any) -> Any:
        """Apply a command (through the delay line) for one period; the controllers' next state."""
        nonlocal estimate
        if estimator is not None:
            observation = plant.step(delay.push(command))
            started = time.perf_counter()
            estimate = estimator.update(observation)
            timings.add("estimation", time.perf_counter() - started)
        else:
            plant.actuate(delay.push(command))
        return estimate if estimated else plant.truth()

    for k in range(loop.n):
        tick_start = time.perf_counter()
        truth = plant.truth()
        log.append(truth, refs, com_target, q_ref, status, planned_zmp(refs), estimate)
        timings.add("measure", time.perf_counter() - tick_start)
        fell_reason = plant.fall()  # checked after every physics step of the last period
        if fell_reason is not None:
            t_fall = refs.t
            break
        if lost.update(refs.t, truth.com, refs.com):  # the ground truth against the sample's (replanned) CoM
            break
        if k == loop.n - 1:
            break
        if should_stop is not None and should_stop():
            interrupted = True
            break
        feet = state.feet_xy_yaw() if controller.foot_motion else None
        # the angular momentum a push gave the body: the state's minus the IK's reference motion's (sample k)
        angular = (momentum.angular(state) - momentum.reference(*controller.ik.configuration())
                   if momentum is not None else None)
        try:  # times "mpc" and (at merge points) "planner" itself
            while planned < min(k + 1 + lead, loop.n - 1):  # samples k+1 .. k+1+lead, the last ones once
                mpc_state = com_feedback.mpc_state(loop.mpc.state, state.com, state.com_vel)
                ahead.append(loop.tick(planned, mpc_state=mpc_state, measured_feet=feet,
                                       measured_com=(state.com, state.com_vel), measured_momentum=angular))
                planned += 1
        except InfeasibleError as exc:  # e.g. a push the MPC cannot balance from the state: the run ends here
            failure = str(exc)
            break
        target = ahead[-1]  # the sample this command acts on: k + 1 + lead (the plan's last at its end)
        refs_next = ahead.popleft()
        command = controller.command(target, refs, state, timings)  # times "ik" or "qp_model", "qp", "ik_posture"
        state = act(command)
        for _ in range(controller.substeps - 1):  # a torque QP faster than the 10 ms references
            state = act(controller.inner(refs, state, timings))
        status, com_target, q_ref = STATUS_CODES.get(command.status, 3), command.com_target, command.q_ref
        refs = refs_next
        timings.add("tick", time.perf_counter() - tick_start)
        if on_progress is not None and refs.t >= next_report:
            wall = time.perf_counter() - wall_start
            on_progress(refs.t, refs.t / wall if wall > 0 else math.inf)
            next_report += 0.5
    wall = time.perf_counter() - wall_start
    frame = log.frame()
    plan, _ = loop.result()
    simulated = float(frame["t"].iloc[-1]) if len(frame) else 0.0
    completed = (fell_reason is None and lost.t_lost is None and failure is None and not interrupted
                 and len(frame) == loop.n)
    info = {
        "format_version": 1,
        "mode": plant.mode,
        "scenario": scenario.name,
        "feedback": com_feedback.kind,
        "momentum_correction": shifted,
        "completed": completed,
        "interrupted": interrupted,
        "fell": fell_reason is not None,
        "t_fall": t_fall,
        "fall_reason": fell_reason,
        "lost": lost.t_lost is not None,
        "t_lost": lost.t_lost,
        "lost_reason": lost.reason,
        "lost_com_error": lost.error,
        "lost_params": {"com_error": lost.com_error, "time": lost.time},
        "failure": failure,
        "simulated_time": simulated,
        "wall_time": wall,
        "real_time_factor": simulated / wall if wall > 0 else None,
        "physics_timestep": plant.model.opt.timestep,
        "control_period": DT,
        "settle_time": params["controller"].settle_time,
        **sensing.info(),
        "plant": plant.built.applied,
        "gains": {"position_kp": params["controller"].position_kp, "position_kv": params["controller"].position_kv},
        "feedback_gains": {"kc": com_feedback.kc, "kd": com_feedback.kd, "ki": com_feedback.ki,
                           "max_correction": com_feedback.max_correction, "blend": com_feedback.blend,
                           "filter_time": com_feedback.filter_time},
        "delay_lead": lead,
        "torque_momentum": ({"weight": qp.params.torque_momentum_weight, "kd": qp.params.torque_momentum_kd}
                            if (qp := getattr(controller, "qp", None)) is not None else None),
        "foot_damping": (dataclasses.asdict(damping.gains) if (damping := getattr(controller, "foot_damping", None))
                         else None),
        "pushes": [{"t": p.t, "body": p.body, "force": list(p.force), "duration": p.duration} for p in scenario.pushes],
        "metrics": {**sim_metrics(frame, plan, robot), **controller.metrics(),
                    "self_collisions": plant.self_collisions.count},
        "estimator": ({**estimator_metrics(frame), "slip_corrections": estimator.slip_corrections}
                      if estimator is not None else None),
        "controller": controller.stats(),
        "timings": timings.summary(),
        "feet_corrections": loop.planner.corrections,
        "adjustments": loop.planner.adjustments,
    }
    return SimResult(frame, info, plan)


__all__ = ["MODES", "Sensing", "SimResult", "simulate"]
