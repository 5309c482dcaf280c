"""The hardware commands of the ``planar2t`` CLI: ``home``, ``move X Y``, ``run circle``, and
``emulator`` (a persistent emulated robot on a pty).

Without ``--port`` the motion commands run against a fresh emulated robot (two MX-64(2.0) on lead
screws with hard stops at the stroke ends, :func:`planar2t.robot.emulated_robot`) over a real
pseudo-terminal, homed where it is built. With ``--port`` (a U2D2, or the pty that ``planar2t
emulator`` prints) the home made by ``planar2t home`` lasts for the commands after it while the
servos stay powered (:mod:`planar2t.home_store`; ``--state FILE`` picks the file), so ``home``,
``move`` and ``run`` are separate commands, as on hardware.

Every option, the path file of ``run`` and the places ``--log``, ``--plot``, ``--animate`` and
``--state`` will write to are checked before the port is opened: bad input known in advance
sends nothing.

Exit status: 0 success; 2 bad input (an option's value, a file that cannot be read or written:
nothing is sent if it is known before the motion; after a run, a figure that cannot be written
leaves the table printed and the log written); 3 unreachable; 4 refused by a safety check
(nothing moved); 5 hardware or communication fault (a port that cannot be opened, a device that
vanished, a servo that does not answer); 130 Ctrl-C (SIGINT), 143 SIGTERM, 129 SIGHUP (128 +
the signal's number); 141 when stdout is closed (``| head -1``): quiet, stdout pointed at
``/dev/null``. Every failure is one line on stderr starting with ``planar2t: `` (with ``--json``
one JSON object, :func:`planar2t._failure.fail`). On every way out
the servos are stopped and torque turned off, and the line says what was read back: "torque off
(read back)", or, when the bus is gone, that the torque state is unknown and the servos' Bus
Watchdog stops them within its period.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import signal
import sys
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from ._core import Design
from ._failure import fail
from ._logs import end_progress
from .design import load_design
from .dynamixel import BAUD_RATES, Bus, DynamixelError
from .dynamixel.protocol import MAX_ID
from .errors import UnreachableError
from .home_store import HomeStore, default_path
from .kinematics import ik
from .robot import Robot, RobotError, SafetyError, StopReport, Transmission, emulator_session

#: The start of the paper's circle in the model frame (eq. 40 minus the offsets).
START = (110.0, 90.0)
#: Signals that stop a motion like Ctrl-C does.
STOP_SIGNALS = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP")
                     if hasattr(signal, n))


class Interrupted(KeyboardInterrupt):
    """SIGINT, SIGTERM or SIGHUP arrived; ``signum`` says which. A KeyboardInterrupt, so every
    stop path that handles Ctrl-C handles it."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


class StdoutClosed(Exception):  # noqa: N818 (a condition, not a failure)
    """The reader of stdout has gone (``| head -1``, ``| true``): the command goes quiet."""


def _print(text: str) -> None:
    """One line of the command's output; flushed, so that a closed stdout shows up here."""
    end_progress()  # on a terminal, the output must not continue the homing's progress line
    try:
        print(text, flush=True)
    except BrokenPipeError:
        raise StdoutClosed from None


def _silence_stdout() -> None:
    # The interpreter flushes stdout once more on exit: let that go to /dev/null, not to the
    # closed pipe (which would print "Exception ignored ... BrokenPipeError").
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, sys.stdout.fileno())
    except (AttributeError, ValueError, OSError):
        pass  # stdout is not a file (captured): there is no final flush to a pipe
    finally:
        os.close(devnull)


class _Session:
    """One command's robot and the stop signals it received."""

    def __init__(self) -> None:
        self.robot: Robot | None = None
        self.signals: list[int] = []

    def on_signal(self, signum: int, frame: object) -> None:
        first = not self.signals
        self.signals.append(signum)
        # Raise once, and never inside a stop: the stop that the first signal started (or the
        # clean one in progress) must finish; the exit status still reports the signal.
        if first and not (self.robot is not None and self.robot.stopping):
            raise Interrupted(signum)

    @contextlib.contextmanager
    def catching_signals(self) -> Iterator[None]:
        if threading.current_thread() is not threading.main_thread():
            yield
            return
        old = {sig: signal.signal(sig, self.on_signal) for sig in STOP_SIGNALS}
        try:
            yield
        finally:
            for sig, handler in old.items():
                signal.signal(sig, handler)


def _design(args: argparse.Namespace) -> Design:
    return load_design(args.design) if getattr(args, "design", None) is not None else Design.paper()


