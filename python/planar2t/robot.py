"""The 2-PPa prototype on hardware (Sec. V): a Design, two servos on lead screws, homing and safety.

Joint positions are x_A5, x_B5 in mm in the model frame of Sec. III (the frame of
:func:`planar2t.ik`); pulses only appear here and in :mod:`planar2t.dynamixel`. Each slider is
driven by one Dynamixel (MX-64(2.0) on the paper's prototype; any X-series model of the
registry works) in extended position mode (4) through a lead screw of 2 mm pitch, with 4096
pulses per revolution: 2048 pulses per mm.

Nothing is sent that was not checked: :meth:`Robot.check_path` checks a whole motion (every
sample inside its stroke, a reachable, interference-free pose of the design through
:func:`planar2t.fk_batch`, every step within ``max_joint_speed`` from the last commanded goal)
before its first byte, without any bus traffic, and each goal is checked again as it is sent. A
failed check raises :class:`SafetyError` naming it and the first failing sample.

Every motion runs inside :meth:`Robot.motion`, which arms the servos' Bus Watchdog: if the host
dies (killed, unplugged), each servo stops by itself within the period. On any exception inside
``with Robot(...)``, KeyboardInterrupt and lost communication included, the servos are stopped
(goal = present position) and torque is turned off; :class:`StopReport` says what was read back.
"""

from __future__ import annotations

import contextlib
import logging
import math
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from ._core import Design
from .dynamixel import MX64_2, Bus, ControlTable, DynamixelError, Servo, decode_hardware_error
from .errors import UnreachableError
from .home_store import TOKEN_ADDRESS, TOKEN_SIZE, HomeStore, new_token, robot_key
from .kinematics import fk, fk_batch, ik, ik_batch, reason_names

log = logging.getLogger(__name__)

if TYPE_CHECKING:
    from typing import Self

    from .dynamixel.emulator import Emulator
    from .dynamixel.virtual_servo import VirtualServo

GOAL_POSITION, PRESENT_POSITION = 116, 132
#: Extended position mode goal range (±256 rev).
EXTENDED_GOAL_LIMIT = 1_048_575
#: Bus Watchdog period: this many control periods, at least WATCHDOG_FLOOR_S (s).
WATCHDOG_PERIODS = 5.0
WATCHDOG_FLOOR_S = 0.5
WATCHDOG_UNIT_S = 0.020  # Bus Watchdog (98) unit


class SafetyError(ValueError):
    """A request refused before anything was sent to the servos (a :class:`ValueError`).

    Parameters
    ----------
    check : str
        The failed check: ``"not homed"``, ``"stroke"``, ``"reachability"``,
        ``"interference"`` or ``"speed"``; kept as the attribute ``check``.
    message : str
        What was asked and why it was refused; the exception's text is ``"check: message"``.
    """

    def __init__(self, check: str, message: str) -> None:
        super().__init__(f"{check}: {message}")
        self.check = check


class RobotError(RuntimeError):
    """The hardware reported a fault (a hardware alert, or a servo that stopped answering).

    A :class:`RuntimeError`: unlike :class:`SafetyError`, it comes after bytes were sent.
    """


@dataclass(frozen=True)
class Transmission:
    """Lead screws and frames of the prototype (Sec. V).

    ``pitch_mm`` and ``pulses_per_rev`` give :attr:`pulses_per_mm` (2048). ``signs``: +1 when
    positive pulses move the slider towards +x, per axis. ``x_offset_mm`` (17.5) and
    ``y_offset_mm`` map the model frame to the robot frame of eq. 40: robot = model + offset. The
    17.5 mm applies to the joint coordinates too (66.411 + 17.5 = 83.911). The paper prints a Y
    offset of 50.95 mm, but its own numbers (152.95 in eq. 40, 90 in the model path) need 62.95
    (ERRATA reading 9); the default is 62.95 so that eq. 40 and the model path agree.

    Parameters
    ----------
    pitch_mm : float, optional
        Lead of the screws (mm per revolution), > 0.
    pulses_per_rev : int, optional
        Encoder pulses per shaft revolution, > 0 (4096 for the Dynamixel servos).
    signs : tuple of two int, optional
        Per axis, +1 or −1.
    x_offset_mm, y_offset_mm : float, optional
        Robot frame minus model frame (mm).

    Raises
    ------
    ValueError
        A non-positive pitch or pulse count, or signs other than two of ±1.

    Examples
    --------
    >>> from planar2t import Transmission
    >>> t = Transmission()
    >>> t.pulses_per_mm, t.to_robot_frame(110.0, 90.0)
    (2048.0, (127.5, 152.95))
    """

    pitch_mm: float = 2.0
    pulses_per_rev: int = 4096
    signs: tuple[int, int] = (1, 1)
    x_offset_mm: float = 17.5
    y_offset_mm: float = 62.95

    def __post_init__(self) -> None:
        if not (self.pitch_mm > 0 and self.pulses_per_rev > 0):
            raise ValueError(f"pitch_mm and pulses_per_rev must be > 0, got {self.pitch_mm}, "
                             f"{self.pulses_per_rev}")
        if any(s not in (1, -1) for s in self.signs) or len(self.signs) != 2:
            raise ValueError(f"signs must be two of +1/-1, got {self.signs}")

    @property
    def pulses_per_mm(self) -> float:
        """Encoder pulses per mm of slider travel."""
        return self.pulses_per_rev / self.pitch_mm

    def mm_per_s(self, rpm: float) -> float:
        """Slider speed (mm/s) for a shaft speed in rpm."""
        return rpm / 60.0 * self.pitch_mm

    def to_robot_frame(self, x: float, y: float) -> tuple[float, float]:
        """A platform point of the model frame in the robot frame of eq. 40 (mm)."""
        return x + self.x_offset_mm, y + self.y_offset_mm

    def from_robot_frame(self, x: float, y: float) -> tuple[float, float]:
        """A platform point of the robot frame of eq. 40 in the model frame (mm)."""
        return x - self.x_offset_mm, y - self.y_offset_mm


