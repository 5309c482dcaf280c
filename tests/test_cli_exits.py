"""Every analysis-CLI failure: its documented exit code and one line on stderr starting with
"planar2t: ", no traceback (issue 13). In process through `planar2t.cli.main`, except what needs a
real process: a closed stdout and a signal."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

import planar2t as p2t
from planar2t.cli import main


def one_line(err: str) -> str:
    """The only line of ``err``, checked to be a planar2t failure line."""
    assert "Traceback" not in err, err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("planar2t: "), err
    return lines[0]


@pytest.fixture
def no_computation(monkeypatch: pytest.MonkeyPatch) -> None:
    """Makes the long work of each command fail: a refusal must come before it."""
    import planar2t.cli
    import planar2t.pose_drawing
    import planar2t.report

    def computed(*args: object, **kwargs: object) -> None:
        raise AssertionError("the computation started before the input was refused")

    for module, name in ((planar2t.cli, "workspace"), (planar2t.cli, "global_indices"),
                         (planar2t.report, "place_circle"), (planar2t.pose_drawing, "pose_figure")):
        monkeypatch.setattr(module, name, computed)


def _report_folder(path: Path, design_hashes: tuple[str, ...] = ()) -> Path:
    """A folder an earlier report made, with its marker."""
    path.mkdir()
    (path / ".planar2t-report").write_text(json.dumps({"planar2t": p2t.__version__,
                                                      "design.toml": list(design_hashes)}))
    (path / "index.html").write_text("<p>an earlier report</p>")
    return path


def _full(tmp: Path, name: str) -> str:
    """A file name that writes into /dev/full: every write fails with ENOSPC."""
    (tmp / name).symlink_to("/dev/full")
    return str(tmp / name)


@dataclass(frozen=True)
class Case:
    id: str
    argv: Callable[[Path], list[str]]
    code: int
    says: tuple[str, ...]
    #: The long computation must not start (the check comes first).
    refused_early: bool = True


def _edited_design(tmp: Path) -> list[str]:
    d = _report_folder(tmp / "r")
    (d / "design.toml").write_text("# my design\nL2 = 101\n")
    return ["report", "--out", str(d), "--force"]


def _hard_link(tmp: Path) -> list[str]:
    mine = tmp / "mine.toml"
    mine.write_text("L2 = 101  # my design\n")
    d = _report_folder(tmp / "r")
    os.link(mine, d / "report.md")
    return ["report", "--out", str(d), "--design", str(mine), "--force"]


def _report_with_full_disk(tmp: Path) -> str:
    d = _report_folder(tmp / "r")
    _full(d, "synthesis.json")  # among the report's first files
    return str(d)


def _file(tmp: Path) -> str:
    (tmp / "a_file").write_text("mine")
    return str(tmp / "a_file")


def _not_empty(tmp: Path) -> list[str]:
    (tmp / "notes.txt").write_text("mine")
    return ["report", "--out", str(tmp)]


def _design_inside(tmp: Path, name: str, force: bool) -> list[str]:
    d = _report_folder(tmp / "r") if name == "design.toml" else tmp / "r"
    d.mkdir(exist_ok=True)
    (d / name).write_text("# my design\nL2 = 101\n")
    return ["report", "--out", str(d), "--design", str(d / name), *(["--force"] if force else [])]


CASES = [
    Case("argparse-bad-float", lambda t: ["ik", "110", "abc"], 2, ("argument Y", "'abc'"), False),
    Case("workspace-plot-no-folder", lambda t: ["workspace", "--plot", "/nonexistent/f.png"], 2,
         ("cannot write /nonexistent/f.png",)),
    Case("indices-plot-no-folder", lambda t: ["indices", "--plot", "/nonexistent/f.png"], 2,
         ("cannot write /nonexistent/f.png",)),
    Case("workspace-plot-empty", lambda t: ["workspace", "--plot", ""], 2, ("--plot", "''")),
    Case("workspace-plot-is-a-folder", lambda t: ["workspace", "--plot", str(t)], 2,
         ("cannot write", "folder")),
    Case("workspace-plot-disk-full", lambda t: ["workspace", "--plot", _full(t, "w.png")], 2,
         ("cannot write", "w.png: No space left on device"), False),
    Case("draw-no-folder", lambda t: ["draw", "110", "90", "--out", "/nonexistent/x.svg"], 2,
         ("cannot write /nonexistent/x.svg",)),
    Case("draw-dpi-absurd", lambda t: ["draw", "110", "90", "--out", str(t / "x.png"), "--dpi", "100000"],
         2, ("--dpi = 100000",)),
    Case("draw-disk-full", lambda t: ["draw", "110", "90", "--out", _full(t, "x.svg")], 2,
         ("x.svg: No space left on device",), False),
    Case("report-out-empty", lambda t: ["report", "--out", ""], 2, ("--out", "''")),
    Case("report-out-a-file", lambda t: ["report", "--out", _file(t)], 2, ("not a folder", "a_file")),
    Case("report-out-proc", lambda t: ["report", "--out", "/proc/x"], 2, ("cannot write /proc/x",)),
    Case("report-out-not-empty", _not_empty, 2, ("not empty", "--force")),
    Case("report-over-its-design", lambda t: _design_inside(t, "design.toml", True), 2,
         ("holds the design file", "--force does not")),
    Case("report-design-in-folder", lambda t: _design_inside(t, "mine.toml", True), 2,
         ("holds the design file",)),
    Case("report-design-hard-link", _hard_link, 2, ("report.md",)),
    Case("report-edited-design-toml", _edited_design, 2, ("design.toml", "not a design file")),
    Case("report-disk-full", lambda t: ["report", "--quiet", "--out", _report_with_full_disk(t)], 2,
         ("synthesis.json: No space left on device",), False),
    Case("report-port-missing", lambda t: ["report", "--out", str(t / "r"), "--port",
                                           "/dev/nonexistent"], 5, ("hardware", "/dev/nonexistent")),
]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_exit_code_and_one_line(case: Case, tmp_path: Path, request: pytest.FixtureRequest,
                                capsys: pytest.CaptureFixture[str]) -> None:
    if case.refused_early:
        request.getfixturevalue("no_computation")
    argv = case.argv(tmp_path)
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file() and not p.is_symlink()}
    assert main(argv) == case.code
    line = one_line(capsys.readouterr().err)
    for s in case.says:
        assert s in line, line
    # Nothing of the user's was changed.
    assert all(p.read_bytes() == b for p, b in before.items())


def test_a_memory_error_is_exit_2_with_its_message(monkeypatch: pytest.MonkeyPatch,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    import planar2t.cli

    def huge(*args: object, **kwargs: object) -> None:
        raise MemoryError("the grid needs 48.0 GB; use a coarser --step")

    monkeypatch.setattr(planar2t.cli, "workspace", huge)
    assert main(["workspace", "--step", "0.01"]) == 2
    line = one_line(capsys.readouterr().err)
    assert line == "planar2t: error: the grid needs 48.0 GB; use a coarser --step"


def test_a_port_that_raises_oserror_is_a_hardware_fault(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path,
        no_computation: None) -> None:
    import planar2t.dynamixel

    def gone(*args: object, **kwargs: object) -> None:
        raise FileNotFoundError(2, "No such file or directory")

    monkeypatch.setattr(planar2t.dynamixel, "Bus", gone)
    assert main(["report", "--out", str(tmp_path / "r"), "--port", "/dev/ttyUSB9"]) == 5
    line = one_line(capsys.readouterr().err)
    assert "cannot open serial port '/dev/ttyUSB9': No such file or directory" in line
    assert not (tmp_path / "r").exists()


def test_compare_names_the_file_it_cannot_write(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "c"
    out.mkdir()
    _full(out, "family_workspaces.png")
    assert main(["compare", "--step", "20", "--out", str(out)]) == 2
    assert one_line(capsys.readouterr().err).endswith("family_workspaces.png: No space left on device")
    assert not list(out.glob("*.part"))


# ---------------------------------------------------------------------------------------------
# In a real process: a closed stdout and signals

#: Runs the CLI with SIGINT, SIGTERM and SIGHUP at their defaults whatever the test runner
#: inherited (a runner under nohup ignores SIGHUP), as in a terminal.
LAUNCH = ("import signal, sys\n"
          "for s in (signal.SIGTERM, signal.SIGHUP): signal.signal(s, signal.SIG_DFL)\n"
          "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
          "from planar2t.cli import main\n"
          "sys.exit(main(sys.argv[1:]))\n")


@pytest.mark.parametrize("argv", [["ik", "110", "90"], ["synthesis"], ["design", "show"], ["--help"]],
                         ids=["ik", "synthesis", "design-show", "help"])
def test_a_closed_stdout_is_quiet_and_exits_141(argv: list[str]) -> None:
    read, write = os.pipe()
    os.close(read)  # closed before the command writes: every write fails, no race with a reader
    try:
        r = subprocess.run([sys.executable, "-c", LAUNCH, *argv], stdout=write, stderr=subprocess.PIPE,
                           text=True, timeout=120)
    finally:
        os.close(write)
    assert (r.returncode, r.stderr) == (141, "")


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP],
                         ids=["SIGINT", "SIGTERM", "SIGHUP"])
def test_a_signal_during_the_report_is_128_plus_n_with_one_line(sig: signal.Signals,
                                                                 tmp_path: Path) -> None:
    out = tmp_path / "r"
    proc = subprocess.Popen([sys.executable, "-c", LAUNCH, "report", "--out", str(out), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        # The marker is the report's first write: from then on it runs in Python for seconds
        # (synthesis, sheets). No sleep decides the outcome, only the marker's presence.
        while not (out / ".planar2t-report").exists():
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.02)  # how often to look, not how long to wait
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 128 + sig
    assert one_line(err) == f"planar2t: interrupted by {sig.name}; the report in {str(out)!r} is incomplete"
