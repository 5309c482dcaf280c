"""Running a trajectory on the robot (Sec. V): the drift-free schedule, the step log, Table 3.

:func:`run_trajectory` sends step k at t0 + k·dt of the robot's monotonic clock (it sleeps until
each deadline and never accumulates sleeps), and logs every step as it happens to a CSV file whose
``#`` header holds the metadata (design, gains, port, firmware, start time). A run cut off by an
error leaves the log complete up to its last step, the servos stopped and torque off; the error is
re-raised with the partial :class:`ExperimentResult` attached as ``exc.experiment_result``.

:meth:`ExperimentResult.rmse` is Table 3: platform X, Y, overall = hypot(X, Y), motor 1, motor 2
(mm), the errors being desired minus FK of the present joints and desired minus present joints.
"""

from __future__ import annotations

import contextlib
import csv
import datetime
import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import numpy as np
import numpy.typing as npt

from .control import (
    PAPER_GAINS,
    Controller,
    JointPID,
    OpenLoop,
    Trajectory,
    correction_bound,
    joint_path,
    paper_circle,
)
from .kinematics import fk
from .published import table3
from .results import OldDict, Result
from .robot import Robot, SafetyError

FloatArray = npt.NDArray[np.float64]

#: The log's columns: step, path time, send time (s since the run's t0: when the goal's Sync
#: Write had been handed to the port, after the step's read and its retries; Sync Write has no
#: status packet, so nothing later can acknowledge it), desired and present joints (mm and
#: pulses), the goal sent (mm and pulses), the correction u (mm), the desired platform point and
#: the FK of the present joints (mm, model frame), and the packets the step's read needed
#: (``read_attempts``: 1 without retries).
COLUMNS = (
    "step", "t", "t_sent",
    "desired_x_A5", "desired_x_B5", "present_x_A5", "present_x_B5",
    "desired_pulses_1", "desired_pulses_2", "present_pulses_1", "present_pulses_2",
    "goal_x_A5", "goal_x_B5", "goal_pulses_1", "goal_pulses_2", "u_1", "u_2",
    "desired_x", "desired_y", "fk_x", "fk_y", "read_attempts",
)
#: Columns a log written before they existed may lack (filled with NaN when read).
_LATER_COLUMNS = ("read_attempts",)
#: Where the counts sit in a row (the step, the servos' pulses, the read's packets): written as
#: integers.
_INTEGERS = frozenset(i for i, n in enumerate(COLUMNS)
                      if n in ("step", "read_attempts") or "_pulses_" in n)

#: Table 3 of the paper (mm), from the module of printed values.
PAPER_TABLE3: dict[str, dict[str, float]] = table3()


@dataclass(frozen=True)
class RMSE(OldDict):
    """Table 3 of one run: root-mean-square errors over its steps (mm).

    Attributes
    ----------
    rmse_x, rmse_y : float
        Of the platform's X and Y: desired against the FK of the read-back joints.
    rmse_xy : float
        The overall error, hypot(rmse_x, rmse_y): Table 3's overall column equals it to its digits.
    rmse_motor1, rmse_motor2 : float
        Of the sliders x_A5 and x_B5: desired against read back.
    steps : int
        The steps of the run (NaN errors for a run of none).

    Examples
    --------
    >>> RMSE(0.03, 0.04, 0.05, 0.01, 0.02, 100).to_dict()["rmse_xy"]
    0.05
    """

    rmse_x: float
    rmse_y: float
    rmse_xy: float
    rmse_motor1: float
    rmse_motor2: float
    steps: int

    _OLD_CALL = "rmse()"


