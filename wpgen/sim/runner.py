"""``wpgen simulate``: the architecture of paper Fig. 4 in a closed loop with MuJoCo.

Every 10 ms tick: measure the robot, advance the planner and the MPC
(:class:`~wpgen.architecture.PlanningLoop`, with the chosen feedback), ask the whole-body
controller for the next command, and run the physics for one control period. The log has
one row per plan sample (CONTRACT.md, simulation output): the measured state at t_k and the
references of sample k.

Timings (``sim_<mode>.json`` ``timings``, :data:`wpgen.timing.MODULES`), each booked where it runs:
``planner`` (per replan), ``mpc`` (per tick), ``ik`` (position: the IK of the set-points), ``ik_posture``
(torque: the IK of the QP's posture reference), ``qp_model`` (torque: the dynamics terms, eq. 12) and
``qp`` (the rest of each torque QP solve: tasks, assembly, clarabel; once per QP period, so twice per
tick at ``controller.torque_qp_period`` 5 ms), ``measure`` (sensor reads and logging), ``physics``
(MuJoCo steps only) and ``tick`` (the whole 10 ms iteration).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np
import pandas as pd

from wpgen.architecture import BodyReferences, PlanningLoop
from wpgen.control.feedback import ComFeedback
from wpgen.control.position import PositionController
from wpgen.errors import InfeasibleError, InputError
from wpgen.params import DT
from wpgen.robot import Robot, load_robot
from wpgen.scenario import Scenario, stage_params
from wpgen.sim.measure import Measurement
from wpgen.sim.metrics import sim_metrics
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


class SimLog:
    """Rows of the simulation table, one per control sample (CONTRACT.md columns and wpgen's extras).

    Beside the measured state and the references of the sample: ``lfoot_roll|pitch``, ``rfoot_roll|pitch``
    [rad], the measured soles' roll and pitch (ZYX Euler angles of the sole frame in the world,
    :func:`~wpgen.sim.measure.sole_tilt`), and ``zmp_x|y`` [m], the planned ZMP of the sample (the MPC's
    table-cart ZMP C chi_k, eq. 7, as ``trajectory.parquet``'s ``zmp_x|y``).
    """

    def __init__(self, joints: tuple[str, ...]) -> None:
        self.joints = joints
        self.rows: list[np.ndarray] = []
        self.columns = (
            ["t", "com_x", "com_y", "com_z", "com_ref_x", "com_ref_y", "com_ref_z",
             "com_target_x", "com_target_y", "com_target_z", "com_vx", "com_vy", "com_vz"]
            + [f"{foot}_{axis}" for foot in ("lfoot", "rfoot", "lfoot_ref", "rfoot_ref") for axis in ("x", "y", "z", "yaw")]
            + ["lfoot_roll", "lfoot_pitch", "rfoot_roll", "rfoot_pitch"]
            + ["lfoot_contact_ref", "rfoot_contact_ref", "left_load_ref", "zmp_x", "zmp_y"]
            + ["lfoot_fz", "rfoot_fz", "lfoot_cop_x", "lfoot_cop_y", "rfoot_cop_x", "rfoot_cop_y", "cop_x", "cop_y"]
            + [f"{foot}_{c}" for foot in ("lfoot", "rfoot") for c in ("fx", "fy", "tx", "ty", "tz")]
            + ["base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"]
            + [f"q_{j}" for j in joints] + [f"q_ref_{j}" for j in joints] + [f"tau_{j}" for j in joints]
            + ["command_status"]
        )

    def append(self, m: Measurement, refs: BodyReferences, com_target: np.ndarray, q_ref: np.ndarray,
               status: int, zmp: np.ndarray) -> None:
        left, right = m.contacts["left"], m.contacts["right"]
        self.rows.append(np.concatenate([
            [refs.t], m.com, refs.com, com_target, m.com_vel,
            m.lfoot, m.rfoot, refs.lfoot, refs.rfoot, m.lfoot_tilt, m.rfoot_tilt,
            [float(refs.lfoot_contact), float(refs.rfoot_contact), refs.left_load], zmp,
            [left.fz, right.fz], left.cop, right.cop, m.cop(),
            left.force[:2], left.torque, right.force[:2], right.torque,
            m.base_position, m.base_quat_wxyz, m.q, q_ref, m.tau, [status],
        ]))

    def frame(self) -> pd.DataFrame:
        data = np.vstack(self.rows) if self.rows else np.zeros((0, len(self.columns)))
        frame = pd.DataFrame(data, columns=self.columns)
        for c in ("lfoot_contact_ref", "rfoot_contact_ref", "command_status"):
            frame[c] = frame[c].astype(np.int8)
        return frame


STATUS_CODES = {"ok": 0, "solved": 0, "uncorrected": 1, "relaxed": 1, "held": 2, "fallback": 3}
"""``command_status`` column: how the command of each sample was obtained (0 as asked; 1 position: the CoM
correction dropped, torque: high-priority tasks relaxed into the cost; 2 the last command held)."""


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
        The table and the JSON of the run. A fall ends the run with ``fell: true`` and ``t_fall``.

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
    com_feedback = ComFeedback(feedback_kind, cparams.feedback_kc, cparams.feedback_kd, cparams.feedback_ki,
                               cparams.feedback_max_correction, cparams.feedback_blend, DT)
    timings = Timings()
    plant = MujocoPlant(robot, mode, cparams)
    for push in scenario.pushes:
        plant.add_push(push.t, push.body, push.force, push.duration)
    if zmp_shift is None and params["mpc"].momentum_correction:
        from wpgen.pipeline import plan_scenario

        zmp_shift = plan_scenario(scenario).com.zmp_shift
    shifted = zmp_shift is not None and bool(np.any(zmp_shift))
    loop = PlanningLoop(scenario, robot, params, timings=timings, foot_motion=mode == "torque", plan_shift=shifted,
                        recovery_from_measured=mode == "torque")
    if mode == "position":
        controller: Any = PositionController(robot, params["ik"], com_feedback)
    else:
        from wpgen.control.torque import TorqueController

        controller = TorqueController(robot, cparams, params["ik"])
    return _run(scenario, robot, params, loop, plant, controller, com_feedback, timings, on_progress, should_stop,
                shifted)


def _run(scenario: Scenario, robot: Robot, params: dict[str, Any], loop: PlanningLoop, plant: MujocoPlant,
         controller: Any, com_feedback: ComFeedback, timings: Timings,
         on_progress: ProgressCallback | None, should_stop: Callable[[], bool] | None,
         shifted: bool = False) -> SimResult:
    """The loop of both modes. Position: the IK's set-points for sample k+1, interpolated over the period.
    Torque: the QP's torques from the references and the state of sample k, held over the period; the
    planner replans at merge points from the measured feet (paper III-A end, Fig. 8)."""
    torque_mode = plant.mode == "torque"
    log = SimLog(robot.joints)
    refs = loop.references(0)
    command = controller.start(refs)
    hold = (lambda m: controller.torque(refs, m).tau) if torque_mode else None
    plant.start(command.base_position, command.base_quat_wxyz, command.q, params["controller"].settle_time, hold)
    fell_reason: str | None = None
    t_fall: float | None = None
    failure: str | None = None
    interrupted = False
    wall_start = time.perf_counter()
    next_report = 0.0
    status, com_target, q_ref = 0, command.com_target, command.q
    zmp_of = loop.mpc.model.zmp  # the planned ZMP C chi (eq. 7) of a sample's references

    def planned_zmp(r: BodyReferences) -> np.ndarray:
        return zmp_of(np.stack([r.com[:2], r.com_vel[:2], r.com_acc[:2]]))

    for k in range(loop.n):
        tick_start = time.perf_counter()
        measured = plant.measure()
        if torque_mode:
            q_ref, com_target = controller.posture, refs.com
        log.append(measured, refs, com_target, q_ref, status, planned_zmp(refs))
        timings.add("measure", time.perf_counter() - tick_start)
        fell_reason = plant.fall()  # checked after every physics step of the last period
        if fell_reason is not None:
            t_fall = refs.t
            break
        if k == loop.n - 1:
            break
        if should_stop is not None and should_stop():
            interrupted = True
            break
        mpc_state = com_feedback.mpc_state(loop.mpc.state, measured.com, measured.com_vel)
        try:  # times "mpc" and (at merge points) "planner" itself
            refs_next = loop.tick(k, mpc_state=mpc_state, measured_feet=measured.feet_xy_yaw() if torque_mode else None,
                                  measured_com=(measured.com, measured.com_vel))
        except InfeasibleError as exc:  # e.g. a push the MPC cannot balance from the measured state: the run ends here
            failure = str(exc)
            break
        if torque_mode:  # times "qp_model", "qp" and "ik_posture" itself
            command_next = controller.command(refs_next, refs, measured, timings)
            started = time.perf_counter()
            plant.step_torque(command_next.tau, plant.qp_steps)
            timings.add("physics", time.perf_counter() - started)
            for _ in range(plant.substeps // plant.qp_steps - 1):  # a QP faster than the 10 ms references
                started = time.perf_counter()
                again = plant.measure()
                timings.add("measure", time.perf_counter() - started)
                tau = controller.torque(refs, again, timings).tau
                started = time.perf_counter()
                plant.step_torque(tau, plant.qp_steps)
                timings.add("physics", time.perf_counter() - started)
            status = STATUS_CODES.get(command_next.status, 3)
        else:
            started = time.perf_counter()
            command_next = controller.command(refs_next, refs, measured)
            timings.add("ik", time.perf_counter() - started)
            started = time.perf_counter()
            plant.step_position(command.q, command_next.q)
            timings.add("physics", time.perf_counter() - started)
            status, com_target, q_ref = STATUS_CODES.get(command_next.status, 3), command_next.com_target, command_next.q
        refs, command = refs_next, command_next
        timings.add("tick", time.perf_counter() - tick_start)
        if on_progress is not None and refs.t >= next_report:
            wall = time.perf_counter() - wall_start
            on_progress(refs.t, refs.t / wall if wall > 0 else math.inf)
            next_report += 0.5
    wall = time.perf_counter() - wall_start
    frame = log.frame()
    plan, _ = loop.result()
    simulated = float(frame["t"].iloc[-1]) if len(frame) else 0.0
    completed = fell_reason is None and failure is None and not interrupted and len(frame) == loop.n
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
        "failure": failure,
        "simulated_time": simulated,
        "wall_time": wall,
        "real_time_factor": simulated / wall if wall > 0 else None,
        "physics_timestep": plant.model.opt.timestep,
        "control_period": DT,
        "settle_time": params["controller"].settle_time,
        "gains": {"position_kp": params["controller"].position_kp, "position_kv": params["controller"].position_kv},
        "feedback_gains": {"kc": com_feedback.kc, "kd": com_feedback.kd, "ki": com_feedback.ki,
                           "max_correction": com_feedback.max_correction, "blend": com_feedback.blend},
        "pushes": [{"t": p.t, "body": p.body, "force": list(p.force), "duration": p.duration} for p in scenario.pushes],
        "metrics": {**sim_metrics(frame, plan, robot), **(_torque_limits(controller) if torque_mode else {})},
        "controller": controller.stats(),
        "timings": timings.summary(),
        "feet_corrections": loop.planner.corrections,
        "adjustments": loop.planner.adjustments,
    }
    return SimResult(frame, info, plan)


def _torque_limits(controller: Any) -> dict[str, Any]:
    """``torque_clipped_ticks`` (QP solves whose own solution exceeded a torque limit beyond the solver's
    tolerance, before clipping; settling included) and ``torque_excess_max`` [N m] (the largest excess)."""
    limits = controller.qp.statistics()["limits"]
    return {"torque_clipped_ticks": int(limits["clipped_solves"]), "torque_excess_max": float(limits["excess_max"])}


__all__ = ["MODES", "STATUS_CODES", "SimLog", "SimResult", "simulate"]
