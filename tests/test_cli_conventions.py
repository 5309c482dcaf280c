"""The CLI's conventions (issue 16, items 3 and 4): ``python -m planar2t`` and ``--version``;
failures as a JSON object with ``--json`` (same exit codes, same message as the text line);
help with units and real defaults; ``--no-limits``; ``-v``/``-q`` and the package's logging
(silent by default); the step log's integer ``step``."""

from __future__ import annotations

import argparse
import io
import json
import logging
import re
import subprocess
import sys
import textwrap
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from test_cli_exits import CASES as EXIT_CASES
from test_cli_exits import no_computation  # noqa: F401 (the fixture, asked for by name)

import planar2t as p2t
from planar2t import _failure, exploration_cli
from planar2t.cli import build_parser, main
from planar2t.experiment import COLUMNS, ExperimentResult

#: The kind each documented exit status stands for (README "Command line").
KIND_OF_CODE = {2: "bad_input", 3: "unreachable", 4: "safety", 5: "hardware", 70: "internal",
                130: "interrupted"}


# -- python -m planar2t, --version ------------------------------------------------------------

def test_python_dash_m_runs_the_cli_and_prints_the_version() -> None:
    r = subprocess.run([sys.executable, "-m", "planar2t", "--version"], capture_output=True, text=True,
                       timeout=120, check=False)
    assert (r.returncode, r.stdout, r.stderr) == (0, f"planar2t {p2t.__version__}\n", "")
    # One version: the package's is the one pyproject.toml and Cargo.toml declare.
    root = Path(__file__).resolve().parents[1]
    for f in ("pyproject.toml", "Cargo.toml"):
        assert f'\nversion = "{p2t.__version__}"\n' in (root / f).read_text(encoding="utf-8"), f


def test_python_dash_m_fails_as_the_cli_does() -> None:
    r = subprocess.run([sys.executable, "-m", "planar2t", "ik", "0", "0"], capture_output=True,
                       text=True, timeout=120, check=False)
    assert r.returncode == 3
    assert r.stderr.startswith("planar2t: unreachable: ") and len(r.stderr.splitlines()) == 1


# -- failures with --json ---------------------------------------------------------------------

@dataclass(frozen=True)
class JsonCase:
    id: str
    argv: Callable[[Path], list[str]]
    code: int
    refused_early: bool = True


def _failing(monkeypatch: pytest.MonkeyPatch, exc: BaseException) -> None:
    import planar2t.cli

    def raising(*args: object, **kwargs: object) -> None:
        raise exc

    monkeypatch.setattr(planar2t.cli, "ik", raising)


#: Every case of tests/test_cli_exits.py, plus one per kind they do not cover (the robot
#: commands' included: their failures go through the same helper).
JSON_CASES = [JsonCase(c.id, c.argv, c.code, c.refused_early) for c in EXIT_CASES] + [
    JsonCase("ik-unreachable", lambda t: ["ik", "0", "0"], 3),
    JsonCase("fk-down-refused-by-limits", lambda t: ["fk", "66", "154", "--mode", "down"], 3),
    JsonCase("indices-no-pose", lambda t: ["indices", "--y-max", "1", "--step", "10"], 3, False),
    JsonCase("unknown-option", lambda t: ["ik", "110", "90", "--bogus"], 2),
    JsonCase("move-refused", lambda t: ["move", "200", "88", "--time-scale", "4"], 4),
    JsonCase("move-port-missing", lambda t: ["move", "111", "89", "--port", "/dev/nonexistent"], 5),
    JsonCase("move-bad-speed", lambda t: ["move", "111", "89", "--speed", "-1"], 2),
    JsonCase("synthesis-bad-pattern", lambda t: ["synthesis", "--pattern", "Qx"], 2),
]


def _run(case: JsonCase, tmp: Path, request: pytest.FixtureRequest, capsys: pytest.CaptureFixture[str],
         as_json: bool) -> tuple[int, str]:
    """The exit status and stderr of ``case`` run in a fresh folder ``tmp``."""
    tmp.mkdir()
    if case.refused_early:
        request.getfixturevalue("no_computation")
    argv = case.argv(tmp) + (["--json"] if as_json else [])
    rc = main(argv)
    return rc, capsys.readouterr().err


