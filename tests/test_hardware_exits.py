"""Exit codes of the hardware commands, case by case: each ends with its documented status and
one line on stderr starting with "planar2t: " (or, for a closed stdout, nothing at all).

Bad input is refused by name before anything is sent (the emulator's record of requests stays
empty); a closed stdout is quiet and the servos stop as on any exit (read back from the
emulator); a file that cannot be written after a run loses none of the run. The CLI runs in
this process against an emulated robot on a pty, or in a child process where stdout must
really be a closed pipe. Nothing here asserts how long anything took.
"""

from __future__ import annotations

import contextlib
import errno
import io
import json
import math
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import planar2t as p2t
from planar2t.cli import main
from planar2t.dynamixel import BAUD_RATES, Emulator, Fault
from planar2t.experiment import ExperimentResult
from planar2t.robot import emulated_robot, watchdog_period_s

#: As in test_hardware_lifecycle: a Bus Watchdog wide enough for a busy machine.
SLACK = "4"


@pytest.fixture
def bench(tmp_path: Path) -> Iterator[tuple[Emulator, str, Path]]:
    """The emulated robot on a pty, and a directory with a regular file in it (``file``)."""
    (tmp_path / "file").write_text("not a directory\n")
    emu = emulated_robot(p2t.Design.paper())
    with emu.serve_pty() as server:
        yield emu, server.path, tmp_path


def one_line(err: str) -> str:
    """The single line on stderr (and that it is one, starting with "planar2t: ")."""
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("planar2t: "), err
    assert "Traceback" not in err
    return lines[0]


def with_port(port: str, tmp: Path, command: str, *argv: str) -> list[str]:
    """``command`` on the bench; the options given after it win over these."""
    return [command, "--port", port, "--state", str(tmp / "homes.json"),
            "--watchdog-slack", SLACK, *argv]


def torque_off(emu: Emulator) -> bool:
    """Both servos with torque off and the Bus Watchdog cleared: a confirmed stop."""
    with emu.lock:
        return all(not emu.servo(i).torque and emu.servo(i).get("bus_watchdog") == 0
                   for i in (1, 2))


# -- bad input: refused by name, before the port is opened ------------------------------------

BAD_INPUT = [
    (("move", "110", "90", "--speed", "0"), "--speed must be a finite number > 0 (mm/s), got 0"),
    (("move", "110", "90", "--speed", "nan"),
     "--speed must be a finite number > 0 (mm/s), got nan"),
    (("move", "110", "90", "--speed", "-1"),
     "--speed must be a finite number > 0 (mm/s), got -1"),
    (("move", "110", "90", "--speed", "inf"),
     "--speed must be a finite number > 0 (mm/s), got inf"),
    (("move", "nan", "90"), "X must be a finite number (mm), got nan"),
    (("move", "110", "inf"), "Y must be a finite number (mm), got inf"),
    (("move", "110", "90", "--baud", "-3"), "--baud must be a positive integer (bit/s), got -3"),
    (("move", "110", "90", "--baud", "0"), "--baud must be a positive integer (bit/s), got 0"),
    (("home", "--watchdog-slack", "0"),
     "--watchdog-slack must be a finite number > 0 (a factor), got 0"),
    (("home", "--watchdog-slack", "nan"),
     "--watchdog-slack must be a finite number > 0 (a factor), got nan"),
    (("home", "--ids", "1", "1"), "--ids must be two different servo IDs in 0..252, got 1 1"),
    (("home", "--ids", "300", "2"), "--ids must be two different servo IDs in 0..252, got 300 2"),
    (("home", "--home", "declared", "--at", "nan", "100"),
     "--at must be finite numbers (mm), got nan 100"),
    (("run", "{tmp}/missing.csv"),
     "cannot read the path file {tmp}/missing.csv: No such file or directory"),
    (("run", "{tmp}"), "cannot read the path file {tmp}: Is a directory"),
    (("run", "{tmp}/latin1.csv"), "cannot read the path file {tmp}/latin1.csv: not UTF-8 text "
                                  "(a CSV of t, x, y was expected)"),
    (("run", "circle", "--log", "{tmp}/nodir/x.csv"),
     "cannot write --log {tmp}/nodir/x.csv: no directory {tmp}/nodir"),
    (("run", "circle", "--log", "{tmp}/file/x.csv"),
     "cannot write --log {tmp}/file/x.csv: {tmp}/file is not a directory"),
    (("run", "circle", "--log", "{tmp}"), "cannot write --log {tmp}: it is a directory"),
    (("run", "circle", "--plot", "{tmp}/file/p.png"),
     "cannot write --plot {tmp}/file/p.png: {tmp}/file is not a directory"),
    (("run", "circle", "--plot", "{tmp}/file"),
     "cannot write --plot {tmp}/file: it is not a directory"),
    (("run", "circle", "--animate", "{tmp}/file/a.gif"),
     "cannot write --animate {tmp}/file/a.gif: {tmp}/file is not a directory"),
    (("home", "--state", "{tmp}/file/homes.json"),
     "cannot write --state {tmp}/file/homes.json: {tmp}/file is not a directory"),
]


