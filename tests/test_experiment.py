"""The circle experiment on the emulated robot over a pty: both controllers, logs, Table 3,
figures, and faults during a run."""

from __future__ import annotations

import math

import numpy as np
import pytest

import planar2t as p2t
from planar2t.control import Trajectory
from planar2t.dynamixel import Fault
from planar2t.experiment import COLUMNS, ExperimentResult, rmse_table, run_trajectory
from planar2t.plotting_experiment import experiment_figure, write_experiment_figures
from planar2t.robot import RobotError, SafetyError, emulator_session

KEYS = {"rmse_x", "rmse_y", "rmse_xy", "rmse_motor1", "rmse_motor2", "steps"}


def _home(robot):
    s = p2t.ik(robot.design, 110.0, 90.0)
    robot.home_declared(s.x_A5, s.x_B5)


def _goals_inside_strokes(emu, robot):
    for i, (lo, hi) in zip((1, 2), robot.strokes):
        servo = emu.servo(i)
        for g in servo.goal_log:
            assert lo * 2048 <= g.value + servo._turn_offset <= hi * 2048, g


def _virtual_session():
    """The emulated robot in process, physics and schedule on one ManualClock advanced only by
    the robot's sleeps: the run's timing is exact whatever the machine is doing."""
    from planar2t.dynamixel import Bus, ManualClock
    from planar2t.robot import Robot, emulated_robot

    clock = ManualClock()
    design = p2t.Design.paper()
    emu = emulated_robot(design, clock=clock)
    return Robot(design, Bus(emu.open_port()), clock=clock, sleep=clock.advance), emu


@pytest.mark.parametrize("controller", ["open", "pid"])
def test_a_full_circle_run(controller, tmp_path):
    log = tmp_path / f"{controller}.csv"
    robot, emu = _virtual_session()
    with robot:
        _home(robot)
        result = run_trajectory(robot, controller=controller, log=log)
        _goals_inside_strokes(emu, robot)
        goals = emu.servo(1).goal_log[-73:]  # the run's goals (the stop adds one on leaving)
    assert result.completed and result.steps == 73
    table = result.rmse().to_dict()
    assert set(table) == KEYS and table["steps"] == 73
    assert table["rmse_xy"] == pytest.approx(math.hypot(table["rmse_x"], table["rmse_y"]))
    assert 0 < table["rmse_motor1"] < 0.2 and 0 < table["rmse_motor2"] < 0.2
    # drift-free schedule: step k is read and sent at exactly t0 + k·dt, and the servos'
    # own record of the goals they received says the same
    dt = math.pi / 36
    assert result["t_sent"] == pytest.approx(result["t"], abs=1e-9)
    assert np.all(result["read_attempts"] == 1)
    times = np.array([g.time for g in goals])
    assert np.diff(times) == pytest.approx(np.full(72, dt), abs=1e-9)
    assert [g.value for g in goals] == list(result["goal_pulses_1"].astype(int))
    again = ExperimentResult.from_csv(log)
    assert again.completed and again.rmse().to_dict() == pytest.approx(table)
    assert again.metadata["controller"] == controller and "design" in again.metadata
    assert again.metadata["firmware"] == {"1": 42, "2": 42}
    if controller == "pid":
        assert again.metadata["gains"] == [[9.0, 0.0, 4.5], [9.01, 18.34, 5.45]]
        assert np.abs(result["u_1"]).max() <= again.metadata["u_max"] + 1e-12
    paths = write_experiment_figures({controller: result}, tmp_path / "fig")
    assert paths[0].stat().st_size > 10_000
    assert "paper" in rmse_table({controller: result})


def test_a_too_fast_path_is_refused_before_the_first_byte_naming_its_sample():
    t = np.arange(12) * 0.1
    xy = np.column_stack([110 + 0.01 * np.arange(12), np.full(12, 90.0)])
    xy[6:, 0] += 1.0  # a 1 mm jump of the platform into sample 6
    robot, emu = _virtual_session()
    _home(robot)
    sent = len(emu.requests)
    with pytest.raises(SafetyError) as e:
        run_trajectory(robot, Trajectory(t, xy, "fast"))
    assert e.value.check == "speed" and "sample 6 of 'fast'" in str(e.value)
    assert len(emu.requests) == sent  # not a write, not even a read


