"""The ``planar2t`` command line.

Every command takes ``--design FILE.toml`` (default: the paper's prototype) and ``--json`` for
machine-readable output; human output is a readable table.

Exit status (:data:`EXIT_CODES`); every failure is one line on stderr starting with "planar2t: ":

- 0 success; 1 ``report``: a row of the paper vs planar2t misses;
- 2 bad input: a value, a file or folder that cannot be read or written, a config, out of memory;
- 3 a pose or joint pair the mechanism cannot take;
- 4 a safety check refused a motion; 5 a hardware or communication fault;
- 128 + N on signal N: 130 Ctrl-C (SIGINT), 143 SIGTERM, 129 SIGHUP;
- 141 stdout closed (``| head -1``): nothing more is printed, as a pipeline expects.

With ``--json`` the failure is one JSON object on stderr instead of the line, the exit status the
same (:func:`planar2t._failure.fail`). ``-v``/``-vv`` before the command log to stderr
(:mod:`planar2t._logs`), ``-q`` turns off the progress shown on a terminal.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import re
import signal
import sys
import threading
from collections.abc import Callable, Iterator, Sequence
from typing import TYPE_CHECKING, Any, NoReturn

from . import __version__, _stops
from ._core import Design, Grid
from ._failure import fail, parameter_of
from ._json import dumps
from ._logs import logging_for
from ._mpl import figure_format
from ._output import OutputError, check_writable, writing
from .design import load_design, load_design_settings, settings_to_toml
from .errors import UnreachableError
from .hardware_cli import STOP_SIGNALS, Interrupted
from .indices import lci
from .kinematics import fk, ik, jacobians, singularity
from .names import GLOBAL_ERROR_INDICES
from .names import label as quantity_label
from .workspace import design_grid, exact_workspace, global_indices, workspace

if TYPE_CHECKING:
    from _typeshed import SupportsWrite

Handler = Callable[[argparse.Namespace], int]


def emit(args: argparse.Namespace, data: dict[str, Any], table: Sequence[tuple[str, Any]]) -> None:
    """Prints ``data`` as JSON with ``--json``, else ``table`` as aligned "name  value" rows."""
    if getattr(args, "json", False):
        print(dumps(data))
        return
    width = max((len(k) for k, _ in table), default=0)
    for k, v in table:
        if isinstance(v, float):
            v = f"{v:.6f}" if math.isfinite(v) else str(v)
        print(f"{k:<{width}}  {v}")


def _design(args: argparse.Namespace) -> Design:
    return load_design(args.design) if getattr(args, "design", None) is not None else Design.paper()


def _deg(rad: float) -> str:
    return f"{rad:.9f} rad ({math.degrees(rad):.4f} deg)"


def cmd_ik(args: argparse.Namespace) -> int:
    d = _design(args)
    s = ik(d, args.x, args.y, check_limits=not args.no_limits)
    data = {"x_P": args.x, "y_P": args.y, **s.to_dict(), "LCI": lci(d, args.x, args.y)}
    emit(
        args,
        data,
        [
            ("x_P", args.x),
            ("y_P", args.y),
            ("x_A5", s.x_A5),
            ("x_B5", s.x_B5),
            ("theta1", _deg(s.theta1)),
            ("theta2", _deg(s.theta2)),
            ("LCI", data["LCI"]),
        ],
    )
    return 0


def cmd_fk(args: argparse.Namespace) -> int:
    d = _design(args)
    s = fk(d, args.x_A5, args.x_B5, mode=args.mode, check_limits=not args.no_limits)
    data = {
        "x_A5": args.x_A5,
        "x_B5": args.x_B5,
        "mode": args.mode,
        **s.to_dict(),
        "LCI": lci(d, s.x_P, s.y_P),
    }
    emit(
        args,
        data,
        [
            ("x_A5", args.x_A5),
            ("x_B5", args.x_B5),
            ("mode", args.mode),
            ("x_P", s.x_P),
            ("y_P", s.y_P),
            ("theta1", _deg(s.theta1)),
            ("theta2", _deg(s.theta2)),
            ("LCI", data["LCI"]),
        ],
    )
    return 0


def cmd_singularity(args: argparse.Namespace) -> int:
    d = _design(args)
    s = singularity(d, args.x, args.y, tol=args.tol)
    data: dict[str, Any] = {"x_P": args.x, "y_P": args.y, **s.to_dict()}
    if s.kind in ("none", "type II"):
        j = jacobians(d, args.x, args.y)
        data["J"] = j.J.tolist()
    emit(
        args,
        data,
        [
            ("x_P", args.x),
            ("y_P", args.y),
            ("kind", s.kind),
            ("Fig. 9 cases", s.cases or "-"),
            (quantity_label("det_JQ_normalised"), s.det_JQ_normalised),
            (quantity_label("det_JX_normalised"), s.det_JX_normalised),
            ("margin", s.margin),
        ],
    )
    return 0


def cmd_design(args: argparse.Namespace) -> int:
    path = args.file if args.file is not None else getattr(args, "design", None)
    d, settings, name = load_design_settings(path) if path is not None else (Design.paper(), {}, None)
    if args.action == "show":
        if args.json:
            print(dumps({"set": settings, "design": d.to_dict()}))
        else:
            # Only what the file sets; the derived values follow as comments.
            print(settings_to_toml(d, settings, name), end="")
        return 0
    ws = exact_workspace(d)
    data = {
        "valid": True,
        "symmetric": d.is_symmetric(),
        "limbs_coplanar": d.limbs_coplanar(),
        "exact_y_range": list(ws.exact_y_range) if ws else None,
        "exact_area_mm2": ws.exact_area_mm2 if ws else 0.0,
    }
    emit(
        args,
        data,
        [
            ("valid", "yes"),
            ("symmetric (L2 = L4, L3 = L5)", "yes" if d.is_symmetric() else "no"),
            ("limbs in one plane", "yes" if d.limbs_coplanar() else "no"),
            ("exact y_P range (mm)",
             f"{ws.exact_y_range[0]:.4f} .. {ws.exact_y_range[1]:.4f}" if ws else "empty"),
            ("exact area (mm^2)", ws.exact_area_mm2 if ws else 0.0),
        ],
    )
    return 0


def _grid(args: argparse.Namespace, d: Design) -> Grid:
    return design_grid(d, step=args.step, x_anchor=args.x_anchor, y_max=args.y_max)


def _plot_file(args: argparse.Namespace) -> None:
    """Refuses a ``--plot`` file that cannot be written before the computation that fills it."""
    if args.plot is not None:
        check_writable(args.plot, "--plot")
        figure_format(args.plot)


def _save_plot(fig: Any, path: str) -> None:
    with writing(path):
        fig.savefig(path, dpi=150, format=figure_format(path))


def cmd_workspace(args: argparse.Namespace) -> int:
    _plot_file(args)
    d = _design(args)
    g = _grid(args, d)
    w = workspace(d, g, indices=False)
    ex = exact_workspace(d, y_max=args.y_max)
    pts = w.points()
    data = {
        "poses": w.poses,
        "area_mm2": w.area_mm2,
        "step": g.step,
        "grid_shape": list(g.shape),
        "y_range": [float(pts[:, 1].min()), float(pts[:, 1].max())] if len(pts) else None,
        "x_range": [float(pts[:, 0].min()), float(pts[:, 0].max())] if len(pts) else None,
        "exact_y_range": list(ex.exact_y_range) if ex else None,
        "exact_area_mm2": ex.exact_area_mm2 if ex else 0.0,
        "failures": w.reason_counts(),
    }
    rows: list[tuple[str, Any]] = [
        ("grid", f"{g.shape[1]} x {g.shape[0]} nodes, step {g.step} mm"),
        ("poses", w.poses),
        ("area (mm^2, poses x step^2)", w.area_mm2),
        ("exact area (mm^2)", data["exact_area_mm2"]),
        ("exact y range (mm)", f"{ex.exact_y_range[0]:.4f} .. {ex.exact_y_range[1]:.4f}" if ex else "empty"),
    ]
    rows += [(f"nodes failing {k}", v) for k, v in w.reason_counts().items() if v]
    emit(args, data, rows)
    if args.plot is not None:
        from .plotting import fig_workspace

        _save_plot(fig_workspace(d, step=g.step), args.plot)
    return 0


def cmd_indices(args: argparse.Namespace) -> int:
    _plot_file(args)
    d = _design(args)
    g = _grid(args, d)
    gi = global_indices(d, g)
    data = gi.to_dict()
    if gi.LCI_range is None:
        return fail(args.json, "unreachable", "the grid holds no workspace pose")
    emit(
        args,
        data,
        [
            ("grid", f"{g.shape[1]} x {g.shape[0]} nodes, step {g.step} mm"
                     + (f", y_P <= {args.y_max} mm" if args.y_max is not None else "")),
            ("poses (SODP)", gi.poses),
            *((quantity_label(k), data[k]) for k in GLOBAL_ERROR_INDICES),
            ("mean LCI", gi.mean_LCI),
            ("LCI range", f"{gi.LCI_range[0]:.6f} .. {gi.LCI_range[1]:.6f}"),
            ("best LECI at y_P (mm)", gi.LECI_best_y),
        ],
    )
    if args.plot is not None:
        from .plotting import fig_error_indices

        _save_plot(fig_error_indices(d, dof="Tx"), args.plot)
    return 0


def _open_port_failure(port: str) -> str | None:
    """Why the serial port cannot be opened, or None once it was opened and closed: the report
    learns it before its computation rather than a minute into it."""
    from .dynamixel import Bus, DynamixelError

    try:
        Bus(port).close()
    except DynamixelError as e:
        return str(e)
    except OSError as e:
        return f"cannot open serial port {port!r}: {e.strerror or e}"
    return None


def cmd_report(args: argparse.Namespace) -> int:
    """Reproduces the paper into a folder; exit 1 when a row misses (see :mod:`planar2t.reproduce`),
    4 when a safety check refuses a motion, 5 on a hardware fault, 128 + N on signal N."""
    from .dynamixel import DynamixelError
    from .report import build_report
    from .robot import RobotError, SafetyError

    design = _design(args)
    failure = _open_port_failure(args.port) if args.port is not None else None
    if failure is not None:
        return fail(args.json, "hardware", f"{failure}; no motion was commanded")
    try:
        r = build_report(args.out, design, port=args.port, quiet=args.quiet or args.log_quiet,
                         compare=True if args.compare_with_paper else None, force=args.force,
                         design_file=args.design)
    except SafetyError as e:
        return fail(args.json, "safety", str(e))
    except (RobotError, DynamixelError) as e:
        # Only what the stop read back (issue 14): the error carries the stop's report when a
        # motion was under way.
        stop = getattr(e, "stop_report", None)
        told = stop.message() if stop is not None else "the servos' state was not read back"
        return fail(args.json, "hardware", f"{e}; {told}")
    except BrokenPipeError:
        raise  # the progress display's stderr closed: main() is quiet about it
    except OSError as e:
        # A write that names no file (a full disk fails on a flush) is one of the folder's.
        where = e.filename or f"the report in {args.out!r}"
        return fail(args.json, "bad_input", f"cannot write {where}: {e.strerror or e}")
    except KeyboardInterrupt as e:
        started = os.path.isdir(args.out)
        return _interrupted(args.json, e, f"the report in {args.out!r} is incomplete" if started else "")
    summary = {
        "out": str(r.out),
        "index": str(r.out / "index.html"),
        "compared_with_paper": r.compared,
        "reproduced": r.reproduced,
        "published": r.published,
        "missed": [{"kind": c.kind, "item": c.item, "location": c.location, "published": c.published,
                    "computed": c.computed} for c in r.missed],
        "seconds": r.seconds,
    }
    if args.json:
        print(dumps(summary))
    else:
        print(f"report written to {r.out / 'index.html'} (and report.md) in {r.seconds:.1f} s")
        if r.compared:
            print(f"{r.reproduced} of {r.published} published numbers reproduced "
                  "within their printed precision")
        else:
            print("no published numbers for this design (the paper prints its prototype's); "
                  f"{r.reproduced} of {r.published} design-independent counts of Sec. II reproduced")
    for c in r.missed:
        shown = c.computed if isinstance(c.computed, str) else f"{c.computed:.6f}"
        print(f"MISSED ({c.kind}, {c.location}): {c.item}: published {c.published}, planar2t {shown}",
              file=sys.stderr)
    return 1 if r.missed else 0


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--design", metavar="FILE.toml", help="design file (default: the paper's prototype)")
    p.add_argument("--json", action="store_true", help="machine-readable output")


def _no_limits(p: argparse.ArgumentParser) -> None:
    p.add_argument("--no-limits", action="store_true",
                   help="ignore the stroke and angle limits (the closed form alone, as "
                   "check_limits=False in the API)")


def _mm_or_none(text: str) -> float | None:
    """``--y-max``'s value: a number of mm, or ``none`` for no cap."""
    if text == "none":
        return None
    try:
        return float(text)
    except ValueError:
        # argparse would say "invalid _mm_or_none value"; this says what is expected.
        raise argparse.ArgumentTypeError(f"expected a number of mm or 'none', got {text!r}") from None