@pytest.mark.parametrize("case", JSON_CASES, ids=[c.id for c in JSON_CASES])
def test_a_failure_with_json_is_one_json_object_with_its_kind_and_the_same_exit_code(
        case: JsonCase, tmp_path: Path, request: pytest.FixtureRequest,
        capsys: pytest.CaptureFixture[str]) -> None:
    rc, err = _run(case, tmp_path / "json", request, capsys, as_json=True)
    assert rc == case.code, err
    lines = err.splitlines()
    assert len(lines) == 1, err
    obj = json.loads(lines[0])
    assert obj["error"] == KIND_OF_CODE[case.code]
    assert set(obj) <= {"error", "message", "parameter", "constraints"}
    assert isinstance(obj["message"], str) and obj["message"]
    # The same failure without --json: the text line says the same message after its word.
    text_rc, text = _run(case, tmp_path / "text", request, capsys, as_json=False)
    assert text_rc == rc
    word = _failure.KINDS[obj["error"]][1]
    want = f"planar2t: {word}{obj['message']}".replace(str(tmp_path / "json"), str(tmp_path / "text"))
    assert text.splitlines() == [want]


def test_an_unreachable_pose_names_its_constraints_in_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["fk", "66", "154", "--mode", "down", "--json"]) == 3
    obj = json.loads(capsys.readouterr().err)
    assert obj["error"] == "unreachable"
    assert obj["constraints"] == ["theta1", "theta2"]  # the message names the same two
    assert "theta1" in obj["message"] and "theta2" in obj["message"]


