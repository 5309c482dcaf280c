"""``planar2t compare``: the Fig. 3 family tabled, ranked and drawn; bad input exits 2."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import planar2t as p2t
from planar2t.cli import main


def test_compare_writes_the_table_figures_and_mechanisms(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "cmp"
    assert main(["compare", "--step", "5", "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert [r["mechanism"] for r in summary["ranking"]]
    for f in ("compare.md", "compare.csv", "compare.json", "family_workspaces.png", "family_indices.png"):
        assert (out / f).stat().st_size > 0
    rows = json.loads((out / "compare.json").read_text())["rows"]
    assert [r["name"] for r in rows] == ["PP-PP", "PP-PaPa", "PP-PPa", "PaPa-PaPa", "PaPa-PPa", "PPa-PPa"]
    assert all(r["poses"] > 0 for r in rows)
    # The prototype through the general engine, with the paper's sources: Sec. IV-D's GEC.
    proto = summary["design_paper_sources"]
    assert proto["published"]
    assert round(proto["GEC_Tx"], 4) == 1.8565 and round(proto["GEC_Ty"], 4) == 1.1585
    md = (out / "compare.md").read_text()
    assert "| PPa-PPa | fig3 |" in md and "Best per index" in md
    m = p2t.load_mechanism(out / "mechanisms" / "PPa-PPa.toml")
    assert [lb.branch for lb in m.limbs] == [1, -1]


def test_compare_takes_a_design_and_mechanisms_of_ones_own(tmp_path: Path) -> None:
    d = p2t.Design(L1=220.0, L2=110.0, L3=15.0)
    p2t.save_design(d, tmp_path / "d.toml")
    mine = p2t.family.dimension("PPa-PPa", p2t.family.Footprint(rod=90.0, half_bar=12.0))
    p2t.save_mechanism(mine, tmp_path / "mine.toml")
    out = tmp_path / "cmp"
    args = [
        "compare",
        "--step",
        "5",
        "--design",
        str(tmp_path / "d.toml"),
        "--mechanism",
        str(tmp_path / "mine.toml"),
    ]
    assert main([*args, "--out", str(out)]) == 0
    summary = json.loads((out / "compare.json").read_text())
    assert summary["rows"][-1]["group"] == "user" and summary["rows"][-1]["poses"] > 0
    # The footprint is the design's: limb A's stroke of PPa-PPa is [L3, L1 - 2 L3].
    m = p2t.load_mechanism(out / "mechanisms" / "PPa-PPa.toml")
    assert m.limbs[0].joints[0].range == (15.0, 190.0) and m.limbs[0].joints[1].rod == 110.0
    assert p2t.load_mechanism(out / "mechanisms" / "user1-PPa-PPa.toml") == mine
    proto = summary["design_paper_sources"]
    assert not proto["published"] and proto["poses"] > 0
    assert main(["compare", "--design", str(tmp_path / "missing.toml"), "--out", str(out)]) == 2


def test_bad_input_exits_2_with_one_line(tmp_path: Path) -> None:
    r = subprocess.run(
        [sys.executable, "-m", "planar2t.cli", "compare", "--step", "0", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "step = 0" in r.stderr
    blocker = tmp_path / "file"
    blocker.write_text("mine")
    r = subprocess.run(
        [sys.executable, "-m", "planar2t.cli", "compare", "--step", "10", "--out", str(blocker)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 2 and "cannot write" in r.stderr and blocker.read_text() == "mine"


def test_sigterm_and_ctrl_c_exit_with_one_line(monkeypatch, capsys) -> None:  # type: ignore[no-untyped-def]
    import os
    import signal

    from planar2t import compare_cli

    def terminated(*args: object, **kwargs: object) -> None:
        os.kill(os.getpid(), signal.SIGTERM)  # delivered to this (main) thread's handler
        signal.pause()

    monkeypatch.setattr(compare_cli, "run_compare", terminated)
    before = signal.getsignal(signal.SIGTERM)
    assert main(["compare", "--out", "unused"]) == 143
    assert capsys.readouterr().err == "planar2t: interrupted by SIGTERM\n"
    assert signal.getsignal(signal.SIGTERM) is before

    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(compare_cli, "run_compare", interrupted)
    assert main(["compare", "--out", "unused"]) == 130
    assert capsys.readouterr().err == "planar2t: interrupted by SIGINT\n"


def test_dominance_on_the_five_indices() -> None:
    from planar2t.compare_cli import dominance
    from planar2t.family import FamilyRow
    from planar2t.mechanism import MechanismGlobalIndices

    def row(name: str, poses: int, lci: float, gec: float, cond: int) -> FamilyRow:
        gi = MechanismGlobalIndices(
            poses=poses, area_mm2=float(poses), GEC_Tx=gec, GEC_Ty=gec, GEP_Tx=0.5, GEP_Ty=0.5,
            GER_TxTy=1.0, GER_TyTx=1.0, mean_LCI=lci, mean_LECI=lci, LCI_range=(lci, lci),
            x_range=(0.0, 1.0), y_range=(0.0, 1.0), conditioned=cond, smallest_margin=0.5,
        )
        return FamilyRow(name, "fig3", None, gi, 100.0)

    rows = [row("a", 100, 2.0, 1.0, 100), row("b", 50, 3.0, 2.0, 40), row("c", 200, 4.0, 3.0, 200)]
    # b is worse than a on everything; a and c trade area against accuracy.
    assert dominance(rows) == {"a": [], "b": ["a"], "c": []}