@contextlib.contextmanager
def open_robot(args: argparse.Namespace, session: _Session) -> Iterator[Robot]:
    """A :class:`Robot` on ``--port`` (with the home store) or, without it, on a fresh
    emulator served on a pty."""
    design = _design(args)
    transmission = Transmission(signs=tuple(args.signs))
    ids = tuple(args.ids)
    if args.port:
        store = HomeStore(args.state)
        with Bus(args.port, args.baud) as bus, \
                Robot(design, bus, ids, transmission, home_store=store,
                      watchdog_slack=args.watchdog_slack) as robot:
            session.robot = robot
            yield robot
        return
    home = tuple(args.emulator_home) if getattr(args, "emulator_home", None) else None
    with emulator_session(design, transmission, ids=ids, home=home,
                          time_scale=args.time_scale, baud=args.baud) as (robot, _):
        session.robot = robot
        yield robot


def _homing(args: argparse.Namespace) -> str:
    """--home, or its default: "declared" for `home` and for a fresh emulator, else "stored"."""
    if args.home:
        return str(args.home)
    return "stored" if args.port and args.command != "home" else "declared"


def _home(robot: Robot, args: argparse.Namespace) -> None:
    how = _homing(args)
    if how == "stored":
        if not all(robot.homed):
            raise SafetyError("not homed", f"no saved home for these servos ({robot.home_status}"
                              f"); run `planar2t home --port {args.port}` first")
        return
    if how == "stops":
        robot.home_hard_stops()
        return
    if args.at:
        a, b = args.at
    else:
        s = ik(robot.design, *START)
        a, b = s.x_A5, s.x_B5
    robot.home_declared(a, b)


def _emit(args: argparse.Namespace, data: dict[str, Any]) -> None:
    if args.json:
        _print(json.dumps(data, indent=2))
    else:
        width = max(len(k) for k in data)
        for k, v in data.items():
            _print(f"{k:<{width}}  {v:.6f}" if isinstance(v, float) else f"{k:<{width}}  {v}")


def cmd_home(args: argparse.Namespace, session: _Session) -> int:
    with open_robot(args, session) as robot:
        _home(robot, args)
        a, b = robot.joints()
        x, y = robot.position()
        _emit(args, {"x_A5": a, "x_B5": b, "x_P": x, "y_P": y, "method": _homing(args),
                     "home": robot.home_status})
    return 0


def cmd_move(args: argparse.Namespace, session: _Session) -> int:
    with open_robot(args, session) as robot:
        _home(robot, args)
        x, y = robot.move_to(args.x, args.y, speed=args.speed)
        a, b = robot.joints()
        _emit(args, {"x_P": x, "y_P": y, "x_A5": a, "x_B5": b})
    return 0


def _trajectory(path: str) -> Any:
    """The path of ``run``: the paper's circle, or a CSV file read and checked now."""
    from .control import Trajectory, paper_circle

    if path == "circle":
        return paper_circle()
    try:
        return Trajectory.from_csv(path)
    except OSError as e:
        raise ValueError(f"cannot read the path file {path}: {e.strerror or e}") from None
    except UnicodeDecodeError:
        raise ValueError(f"cannot read the path file {path}: not UTF-8 text (a CSV of t, x, y "
                         "was expected)") from None


def _written(option: str, path: Path, write: Any) -> None:
    """``write()`` a result file, a failure being bad input that names the file."""
    try:
        write()
    except OSError as e:
        raise ValueError(f"cannot write {option} {path}: {e.strerror or e}") from None


def cmd_run(args: argparse.Namespace, session: _Session) -> int:
    from .experiment import rmse_table, run_trajectory

    trajectory = _trajectory(args.path)
    with open_robot(args, session) as robot:
        _home(robot, args)
        result = run_trajectory(robot, trajectory, args.controller, log=args.log, port=args.port)
    # The table first: a figure that cannot be written below must not lose the run.
    table = result.rmse()
    if args.json:
        _print(json.dumps(table.to_dict(), indent=2))
    else:
        _print(rmse_table({args.controller: result}, paper=args.path == "circle"))
        _print(f"steps: {table['steps']}" + (f", log: {args.log}" if args.log else ""))
    if args.plot:
        from ._mpl import FIGURE_FORMATS
        from .plotting_experiment import save_experiment_figure, write_experiment_figures

        if args.plot.suffix.lower().lstrip(".") in FIGURE_FORMATS:
            _written("--plot", args.plot, lambda: save_experiment_figure(result, args.plot))
        else:
            _written("--plot", args.plot,
                     lambda: write_experiment_figures({args.controller: result}, args.plot))
    if args.animate:
        from .animation import animate

        _written("--animate", args.animate, lambda: animate(_design(args), result, args.animate))
    return 0