@dataclass(frozen=True)
class StopReport:
    """What a stop confirmed, servo by servo (axis A, axis B).

    ``torque_off``: True when Torque Enable read back 0 after the stop, False when it read back
    1, None when it could not be read (the bus is gone). ``held``: the stop goals (goal =
    present position) were written. ``watchdog_ms``: the Bus Watchdog period still armed in the
    servos (None when it was not armed, or was cleared because torque is confirmed off).
    """

    ids: tuple[int, int]
    torque_off: tuple[bool | None, bool | None]
    held: bool
    watchdog_ms: float | None

    @property
    def confirmed(self) -> bool:
        """Torque off, read back from both servos."""
        return all(t is True for t in self.torque_off)

    def message(self) -> str:
        """One line stating only what was confirmed."""
        if self.confirmed:
            return "servos stopped, torque off (read back)"
        parts = []
        off = [i for i, t in zip(self.ids, self.torque_off) if t is True]
        on = [i for i, t in zip(self.ids, self.torque_off) if t is False]
        unknown = [i for i, t in zip(self.ids, self.torque_off) if t is None]
        if off:
            parts.append(f"torque off read back from servo {', '.join(map(str, off))}")
        if on:
            parts.append(f"servo {', '.join(map(str, on))} still reads torque ON: switch off "
                         "the servos' power supply")
        if unknown:
            who = "" if len(unknown) == 2 else f" with servo {unknown[0]}"
            tail = (f"the servos' watchdog stops them within {self.watchdog_ms:.0f} ms"
                    if self.watchdog_ms else "their watchdog was not armed: switch off the "
                    "servos' power supply")
            parts.append(f"communication lost{who}: torque state unknown; {tail}")
        return "; ".join(parts)


def watchdog_period_s(control_period_s: float, slack: float = 1.0) -> float:
    """The Bus Watchdog period of a motion commanded every ``control_period_s`` seconds.

    ``WATCHDOG_PERIODS`` (5) control periods, at least ``WATCHDOG_FLOOR_S`` (0.5 s), times
    ``slack``, in whole 20 ms units up to 127 (2.54 s): long enough that a host that is merely
    slow for a few periods does not stop a run, short enough that a dead host leaves the
    sliders moving for well under a second (at 2.1 mm/s, ≤ 1 mm for the paper's circle).
    """
    if not (control_period_s > 0 and slack > 0):
        raise ValueError(f"control_period_s and slack must be > 0, got {control_period_s}, "
                         f"{slack}")
    want = max(WATCHDOG_PERIODS * control_period_s, WATCHDOG_FLOOR_S) * slack
    return min(127, max(1, math.ceil(want / WATCHDOG_UNIT_S - 1e-9))) * WATCHDOG_UNIT_S