def _grid_options(p: argparse.ArgumentParser, y_max: float | None) -> None:
    p.add_argument("--step", type=float, default=1.0, help="grid step (mm, default 1)")
    p.add_argument(
        "--x-anchor",
        type=float,
        default=0.5,
        help="x nodes at anchor + k*step (mm, default 0.5: half-integers, as the paper)",
    )
    p.add_argument(
        "--y-max",
        type=_mm_or_none,
        default=y_max,
        help="cap on y_P (mm, or 'none'; default "
        + (f"{y_max:g}: the paper's unstated cap, ERRATA 8)" if y_max is not None
           else "none: the whole workspace)"),
    )
    p.add_argument("--plot", metavar="FILE", help="also write the figure (PNG, SVG or PDF)")


#: The exit codes of every command (the robot's 4 and 5 from :mod:`planar2t.hardware_cli`).
EXIT_CODES: tuple[tuple[str, str], ...] = (
    ("0", "success"),
    ("1", "report: a row of the paper vs planar2t misses"),
    ("2", "bad input: a value, a file or folder, a config; out of memory"),
    ("3", "a pose or joint pair the mechanism cannot take"),
    ("4", "a safety check refused a motion"),
    ("5", "a hardware or communication fault"),
    ("130, 143, 129", "Ctrl-C (SIGINT), SIGTERM, SIGHUP: 128 + the signal's number"),
    ("141", "stdout closed (| head -1): quiet"),
    ("70", "an internal error (a bug in planar2t: please report the line)"),
)


