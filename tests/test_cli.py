"""The command line, run as a user runs it: a subprocess of the installed `planar2t`."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import planar2t as p2t

# The installed console script when it is on PATH, else the same entry point through Python.
_SCRIPT = shutil.which("planar2t")
EXE = [_SCRIPT] if _SCRIPT else [sys.executable, "-m", "planar2t.cli"]


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*EXE, *args], capture_output=True, text=True, timeout=120)


def test_ik_json_uses_the_papers_names() -> None:
    r = run("ik", "110", "90", "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert set(d) == {"x_P", "y_P", "x_A5", "x_B5", "theta1", "theta2", "LCI"}
    assert round(d["x_A5"] + 17.5, 3) == 83.911 and round(d["x_B5"] + 17.5, 2) == 171.09


def test_fk_round_trips_ik() -> None:
    s = p2t.ik(p2t.Design.paper(), 110.0, 90.0)
    r = run("fk", repr(s.x_A5), repr(s.x_B5), "--json")
    d = json.loads(r.stdout)
    assert abs(d["x_P"] - 110.0) < 1e-9 and abs(d["y_P"] - 90.0) < 1e-9
    assert run("fk", repr(s.x_A5), repr(s.x_B5), "--mode", "down").returncode == 3


def test_human_tables_are_readable() -> None:
    r = run("ik", "110", "90")
    assert "x_A5" in r.stdout and "66.411011" in r.stdout and "deg" in r.stdout
    r = run("singularity", "110", "90")
    assert "kind" in r.stdout and "none" in r.stdout


def test_unreachable_and_bad_input_exit_codes() -> None:
    r = run("ik", "110", "150")
    assert r.returncode == 3 and "reach" in r.stderr and "Traceback" not in r.stderr
    r = run("ik", "110", "nan")
    assert r.returncode == 2 and "y_P" in r.stderr


def test_design_files(tmp_path: Path) -> None:
    f = tmp_path / "asym.toml"
    p2t.save_design(p2t.Design(L2=100.0, L4=110.0, L5=20.0, L1=200.0), f)
    r = run("design", "check", str(f), "--json")
    assert r.returncode == 0 and json.loads(r.stdout)["symmetric"] is False
    assert "L4 = 110.0" in run("design", "show", "--design", str(f)).stdout
    bad = tmp_path / "bad.toml"
    bad.write_text("L2 = -3\n")
    r = run("design", "check", str(bad))
    assert r.returncode == 2 and "L2 = -3" in r.stderr
    r = run("ik", "100", "90", "--design", str(f), "--json")
    prototype = json.loads(run("ik", "100", "90", "--json").stdout)
    assert r.returncode == 0 and json.loads(r.stdout)["x_B5"] != prototype["x_B5"]


def test_indices_json_reproduces_the_paper() -> None:
    d = json.loads(run("indices", "--json").stdout)
    assert d["poses"] == 1059 and d["LECI_best_y"] == 77.0
    assert round(d["GEC_Tx"], 4) == 1.8565 and round(d["GER_TyTx"], 4) == 0.6606
    assert {"poses", "area_mm2", "GEC_Tx", "GEP_Ty", "GER_TxTy", "LECI_best_y"} <= set(d)


def test_workspace_json() -> None:
    d = json.loads(run("workspace", "--json").stdout)
    assert d["poses"] > 1000 and round(d["exact_area_mm2"], 2) == 1251.10
    d95 = json.loads(run("workspace", "--y-max", "95", "--json").stdout)
    assert d95["poses"] == 1059


@pytest.mark.parametrize("cmd", ["report", "workspace", "indices", "design", "ik"])
def test_help(cmd: str) -> None:
    r = run(cmd, "--help")
    assert r.returncode == 0 and "--design" in r.stdout


def test_plots_are_written(tmp_path: Path) -> None:
    for cmd in ("workspace", "indices"):
        f = tmp_path / f"{cmd}.png"
        r = run(cmd, "--plot", str(f))
        assert r.returncode == 0, r.stderr
        assert f.read_bytes().startswith(b"\x89PNG") and f.stat().st_size > 5000


def test_synthesis_json_lists_the_70_mechanisms() -> None:
    r = run("synthesis", "--json")
    assert r.returncode == 0, r.stderr
    records = json.loads(r.stdout)
    mechanisms = records["mechanisms"] if isinstance(records, dict) else records
    assert len(mechanisms) == 70
    f = next(m for m in mechanisms if m["name"] == "PPa-PPa")
    assert f["group"] == "fig3" and f["platform_twist"] == ["Tx", "Ty"] and f["dof"] == 2