def _stop_line(exc: BaseException | None, session: _Session) -> str:
    """What the stop confirmed (only that), for the command's last line."""
    report: StopReport | None = getattr(exc, "stop_report", None)
    if report is None and session.robot is not None:
        report = session.robot.last_stop
    return report.message() if report is not None else "no motion was commanded"


def _one_line(text: object) -> str:
    """A message on one line (a list of likely causes joined with "; ")."""
    head, *rest = [line.strip().removeprefix("- ") for line in str(text).splitlines()] or [""]
    return " ".join([head, "; ".join(r for r in rest if r)]).strip()


def _guard(handler: Any) -> Any:
    def run(args: argparse.Namespace) -> int:
        session = _Session()
        as_json = bool(args.json)
        try:
            _check_options(args)
            with session.catching_signals():
                rc = int(handler(args, session))
        except StdoutClosed:
            # The stop ran on the way out, as on any exit; it is not a fault, and not worth a word.
            _silence_stdout()
            return 141
        except SafetyError as e:
            return fail(as_json, "safety", f"{_one_line(e)}; {_stop_line(e, session)}")
        except UnreachableError as e:
            return fail(as_json, "unreachable", f"{_one_line(e)}{_stop_tail(e, session)}",
                        constraints=e.constraints)
        except (ValueError, TypeError) as e:
            return fail(as_json, "bad_input", f"{_one_line(e)}{_stop_tail(e, session)}")
        except (RobotError, DynamixelError, OSError) as e:
            return fail(as_json, "hardware", f"{_one_line(e)}; {_stop_line(e, session)}")
        except KeyboardInterrupt as e:
            signum = e.signum if isinstance(e, Interrupted) else signal.SIGINT
            return _interrupted(as_json, int(signum), _stop_line(e, session))
        if session.signals:  # it arrived while the final stop ran: report it all the same
            return _interrupted(as_json, session.signals[0], _stop_line(None, session))
        return rc
    return run


def _interrupted(as_json: bool, signum: int, stop: str) -> int:
    return fail(as_json, "interrupted", f"interrupted by {signal.Signals(signum).name}; {stop}",
                code=128 + signum)


def _stop_tail(exc: BaseException, session: _Session) -> str:
    """``_stop_line`` after "; " if a stop ran (bad input found before the port: nothing)."""
    ran = session.robot is not None or getattr(exc, "stop_report", None) is not None
    return f"; {_stop_line(exc, session)}" if ran else ""


# -- the options, checked before the port is opened -------------------------------------------

def _finite(name: str, values: Any, what: str, *, above: float | None = None,
            least: float | None = None) -> None:
    """``values`` (one number or several) are finite, and > ``above`` or >= ``least``."""
    several = isinstance(values, (list, tuple))
    numbers = list(values) if several else [values]
    if all(math.isfinite(v) and (above is None or v > above) and (least is None or v >= least)
           for v in numbers):
        return
    got = " ".join(f"{v:g}" for v in numbers)
    need = "finite numbers" if several else "a finite number"
    need += f" > {above:g}" if above is not None else f" >= {least:g}" if least is not None else ""
    raise ValueError(f"{name} must be {need} ({what}), got {got}")


def _check_ids(ids: list[int]) -> None:
    if len(set(ids)) != 2 or not all(0 <= i <= MAX_ID for i in ids):
        raise ValueError(f"--ids must be two different servo IDs in 0..{MAX_ID}, got "
                         f"{' '.join(map(str, ids))}")


def _check_baud(baud: int) -> None:
    if baud not in BAUD_RATES.values():
        raise ValueError(f"--baud must be one of {', '.join(map(str, BAUD_RATES.values()))} "
                         f"(the emulated servos' rates), got {baud}")


def _writable(option: str, path: Path | None, *, makes_dirs: bool, directory: bool = False
              ) -> None:
    """``path`` can be written: a file (not a directory) whose directory exists or, with
    ``makes_dirs``, can be made (the nearest existing ancestor is a writable directory); with
    ``directory``, a directory to write into."""
    if path is None:
        return
    if path.is_dir() != directory and path.exists():
        raise ValueError(f"cannot write {option} {path}: it is "
                         f"{'not ' if directory else ''}a directory")
    parent = path if directory else path.parent
    if not makes_dirs and not parent.exists():
        raise ValueError(f"cannot write {option} {path}: no directory {parent}")
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise ValueError(f"cannot write {option} {path}: {parent} is not a directory")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValueError(f"cannot write {option} {path}: {parent} is not writable")


