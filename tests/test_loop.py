"""The closed loop behind a robot's boundary (issue 17): the controllers run on the observation's estimate, the
command acts a delay later, the noise is seeded; ``wpgen.sim`` (the plant) imports no controller."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

from wpgen.control.position import PositionController
from wpgen.control.torque import TorqueController
from wpgen.errors import InputError
from wpgen.estimation import EstimatedState
from wpgen.loop.closed_loop import simulate
from wpgen.loop.pushes import stop_at
from wpgen.scenario import load_scenario
from wpgen.scenario.sensing import with_sensing
from wpgen.sim.measure import Measurement
from wpgen.sim.plant import MujocoPlant

ROOT = Path(__file__).resolve().parent.parent
SHORT_WALK = ROOT / "tests" / "regress" / "short_walk.yaml"


@pytest.fixture(scope="module")
def short_walk():
    return load_scenario(SHORT_WALK)


def _imports(path: Path) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def test_the_plant_package_imports_neither_the_controllers_nor_the_loop() -> None:
    for path in sorted((ROOT / "wpgen" / "sim").glob("*.py")):
        bad = {n for n in _imports(path) if n.split(".")[:2] in (["wpgen", "control"], ["wpgen", "loop"])}
        assert not bad, f"{path.name} imports {bad}"


def _spy(monkeypatch: pytest.MonkeyPatch, cls: type, method: str, calls: list) -> None:
    original = getattr(cls, method)

    def spied(self, *args, **kwargs):
        result = original(self, *args, **kwargs)
        calls.append((args, result))
        return result

    monkeypatch.setattr(cls, method, spied)


def test_under_estimation_the_controller_gets_the_estimate_never_the_truth(monkeypatch, short_walk) -> None:
    """After settling (on the truth, before t = 0) every state a controller receives is the estimator's."""
    calls: list = []
    _spy(monkeypatch, PositionController, "command", calls)
    scenario = with_sensing(short_walk, sensors="icub", estimation="estimated")
    result = simulate(scenario, "position", should_stop=stop_at(0.3))
    assert result.info["state_estimation"] == "estimated" and len(calls) == 30
    states = [args[2] for args, _ in calls]
    assert all(isinstance(s, EstimatedState) for s in states) and not any(isinstance(s, Measurement) for s in states)


def test_a_delay_shifts_the_applied_command_by_as_many_ticks(monkeypatch, short_walk) -> None:
    """Torque mode, exact sensors: the torque acting over [t_k, t_k+1) (the log's ``tau_*`` at t_k+1, MuJoCo's
    actuator force) is the one computed from the state of t_(k-d) for a delay of d ticks; the first d periods hold
    the settling torque."""
    computed: list = []
    applied: list = []
    _spy(monkeypatch, TorqueController, "command", computed)
    original = MujocoPlant.actuate  # ideal sensors on the truth: the loop actuates without reading the sensors
    monkeypatch.setattr(MujocoPlant, "actuate", lambda self, command: (applied.append(command.tau), original(self, command))[1])
    result = simulate(with_sensing(short_walk, sensors="ideal", delay=20.0), "torque", should_stop=stop_at(0.2))
    assert result.info["delay"] == 20.0 and result.info["delay_periods"] == 2
    taus = [r.tau for _, r in computed]
    assert len(taus) == len(applied) == 20
    for k in range(2, 20):
        assert applied[k] is taus[k - 2]
    tau_log = result.frame[[c for c in result.frame.columns if c.startswith("tau_")]].to_numpy()
    for k in range(2, 20):  # the log's torque at t_k+1 acted over [t_k, t_k+1)
        np.testing.assert_allclose(tau_log[k + 1], taus[k - 2], atol=1e-9)
    np.testing.assert_allclose(applied[0], applied[1])  # the settling torque, held


@pytest.mark.parametrize("compensate", [True, False])
def test_position_mode_plans_as_far_ahead_as_the_delay(monkeypatch, short_walk, compensate) -> None:
    """``controller.delay_compensation``: with a delay of 2 ticks the set-points computed at t_k are the IK of
    sample k + 3 (the sample they act on), of k + 1 without it; the log's references stay sample k's, the same
    plan as without a delay (open loop: no feedback, so nothing measured enters the plan)."""
    calls: list = []
    _spy(monkeypatch, PositionController, "command", calls)
    scenario = with_sensing(short_walk, delay=20.0)
    scenario = scenario.model_copy(update={"controller": scenario.controller.model_copy(
        update={"delay_compensation": compensate, "feedback": "none"})})
    delayed = simulate(scenario, "position", should_stop=stop_at(0.3))
    assert delayed.info["delay_lead"] == (2 if compensate else 0)
    lead = 2 if compensate else 0
    for k, (args, _) in enumerate(calls):
        target, now = args[0], args[1]
        assert now.k == k and target.k == k + 1 + lead
    plain = with_sensing(short_walk, delay=0.0)
    plain = plain.model_copy(update={"controller": plain.controller.model_copy(update={"feedback": "none"})})
    reference = simulate(plain, "position", should_stop=stop_at(0.3)).frame
    for column in ("com_ref_x", "com_ref_y", "lfoot_ref_x", "rfoot_ref_y"):
        np.testing.assert_array_equal(delayed.frame[column].to_numpy(), reference[column].to_numpy())


def test_a_delay_must_be_whole_ticks(short_walk) -> None:
    with pytest.raises(InputError, match="controller.delay: 5 ms is not a whole number of 10 ms"):
        simulate(with_sensing(short_walk, delay=5.0), "position")