@dataclass(frozen=True)
class ExperimentResult(Result):
    """The log of a run: one array per column of :data:`COLUMNS`.

    Parameters
    ----------
    columns : dict of str to ndarray, shape (steps,)
        The log's columns (mm, pulses, s; see :data:`COLUMNS`); ``result[name]`` reads one.
    metadata : dict, optional
        Design, controller, trajectory and port of the run, as the log's header holds them.
    completed : bool, optional
        Whether every step ran.
    error : str or None, optional
        What stopped an incomplete run.

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t import ExperimentResult
    >>> from planar2t.experiment import COLUMNS
    >>> r = ExperimentResult({n: np.zeros(3) for n in COLUMNS})
    >>> r.steps, r.rmse().rmse_xy
    (3, 0.0)
    """

    columns: dict[str, FloatArray]
    metadata: dict[str, Any] = field(default_factory=dict)
    completed: bool = True
    error: str | None = None

    def __getitem__(self, name: str) -> FloatArray:
        """The column ``name``, shape (steps,)."""
        return self.columns[name]

    @property
    def steps(self) -> int:
        """The number of logged steps."""
        return int(self.columns["step"].size)

    def rmse(self) -> RMSE:
        """Table 3 of this run: the root-mean-square errors (mm).

        Returns
        -------
        RMSE
            ``rmse_x``, ``rmse_y``, ``rmse_xy`` (= hypot), ``rmse_motor1``, ``rmse_motor2`` (mm)
            and ``steps``.

        Examples
        --------
        >>> from planar2t.experiment import COLUMNS
        >>> ExperimentResult({n: np.ones(4) for n in COLUMNS}).rmse().rmse_xy
        0.0
        """
        c = self.columns

        def r(a: FloatArray) -> float:
            return float(np.sqrt(np.mean(a**2))) if a.size else math.nan

        rx, ry = r(c["desired_x"] - c["fk_x"]), r(c["desired_y"] - c["fk_y"])
        return RMSE(rx, ry, math.hypot(rx, ry), r(c["desired_x_A5"] - c["present_x_A5"]),
                    r(c["desired_x_B5"] - c["present_x_B5"]), self.steps)

    def to_csv(self, path: str | Path) -> None:
        """Writes the log (metadata header, then the rows) as :func:`run_trajectory` does."""
        log = _LogWriter(path, self.metadata)
        try:
            for k in range(self.steps):
                log.row([self.columns[n][k] for n in COLUMNS])
            if not self.completed:
                log.trailer(self.error or "aborted")
        finally:
            with contextlib.suppress(LogError):
                log.close()

    @classmethod
    def from_csv(cls, path: str | Path) -> ExperimentResult:
        """Re-loads a log (complete or cut off) so that the table can be recomputed."""
        metadata: dict[str, Any] = {}
        rows: list[list[float]] = []
        error = None
        header: list[str] | None = None
        with open(path, newline="", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("# "):
                    key, _, value = line[2:].rstrip("\n").partition(": ")
                    if key == "aborted":
                        error = value
                    else:
                        try:
                            metadata[key] = json.loads(value)
                        except json.JSONDecodeError:
                            metadata[key] = value
                    continue
                fields = next(csv.reader([line]))
                if header is None:
                    header = fields
                elif fields:
                    rows.append([float(v) for v in fields])
        if header is None or any(n not in header for n in COLUMNS if n not in _LATER_COLUMNS):
            raise ValueError(f"{path}: not an experiment log (columns {COLUMNS})")
        a = np.array(rows, dtype=np.float64).reshape(-1, len(header))
        cols = {n: np.ascontiguousarray(a[:, header.index(n)]) if n in header
                else np.full(len(a), np.nan) for n in COLUMNS}
        completed = error is None and bool(metadata.get("steps_planned", len(rows)) == len(rows))
        return cls(cols, metadata, completed, error)


class LogError(ValueError):
    """The step log cannot be written (a bad ``log`` path, a full disk): names the file."""

    def __init__(self, path: str | Path, exc: OSError) -> None:
        super().__init__(f"cannot write the log {path}: {exc.strerror or exc}")
        self.path = path


class _LogWriter:
    """CSV rows flushed one by one, after a ``# key: value`` header (values as JSON).

    Opens ``path`` for writing; every failure to write it is a :class:`LogError`.
    """

    def __init__(self, path: str | Path, metadata: dict[str, Any]) -> None:
        self.path = path
        try:
            self.fh: IO[str] = open(path, "w", newline="", encoding="utf-8")
        except OSError as e:
            raise LogError(path, e) from None
        self.w = csv.writer(self.fh)

        def header() -> None:
            for k, v in metadata.items():
                self.fh.write(f"# {k}: {json.dumps(v)}\n")
            self.w.writerow(COLUMNS)

        self._write(header)

    def _write(self, write: Callable[[], object]) -> None:
        try:
            write()
            self.fh.flush()
        except OSError as e:
            raise LogError(self.path, e) from None

    def row(self, values: list[float]) -> None:
        # A count is written "842", not "842.0", so that a reader's integer parse takes it; one
        # that is not a whole number (NaN: an old log's missing read_attempts) keeps every digit.
        cells = [str(int(v)) if i in _INTEGERS and float(v).is_integer() else repr(float(v))
                 for i, v in enumerate(values)]
        self._write(lambda: self.w.writerow(cells))

    def trailer(self, error: str) -> None:
        self._write(lambda: self.fh.write(f"# aborted: {error}\n"))

    def close(self) -> None:
        try:
            self.fh.close()
        except OSError as e:
            raise LogError(self.path, e) from None


def _metadata(robot: Robot, trajectory: Trajectory, controller: Controller, port: str | None
              ) -> dict[str, Any]:
    firmware: dict[str, int | None] = {}
    for s in robot.servos:
        try:
            firmware[str(s.id)] = s.read("firmware_version")
        except Exception:  # noqa: BLE001 - metadata is best effort
            firmware[str(s.id)] = None
    from . import __version__

    meta: dict[str, Any] = {
        "planar2t": __version__,
        "start_time": datetime.datetime.now(datetime.timezone.utc).isoformat(),
        "path": trajectory.name,
        "steps_planned": trajectory.steps,
        "dt": trajectory.dt,
        "controller": controller.name,
        "design": robot.design.to_dict(),
        "port": port or getattr(robot.bus, "url", None),
        "baud": getattr(robot.bus, "baud", None),
        "servo_ids": list(robot.ids),
        "firmware": firmware,
        "transmission": {"pitch_mm": robot.transmission.pitch_mm,
                         "pulses_per_rev": robot.transmission.pulses_per_rev,
                         "signs": list(robot.transmission.signs),
                         "x_offset_mm": robot.transmission.x_offset_mm,
                         "y_offset_mm": robot.transmission.y_offset_mm},
        "max_joint_speed": robot.max_joint_speed,
    }
    if isinstance(controller, JointPID):
        meta["gains"] = [[g.kp, g.ki, g.kd] for g in controller.gains]
        meta["u_max"] = controller.u_max
    return meta


def make_controller(kind: str | Controller, trajectory: Trajectory, robot: Robot) -> Controller:
    """``"open"``, ``"pid"`` (the paper's gains, u_max from :func:`correction_bound`) or a
    controller object as is."""
    if not isinstance(kind, str):
        return kind
    if kind == "open":
        return OpenLoop()
    if kind == "pid":
        q = joint_path(robot.design, trajectory).q
        return JointPID(trajectory.dt, PAPER_GAINS,
                        correction_bound(q, trajectory.dt, robot.max_joint_speed))
    raise ValueError(f"controller must be 'open', 'pid' or a Controller, got {kind!r}")


def run_trajectory(robot: Robot, trajectory: Trajectory | None = None,
                   controller: str | Controller = "open", *, log: str | Path | None = None,
                   port: str | None = None, approach: bool = True,
                   on_step: Callable[[int, dict[str, float]], None] | None = None
                   ) -> ExperimentResult:
    """Runs ``trajectory`` (default :func:`paper_circle`) on a homed ``robot``.

    The whole run is checked before its first byte, with no bus traffic: the approach line from
    the last commanded goal to the path's start, and every sample of the path (stroke,
    reachability, interference, and each step within the speed limit widened by twice the
    controller's bound ``u_max``); a refusal names the first failing sample. Each goal is
    checked again as it is sent. With ``approach``, the platform first moves to the path's
    start (:meth:`Robot.move_to`). The run is guarded by the servos' Bus Watchdog
    (:meth:`Robot.motion`, period from dt). At step k: sleep until t0 + k·dt, read the joints,
    compute e_k and u_k, send q_d(t_{k+1}) + u_k (the last step holds q_d(t_N−1) + u), log the
    row. ``on_step(k, row)`` is called after each logged step (a test hook; an exception from it
    stops the run like any other).

    Parameters
    ----------
    robot : Robot
        A homed robot (on hardware or on the emulator).
    trajectory : Trajectory, optional
        The path (model frame, mm, on a uniform schedule); :func:`paper_circle` by default.
    controller : {"open", "pid"} or Controller, optional
        ``"open"``: the IK goals alone; ``"pid"``: :class:`JointPID` with the gains of eq. 43;
        or any object with ``name``, ``reset()`` and ``correction(e, y, q_dot)``.
    log : str or Path, optional
        A CSV file written step by step (a ``# key: value`` header, then one row per step).
    port : str, optional
        Recorded in the metadata.
    approach : bool, optional
        Move to the path's start first.
    on_step : callable, optional
        ``on_step(k, row)`` after each logged step.

    Returns
    -------
    ExperimentResult
        The log as arrays; :meth:`ExperimentResult.rmse` gives the rows of Table 3.

    Raises
    ------
    SafetyError
        The approach or the path fails a check before the run (nothing was sent).
    RobotError
        The hardware faulted during the run (an alert, a servo that stopped answering); this
        exception, like any other that stops the run (a
        :class:`~planar2t.dynamixel.DynamixelError`, Ctrl-C), carries ``experiment_result``
        (the steps so far) and ``stop_report``.

    Examples
    --------
    A five-step line on the emulator:

    >>> import planar2t as p2t
    >>> line = p2t.Trajectory.from_function(lambda t: (110.0 + t, 90.0 + 0 * t),
    ...                                     duration=0.4, steps=5, name="line")
    >>> with p2t.emulator_session(time_scale=4) as (robot, emu):
    ...     start = p2t.ik(robot.design, 110.0, 90.0)
    ...     robot.home_declared(start.x_A5, start.x_B5)
    ...     result = p2t.run_trajectory(robot, line, "pid")
    >>> result.completed, result.steps, result["desired_x"].tolist()
    (True, 5, [110.0, 110.1, 110.2, 110.3, 110.4])
    """
    trajectory = trajectory or paper_circle()
    try:
        jp = joint_path(robot.design, trajectory)
    except ValueError as e:
        raise SafetyError("reachability", str(e)) from None
    ctrl = make_controller(controller, trajectory, robot)
    ctrl.reset()
    u_max = float(getattr(ctrl, "u_max", 0.0))
    start = robot.last_goal
    if approach:
        x0, y0 = trajectory.xy[0]
        line, line_dt = robot.plan_line(float(x0), float(y0))
        robot.check_path(line, line_dt, name="the approach")
        start = (float(jp.q[0, 0]), float(jp.q[0, 1]))
    robot.check_path(jp.q, trajectory.dt, start=start, extra_step_mm=2.0 * u_max,
                     name=repr(trajectory.name))
    meta = _metadata(robot, trajectory, ctrl, port)
    rows: list[list[float]] = []
    writer = _LogWriter(log, meta) if log is not None else None
    dt, n = trajectory.dt, trajectory.steps
    try:
        with robot.motion(dt):
            if approach:
                robot.move_to(*trajectory.xy[0], tolerance_mm=0.005)
            t0 = robot.clock()
            for k in range(n):
                robot.sleep_until(t0 + k * dt)
                p = robot.read_pulses()
                attempts = robot.last_read_attempts
                y = np.array([robot.to_mm(0, p[0]), robot.to_mm(1, p[1])])
                error = jp.q[k] - y
                u = ctrl.correction(error, y, jp.q_dot[k])
                goal = jp.q[min(k + 1, n - 1)] + u
                sent = robot.send_joints(float(goal[0]), float(goal[1]), dt)
                t_sent = robot.clock() - t0
                s = fk(robot.design, float(y[0]), float(y[1]), check_limits=False)
                row = [k, trajectory.t[k], t_sent, jp.q[k, 0], jp.q[k, 1], y[0], y[1],
                       robot.to_pulses(0, jp.q[k, 0]), robot.to_pulses(1, jp.q[k, 1]), p[0],
                       p[1], goal[0], goal[1], sent[0], sent[1], u[0], u[1],
                       trajectory.xy[k, 0], trajectory.xy[k, 1], s.x_P, s.y_P, attempts]
                rows.append(row)
                if writer is not None:
                    writer.row(row)
                if on_step is not None:
                    on_step(k, dict(zip(COLUMNS, row)))
    except BaseException as exc:
        report = robot.stop()
        with contextlib.suppress(AttributeError):
            exc.stop_report = report  # type: ignore[attr-defined]
        if writer is not None:
            with contextlib.suppress(LogError):  # the rows written so far stay; so does exc
                writer.trailer(f"{type(exc).__name__}: {exc}")
            with contextlib.suppress(LogError):
                writer.close()
        try:
            exc.experiment_result = _result(rows, meta, False, f"{type(exc).__name__}: {exc}")  # type: ignore[attr-defined]
        except AttributeError:
            pass
        raise
    if writer is not None:
        writer.close()
    return _result(rows, meta, True, None)


def _result(rows: list[list[float]], meta: dict[str, Any], completed: bool, error: str | None
            ) -> ExperimentResult:
    a = np.array(rows, dtype=np.float64).reshape(-1, len(COLUMNS))
    return ExperimentResult({n: np.ascontiguousarray(a[:, i]) for i, n in enumerate(COLUMNS)},
                            meta, completed, error)


def rmse_table(results: dict[str, ExperimentResult], *, paper: bool = True) -> str:
    """Table 3 as Markdown: one row per result, with the paper's row beside each when known."""
    keys = ("rmse_x", "rmse_y", "rmse_xy", "rmse_motor1", "rmse_motor2")
    lines = ["| case | X | Y | overall | motor 1 | motor 2 |", "|---|---:|---:|---:|---:|---:|"]
    for name, r in results.items():
        t = r.rmse()
        lines.append(f"| {name} (planar2t) | " + " | ".join(f"{getattr(t, k):.4f}" for k in keys) + " |")
        if paper and name in PAPER_TABLE3:
            lines.append(f"| {name} (paper) | " + " | ".join(f"{PAPER_TABLE3[name][k]:.4f}"
                                                         for k in keys) + " |")
    return "\n".join(lines)