def _check_options(args: argparse.Namespace) -> None:
    """Bad values of the hardware commands' options, refused by name before anything is sent."""
    if args.command == "move":
        _finite("X", args.x, "mm")
        _finite("Y", args.y, "mm")
        _finite("--speed", args.speed, "mm/s", above=0)
    if args.port is not None and not args.port:
        raise ValueError("--port must name a serial port, got ''")
    if args.port:
        if args.baud <= 0:
            raise ValueError(f"--baud must be a positive integer (bit/s), got {args.baud}")
    else:
        _check_baud(args.baud)
    _check_ids(args.ids)
    _finite("--time-scale", args.time_scale, "a factor", above=0)
    _finite("--watchdog-slack", args.watchdog_slack, "a factor", above=0)
    if args.at is not None:
        _finite("--at", args.at, "mm")
    if args.emulator_home is not None:
        _finite("--emulator-home", args.emulator_home, "mm")
    if args.port:
        _writable("--state", args.state or default_path(), makes_dirs=True)
    if args.command == "run":
        from ._mpl import FIGURE_FORMATS

        _writable("--log", args.log, makes_dirs=False)
        _writable("--plot", args.plot, makes_dirs=True,
                  directory=args.plot is not None
                  and args.plot.suffix.lower().lstrip(".") not in FIGURE_FORMATS)
        _writable("--animate", args.animate, makes_dirs=True)


def _options(p: argparse.ArgumentParser, command: str) -> None:
    p.add_argument("--port", metavar="URL", help="serial port or pyserial URL (default: the emulator)")
    p.add_argument("--baud", type=int, default=57600, help="baud rate (default 57600, the factory default)")
    p.add_argument("--ids", type=int, nargs=2, default=[1, 2], metavar=("ID_A", "ID_B"),
                   help="servo IDs of the x_A5 and x_B5 axes (default 1 2)")
    p.add_argument("--signs", type=int, nargs=2, default=[1, 1], choices=[-1, 1], metavar=("SA", "SB"),
                   help="+1/-1: direction of positive pulses along +x, per axis (default 1 1)")
    p.add_argument("--home", choices=["declared", "stops", "stored"],
                   help="homing: 'declared' (the carriages are at --at now), 'stops' (hard "
                        "stops) or 'stored' (the home saved by `planar2t home`) ("
                        + ("default declared)" if command == "home" else
                           "default: stored with --port, declared on the emulator)"))
    p.add_argument("--state", metavar="FILE", type=Path,
                   help="home state file (default $PLANAR2T_STATE or "
                        "~/.local/state/planar2t/homes.json)")
    p.add_argument("--at", type=float, nargs=2, metavar=("XA5", "XB5"),
                   help="declared joint positions, mm, model frame (default: the circle's start, "
                        "66.411 153.589)")
    p.add_argument("--time-scale", type=float, default=1.0, help=argparse.SUPPRESS)
    p.add_argument("--watchdog-slack", type=float, default=1.0, help=argparse.SUPPRESS)
    p.add_argument("--emulator-home", type=float, nargs=2, help=argparse.SUPPRESS)
    p.add_argument("--design", metavar="FILE.toml", help="design file (default: the paper's prototype)")
    p.add_argument("--json", action="store_true", help="machine-readable output")