@pytest.mark.parametrize(("argv", "parameter"), [
    # argparse's refusals: a positional argument by the quantity its help names, not its metavar
    (["ik", "110", "abc", "--json"], "y_P"),
    (["fk", "66", "--json"], "x_B5"),
    (["ik", "110", "90", "--json", "--bogus"], None),
    (["workspace", "--y-max", "abc", "--json"], "--y-max"),
    # the CLI's own checks, by their option
    (["workspace", "--plot", "", "--json"], "--plot"),
    (["move", "111", "89", "--speed", "nan", "--json"], "--speed"),
    # the core's value checks ("name = value: rule"), by the name they give
    (["workspace", "--step", "0", "--json"], "step"),
    (["singularity", "97.5", "80", "--tol", "-1", "--json"], "tol"),
    (["ik", "nan", "90", "--json"], "x_P"),
])
def test_bad_input_names_its_parameter_when_it_is_known(argv: list[str], parameter: str | None,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    obj = json.loads(capsys.readouterr().err)
    assert obj["error"] == "bad_input"
    assert obj.get("parameter") == parameter


@pytest.mark.parametrize(("exc", "code", "kind"), [
    (RuntimeError("boom"), 70, "internal"),
    (KeyboardInterrupt(), 130, "interrupted"),
    (MemoryError("the grid needs 48.0 GB"), 2, "bad_input"),
])
def test_internal_errors_and_interruptions_are_json_too(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
        exc: BaseException, code: int, kind: str) -> None:
    _failing(monkeypatch, exc)
    assert main(["ik", "110", "90", "--json"]) == code
    obj = json.loads(capsys.readouterr().err)
    assert obj["error"] == kind
    _failing(monkeypatch, exc)
    assert main(["ik", "110", "90"]) == code
    assert capsys.readouterr().err == f"planar2t: {_failure.KINDS[kind][1]}{obj['message']}\n"


def test_json_after_a_double_dash_is_an_argument_not_the_option(capsys: pytest.CaptureFixture[str]
                                                                 ) -> None:
    assert main(["ik", "110", "--", "--json"]) == 2
    assert capsys.readouterr().err.startswith("planar2t: error: ")


def test_fail_needs_the_code_of_an_interruption() -> None:
    with pytest.raises(ValueError, match="code"):
        _failure.fail(False, "interrupted", "interrupted by SIGINT")


# -- help -------------------------------------------------------------------------------------

def _subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


@pytest.mark.parametrize("command", sorted(_subparsers()))
def test_help_never_shows_a_default_of_none(command: str) -> None:
    text = _subparsers()[command].format_help()
    assert "None" not in text, text


@pytest.mark.parametrize(("command", "args"), [("ik", ("X", "Y")), ("singularity", ("X", "Y")),
                                               ("fk", ("XA5", "XB5")), ("move", ("X", "Y")),
                                               ("draw", ("X", "Y"))])
def test_positional_coordinates_say_mm(command: str, args: tuple[str, ...]) -> None:
    p = _subparsers()[command]
    for metavar in args:
        action = next(a for a in p._actions if a.metavar == metavar)
        assert action.help is not None and "mm" in action.help, (command, metavar, action.help)


_FLAGS = (argparse._HelpAction, argparse._StoreTrueAction, argparse._VersionAction, argparse._CountAction)


@pytest.mark.parametrize("command", sorted(_subparsers()))
def test_every_argument_has_help_and_every_default_is_shown(command: str) -> None:
    for a in _subparsers()[command]._actions:
        if a.help == argparse.SUPPRESS or isinstance(a, _FLAGS):
            continue
        assert a.help, (command, a.dest)
        # None: the option's absence, said in words; but an option of choices always makes one.
        if a.option_strings and (a.default is not None or a.choices is not None):
            assert "default" in a.help, (command, a.option_strings, a.help)


@pytest.mark.parametrize(("command", "default"), [
    ("home", "default declared"), ("move", "default: stored with --port, declared on the emulator"),
    ("run", "default: stored with --port, declared on the emulator")])
def test_the_help_of_home_gives_its_real_default(command: str, default: str) -> None:
    # hardware_cli._homing's choice when --home is absent
    home = next(a for a in _subparsers()[command]._actions if "--home" in a.option_strings)
    assert home.help is not None and default in home.help, home.help


def test_the_help_of_sweep_describes_the_configuration(tmp_path: Path) -> None:
    text = _subparsers()["sweep"].format_help()
    for section in exploration_cli._SECTIONS:
        assert f"[{section}]" in text, section
    for section, keys in exploration_cli._KEYS.items():
        for key in keys:
            assert re.search(rf"\b{key}\b", text), (section, key)
    # Its example is a configuration the command takes.
    example = text.split("example:\n", 1)[1]
    (tmp_path / "sweep.toml").write_text(textwrap.dedent(example))
    cfg = exploration_cli.load_config(tmp_path / "sweep.toml")
    assert set(cfg.senses) == {"area_mm2", "GEC_Tx"}


@pytest.mark.parametrize("command", sorted(_subparsers()))
def test_every_type_is_a_named_function(command: str) -> None:
    # argparse's message is "invalid <type's __name__> value": a lambda's says "<lambda>".
    for a in _subparsers()[command]._actions:
        assert getattr(a.type, "__name__", "") != "<lambda>", (command, a.option_strings or a.dest)


def test_a_bad_y_max_says_what_is_expected(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["workspace", "--y-max", "abc"]) == 2
    err = capsys.readouterr().err
    assert "lambda" not in err and "a number of mm or 'none', got 'abc'" in err, err


def test_indices_without_a_y_cap_says_nothing_of_none(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["indices", "--y-max", "none", "--step", "10"]) == 0
    out = capsys.readouterr().out
    assert "None" not in out and "y_P <=" not in out
    assert main(["indices", "--step", "10"]) == 0
    assert "y_P <= 95.0 mm" in capsys.readouterr().out  # the default cap, with its unit


def test_the_help_of_y_max_gives_the_real_defaults() -> None:
    assert "default none: the whole workspace" in " ".join(_subparsers()["workspace"].format_help().split())
    assert "default 95: the paper's" in " ".join(_subparsers()["indices"].format_help().split())


# -- --no-limits ------------------------------------------------------------------------------

def test_fk_down_needs_no_limits(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["fk", "66", "154", "--mode", "down", "--json"]) == 3
    capsys.readouterr()
    assert main(["fk", "66", "154", "--mode", "down", "--no-limits", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    s = p2t.fk(p2t.Design.paper(), 66.0, 154.0, mode="down", check_limits=False)
    assert out["y_P"] == pytest.approx(s.y_P) and s.y_P < 0  # the lower branch


def test_ik_no_limits_solves_outside_the_strokes(capsys: pytest.CaptureFixture[str]) -> None:
    d = p2t.Design.paper()
    with pytest.raises(p2t.UnreachableError):
        p2t.ik(d, 400.0, 90.0)
    assert main(["ik", "400", "90", "--no-limits", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["x_A5"] == pytest.approx(p2t.ik(d, 400.0, 90.0, check_limits=False).x_A5)


# -- logging ----------------------------------------------------------------------------------

HOME_STOPS = ["home", "--home", "stops", "--emulator-home", "24", "171", "--time-scale", "8"]


def test_the_package_logs_nowhere_by_default() -> None:
    handlers = logging.getLogger("planar2t").handlers
    assert any(isinstance(h, logging.NullHandler) for h in handlers)
    r = subprocess.run([sys.executable, "-c", "import logging, planar2t as p\n"
                        "logging.getLogger('planar2t.robot').warning('not shown')\n"
                        "p.sweep([p.Design.paper()], {'step': 10})"],
                       capture_output=True, text=True, timeout=120, check=False)
    assert (r.returncode, r.stderr) == (0, "")


def test_a_command_is_silent_on_stderr_without_v(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(HOME_STOPS) == 0
    assert capsys.readouterr().err == ""  # not a terminal: no progress line either


def test_v_shows_each_homing_phase_and_vv_the_details(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["-v", *HOME_STOPS]) == 0
    lines = capsys.readouterr().err.splitlines()
    assert lines and all(re.match(r"planar2t: (INFO|WARNING) planar2t\.", line) for line in lines), lines
    for phase in ("axis A towards its low stop", "axis A stop found", "axis A homed",
                  "axis B towards its high stop", "axis B stop found", "axis B homed"):
        assert sum(phase in line for line in lines) == 1, (phase, lines)
    assert not any("DEBUG" in line for line in lines)
    assert main(["-vv", *HOME_STOPS]) == 0
    assert "planar2t: DEBUG planar2t.robot: homing: axis A at count" in capsys.readouterr().err


def test_logging_is_undone_after_the_command(capsys: pytest.CaptureFixture[str]) -> None:
    root = logging.getLogger("planar2t")
    before = (list(root.handlers), root.level)
    assert main(["-vv", "ik", "110", "90"]) == 0
    assert (list(root.handlers), root.level) == before


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_homing_on_a_terminal_shows_one_progress_line_and_clears_it(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    assert main(HOME_STOPS) == 0
    shown = term.getvalue()
    assert "\n" not in shown  # one line, rewritten in place
    assert "\r\x1b[Kplanar2t: homing: axis A towards its low stop" in shown
    assert "\r\x1b[Kplanar2t: homing: axis B homed" in shown
    assert shown.endswith("\r\x1b[K")  # cleared before the output
    assert capsys.readouterr().out.startswith("x_A5")


def test_a_failure_on_a_terminal_starts_on_a_cleared_line(monkeypatch: pytest.MonkeyPatch) -> None:
    import planar2t.robot

    def no_stop(self: object, *args: object, **kwargs: object) -> None:
        planar2t.robot.log.info("homing: axis A towards its low stop")
        raise planar2t.robot.RobotError("axis A: no hard stop found within 175.0 mm")

    monkeypatch.setattr(planar2t.robot.Robot, "home_hard_stop", no_stop)
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    assert main(HOME_STOPS) == 5
    shown = term.getvalue()
    progress, failure = shown.split("\r\x1b[K", 2)[1:]
    assert progress == "planar2t: homing: axis A towards its low stop"
    assert failure.startswith("planar2t: hardware: axis A: no hard stop found") and failure.endswith("\n")


def test_q_turns_the_terminal_progress_off(monkeypatch: pytest.MonkeyPatch) -> None:
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    assert main(["-q", *HOME_STOPS]) == 0
    assert term.getvalue() == ""


@pytest.mark.parametrize("argv", [["-v", "-q"], ["-q", "-vv"], ["--verbose", "--quiet"]])
def test_v_and_q_together_are_bad_input(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*argv, "ik", "110", "90"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("planar2t: error: ") and "not allowed with" in err, err
    assert len(err.splitlines()) == 1


def test_bus_retries_and_faults_are_logged(caplog: pytest.LogCaptureFixture) -> None:
    from planar2t.dynamixel import Bus, Emulator, Fault, NoStatusError

    emu = Emulator.with_servos([1])
    with caplog.at_level(logging.INFO, logger="planar2t"), Bus(emu.open_port(), retries=1) as bus:
        emu.faults.add(Fault("drop", at=[0]))
        bus.read_int(1, 0, 2)
        retried = [r for r in caplog.records if r.name == "planar2t.dynamixel.bus"]
        assert [r.levelname for r in retried] == ["INFO"]
        assert "ID 1: no reply (attempt 1); retrying" in retried[0].getMessage()
        caplog.clear()
        emu.faults.add(Fault("drop", at=[emu.faults.count, emu.faults.count + 1]))
        with pytest.raises(NoStatusError):
            bus.read_int(1, 0, 2)
        assert [r.levelname for r in caplog.records] == ["INFO", "WARNING"]
        assert "no reply after 2 attempts" in caplog.records[1].getMessage()


def test_a_sweep_logs_its_start_and_end(caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.INFO, logger="planar2t.sweeps"):
        p2t.sweep([p2t.Design.paper(), p2t.Design.paper()], {"step": 10})
    messages = [r.getMessage() for r in caplog.records if r.name == "planar2t.sweeps"]
    assert messages[0].startswith("sweep: 2 designs in ")
    assert messages[-1] == "sweep: 2 designs evaluated"


def test_the_report_logs_one_line_per_section(caplog: pytest.LogCaptureFixture) -> None:
    from planar2t.report import SECTIONS, Progress

    progress = Progress(len(SECTIONS), quiet=True, stream=io.StringIO())
    with caplog.at_level(logging.INFO, logger="planar2t.report"):
        for label, _ in SECTIONS:
            progress.step(label)
            progress.done()
    messages = [r.getMessage() for r in caplog.records]
    assert len(messages) == len(SECTIONS)
    for (label, _), m in zip(SECTIONS, messages):
        assert label in m and "done in" in m


# -- the step log -----------------------------------------------------------------------------

#: The log's counts, by their meaning (COLUMNS' comment): the step, pulses, the read's packets.
COUNTS = ("step", "desired_pulses_1", "desired_pulses_2", "present_pulses_1", "present_pulses_2",
          "goal_pulses_1", "goal_pulses_2", "read_attempts")


def test_the_step_log_writes_every_count_as_an_integer(tmp_path: Path) -> None:
    n = 3
    cols = {name: np.arange(n, dtype=np.float64) + (840.0 if name in COUNTS else 0.5) for name in COLUMNS}
    result = ExperimentResult(cols, {"steps_planned": n}, True, None)
    path = tmp_path / "log.csv"
    result.to_csv(path)
    rows = [line.split(",") for line in path.read_text().splitlines() if not line.startswith("#")]
    header, first = rows[0], rows[1]
    for name in COUNTS:
        assert first[header.index(name)] == "840", name
    assert first[header.index("t")] == "0.5"  # the other columns stay floats
    back = ExperimentResult.from_csv(path)
    assert back.steps == n
    for name in COLUMNS:
        np.testing.assert_array_equal(back[name], cols[name])


def test_a_log_with_counts_written_as_floats_still_reads(tmp_path: Path) -> None:
    # Before the counts were integers: "842.0"; and before read_attempts existed: no such column.
    names = [c for c in COLUMNS if c != "read_attempts"]
    path = tmp_path / "old.csv"
    path.write_text('# steps_planned: 1\n' + ",".join(names) + "\n"
                    + ",".join("842.0" if c in COUNTS else "0.25" for c in names) + "\n")
    back = ExperimentResult.from_csv(path)
    assert back.completed and back["goal_pulses_1"][0] == 842.0 and back["t"][0] == 0.25
    assert np.isnan(back["read_attempts"][0])
    back.to_csv(tmp_path / "again.csv")  # the missing count stays missing ("nan"), not an error
    again = ExperimentResult.from_csv(tmp_path / "again.csv")
    assert again["desired_pulses_1"][0] == 842.0 and np.isnan(again["read_attempts"][0])