class _Parser(argparse.ArgumentParser):
    """argparse with the CLI's one-line failure (its usage stays under ``--help``), and a help
    that lets a closed stdout through to :func:`main` (argparse would swallow it and exit 0).
    Negative numbers in any float spelling (``-1e-05``, ``-inf``) are values, not options."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        # argparse's own pattern knows only -1 and -1.5; none of the options looks like a number.
        self._negative_number_matcher = re.compile(
            r"^-(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|inf(?:inity)?|nan)$", re.IGNORECASE)

    def print_help(self, file: SupportsWrite[str] | None = None) -> None:
        (file or sys.stdout).write(self.format_help())

    def error(self, message: str) -> NoReturn:
        raise UsageError(self.prog, message)


class UsageError(Exception):
    """The command line itself is wrong; :func:`main` reports it as bad input, in the output form
    (text or ``--json``) the command line asked for."""

    def __init__(self, prog: str, message: str) -> None:
        where = prog.removeprefix("planar2t").strip()
        super().__init__(f"{where + ': ' if where else ''}{message} (see `{prog} --help`)")
        self.parameter = parameter_of(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="planar2t",
        description="Planar parallel robots with pure translations (Zou et al.): the 2-PPa robot.",
        epilog="exit status (one line on stderr for each failure):\n"
        + "\n".join(f"  {code:<15} {what}" for code, what in EXIT_CODES),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"planar2t {__version__}")
    # Before the command (`planar2t -v home`): their own names, as `report --quiet` is another option.
    # Exclusive: "log every detail" and "print nothing but the failure" cannot both hold.
    loudness = parser.add_mutually_exclusive_group()
    loudness.add_argument("-v", "--verbose", dest="log_verbose", action="count", default=0,
                          help="log to stderr: -v what is done (homing phases, retries, sweeps, "
                          "report sections), -vv every detail (default: silent)")
    loudness.add_argument("-q", "--quiet", dest="log_quiet", action="store_true",
                          help="no progress on stderr, only the failure line (not with -v)")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("report", help="reproduce the paper: an HTML/Markdown report folder")
    _common(p)
    p.add_argument("--out", default="report", metavar="DIR",
                   help="output folder (default ./report): a new or empty one, or a report folder")
    p.add_argument("--force", action="store_true",
                   help="also write into a non-empty folder that holds no report (same-named files "
                   "are replaced; the design input and a design.toml not the report's never are)")
    p.add_argument("--port", metavar="URL", help="run the experiment on hardware at this serial URL")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.add_argument("--compare-with-paper", action="store_true",
                   help="compare this design's numbers with the paper's printed ones "
                   "(e.g. an as-built prototype)")
    p.set_defaults(func=cmd_report)

    from .synthesis.cli import add_synthesis_command

    add_synthesis_command(sub)

    p = sub.add_parser("ik", help="inverse kinematics of a platform point (mm)")
    p.add_argument("x", type=float, metavar="X", help="x_P of the platform point (mm, model frame)")
    p.add_argument("y", type=float, metavar="Y", help="y_P of the platform point (mm, model frame)")
    _no_limits(p)
    _common(p)
    p.set_defaults(func=cmd_ik)

    p = sub.add_parser("fk", help="forward kinematics of the two sliders (mm)")
    p.add_argument("x_A5", type=float, metavar="XA5", help="slider A5 position x_A5 (mm, model frame)")
    p.add_argument("x_B5", type=float, metavar="XB5", help="slider B5 position x_B5 (mm, model frame)")
    p.add_argument("--mode", choices=["up", "down"], default="up",
                   help="assembly mode (default up; down needs --no-limits: the angle limits "
                   "refuse it)")
    _no_limits(p)
    _common(p)
    p.set_defaults(func=cmd_fk)

    p = sub.add_parser("singularity", help="singularity class (Fig. 9) and margin at a point")
    p.add_argument("x", type=float, metavar="X", help="x_P of the platform point (mm, model frame)")
    p.add_argument("y", type=float, metavar="Y", help="y_P of the platform point (mm, model frame)")
    p.add_argument("--tol", type=float, default=1e-9,
                   help="tolerance of the conditions (dimensionless, default 1e-9)")
    _common(p)
    p.set_defaults(func=cmd_singularity)

    p = sub.add_parser("design", help="show or check a design file")
    p.add_argument("action", choices=["show", "check"],
                   help="show: the file's settings; check: validate it and report its workspace")
    p.add_argument("file", nargs="?", metavar="FILE", help="design file (default: --design or the prototype)")
    _common(p)
    p.set_defaults(func=cmd_design)

    p = sub.add_parser("workspace", help="reachable workspace by grid search (Sec. IV-B)")
    _common(p)
    _grid_options(p, None)
    p.set_defaults(func=cmd_workspace)

    p = sub.add_parser("indices", help="global error indices GEC, GEP, GER (eqs. 35-37)")
    _common(p)
    _grid_options(p, 95.0)
    p.set_defaults(func=cmd_indices)

    from .hardware_cli import add_hardware_commands

    add_hardware_commands(sub)

    from .exploration_cli import add_sweep_command

    add_sweep_command(sub)

    from .drawing_cli import add_draw_command

    add_draw_command(sub)

    from .compare_cli import add_compare_command

    add_compare_command(sub)
    return parser


def _interrupted(as_json: bool, e: KeyboardInterrupt, note: str = "") -> int:
    """The line and the exit status (128 + the signal's number) of an interruption."""
    signum = e.signum if isinstance(e, Interrupted) else int(signal.SIGINT)
    return fail(as_json, "interrupted",
                f"interrupted by {signal.Signals(signum).name}{'; ' + note if note else ''}",
                code=128 + signum)


def _raise_interrupted(signum: int, frame: object) -> None:
    # Recorded as well as raised: Python drops an exception raised where it cannot propagate
    # (a finaliser, a callback), and the command must not then end as if nothing happened.
    _stops.received.append(signum)
    raise Interrupted(signum)


@contextlib.contextmanager
def _stop_signals() -> Iterator[None]:
    """SIGINT, SIGTERM and SIGHUP stop a command as Ctrl-C does; a signal the caller ignores
    (``nohup``) or handles outside Python stays so."""
    _stops.received.clear()
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {}
    for sig in STOP_SIGNALS:
        now = signal.getsignal(sig)
        if now is signal.default_int_handler or (sig != signal.SIGINT and now not in (signal.SIG_IGN, None)):
            old[sig] = signal.signal(sig, _raise_interrupted)
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)