@pytest.mark.parametrize(("argv", "message"), BAD_INPUT, ids=[" ".join(a) for a, _ in BAD_INPUT])
def test_bad_input_is_refused_by_name_before_anything_is_sent(bench, capsys, argv, message
                                                              ) -> None:
    emu, port, tmp = bench
    (tmp / "latin1.csv").write_bytes("t,x,y\n0,110,90\n1,111,90 \xb5\n".encode("latin-1"))
    rc = main(with_port(port, tmp, *(a.format(tmp=tmp) for a in argv)))
    err = capsys.readouterr().err
    assert rc == 2, err
    assert one_line(err) == f"planar2t: error: {message.format(tmp=tmp)}"
    with emu.lock:
        assert not emu.requests  # not a byte reached the servos


EMULATOR_INPUT = [
    (("move", "110", "90", "--baud", "12345"),
     "--baud must be one of 9600, 57600, 115200, 1000000, 2000000, 3000000, 4000000, 4500000 "
     "(the emulated servos' rates), got 12345"),
    (("move", "110", "90", "--time-scale", "0"),
     "--time-scale must be a finite number > 0 (a factor), got 0"),
    (("move", "110", "90", "--time-scale", "nan"),
     "--time-scale must be a finite number > 0 (a factor), got nan"),
    (("home", "--emulator-home", "inf", "100"),
     "--emulator-home must be finite numbers (mm), got inf 100"),
    (("move", "110", "90", "--port", ""), "--port must name a serial port, got ''"),
    (("emulator", "--latency-ms", "-1"), "--latency-ms must be a finite number >= 0 (ms), got -1"),
    (("emulator", "--latency-ms", "nan", "--wire-timing"),
     "--latency-ms must be a finite number >= 0 (ms), got nan"),
    (("emulator", "--ids", "1", "1"), "--ids must be two different servo IDs in 0..252, got 1 1"),
    (("emulator", "--at", "nan", "100"), "--at must be finite numbers (mm), got nan 100"),
    (("emulator", "--baud", "0"),
     "--baud must be one of 9600, 57600, 115200, 1000000, 2000000, 3000000, 4000000, 4500000 "
     "(the emulated servos' rates), got 0"),
]


@pytest.mark.parametrize(("argv", "message"), EMULATOR_INPUT,
                         ids=[" ".join(a) for a, _ in EMULATOR_INPUT])
