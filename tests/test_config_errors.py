"""Bad design files, sweep configs and results files through the CLI: each gets exit 2 and one
line "planar2t: error: ..." naming the file and the key or line, never a traceback, a hang or a
lost file; Ctrl-C during a sweep gets 130 and a results file that resumes."""

from __future__ import annotations

import json
import os
import socket
from pathlib import Path

import numpy as np
import pytest

import planar2t as p2t
from planar2t import sweeps as sw
from planar2t.cli import main
from planar2t.home_store import HomeStore
from planar2t.sweeps import progress as sweep_progress
from planar2t.sweeps import run as sweep_run

SWEEP = """
[parameters]
L2 = { range = [90, 130], num = 3 }
L3 = { values = [15, 22.5] }
[constraints]
L4 = "L2"
[grid]
step = 2.0
y_max = 95
[objectives]
area_mm2 = "max"
GEC_Tx = "min"
[executor]
chunksize = 2
"""


def _sweep(old: str, new: str) -> str:
    assert old in SWEEP, old
    return SWEEP.replace(old, new)


def _lhs(n: str) -> str:
    return SWEEP.replace("[parameters]", f'[sampling]\nmethod = "lhs"\nn = {n}\n[parameters]').replace(
        "L3 = { values = [15, 22.5] }", "L3 = { range = [15, 30] }")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    rc = main(argv)
    out, err = capsys.readouterr()
    return rc, out, err


def _one_error_line(err: str) -> str:
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("planar2t: error: "), err
    assert "Traceback" not in err
    return lines[0]


DEEP = ("a = " + "[" * 100_000 + "]" * 100_000 + "\n").encode()
BIG_INT = ("L1 = 1" + "0" * 400 + "\n").encode()

# (id, the file's content, the command (FILE: its path), the words the error names)
DESIGN_CASES = [
    ("plane overflow", b"limb_planes = [0, 9999999999]\n", ["design", "check", "FILE"],
     ["FILE", "limb_planes", "9999999999", "2147483647"]),
    ("deep nesting", DEEP, ["design", "check", "FILE"], ["FILE", "nested too deeply"]),
    ("not UTF-8", b"L1 = 195\n# \xff\xfe\n", ["design", "check", "FILE"],
     ["FILE", "not UTF-8", "byte 0xff at line 2, column 3"]),
    ("too large", None, ["design", "check", "FILE"], ["FILE", "more than the limit of 1048576 bytes"]),
    ("integer beyond float", BIG_INT, ["ik", "100", "80", "--design", "FILE"], ["FILE", "L1 = 1000"]),
    ("integer beyond digits", ("L1 = 1" + "0" * 5000 + "\n").encode(), ["design", "check", "FILE"],
     ["FILE", "4300 digits"]),
    ("degrees beyond float", ("theta1_range_deg = [0, 1" + "0" * 400 + "]\n").encode(),
     ["design", "check", "FILE"], ["FILE", "theta1_range_deg"]),
    ("name not a string", b"name = 5\nL2 = 110\n", ["ik", "100", "80", "--design", "FILE"],
     ["FILE", "name = 5", "string"]),
    ("description not a string", b"description = [1]\n", ["design", "check", "FILE"],
     ["FILE", "description", "string"]),
    ("misspelt key", b"rod_diam = 4\n", ["design", "check", "FILE"],
     ["FILE", "unknown key 'rod_diam'", "did you mean 'rod_diameter'?"]),
    ("long value shown short", ("x_A5_range = [" + ", ".join(["1"] * 2000) + "]\n").encode(),
     ["design", "check", "FILE"], ["FILE", "x_A5_range", "..."]),
]


@pytest.mark.parametrize("content, argv, words", [c[1:] for c in DESIGN_CASES],
                         ids=[c[0] for c in DESIGN_CASES])
def test_a_bad_design_file_is_one_line_naming_file_and_key(tmp_path, capsys, content, argv, words) -> None:
    f = tmp_path / "d.toml"
    if content is None:  # a sparse file of 2 MiB: cheap to make, too large to read
        with open(f, "wb") as fh:
            fh.truncate(2 << 20)
    else:
        f.write_bytes(content)
    rc, out, err = _run([str(f) if a == "FILE" else a for a in argv], capsys)
    line = _one_error_line(err)
    assert rc == 2 and out == ""
    for w in words:
        assert (str(f) if w == "FILE" else w) in line, line
    assert len(line) < 600, line