def test_the_noise_is_seeded(short_walk) -> None:
    """Same seed, same run (every column); another seed, other readings (the estimate differs, the truth too)."""
    def run(seed: int):
        return simulate(with_sensing(short_walk, sensors="icub", seed=seed), "position", should_stop=stop_at(0.2)).frame

    first, again, other = run(3), run(3), run(4)
    assert first.equals(again)
    assert not np.allclose(first["est_com_x"], other["est_com_x"], atol=1e-7)


def test_a_short_walk_under_icub_sensing_estimated_and_delayed_walks(short_walk) -> None:
    """iCub-like sensors, the controllers on the estimate, 10 ms from observation to actuation (issue 17)."""
    result = simulate(with_sensing(short_walk, sensors="icub", delay=10.0, estimation="estimated"), "position")
    info = result.info
    assert info["completed"] and not info["fell"]
    assert info["metrics"]["com_rms"] < 0.01 and info["metrics"]["foot_landing_error_max"] < 0.02  # issue 17 acceptance
    estimator = info["estimator"]
    assert estimator["com_rms"] < 0.003 and estimator["base_drift_per_m"] < 0.03 and estimator["yaw_drift_per_m"] < 3.0
    assert estimator["slip_corrections"] == 0  # the yaw slip gate is off by default
    assert set(info["sensors"]) >= {"preset", "gyro_noise_density", "ft_force_offset"} and info["sensors"]["preset"] == "icub"


def test_the_plant_section_refuses_an_unknown_sensor_field_naming_the_valid_ones(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from wpgen.cli import app

    path = tmp_path / "walk.yaml"
    path.write_text(SHORT_WALK.read_text() + "plant: {sensors: icub, sensor_params: {gyro_noise: 0.1}}\n")
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert "plant.sensor_params" in result.output and "gyro_noise_density" in result.output
    path.write_text(SHORT_WALK.read_text() + "plant: {sensors: noisy}\n")
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2 and "plant.sensors" in result.output


def test_the_estimator_section_is_checked_and_reaches_the_estimator(tmp_path: Path, short_walk) -> None:
    """``controller.estimator``: an unknown field or a value out of bounds exits 2 naming the field (and the valid
    names); a valid one is what the run's estimator uses (``sim_<mode>.json`` ``estimator_params``)."""
    from typer.testing import CliRunner

    from wpgen.cli import app
    from wpgen.scenario import parse_scenario

    text = SHORT_WALK.read_text()
    assert "\ncontroller:" not in text
    path = tmp_path / "walk.yaml"
    for section, expected in (("{contact_make: 100}", "contact_make_force"),
                              ("{kinematic_tilt_time: -1}", "controller.estimator.kinematic_tilt_time"),
                              ("{flat_floor: 2.0}", "flat_floor")):
        path.write_text(text + f"controller: {{estimator: {section}}}\n")
        result = CliRunner().invoke(app, ["validate", str(path)])
        assert result.exit_code == 2 and expected in result.output, result.output
    scenario = parse_scenario(text + "controller: {estimator: {contact_make_force: 120, keep_last_stance: false}}\n")
    info = simulate(with_sensing(scenario, sensors="icub"), "position", should_stop=stop_at(0.1)).info
    assert info["estimator_params"]["contact_make_force"] == 120.0 and info["estimator_params"]["keep_last_stance"] is False


def test_a_delayed_or_estimated_loop_takes_the_robots_feedback_gains(short_walk) -> None:
    """The ideal loop (the truth, no delay) corrects the CoM with feedback_kc/ki; a delay or the estimate switches
    to estimated_feedback_kc/kd/ki (measured: a P/I correction topples brisk_straight under a 10 ms delay)."""
    from wpgen.params import ControllerParams

    defaults = ControllerParams()
    robots = (defaults.estimated_feedback_kc, defaults.estimated_feedback_kd, defaults.estimated_feedback_ki)
    for sensing, expected in (({"sensors": "ideal"}, (defaults.feedback_kc, defaults.feedback_kd, defaults.feedback_ki)),
                              ({"sensors": "ideal", "delay": 10.0}, robots),
                              ({"sensors": "icub", "delay": 0.0}, robots),
                              ({}, robots)):  # the iCub's default world: icub sensing, the estimate, 10 ms
        gains = simulate(with_sensing(short_walk, **sensing), "position", should_stop=stop_at(0.05)).info["feedback_gains"]
        assert (gains["kc"], gains["kd"], gains["ki"]) == expected, sensing


@pytest.mark.parametrize("robot", ["g1", "talos"])
def test_icub_sensing_on_a_robot_without_its_sensor_frames_is_refused_clearly(robot: str) -> None:
    """The sensor model and the estimator read iCub's IMU and feet F/T frames: on Talos or the G1 ``--sensors icub``
    is an input error naming what is missing and the way out (it was a ModelError, exit 1)."""
    from wpgen.loop.closed_loop import Sensing
    from wpgen.robot import load_robot
    from wpgen.scenario import stage_params

    scenario = load_scenario(Path(__file__).parents[1] / "scenarios" / "robots" / f"{robot}_straight.yaml")
    scenario = with_sensing(scenario, sensors="icub", delay=10.0, estimation="estimated")
    robot_model = load_robot(robot)
    with pytest.raises(InputError, match=f"IMU and feet F/T frames .* for robot '{robot}' use plant.sensors: ideal"):
        Sensing(scenario, robot_model, stage_params(scenario, robot_model.defaults), 0.01)