def cmd_emulator(args: argparse.Namespace) -> int:
    """Serve the emulated robot on a pty until SIGINT/SIGTERM/SIGHUP; SIGUSR1 power-cycles it."""
    import time

    from .dynamixel import known_models, table_for
    from .robot import emulated_robot

    _check_baud(args.baud)
    _check_ids(args.ids)
    if args.at is not None:
        _finite("--at", args.at, "mm")
    _finite("--latency-ms", args.latency_ms, "ms", least=0)
    by_name = {name.lower(): number for number, name in known_models().items()}
    if args.model.lower() not in by_name:
        raise ValueError(f"--model must be one of {', '.join(known_models().values())}, "
                         f"got {args.model!r}")
    table = table_for(by_name[args.model.lower()])
    design = _design(args)
    emu = emulated_robot(design, Transmission(signs=tuple(args.signs)), ids=tuple(args.ids),
                         home=tuple(args.at) if args.at else None, baud=args.baud, table=table,
                         wire_timing=args.wire_timing, latency_s=args.latency_ms / 1e3)
    for servo in emu.servos:
        servo.goal_log_max = 100_000  # a server may run for hours
    power_cycles: list[int] = []
    stop: list[int] = []
    old = {sig: signal.signal(sig, lambda n, f: stop.append(n)) for sig in STOP_SIGNALS}
    if hasattr(signal, "SIGUSR1"):
        old[signal.SIGUSR1] = signal.signal(signal.SIGUSR1, lambda n, f: power_cycles.append(n))
    try:
        with emu.serve_pty() as server:
            _print(server.path)
            print(f"planar2t emulator: two {table.model_name} IDs {args.ids} at {args.baud} "
                  f"bit/s on {server.path} (pid {os.getpid()}); SIGUSR1 power-cycles them, "
                  "Ctrl-C stops", file=sys.stderr, flush=True)
            while not stop:
                time.sleep(0.05)
                while power_cycles:
                    power_cycles.pop()
                    with emu.lock:
                        for servo in emu.servos:
                            servo.reboot()  # RAM reset, turn count lost: as a power cycle
    except StdoutClosed:  # nobody can read the path: no client will come
        _silence_stdout()
        return 141
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)
    return 0


def _animation_file(text: str) -> Path:
    from .animation import writer_for

    try:
        writer_for(text, 10.0)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return Path(text)


def add_hardware_commands(subparsers: Any) -> None:
    """Registers ``home``, ``move``, ``run`` and ``emulator`` on an argparse ``subparsers``
    object."""
    p = subparsers.add_parser("home", help="home the two lead screws (declared or hard stops)")
    _options(p, "home")
    p.set_defaults(func=_guard(cmd_home))

    p = subparsers.add_parser("move", help="move the platform to X Y (mm, model frame)")
    p.add_argument("x", type=float, metavar="X", help="x_P of the goal (mm, model frame)")
    p.add_argument("y", type=float, metavar="Y", help="y_P of the goal (mm, model frame)")
    p.add_argument("--speed", type=float, default=1.0, help="platform speed, mm/s (default 1)")
    _options(p, "move")
    p.set_defaults(func=_guard(cmd_move))

    p = subparsers.add_parser("run", help="run the circle of Sec. V (or a CSV path t,x,y) and log it")
    p.add_argument("path", metavar="circle|FILE.csv", help="'circle' or a CSV of t, x, y (s, mm)")
    p.add_argument("--controller", choices=["open", "pid"], default="open",
                   help="open loop or the joint-space PID of eqs. 41-43 (default open)")
    p.add_argument("--log", metavar="FILE.csv", type=Path, help="write the step log here")
    p.add_argument("--plot", metavar="FILE|DIR", type=Path,
                   help="write the Fig. 15/16 figure: FILE.png/.svg/.pdf, or into DIR as PNG")
    p.add_argument("--animate", metavar="FILE", type=_animation_file,
                   help="write the run animated, desired vs measured (.gif; .mp4 with ffmpeg)")
    _options(p, "run")
    p.set_defaults(func=_guard(cmd_run))

    p = subparsers.add_parser("emulator", help="serve an emulated robot on a pty (prints its path)")
    p.add_argument("--ids", type=int, nargs=2, default=[1, 2], metavar=("ID_A", "ID_B"),
                   help="servo IDs of the x_A5 and x_B5 axes (default 1 2)")
    p.add_argument("--baud", type=int, default=57600, help="servo baud rate (default 57600)")
    p.add_argument("--model", default="MX-64(2.0)",
                   help="servo model: MX-64(2.0), XM430-W350, XL430-W250, XM540-W270, "
                        "XC430-W150 (default MX-64(2.0))")
    p.add_argument("--signs", type=int, nargs=2, default=[1, 1], choices=[-1, 1],
                   metavar=("SA", "SB"),
                   help="+1/-1: direction of positive pulses along +x, per axis (default 1 1)")
    p.add_argument("--at", type=float, nargs=2, metavar=("XA5", "XB5"),
                   help="carriage positions at power-on, mm (default: the circle's start)")
    p.add_argument("--wire-timing", action="store_true",
                   help="delay replies by wire time, return delay and latency")
    p.add_argument("--latency-ms", type=float, default=0.0,
                   help="USB latency added to each reply with --wire-timing (ms, default 0)")
    p.add_argument("--design", metavar="FILE.toml", help="design file (default: the paper's prototype)")
    p.set_defaults(func=cmd_emulator)