def test_bad_options_of_the_emulated_robot_are_refused_by_name(argv, message) -> None:
    # In a child: accepted by mistake, `emulator` would serve until killed.
    done = subprocess.run([sys.executable, "-m", "planar2t.cli", *argv], capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 2, done.stderr
    assert one_line(done.stderr) == f"planar2t: error: {message}"


# Numbers the options of `move` must refuse, and numbers they take (each option alone bad).
BAD_NUMBERS = st.sampled_from([math.nan, math.inf, -math.inf]) | st.floats(allow_nan=False)
BAUDS = st.sampled_from(sorted(BAUD_RATES.values())) | st.integers(-10**7, 10**7)
IDS = st.sampled_from([1, 2, 3]) | st.integers(-5, 300)
def arg(v: float) -> str:
    """``v`` as argparse takes it after a space: it reads "-inf" or "-1e-05" as an option name,
    so negative numbers are written out ("-0.000010") and −inf stands in as inf (as bad)."""
    if v == -math.inf:
        return "inf"
    return f"{v:f}" if v < 0 else repr(v)


def positive(v: float) -> bool:
    return math.isfinite(v) and v > 0


OPTIONS = {  # option → (the arguments of `move` with the value in, whether it is fine)
    "X": (lambda v: [arg(v), "90"], math.isfinite),
    "Y": (lambda v: ["110", arg(v)], math.isfinite),
    "--speed": (lambda v: ["110", "90", "--speed", arg(v)], positive),
    "--time-scale": (lambda v: ["110", "90", "--time-scale", arg(v)], positive),
    "--watchdog-slack": (lambda v: ["110", "90", "--watchdog-slack", arg(v)], positive),
    "--at": (lambda v: ["110", "90", "--home", "declared", "--at", "66", arg(v)],
             math.isfinite),
    "--emulator-home": (lambda v: ["110", "90", "--emulator-home", arg(v), "150"],
                        math.isfinite),
}


@settings(max_examples=300, deadline=None, derandomize=True)
@given(st.sampled_from(sorted(OPTIONS)), BAD_NUMBERS, BAUDS, IDS, IDS)
def test_any_bad_number_is_refused_by_name_before_the_robot_is_built(option, value, baud, id_a,
                                                                     id_b) -> None:
    # One option at a time takes an arbitrary float (or the baud rate and IDs arbitrary ints);
    # every value it must refuse gets exit 2 and one line naming it, and no robot is built.
    import planar2t.hardware_cli as hw

    argv_of, fine = OPTIONS[option]
    argv = ["move", *argv_of(value)]
    expect = None if fine(value) else option
    if expect is None and baud not in BAUD_RATES.values():
        argv, expect = [*argv, "--baud", str(baud)], "--baud"
    elif expect is None and (id_a == id_b or not (0 <= id_a <= 252 and 0 <= id_b <= 252)):
        argv, expect = [*argv, "--ids", str(id_a), str(id_b)], "--ids"
    if expect is None:
        return  # a good command: running it is the job of the other tests
    built: list[object] = []

    def no_robot(*args: object, **kwargs: object) -> object:
        built.append(args)
        raise AssertionError("the robot was built")

    err = io.StringIO()
    with pytest.MonkeyPatch.context() as mp, contextlib.redirect_stderr(err):
        mp.setattr(hw, "emulator_session", no_robot)
        rc = main(argv)
    assert (rc, built) == (2, []), err.getvalue()
    assert one_line(err.getvalue()).startswith(f"planar2t: error: {expect} must be ")


# -- a closed stdout: quiet, and the servos stop as on any exit ------------------------------

def closed_stdout(argv: list[str]) -> subprocess.CompletedProcess[str]:
    """The CLI in a child whose stdout is a pipe with no reader (as `| head -0` once it left)."""
    read, write = os.pipe()
    os.close(read)
    try:
        return subprocess.run([sys.executable, "-m", "planar2t.cli", *argv], stdout=write,
                              stderr=subprocess.PIPE, text=True, timeout=300, check=False)
    finally:
        os.close(write)


@pytest.mark.parametrize("argv", [
    ("move", "111", "89", "--home", "declared"),
    ("move", "111", "89", "--home", "declared", "--json"),
    ("home",),
    ("run", "circle", "--home", "declared"),
], ids=" ".join)
def test_a_closed_stdout_is_quiet_and_the_servos_stop_as_on_any_exit(bench, argv) -> None:
    emu, port, tmp = bench
    done = closed_stdout(with_port(port, tmp, *argv))
    assert (done.returncode, done.stderr) == (141, "")
    assert torque_off(emu)
    with emu.lock:
        assert emu.requests  # it did run: the output came last


@pytest.mark.parametrize("argv", [("move", "111", "89", "--time-scale", "8"), ("emulator",)],
                         ids=" ".join)
def test_a_closed_stdout_is_quiet_without_a_port_too(argv) -> None:
    done = closed_stdout(list(argv))
    assert (done.returncode, done.stderr) == (141, "")


# -- a file that cannot be written once the run is over ---------------------------------------

@pytest.mark.parametrize(("option", "module", "name"), [
    ("--plot", "planar2t.plotting_experiment", "save_experiment_figure"),
    ("--animate", "planar2t.animation", "animate"),
])
def test_a_figure_that_cannot_be_written_after_a_run_loses_none_of_it(
        bench, capsys, monkeypatch, option, module, name) -> None:
    emu, port, tmp = bench

    def refuse(*args: object, **kwargs: object) -> None:
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES))

    monkeypatch.setattr(f"{module}.{name}", refuse)
    figure, log = tmp / ("fig.png" if option == "--plot" else "run.gif"), tmp / "run.csv"
    rc = main(with_port(port, tmp, "run", "circle", "--home", "declared", "--json",
                        "--log", str(log), option, str(figure)))
    out, err = capsys.readouterr()
    assert rc == 2, err
    # With --json the failure is the JSON object (issue 16), on one line as the text form.
    assert len(err.splitlines()) == 1, err
    assert json.loads(err) == {"error": "bad_input", "message": (
        f"cannot write {option} {figure}: Permission denied; servos stopped, torque off (read back)")}
    assert json.loads(out)["steps"] == 73  # the table was printed ...
    kept = ExperimentResult.from_csv(log)  # ... and the log written, complete
    assert kept.completed and kept.steps == 73
    assert torque_off(emu)