def test_t_sent_is_after_the_goal_write_and_the_reads_retries_are_logged():
    with emulator_session(time_scale=1) as (robot, emu):
        _home(robot)
        # the two replies of step 3's Sync Read (after the approach's replies) are dropped twice
        result = run_trajectory(robot, _short_path(), "open", approach=False,
                                on_step=lambda k, row: k == 2 and emu.faults.add(
                                    Fault("drop", at=[emu.faults.count + n for n in range(4)])))
        timeout = robot.bus.timeout_for(14, 2 * 15, 2)
    assert list(result["read_attempts"][:5]) == [1, 1, 1, 3, 1]
    # two timeouts passed before the goal of step 3 was written: a lower bound, not a timing
    assert result["t_sent"][3] - result["t"][3] >= 2 * timeout


def test_an_unreachable_path_is_refused_with_nothing_sent():
    path = Trajectory(np.arange(3.0), np.array([[110, 90], [110, 80], [110, 120]], float))
    with emulator_session(time_scale=4) as (robot, emu):
        _home(robot)
        with pytest.raises(SafetyError) as e:
            run_trajectory(robot, path)
        assert e.value.check == "reachability"
        assert not emu.servo(1).goal_log and not emu.servo(2).goal_log


def _short_path():
    t = np.arange(25) * (math.pi / 36)
    return Trajectory(t, np.column_stack([110 + np.sin(t), 90 + np.cos(t) - 1]), "arc")


@pytest.mark.parametrize("kind", ["drop", "corrupt", "garbage", "delay"])
def test_reply_faults_are_recovered_by_retry(kind):
    with emulator_session(time_scale=4) as (robot, emu):
        _home(robot)
        n = emu.faults.count
        emu.faults.add(Fault(kind, at=[n + 30, n + 31, n + 40], delay_s=0.1))
        result = run_trajectory(robot, _short_path(), "pid")
        assert result.completed and result.steps == 25
        assert [f[2] for f in emu.faults.log] == [kind] * 3
        _goals_inside_strokes(emu, robot)


@pytest.mark.parametrize("kind", ["alert", "disconnect"])
def test_faults_that_end_the_run_stop_safely_with_a_complete_log(kind, tmp_path):
    log = tmp_path / "run.csv"
    with emulator_session(time_scale=4) as (robot, emu):
        _home(robot)
        n = emu.faults.count
        emu.faults.add(Fault(kind, at=[n + 40]))
        with pytest.raises((RobotError, p2t.dynamixel.DynamixelError)) as e:
            run_trajectory(robot, _short_path(), "open", log=log)
        partial = e.value.experiment_result
        _goals_inside_strokes(emu, robot)
        assert not emu.servo(1).torque or kind == "disconnect"
        if kind == "alert":  # the latched bits are read and named, not "unknown"
            assert "Overload Error" in str(e.value) and e.value.stop_report.confirmed
        else:
            assert e.value.stop_report.torque_off == (None, None)
    assert not partial.completed and 0 < partial.steps < 25
    again = ExperimentResult.from_csv(log)
    assert not again.completed and again.steps == partial.steps
    assert again.error.startswith(type(e.value).__name__)
    assert again.rmse().steps == partial.steps


def test_ctrl_c_stops_the_servos_turns_torque_off_and_keeps_the_log(tmp_path):
    log = tmp_path / "run.csv"

    def interrupt(k, row):
        if k == 10:
            raise KeyboardInterrupt

    with emulator_session(time_scale=4) as (robot, emu):
        _home(robot)
        with pytest.raises(KeyboardInterrupt):
            run_trajectory(robot, _short_path(), "pid", log=log, on_step=interrupt)
        assert not emu.servo(1).torque and not emu.servo(2).torque
        # the stop goal is the position read just before it: each servo ends within what it can
        # travel between that read and the goal's arrival (at most the time since the goal before
        # it, from the emulator's own record, so the check holds on a busy machine too) plus one
        # lag of its position loop
        for i in (1, 2):
            s = emu.servo(i)
            gap = s.goal_log[-1].time - s.goal_log[-2].time
            reach = s._speed_cap() * (gap + s.lag_s)
            assert abs(s.goal_log[-1].value - s.present_position) <= reach + 1
    again = ExperimentResult.from_csv(log)
    assert again.steps == 11 and not again.completed and "KeyboardInterrupt" in again.error
    assert list(again.columns) == list(COLUMNS)


def test_figure_has_the_four_panels_of_figs_15_16():
    t = np.arange(5.0)
    cols = {n: np.zeros(5) for n in COLUMNS}
    cols["t"] = t
    fig = experiment_figure(ExperimentResult(cols, {"controller": "open"}))
    assert [a.get_title()[:3] for a in fig.axes] == ["(a)", "(b)", "(c)", "(d)"]