def _quiet_stdout() -> None:
    """Points stdout at the null device, so that the interpreter's last flush of a closed pipe
    prints nothing."""
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, sys.stdout.fileno())
    except (AttributeError, OSError, ValueError):  # a stdout without a descriptor
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 (it lives as long as the process)
    finally:
        os.close(null)


def _json_requested(argv: Sequence[str]) -> bool:
    """``--json`` on the command line (before a ``--``), for a failure before or while it parses."""
    words = list(argv)
    return "--json" in (words[:words.index("--")] if "--" in words else words)


def main(argv: Sequence[str] | None = None) -> int:
    """Runs one command and returns its exit status (:data:`EXIT_CODES`): a failure is one line
    on stderr (a JSON object with ``--json``), not an exception (the parser's included: no
    SystemExit)."""
    words = sys.argv[1:] if argv is None else list(argv)
    as_json = _json_requested(words)
    with _stop_signals():
        try:
            try:
                args = build_parser().parse_args(words)
            except SystemExit as e:  # --help or --version
                sys.stdout.flush()
                return 0 if e.code is None else e.code if isinstance(e.code, int) else 2
            as_json = bool(getattr(args, "json", as_json))
            with logging_for(args.log_verbose, quiet=args.log_quiet):
                rc = int(args.func(args))
            if _stops.received and rc != 128 + _stops.received[0]:  # its exception was dropped
                _stops.raise_if_received()
            sys.stdout.flush()  # here, where a closed pipe can still be answered
            return rc
        except BrokenPipeError:
            _quiet_stdout()
            return 141
        except KeyboardInterrupt as e:
            return _interrupted(as_json, e)
        except UsageError as e:
            return fail(as_json, "bad_input", str(e), parameter=e.parameter)
        except UnreachableError as e:
            return fail(as_json, "unreachable", str(e), constraints=e.constraints)
        except MemoryError as e:  # the core's names the bytes and what to do
            why = str(e) or "out of memory: the computation needs more than this machine has"
            return fail(as_json, "bad_input", why)
        except OutputError as e:
            return fail(as_json, "bad_input", str(e))
        except OSError as e:
            where = f"{e.filename}: " if e.filename else ""
            return fail(as_json, "bad_input", f"{where}{e.strerror or e}")
        except (ValueError, TypeError) as e:
            return fail(as_json, "bad_input", str(e))
        except Exception as e:  # a bug: still one line, and its own status
            return _internal(as_json, e)
        except BaseException as e:
            if type(e).__name__ != "PanicException":  # SystemExit and the like pass
                raise
            return _internal(as_json, e)


def _internal(as_json: bool, e: BaseException) -> int:
    return fail(as_json, "internal", f"{type(e).__name__}: {e} (a bug in planar2t; please report "
                "this line and the command)")


if __name__ == "__main__":
    sys.exit(main())