@pytest.mark.parametrize("path", ["/dev/zero", "FIFO", "DIR"])
def test_a_design_path_that_is_no_regular_file_is_refused_before_reading(tmp_path, capsys, path) -> None:
    # /dev/zero would fill memory and a FIFO would block the open() until a writer comes.
    if path == "FIFO":
        path = str(tmp_path / "pipe.toml")
        os.mkfifo(path)
    elif path == "DIR":
        path = str(tmp_path)
    rc, _, err = _run(["design", "check", path], capsys)
    line = _one_error_line(err)
    assert rc == 2 and path in line and "not a regular file" in line


@pytest.mark.parametrize("argv", [["design", "check", ""], ["ik", "100", "80", "--design", ""],
                                  ["design", "show", "--design", ""]])
def test_an_empty_design_path_is_refused_not_read_as_the_prototype(capsys, argv) -> None:
    rc, out, err = _run(argv, capsys)
    line = _one_error_line(err)
    assert rc == 2 and out == "" and "design file" in line and "''" in line


# (id, the config, the words the error names besides the file)
SWEEP_CASES = [
    ("num beyond the limit", _sweep("num = 3", "num = 100000000"),
     ["parameters L2 (100000000) x L3 (2)", "200000000 designs", "limit of 1000000", "split"]),
    ("lhs n beyond the limit", _lhs("100000000000"),
     ["sampling.n", "100000000000 designs", "limit of 1000000"]),
    ("lhs n a float", _lhs("1e11"), ["sampling.n", "integer", "write 100000000000"]),
    ("lhs seed negative", _lhs("5").replace("n = 5", "n = 5\nseed = -1"), ["sampling.seed", "-1", ">= 0"]),
    ("range of three", _sweep("range = [90, 130]", "range = [90, 130, 3]"),
     ["parameters.L2.range", "[low, high]"]),
    ("range holds a bool", _sweep("range = [90, 130]", "range = [true, 130]"),
     ["parameters.L2.range[0]", "True", "number"]),
    ("range low above high", _sweep("range = [90, 130]", "range = [130, 90]"),
     ["parameters.L2.range", "low must be < high"]),
    ("range not finite", _sweep("range = [90, 130]", "range = [90, inf]"),
     ["parameters.L2.range[1]", "finite"]),
    ("values hold a string", _sweep("values = [15, 22.5]", 'values = [15, "x"]'),
     ["parameters.L3.values[1]", "'x'", "number"]),
    ("length not positive", _sweep("values = [15, 22.5]", "values = [15, -2]"),
     ["parameters.L3.values", "-2", "> 0 mm"]),
    ("num a string", _sweep("num = 3", 'num = "3"'), ["parameters.L2.num", "'3'", "integer"]),
    ("num zero", _sweep("num = 3", "num = 0"), ["parameters.L2.num", "integer >= 1"]),
    ("values and range", _sweep("values = [15, 22.5]", "values = [15], range = [1, 2]"),
     ["parameters.L3", "not both"]),
    ("misspelt parameter key", _sweep("num = 3", "nums = 3"),
     ["parameters.L2", "'nums'", "did you mean 'num'?"]),
    ("misspelt parameter", _sweep("L3 = {", "L33 = {"), ["'L33'", "did you mean"]),
    ("unknown sampler", _sweep("[parameters]", '[sampling]\nmethod = "sobol"\n[parameters]'),
     ["sampling.method", "'sobol'", "'grid', 'lhs'"]),
    ("misspelt section", _sweep("[objectives]", "[objective]"),
     ["[objective]", "did you mean 'objectives'?"]),
    ("misspelt objective", _sweep('GEC_Tx = "min"', 'GEC_tx = "min"'),
     ["'GEC_tx'", "did you mean 'GEC_Tx'?"]),
    ("sense not min or max", _sweep('area_mm2 = "max"', 'area_mm2 = "maximum"'),
     ["objectives.area_mm2", "'maximum'", "'min', 'max'"]),
    ("grid step a string", _sweep("step = 2.0", 'step = "2"'), ["grid step", "'2'", "number"]),
    ("misspelt grid key", _sweep("step = 2.0", "steps = 2.0"), ["[grid]", "'steps'", "did you mean 'step'?"]),
    ("grid anchor not finite", _sweep("step = 2.0", "step = 2.0\nx_anchor = nan"),
     ["grid x_anchor", "finite"]),
    ("workers a bool", _sweep("chunksize = 2", "chunksize = 2\nworkers = true"),
     ["executor.workers", "True", "integer"]),
    ("chunksize negative", _sweep("chunksize = 2", "chunksize = -1"), ["executor.chunksize", "-1"]),
    ("workers beyond the limit", _sweep("chunksize = 2", 'kind = "processes"\nworkers = 100000'),
     ["executor.workers", "100000", "at most 256"]),
    ("address without dask", _sweep("chunksize = 2", 'address = "tcp://h:1"'),
     ["executor.address", "kind = 'dask'"]),
    ("misspelt executor kind", _sweep("chunksize = 2", 'kind = "process"'),
     ["executor.kind", "did you mean 'processes'?"]),
    ("division by zero", _sweep('L4 = "L2"', 'L4 = "L2 / 0"'), ["constraints['L4']", "inf", "division"]),
    ("constant division by zero", _sweep('L4 = "L2"', 'L4 = "1 / 0"'), ["constraints['L4']", "division"]),
    ("bad base", _sweep("[grid]", "[base]\nL1 = true\n[grid]"), ["[base]", "L1 = True"]),
    ("not UTF-8", _sweep("[grid]", "# \udcff\n[grid]"), ["not UTF-8", "line"]),
]