def test_a_log_that_cannot_be_written_mid_run_stops_it_as_bad_input(bench, capsys, monkeypatch
                                                                    ) -> None:
    import csv

    emu, port, tmp = bench
    real = csv.writer

    def filling_up(fh: object) -> object:  # the disk fills up after the header and 10 rows
        writer = real(fh)  # type: ignore[call-overload]
        rows = []

        class Full:
            def writerow(self, row: list[object]) -> object:
                if len(rows) == 11:
                    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
                rows.append(row)
                return writer.writerow(row)

        return Full()

    monkeypatch.setattr(csv, "writer", filling_up)
    log = tmp / "run.csv"
    rc = main(with_port(port, tmp, "run", "circle", "--home", "declared", "--log", str(log)))
    err = capsys.readouterr().err
    monkeypatch.undo()
    assert rc == 2, err
    assert one_line(err) == (f"planar2t: error: cannot write the log {log}: No space left on "
                             "device; servos stopped, torque off (read back)")
    kept = ExperimentResult.from_csv(log)
    assert not kept.completed and kept.steps == 10  # the rows written before stay
    assert torque_off(emu)


def test_a_log_on_a_full_disk_is_refused_before_the_run(bench, capsys) -> None:
    emu, port, tmp = bench
    with emu.lock:
        before = [emu.servo(i).shaft for i in (1, 2)]
    rc = main(with_port(port, tmp, "run", "circle", "--home", "declared", "--log", "/dev/full"))
    assert rc == 2
    assert one_line(capsys.readouterr().err) == (
        "planar2t: error: cannot write the log /dev/full: No space left on device; servos "
        "stopped, torque off (read back)")
    with emu.lock:  # nothing moved: the log is opened before the approach
        assert [emu.servo(i).shaft for i in (1, 2)] == pytest.approx(before, abs=0.5)
    assert torque_off(emu)


# -- hardware: a port that is not there, a servo that does not answer, a device that vanished -

def test_a_port_that_does_not_exist_is_a_hardware_fault(tmp_path, capsys) -> None:
    port = tmp_path / "ttyUSB9"
    rc = main(["home", "--port", str(port), "--state", str(tmp_path / "homes.json")])
    assert rc == 5
    assert one_line(capsys.readouterr().err) == (
        f"planar2t: hardware: cannot open serial port {port}: No such file or directory; "
        "no motion was commanded")


def test_opening_a_port_that_does_not_exist_raises_port_error(tmp_path) -> None:
    # The type the report maps to "hardware: unreachable device".
    from planar2t.dynamixel import Bus, DynamixelError, PortError

    with pytest.raises(PortError, match=f"^cannot open serial port {tmp_path}/x: No such file "
                                        "or directory$") as caught:
        Bus(str(tmp_path / "x"))
    assert isinstance(caught.value, DynamixelError) and not isinstance(caught.value, OSError)


def test_a_servo_that_does_not_answer_is_one_line(bench, capsys) -> None:
    emu, port, tmp = bench
    rc = main(with_port(port, tmp, "home", "--ids", "1", "3"))
    assert rc == 5
    line = one_line(capsys.readouterr().err)
    assert line.startswith("planar2t: hardware: no status packet from ID 3 ")
    assert "Likely causes: baud rate of the port differs" in line


def test_a_device_that_vanishes_mid_run_is_a_hardware_fault_saying_what_was_confirmed(
        bench, capsys) -> None:
    emu, port, tmp = bench
    emu.faults.add(Fault("disconnect", at=[emu.faults.count + 70]))
    rc = main(with_port(port, tmp, "run", "circle", "--home", "declared"))
    assert rc == 5
    line = one_line(capsys.readouterr().err)
    ms = watchdog_period_s(math.pi / 36, float(SLACK)) * 1e3
    assert line.startswith("planar2t: hardware: ")
    assert line.endswith(f"communication lost: torque state unknown; the servos' watchdog stops "
                         f"them within {ms:.0f} ms")