class Robot:
    """The 2-PPa robot: ``design`` (mm), two servos ``ids`` (axis A = x_A5, axis B = x_B5) on ``bus``.

    Any model of :func:`planar2t.dynamixel.known_models` works (MX-64(2.0), XM430-W350,
    XL430-W250, XM540-W270, XC430-W150): each servo's table is the one its Ping names.
    ``max_joint_speed`` (mm/s) bounds the step between consecutive goals; the default is the
    servos' own Velocity Limit (44) at the screw (MX-64(2.0) factory setting: 435 × 0.229 rpm =
    3.32 mm/s; the motor itself reaches 2.1 mm/s at 12 V). ``clock`` and ``sleep`` (seconds)
    let tests run on a scaled or virtual clock. ``home_store``: a :class:`HomeStore` to keep
    the home from one process to the next (restored here when the servos' RAM still holds its
    token). ``watchdog_slack`` widens the Bus Watchdog period (:func:`watchdog_period_s`).

    Construction pings both servos, reads their Status Return Level, puts them in extended
    position mode with an unlimited profile, clears a tripped Bus Watchdog and turns torque on;
    if any of it fails, torque is turned off again before the error propagates. As a context
    manager the robot stops (torque off) on leaving.

    Parameters
    ----------
    design : Design
        The mechanism's dimensions (mm, rad).
    bus : planar2t.dynamixel.Bus
        An open bus with both servos on it.
    ids : sequence of two int, optional
        Servo IDs of axis A (x_A5) and axis B (x_B5), different.
    transmission : Transmission, optional
        Lead screws and frames; the prototype's by default.
    max_joint_speed : float, optional
        Bound on the slider speed between consecutive goals (mm/s, > 0).
    clock, sleep : callable, optional
        Time source and sleep (s).
    home_store : HomeStore, optional
        Where the home is kept between processes.
    watchdog_slack : float, optional
        Factor (> 0) widening the Bus Watchdog period.

    Raises
    ------
    ValueError
        Bad ``ids``, ``max_joint_speed`` or ``watchdog_slack``.
    planar2t.dynamixel.DynamixelError
        A servo does not answer or reports an error during the setup.

    Examples
    --------
    On the emulator (:func:`emulator_session`); on hardware the bus is
    ``Bus("/dev/ttyUSB0")``:

    >>> import planar2t as p2t
    >>> with p2t.emulator_session(time_scale=4) as (robot, emu):
    ...     start = p2t.ik(robot.design, 110.0, 90.0)
    ...     robot.home_declared(start.x_A5, start.x_B5)
    ...     [round(q, 3) for q in robot.joints()]
    [66.411, 153.589]
    """

    def __init__(self, design: Design, bus: Bus, ids: Sequence[int] = (1, 2),
                 transmission: Transmission | None = None, *, max_joint_speed: float | None = None,
                 clock: Callable[[], float] = time.monotonic,
                 sleep: Callable[[float], None] = time.sleep,
                 home_store: HomeStore | None = None, watchdog_slack: float = 1.0) -> None:
        if len(ids) != 2 or len(set(ids)) != 2:
            raise ValueError(f"ids must be two different servo IDs, got {tuple(ids)}")
        if max_joint_speed is not None and not max_joint_speed > 0:
            raise ValueError(f"max_joint_speed must be > 0 mm/s, got {max_joint_speed}")
        if not watchdog_slack > 0:
            raise ValueError(f"watchdog_slack must be > 0, got {watchdog_slack}")
        self.design = design
        self.bus = bus
        self.ids = (int(ids[0]), int(ids[1]))
        self.transmission = transmission or Transmission()
        self.clock = clock
        self.sleep = sleep
        self.home_store = home_store
        self.watchdog_slack = watchdog_slack
        #: The Bus Watchdog period armed in the servos (ms), or None.
        self.watchdog_ms: float | None = None
        #: The report of the last :meth:`stop`.
        self.last_stop: StopReport | None = None
        #: Why the robot is (not) homed, for messages: "not homed", "restored", "lost: ...".
        self.home_status = "not homed"
        #: Packets the last :meth:`read_pulses` needed (1 without retries).
        self.last_read_attempts = 0
        # (x_mm, pulses) pairs tying each axis's encoder count to a slider position.
        self._ref: list[tuple[float, int] | None] = [None, None]
        self._last_goal: tuple[float, float] | None = None
        self._stopped = False
        self._motion_depth = 0
        self._home_key: str | None = None
        #: True while :meth:`stop` runs (a signal handler must not interrupt it).
        self.stopping = False
        self.servos = [Servo(bus, i) for i in self.ids]
        try:
            modes_kept = self._setup()
            self.max_joint_speed = (self._velocity_limit_mm_s() if max_joint_speed is None
                                    else float(max_joint_speed))
            if home_store is not None:
                self._restore_home(modes_kept)
        except BaseException as exc:
            _attach(exc, self.stop())
            raise

    def _setup(self) -> bool:
        """Mode 4, unlimited profile, watchdog cleared, torque on; whether no mode changed."""
        kept = True
        for s in self.servos:
            if s.operating_mode != 4:
                kept = False
            s.set_operating_mode(4)
            s.set_profile(0, 0)
            s.write("bus_watchdog", 0)  # a trip left by a host that died is cleared here
            s.torque_enabled = True
        return kept

    def _velocity_limit_mm_s(self) -> float:
        rpm = []
        for s in self.servos:
            limit = s.read("velocity_limit") * s.table["velocity_limit"].scale
            rpm.append(limit if limit > 0 else s.table.no_load_rpm)
        return self.transmission.mm_per_s(min(rpm))

    # ------------------------------------------------------------------ context manager
    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: object, exc: BaseException | None, tb: object) -> None:
        report = self.last_stop if self._stopped and self.last_stop else self.stop()
        if exc is not None:
            _attach(exc, report)

    @property
    def strokes(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """Stroke ranges (mm) of x_A5 and x_B5."""
        return tuple(self.design.x_A5_range), tuple(self.design.x_B5_range)  # type: ignore[return-value]

    # ------------------------------------------------------------------ units
    def _not_homed(self, axis: int) -> SafetyError:
        why = "" if self.home_status == "not homed" else f" (saved home {self.home_status})"
        return SafetyError("not homed", f"axis {'AB'[axis]} (servo {self.ids[axis]}) is not "
                           f"homed{why}; run home_declared() or home_hard_stops() first")

    def to_pulses(self, axis: int, x_mm: float) -> int:
        """Goal Position (pulses) of axis 0 (A) or 1 (B) for slider position ``x_mm``."""
        ref = self._ref[axis]
        if ref is None or self.servos[axis].needs_homing:
            raise self._not_homed(axis)
        x0, p0 = ref
        return p0 + round(self.transmission.signs[axis] * (x_mm - x0) * self.transmission.pulses_per_mm)

    def to_mm(self, axis: int, pulses: int) -> float:
        """Slider position (mm) of axis 0 (A) or 1 (B) at encoder count ``pulses``."""
        ref = self._ref[axis]
        if ref is None or self.servos[axis].needs_homing:
            raise self._not_homed(axis)
        x0, p0 = ref
        return x0 + self.transmission.signs[axis] * (pulses - p0) / self.transmission.pulses_per_mm

    @property
    def homed(self) -> tuple[bool, bool]:
        """Per axis (A, B): a home ties its encoder count to a slider position and the servo
        has not lost its turn count since."""
        return tuple(r is not None and not s.needs_homing  # type: ignore[return-value]
                     for r, s in zip(self._ref, self.servos))

    # ------------------------------------------------------------------ reading
    def read_pulses(self) -> tuple[int, int]:
        """Present Position (pulses) of both servos in one Sync Read (retried by the bus)."""
        result = self.bus.sync_read(list(self.ids), PRESENT_POSITION, 4)
        self.last_read_attempts = result.attempts
        self._raise_for(result.alerts, result.missing, result.errors)
        v = result.ints()
        return v[self.ids[0]], v[self.ids[1]]

    def _raise_for(self, alerts: frozenset[int], missing: Sequence[int], errors: dict) -> None:
        if alerts:
            sid = min(alerts)
            try:
                value = self.servos[self.ids.index(sid)].hardware_error_status
                bits = ", ".join(decode_hardware_error(value)) or "none latched"
            except DynamixelError as e:
                bits = f"Hardware Error Status unreadable ({e})"
            raise RobotError(f"hardware alert from servo {sid}: {bits}")
        if missing:
            raise RobotError(f"no answer from servo(s) {', '.join(map(str, missing))}")
        if errors:
            raise next(iter(errors.values()))

    def joints(self) -> tuple[float, float]:
        """Present x_A5, x_B5 (mm, model frame)."""
        p = self.read_pulses()
        return self.to_mm(0, p[0]), self.to_mm(1, p[1])

    def position(self) -> tuple[float, float]:
        """Platform position (mm, model frame): FK of the present joints."""
        a, b = self.joints()
        s = fk(self.design, a, b, check_limits=False)
        return s.x_P, s.y_P

    @property
    def last_goal(self) -> tuple[float, float] | None:
        """The last goal pair commanded (mm): after homing, the homed position; after a stop,
        where the sliders stopped; None when unknown (not homed, or communication lost)."""
        return self._last_goal

    # ------------------------------------------------------------------ safety
    def check_path(self, q: npt.ArrayLike, dt: float | None, *,
                   start: tuple[float, float] | None = None, extra_step_mm: float = 0.0,
                   name: str = "path") -> None:
        """Raises :class:`SafetyError` naming the first failing sample unless every sample of
        ``q`` ((N, 2) x_A5, x_B5, mm) may be sent. Sends nothing and reads nothing.

        Checks, for every sample: both axes homed; each joint inside its stroke; the pair a
        reachable, interference-free pose (all Sec. IV-B constraints, :func:`fk_batch`); with
        ``dt`` (s per sample), each step, from ``start`` (default :attr:`last_goal`) to sample
        0 and between samples, widened by ``extra_step_mm`` (a controller's correction), within
        ``max_joint_speed·dt``. Of several failures the earliest sample is named.
        """
        for axis in (0, 1):
            if not self.homed[axis]:
                raise self._not_homed(axis)
        q = np.ascontiguousarray(q, dtype=np.float64).reshape(-1, 2)
        n = len(q)
        label = (lambda k: "the goal") if name == "goal" else (lambda k: f"sample {k} of {name}")
        first: tuple[int, str, str] = (n, "", "")
        finite = np.all(np.isfinite(q), axis=1)
        for axis, var in ((0, "x_A5"), (1, "x_B5")):
            lo, hi = self.strokes[axis]
            bad = np.flatnonzero(finite & ((q[:, axis] < lo) | (q[:, axis] > hi)))
            if bad.size and bad[0] < first[0]:
                k = int(bad[0])
                first = (k, "stroke", f"{var} = {q[k, axis]:.4f} mm is outside the stroke "
                         f"[{lo}, {hi}] mm")
        reason = np.where(finite, fk_batch(self.design, np.where(finite[:, None], q, 0.0),
                                           check_limits=True).reason, 1)
        bad = np.flatnonzero(reason)
        if bad.size and bad[0] < first[0]:
            k = int(bad[0])
            names = reason_names(int(reason[k])) if finite[k] else ["not a number"]
            check = "interference" if "interference" in names else "reachability"
            first = (k, check, f"joints ({q[k, 0]:.4f}, {q[k, 1]:.4f}) mm are not a feasible "
                     f"pose: {', '.join(names)}")
        if dt is not None and n:
            prev = start if start is not None else self._start_joints()
            steps = np.abs(np.diff(np.vstack([np.asarray(prev, dtype=np.float64), q]), axis=0))
            step = steps.max(axis=1) + extra_step_mm
            limit = self.max_joint_speed * dt + 1e-9
            bad = np.flatnonzero(~(step <= limit)) if dt > 0 else np.arange(n)
            if bad.size and bad[0] < first[0]:
                k = int(bad[0])
                first = (k, "speed", f"a step of {step[k]:.4f} mm in {dt:.4f} s exceeds "
                         f"{self.max_joint_speed:.3f} mm/s")
        if first[0] < n:
            k, check, why = first
            raise SafetyError(check, f"{label(k)}: {why}")

    def check_goals(self, x_A5: float, x_B5: float, dt: float | None = None) -> None:
        """Raises :class:`SafetyError` unless the goal pair may be sent now (:meth:`check_path`
        of one sample; ``dt=None`` skips the speed check). Sends and reads nothing."""
        self.check_path([[x_A5, x_B5]], dt, name="goal")

    def _start_joints(self) -> tuple[float, float]:
        """Where the next motion starts: the last goal, or (only when it is unknown, after lost
        communication) the present joints."""
        return self._last_goal if self._last_goal is not None else self.joints()

    # ------------------------------------------------------------------ commanding
    def send_joints(self, x_A5: float, x_B5: float, dt: float) -> tuple[int, int]:
        """Checks, then sends the goal pair (mm) in one Sync Write; returns the goal pulses."""
        self.check_goals(x_A5, x_B5, dt)
        pulses = self.to_pulses(0, x_A5), self.to_pulses(1, x_B5)
        if any(abs(p) > EXTENDED_GOAL_LIMIT for p in pulses):
            raise SafetyError("stroke", f"goal pulses {pulses} outside the extended-mode range")
        self._write_goals(pulses)
        self._last_goal = (x_A5, x_B5)
        return pulses

    def _write_goals(self, pulses: tuple[int, int]) -> None:
        self._stopped = False
        self.bus.sync_write(GOAL_POSITION, 4, {i: p.to_bytes(4, "little", signed=True)
                                               for i, p in zip(self.ids, pulses)})

    @contextlib.contextmanager
    def motion(self, control_period_s: float) -> Iterator[None]:
        """The servos' own stop for a motion commanded every ``control_period_s`` s.

        On entry: Bus Watchdog armed with :func:`watchdog_period_s` (torque on, a previous trip
        cleared); if the host then stops sending for longer than that, each servo stops by
        itself. On a clean exit: the watchdog read back (a trip means the motion was cut short:
        :class:`RobotError`) and cleared. Nested motions keep the outer period. On an exception
        it stays armed: :meth:`stop` clears it once torque off is confirmed.
        """
        if self._motion_depth:
            self._motion_depth += 1
            try:
                yield
            finally:
                self._motion_depth -= 1
            return
        units = round(watchdog_period_s(control_period_s, self.watchdog_slack) / WATCHDOG_UNIT_S)
        self._stopped = False
        for s in self.servos:
            s.write("bus_watchdog", 0)
            s.torque_enabled = True
            s.write("bus_watchdog", units)
        self.watchdog_ms = units * WATCHDOG_UNIT_S * 1e3
        self._motion_depth = 1
        try:
            yield
        except RobotError as exc:  # e.g. the sliders never arrived: was it the watchdog?
            with contextlib.suppress(DynamixelError, OSError):
                self._check_watchdog()
            raise exc
        finally:
            self._motion_depth = 0
        self._check_watchdog()
        for s in self.servos:
            s.write("bus_watchdog", 0)
        self.watchdog_ms = None

    def _check_watchdog(self) -> None:
        tripped = [s.id for s in self.servos if s.read("bus_watchdog") == -1]
        if tripped:
            raise RobotError(f"Bus Watchdog of servo {', '.join(map(str, tripped))} tripped "
                             f"during the motion: more than {self.watchdog_ms:.0f} ms passed "
                             "between two instructions, so the servos stopped early (a "
                             "stalled host?)")

    def plan_line(self, x: float, y: float, *, speed: float = 1.0, step_s: float = 0.05,
                  start: tuple[float, float] | None = None) -> tuple[npt.NDArray[np.float64], float]:
        """The goals of a straight line of the platform to (x, y) (mm, model frame) at
        ``speed`` mm/s, from the joints ``start`` (default :attr:`last_goal`): ``(q, dt)`` with
        q (n, 2) x_A5, x_B5 mm, one goal per ``dt`` s, sampled finely enough that no joint step
        exceeds 80 % of ``max_joint_speed``. Sends nothing; the last sample is the exact IK of
        (x, y) (SafetyError if it has none)."""
        if not (math.isfinite(speed) and speed > 0 and math.isfinite(step_s) and step_s > 0):
            raise ValueError(f"speed and step_s must be finite and > 0, got {speed}, {step_s}")
        try:
            target = ik(self.design, x, y)
        except UnreachableError as e:
            check = "interference" if "interference" in e.constraints else "reachability"
            raise SafetyError(check, f"({x}, {y}) mm is not reachable: {', '.join(e.constraints)}"
                              ) from None
        a0, b0 = start if start is not None else self._start_joints()
        p0 = fk(self.design, a0, b0, check_limits=False)
        dist = math.hypot(x - p0.x_P, y - p0.y_P)
        joint_dist = max(abs(target.x_A5 - a0), abs(target.x_B5 - b0))
        duration = max(dist / speed, joint_dist / (0.8 * self.max_joint_speed), step_s)
        n = max(1, math.ceil(duration / step_s))
        f = np.arange(1, n + 1, dtype=np.float64) / n
        pts = np.column_stack([p0.x_P + f * (x - p0.x_P), p0.y_P + f * (y - p0.y_P)])
        line = ik_batch(self.design, pts, check_limits=False)
        q = np.column_stack([line.x_A5, line.x_B5])
        q[-1] = (target.x_A5, target.x_B5)
        return q, duration / n

    def move_to(self, x: float, y: float, *, speed: float = 1.0, step_s: float = 0.05,
                tolerance_mm: float = 0.01, timeout_s: float = 10.0) -> tuple[float, float]:
        """Moves the platform along a straight line to (x, y) (mm, model frame) at ``speed``
        mm/s (:meth:`plan_line`). The whole line is checked (:meth:`check_path`) before the
        first byte; the Bus Watchdog guards it (:meth:`motion`). Returns the position reached.
        """
        start = self._start_joints()
        q, dt = self.plan_line(x, y, speed=speed, step_s=step_s, start=start)
        self.check_path(q, dt, start=start, name=f"the line to ({x}, {y})")
        with self.motion(dt):
            t0 = self.clock()
            for k, (a, b) in enumerate(q):
                self.sleep_until(t0 + k * dt)
                self.send_joints(float(a), float(b), dt)
            self.wait_until_at((float(q[-1, 0]), float(q[-1, 1])), tolerance_mm, timeout_s)
        return self.position()

    def sleep_until(self, deadline: float) -> None:
        """Sleeps until ``clock() >= deadline`` (a drift-free schedule never accumulates sleeps)."""
        remaining = deadline - self.clock()
        if remaining > 0:
            self.sleep(remaining)

    def wait_until_at(self, joints: tuple[float, float], tolerance_mm: float = 0.01,
                      timeout_s: float = 10.0) -> None:
        """Polls until both sliders are within ``tolerance_mm`` of ``joints``."""
        deadline = self.clock() + timeout_s
        while True:
            a, b = self.joints()
            if abs(a - joints[0]) <= tolerance_mm and abs(b - joints[1]) <= tolerance_mm:
                return
            if self.clock() > deadline:
                raise RobotError(f"the sliders did not reach ({joints[0]:.4f}, {joints[1]:.4f}) mm "
                                 f"within {timeout_s} s (at {a:.4f}, {b:.4f})")
            self.sleep(0.02)

    # ------------------------------------------------------------------ homing
    def home_declared(self, x_A5: float, x_B5: float) -> None:
        """Declares where the sliders are now (mm, model frame): the present encoder counts are
        tied to these positions. The pair must be a feasible pose of the design (inside the
        strokes, reachable, free of interference): anything else is no pose of this robot."""
        for name, v, (lo, hi) in (("x_A5", x_A5, self.strokes[0]), ("x_B5", x_B5, self.strokes[1])):
            if not (math.isfinite(v) and lo <= v <= hi):
                raise SafetyError("stroke", f"declared {name} = {v} mm is outside [{lo}, {hi}] mm")
        try:
            fk(self.design, x_A5, x_B5, check_limits=True)
        except UnreachableError as e:
            check = "interference" if "interference" in e.constraints else "reachability"
            raise SafetyError(check, f"declared joints ({x_A5}, {x_B5}) mm are not a feasible "
                              f"pose: {', '.join(e.constraints)}") from None
        self._forget_home()
        pulses = self.read_pulses()
        log.info("homing: declared x_A5 = %g mm, x_B5 = %g mm at counts %d, %d", x_A5, x_B5, *pulses)
        for axis, x in ((0, x_A5), (1, x_B5)):
            self._ref[axis] = (float(x), pulses[axis])
            self.servos[axis].mark_homed()
        self._last_goal = (float(x_A5), float(x_B5))  # torque is on: the servos hold here
        self._remember_home()

    def home_hard_stop(self, axis: int, direction: int, stop_mm: float | None = None, *,
                       speed: float = 0.5, current_threshold_a: float = 1.0,
                       stall_velocity: int = 2, stall_polls: int = 5, back_off_mm: float = 0.5,
                       travel_mm: float | None = None, poll_s: float = 0.02,
                       timeout_s: float | None = None) -> int:
        """Homes one axis (0 = A, 1 = B) against its hard stop in ``direction`` (−1 or +1, in mm).

        The axis moves at ``speed`` mm/s (Profile Velocity) towards the stop; a stall is Present
        Current above ``current_threshold_a`` (the position loop pushing against the stop; only
        on models that sense current) or ``|Present Velocity| <= stall_velocity`` (0.229 rpm
        units) for ``stall_polls`` polls in a row. The count at the stall is tied to ``stop_mm``
        (default: the stroke end in that direction), the axis backs off by ``back_off_mm``, and
        the profile is restored. The safety checks cannot apply during the search (the position
        is unknown); keep the other axis where the mechanism allows this axis's full travel. The
        Bus Watchdog guards the search (:meth:`motion`, one period per poll). Returns the stop's
        count.
        """
        if direction not in (-1, 1) or axis not in (0, 1):
            raise ValueError(f"axis must be 0/1 and direction -1/+1, got {axis}, {direction}")
        lo, hi = self.strokes[axis]
        stop_mm = (lo if direction < 0 else hi) if stop_mm is None else float(stop_mm)
        travel_mm = (hi - lo) + 5.0 if travel_mm is None else travel_mm
        timeout_s = travel_mm / speed * 1.2 + 2.0 if timeout_s is None else timeout_s
        servo = self.servos[axis]
        sign = self.transmission.signs[axis] * direction
        ppm = self.transmission.pulses_per_mm
        profile = max(1, round(speed / self.transmission.mm_per_s(0.229)))
        self._forget_home()
        self._ref[axis] = None
        self._last_goal = None
        servo.needs_homing = True
        name = "AB"[axis]
        log.info("homing: axis %s towards its %s stop at %g mm/s (at most %.0f s)", name,
                 "low" if direction < 0 else "high", speed, timeout_s)
        with self.motion(poll_s):
            servo.set_profile(profile, 0)
            start = servo.present_position
            servo.goal_position = start + sign * round(travel_mm * ppm)
            still = 0
            deadline = self.clock() + timeout_s
            while True:
                self.sleep(poll_s)
                pushing = (servo.senses_current
                           and abs(servo.present_current_a) >= current_threshold_a)
                velocity = abs(servo.present_velocity)
                position = servo.present_position  # one read: the log below must not add one
                moved = abs(position - start) > stall_velocity
                still = still + 1 if velocity <= stall_velocity and moved else 0
                log.debug("homing: axis %s at count %d, velocity %d, %s", name, position, velocity,
                          "pushing" if pushing else "moving")
                if pushing or still >= stall_polls:
                    break
                if self.clock() > deadline:
                    servo.goal_position = servo.present_position
                    raise RobotError(f"axis {'AB'[axis]}: no hard stop found within {travel_mm} mm")
            stop = servo.present_position
            log.info("homing: axis %s stop found at count %d (%s); backing off %g mm", name, stop,
                     "current" if pushing else "stalled", back_off_mm)
            servo.goal_position = stop - sign * round(back_off_mm * ppm)
            t_back = self.clock() + back_off_mm / speed + 0.2
            while self.clock() < t_back:  # keep talking: the watchdog is armed
                self.sleep(poll_s)
                servo.ping()
            servo.set_profile(0, 0)
        self._ref[axis] = (stop_mm, stop)
        servo.mark_homed()
        log.info("homing: axis %s homed: count %d is %g mm", name, stop, stop_mm)
        if all(self.homed):
            self._last_goal = self.joints()
            self._remember_home()
        return stop

    def home_hard_stops(self, **kwargs: float) -> tuple[int, int]:
        """Homes axis A against its low stop, then axis B against its high stop (for the
        paper's design both searches stay inside the workspace, the carriages moving apart)."""
        return self.home_hard_stop(0, -1, **kwargs), self.home_hard_stop(1, +1, **kwargs)  # type: ignore[arg-type]

    # ------------------------------------------------------------------ homing that lasts
    @property
    def home_key(self) -> str:
        """The key of this robot's home in a :class:`HomeStore` (port, IDs, models, firmware)."""
        if self._home_key is None:
            self._home_key = robot_key(self.bus.url, [
                (s.id, s.table.model_number, s.read("firmware_version")) for s in self.servos])
        return self._home_key

    def _transmission_entry(self) -> dict[str, object]:
        return {"pulses_per_mm": self.transmission.pulses_per_mm,
                "signs": list(self.transmission.signs)}

    def _remember_home(self) -> None:
        """Token to both servos' RAM, then the home to the store (a lost write loses nothing:
        a token that does not match is a lost home)."""
        if self.home_store is None:
            return
        token = new_token()
        for s in self.servos:
            self.bus.write(s.id, TOKEN_ADDRESS, token.to_bytes(TOKEN_SIZE, "little"))
        self.home_store.put(self.home_key, {
            "token": token, "refs": [list(r) for r in self._ref if r is not None],
            "transmission": self._transmission_entry(), "ids": list(self.ids)})
        self.home_status = "saved"

    def _forget_home(self) -> None:
        if self.home_store is not None:
            self.home_store.put(self.home_key, None)
        self.home_status = "not homed"

    def _restore_home(self, modes_kept: bool) -> None:
        assert self.home_store is not None
        entry = self.home_store.get(self.home_key)
        if entry is None:
            self.home_status = "not homed"
            return
        tokens = [self.bus.read_int(s.id, TOKEN_ADDRESS, TOKEN_SIZE, signed=False)
                  for s in self.servos]
        if not modes_kept:
            why = "lost: an Operating Mode was changed since homing (the turn count reset)"
        elif any(t != entry.get("token") for t in tokens):
            why = ("lost: the servos' RAM was reset (power cycle or reboot) since homing, so "
                   "their turn count is gone")
        elif entry.get("transmission") != self._transmission_entry():
            why = "lost: it was made with another transmission (pitch, signs)"
        else:
            self._ref = [(float(x), int(p)) for x, p in entry["refs"]]
            for s in self.servos:
                s.mark_homed()
            self._last_goal = self.joints()
            self.home_status = "restored"
            return
        self.home_store.put(self.home_key, None)
        self.home_status = why

    # ------------------------------------------------------------------ stopping
    def stop(self) -> StopReport:
        """Safe stop: goal = present position, torque off, then Torque Enable read back from
        each servo; errors on the way are swallowed so that every servo gets its chance (the
        port may be dead). Once torque off is confirmed on both, the Bus Watchdog is cleared;
        otherwise it stays armed, the servos' own stop. Returns (and keeps in
        :attr:`last_stop`) a :class:`StopReport` of what was confirmed."""
        self.stopping = True
        try:
            return self._stop()
        finally:
            self.stopping = False

    def _stop(self) -> StopReport:
        present: tuple[int, int] | None = None
        try:
            r = self.bus.sync_read(list(self.ids), PRESENT_POSITION, 4)
            if r.ok:
                v = r.ints()
                present = (v[self.ids[0]], v[self.ids[1]])
                self._write_goals(present)
        except (DynamixelError, OSError):
            present = None
        torque_off: list[bool | None] = []
        for s in self.servos:
            try:
                s.write("torque_enable", 0, check_alert=False)
                torque_off.append(s.read("torque_enable", check_alert=False) == 0)
            except (DynamixelError, OSError):
                torque_off.append(None)
        if all(t is True for t in torque_off):
            try:
                for s in self.servos:
                    s.write("bus_watchdog", 0, check_alert=False)
                self.watchdog_ms = None
            except (DynamixelError, OSError):
                pass
        self._last_goal = (self.to_mm(0, present[0]), self.to_mm(1, present[1])
                           ) if present is not None and all(self.homed) else None
        report = StopReport(self.ids, (torque_off[0], torque_off[1]), present is not None,
                            self.watchdog_ms)
        self.last_stop = report
        self._stopped = True
        return report

    close = stop


def _attach(exc: BaseException, report: StopReport) -> None:
    """Keep the stop's report on the exception that caused it (for the CLI's last line)."""
    with contextlib.suppress(AttributeError):
        exc.stop_report = report  # type: ignore[attr-defined]


# ---------------------------------------------------------------------- the emulated robot
def emulated_servos(design: Design, transmission: Transmission | None = None, *,
                    home: tuple[float, float] | None = None, ids: Sequence[int] = (1, 2),
                    clock: Callable[[], float] = time.monotonic,
                    zero_mm: tuple[float, float] = (0.0, 0.0), baud: int = 57600,
                    table: ControlTable = MX64_2) -> list[VirtualServo]:
    """Two emulated servos of model ``table`` (default MX-64(2.0)) in mode 4, each on a lead
    screw with hard stops at its stroke ends.

    Shaft pulses are ``sign·(x − zero_mm)·pulses_per_mm``; ``home`` (default: the start of the
    paper's circle, X = (110, 90)) is where the carriages are at power-on. Present Position then
    starts within one turn, as on hardware: the turn count is lost and the robot must home. The
    servo's dynamics are the emulator's model: speed capped at the model's no-load speed (MX-64:
    63 rpm, 2.1 mm/s), a 5 ms first-order lag, whole-pulse encoder counts (1/2048 mm); nothing
    is tuned.
    ``baud`` sets Baud Rate (8) (57600 is the factory default).
    """
    from .dynamixel.virtual_servo import BAUD_RATES, VirtualServo

    codes = {bps: code for code, bps in BAUD_RATES.items()}
    if baud not in codes:
        raise ValueError(f"baud must be one of {sorted(codes)}, got {baud}")

    t = transmission or Transmission()
    if home is None:
        s = ik(design, 110.0, 90.0)
        home = (s.x_A5, s.x_B5)
    servos = []
    for axis, (x, (lo, hi)) in enumerate(zip(home, (design.x_A5_range, design.x_B5_range))):
        sign, ppm = t.signs[axis], t.pulses_per_mm
        ends = sorted((sign * (lo - zero_mm[axis]) * ppm, sign * (hi - zero_mm[axis]) * ppm))
        servo = VirtualServo(ids[axis], clock=clock, position_limits=(ends[0], ends[1]),
                             initial_position=sign * (x - zero_mm[axis]) * ppm, table=table)
        servo.mem[11] = 4
        servo.mem[8] = codes[baud]
        servos.append(servo)
    return servos


def emulated_robot(design: Design, transmission: Transmission | None = None, **kwargs: object
                   ) -> Emulator:
    """An :class:`~planar2t.dynamixel.Emulator` with :func:`emulated_servos` (same keywords plus
    the Emulator's: ``faults``, ``seed``, ``wire_timing``, ``latency_s``)."""
    from .dynamixel.emulator import Emulator

    servo_keys = {"home", "ids", "clock", "zero_mm", "baud", "table"}
    servos = emulated_servos(design, transmission,
                             **{k: v for k, v in kwargs.items() if k in servo_keys})  # type: ignore[arg-type]
    return Emulator(servos, **{k: v for k, v in kwargs.items() if k not in servo_keys})  # type: ignore[arg-type]


class ScaledClock:
    """A monotonic clock running ``scale`` times faster than real time, with its own ``sleep``:
    share it between the emulator and the robot so that physics and schedule scale together."""

    def __init__(self, scale: float = 1.0) -> None:
        if not scale > 0:
            raise ValueError(f"scale must be > 0, got {scale}")
        self.scale = scale
        self._t0 = time.monotonic()

    def __call__(self) -> float:
        return (time.monotonic() - self._t0) * self.scale

    def sleep(self, dt: float) -> None:
        if dt > 0:
            time.sleep(dt / self.scale)


@contextlib.contextmanager
def emulator_session(design: Design | None = None, transmission: Transmission | None = None, *,
                     ids: Sequence[int] = (1, 2), home: tuple[float, float] | None = None,
                     time_scale: float = 1.0, baud: int = 57600, watchdog_slack: float = 4.0,
                     **emulator_kwargs: object) -> Iterator[tuple[Robot, Emulator]]:
    """A :class:`Robot` on the emulated robot served on a real pty, and the emulator.

    ``home``: carriage positions at power-on (mm; default the circle's start); the robot is not
    homed. ``time_scale`` runs the emulator's physics and the robot's schedule on one
    :class:`ScaledClock`; a scaled clock magnifies the host's hiccups by the same factor, so the
    emulated servos' Bus Watchdog counts host time (its unit widened by the scale: the register
    caps the period at 2.54 s, which a scaled clock would otherwise shrink in real time), and the
    period is widened by ``watchdog_slack`` (default 4: an emulated robot endangers nobody, and
    a busy machine should not cut a demo or a test short).
    ``table`` picks the servo model; other keywords go to the Emulator (``faults``, ``seed``,
    ...). The robot is stopped (torque off) on leaving.

    Parameters
    ----------
    design : Design, optional
        The mechanism (mm, rad); the paper's prototype by default.
    transmission : Transmission, optional
        Lead screws and frames; the prototype's by default.
    ids : sequence of int, optional
        The emulated servos' IDs (axis A, axis B).
    home : tuple of two float, optional
        Carriage positions x_A5, x_B5 at power-on (mm).
    time_scale : float, optional
        How many times faster than real time the emulator and the schedule run.
    baud : int, optional
        Baud rate of the pty link (bit/s).
    watchdog_slack : float, optional
        Factor widening the Bus Watchdog period.
    **emulator_kwargs
        Passed to the emulator (``table``, ``faults``, ``seed``, ...).

    Yields
    ------
    tuple of (Robot, Emulator)
        The robot, not homed, and the emulator serving it.

    Examples
    --------
    >>> import planar2t as p2t
    >>> with p2t.emulator_session(time_scale=4) as (robot, emu):
    ...     start = p2t.ik(robot.design, 110.0, 90.0)
    ...     robot.home_declared(start.x_A5, start.x_B5)
    ...     [round(q, 3) for q in robot.joints()]
    [66.411, 153.589]
    """
    from .dynamixel import Bus

    design = design or Design.paper()
    clock = ScaledClock(time_scale)
    emu = emulated_robot(design, transmission, home=home, ids=ids, clock=clock, baud=baud,
                         **emulator_kwargs)
    for servo in emu.servos:
        servo.watchdog_unit_s = WATCHDOG_UNIT_S * time_scale
    with emu.serve_pty() as server, Bus(server.path, baud) as bus, \
            Robot(design, bus, ids, transmission, clock=clock, sleep=clock.sleep,
                  watchdog_slack=watchdog_slack) as robot:
        yield robot, emu