@pytest.mark.parametrize("config, words", [c[1:] for c in SWEEP_CASES], ids=[c[0] for c in SWEEP_CASES])
def test_a_bad_sweep_config_is_one_line_naming_file_and_key(tmp_path, capsys, config, words) -> None:
    cfg = tmp_path / "sweep.toml"
    cfg.write_bytes(config.encode("utf-8", "surrogateescape"))
    rc, out, err = _run(["sweep", str(cfg), "--out", str(tmp_path / "out"), "--no-progress"], capsys)
    line = _one_error_line(err)
    assert rc == 2 and out == ""
    assert f"config file {str(cfg)!r}: " in line, line
    for w in words:
        assert w in line, line
    assert not (tmp_path / "out" / "sweep-partial.jsonl").exists()  # refused before any work


@pytest.mark.parametrize("config", ["", "/dev/zero", "DIR"])
def test_a_sweep_config_path_that_names_no_regular_file_is_refused(tmp_path, capsys, config) -> None:
    config = str(tmp_path) if config == "DIR" else config
    rc, _, err = _run(["sweep", config, "--out", str(tmp_path / "o"), "--no-progress"], capsys)
    line = _one_error_line(err)
    assert rc == 2 and "config file" in line
    assert ("empty" in line) if config == "" else ("not a regular file" in line)


def test_an_empty_out_is_refused_not_the_current_directory(tmp_path, capsys, monkeypatch) -> None:
    cfg = tmp_path / "sweep.toml"
    cfg.write_text(SWEEP)
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    monkeypatch.chdir(cwd)
    rc, _, err = _run(["sweep", str(cfg), "--out", "", "--no-progress"], capsys)
    assert rc == 2 and "--out must name a directory, got ''" in _one_error_line(err)
    assert list(cwd.iterdir()) == []


def test_an_unreachable_dask_scheduler_is_named_within_the_connect_timeout(tmp_path, capsys) -> None:
    pytest.importorskip("distributed")
    address = f"tcp://127.0.0.1:{_free_port()}"  # nothing listens there
    cfg = tmp_path / "sweep.toml"
    cfg.write_text(_sweep("chunksize = 2", f'kind = "dask"\naddress = "{address}"\nconnect_timeout = 0.5'))
    rc, _, err = _run(["sweep", str(cfg), "--out", str(tmp_path / "o"), "--no-progress"], capsys)
    line = _one_error_line(err)
    assert rc == 2 and address in line and "no Dask scheduler answered within 0.5 s" in line


def _results(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[Path, list[str], list[str]]:
    """A config, a finished sweep's results file (lines) and the command that resumes it."""
    cfg = tmp_path / "sweep.toml"
    cfg.write_text(SWEEP)
    out = tmp_path / "out"
    argv = ["sweep", str(cfg), "--out", str(out), "--no-progress"]
    assert _run(argv, capsys)[0] == 0
    results = out / "sweep-partial.jsonl"
    return results, results.read_text().splitlines(keepends=True), argv


def _cut_header(lines: list[str]) -> str:
    return lines[0][:25]


def _few_rows(lines: list[str]) -> str:
    rec = json.loads(lines[2])
    rec["rows"] = rec["rows"][:1]
    return lines[0] + lines[1] + json.dumps(rec) + "\n" + "".join(lines[3:])


def _few_fields(lines: list[str]) -> str:
    rec = json.loads(lines[2])
    rec["rows"][1] = rec["rows"][1][:5]
    return lines[0] + lines[1] + json.dumps(rec) + "\n"


def _garbage_inside(lines: list[str]) -> str:
    return lines[0] + lines[1] + lines[2][:30] + "\n" + "".join(lines[3:])


def _foreign(lines: list[str]) -> str:
    return "my notes\n"


RESULTS_CASES = [
    ("header cut", _cut_header, ["header cut at line 1"]),
    ("too few rows", _few_rows, ["line 3", "batch 1 has 1 rows, expected 2"]),
    ("too few fields", _few_fields, ["line 3", "row 1 of batch 1 has 5 fields, expected 19"]),
    ("garbage inside", _garbage_inside, ["line 3 is not JSON"]),
    ("not a results file", _foreign, ["line 1 is not JSON"]),
]


@pytest.mark.parametrize("damage, words", [c[1:] for c in RESULTS_CASES], ids=[c[0] for c in RESULTS_CASES])
def test_a_results_file_that_does_not_parse_is_refused_and_left_as_it_is(tmp_path, capsys, damage,
                                                                       words) -> None:
    results, lines, argv = _results(tmp_path, capsys)
    results.write_text(damage(lines))
    before = results.read_bytes()
    rc, _, err = _run(argv, capsys)
    line = _one_error_line(err)
    assert rc == 2 and f"results file {str(results)!r}" in line
    for w in words:
        assert w in line, line
    assert results.read_bytes() == before


def test_ctrl_c_during_a_sweep_exits_130_and_the_same_command_resumes(tmp_path, capsys, monkeypatch) -> None:
    cfg = tmp_path / "sweep.toml"
    cfg.write_text(SWEEP)  # 6 designs, 3 batches of 2
    argv = ["sweep", str(cfg), "--out", str(tmp_path / "out"), "--no-progress", "--json"]
    real = sweep_run._evaluate_chunk
    calls: list[int] = []

    def interrupted_at_the_second(*a):  # as a Ctrl-C arriving while the core evaluates
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(*a)

    monkeypatch.setattr(sweep_run, "_evaluate_chunk", interrupted_at_the_second)
    try:
        rc, out, err = _run(argv, capsys)
    except KeyboardInterrupt:
        pytest.fail("Ctrl-C escaped the CLI as a KeyboardInterrupt")
    results = tmp_path / "out" / "sweep-partial.jsonl"
    assert rc == 130 and out == ""
    # --json: the failure is a JSON object (issue 16) with the line's message.
    assert len(err.splitlines()) == 1 and json.loads(err) == {
        "error": "interrupted", "message": f"interrupted; 1 of 3 batches saved in {str(results)!r}: "
        "run the same command again to resume"}
    calls.clear()
    monkeypatch.setattr(sweep_run, "_evaluate_chunk", lambda *a: calls.append(1) or real(*a))
    rc, out, _ = _run(argv, capsys)
    assert rc == 0 and json.loads(out)["designs"] == 6
    assert len(calls) == 2 + 1  # the two batches left, then the prototype's reference row
    resumed = json.loads((tmp_path / "out" / "table.json").read_text())
    fresh = tmp_path / "fresh"
    assert _run(["sweep", str(cfg), "--out", str(fresh), "--no-progress"], capsys)[0] == 0
    assert resumed == json.loads((fresh / "table.json").read_text())


@pytest.mark.parametrize("call, words", [
    (lambda: sw.grid_designs({"L2": range(1, 1001), "L3": range(1, 1002)}), ["values", "1001000 designs"]),
    (lambda: sw.lhs_designs({"L2": (90, 130)}, 10**11), ["n:", "100000000000 designs"]),
    (lambda: sw.lhs_designs({"L2": (90, 130)}, 5, seed=-1), ["seed = -1"]),
    (lambda: sw.grid_designs({"L2": [100.0]}, constraints={"L4": "1/0"}), ["constraints['L4']"]),
    (lambda: sw.grid_designs({"L2": [100.0]}, constraints={"L4": "(" * 300 + "L2" + ")" * 300}),
     ["constraints['L4']", "at most 500"]),
    (lambda: sw.GridSpec(step="1"), ["grid step", "number"]),
    (lambda: sw.GridSpec(x_anchor=float("nan")), ["grid x_anchor", "finite"]),
])
def test_the_api_checks_counts_and_values_before_allocating(call, words) -> None:
    with pytest.raises(ValueError) as e:
        call()
    for w in words:
        assert w in str(e.value), str(e.value)


@pytest.mark.parametrize("text, words", [("[1, 2, 3]\n", "not a planar2t state file"),
                                         ("[" * 100_000, "not JSON")], ids=["a list", "deep nesting"])
def test_a_state_file_that_is_not_one_is_refused_not_overwritten(tmp_path, text, words) -> None:
    f = tmp_path / "homes.json"
    f.write_text(text)
    store = HomeStore(f)
    with pytest.raises(ValueError, match=words):
        store.put("k", {"token": 1})
    with pytest.raises(ValueError, match=words):
        store.get("k")
    assert f.read_text() == text
    with pytest.raises(ValueError, match="not a regular file"):
        HomeStore("/dev/zero").get("k")
    assert HomeStore(tmp_path / "none.json").get("k") is None


def test_a_sweep_of_the_limit_is_still_taken() -> None:
    # The limit refuses counts, not sweeps: MAX_DESIGNS designs are made (here as a grid).
    assert len(sw.grid_designs({"L2": np.linspace(90, 130, 1000), "L3": np.linspace(15, 30, 1000)},
                               constraints={"L4": "L2"})) == sw.MAX_DESIGNS
    assert p2t.sweeps.MAX_DESIGNS == 10**6


@pytest.mark.parametrize("kind", ["processes", "dask"])
def test_ctrl_c_with_worker_processes_is_one_line_and_leaves_no_worker(tmp_path, capfd, monkeypatch,
                                                                      kind) -> None:
    # capfd: the workers write to the same stderr as this process, beyond sys.stderr.
    if kind == "dask":
        pytest.importorskip("distributed")
    import multiprocessing

    cfg = tmp_path / "sweep.toml"
    cfg.write_text(_sweep("chunksize = 2", f'kind = "{kind}"\nworkers = 2\nchunksize = 1'))
    argv = ["sweep", str(cfg), "--out", str(tmp_path / "out"), "--no-progress"]
    steps: list[int] = []
    real_step = sweep_progress._Reporter.step

    def interrupted_after_two(self):  # as a Ctrl-C arriving while the workers evaluate
        real_step(self)
        steps.append(1)
        if len(steps) == 2:
            raise KeyboardInterrupt

    monkeypatch.setattr(sweep_progress._Reporter, "step", interrupted_after_two)
    try:
        rc = main(argv)
    except KeyboardInterrupt:
        pytest.fail("Ctrl-C escaped the CLI as a KeyboardInterrupt")
    out, err = capfd.readouterr()
    results = tmp_path / "out" / "sweep-partial.jsonl"
    assert rc == 130 and out == ""
    assert err.splitlines() == [f"planar2t: interrupted; 2 of 6 batches saved in {str(results)!r}: "
                                "run the same command again to resume"], err
    assert multiprocessing.active_children() == []
    monkeypatch.setattr(sweep_progress._Reporter, "step", real_step)
    assert main(argv) == 0
    assert len(json.loads((tmp_path / "out" / "table.json").read_text())["design"]) == 6
