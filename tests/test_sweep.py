"""Dimensional sweeps: sampling, constraints, evaluation, executors, resume and the CLI."""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import doctest
import importlib
import json
import multiprocessing
import pickle
import warnings

import numpy as np
import pytest

import planar2t as p2t
from planar2t import sweeps as sw
from planar2t.exploration_cli import add_sweep_command, run_sweep
from planar2t.sweeps import run as sweep_run

PAPER_GRID = sw.GridSpec(step=1.0, x_anchor=0.5, y_max=95.0)


def _samples() -> sw.DesignSamples:
    return sw.grid_designs({"L2": np.linspace(90, 130, 6), "L3": [15.0, 22.5, 30.0, 60.0]},
                           constraints={"L4": "L2", "L5": "L3", "L6": "-L3"})


def _equal(a: dict, b: dict) -> None:
    assert list(a) == list(b)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_prototype_row_reproduces_the_published_global_indices() -> None:
    # ERRATA table: GEC/GEP/GER (Tx) 1.856539/0.833624/1.709337, (Ty) 1.158540/0.530466/0.660614.
    t = sw.sweep([p2t.Design.paper()], PAPER_GRID)
    expected = {"GEC_Tx": 1.856539, "GEP_Tx": 0.833624, "GER_TxTy": 1.709337,
                "GEC_Ty": 1.158540, "GEP_Ty": 0.530466, "GER_TyTx": 0.660614,
                "best_LCI": 2.000067, "worst_LCI": 3.371119, "LECI_best_y": 77.0}
    for k, v in expected.items():
        assert t[k][0] == pytest.approx(v, abs=5e-7), k
    assert t["poses"][0] == 1059 and t["y_min"][0] == 67.0 and t["y_max"][0] == 95.0


def test_each_row_equals_global_indices_of_that_design() -> None:
    s = _samples()
    t = sw.sweep(s, PAPER_GRID)
    for k in range(len(s)):
        d = s.design(k)
        assert d is not None
        g = p2t.global_indices(d, p2t.design_grid(d, step=1.0, x_anchor=0.5, y_max=95.0))
        assert t["poses"][k] == g.poses
        if g.poses:
            assert t["GEC_Tx"][k] == g.GEC_Tx and t["mean_LCI"][k] == g.mean_LCI
            assert t["worst_LCI"][k] == g.LCI_range[1]


def test_constraints_hold_in_every_row_and_grid_order_is_product_order() -> None:
    t = sw.sweep(_samples(), PAPER_GRID, ["poses"])
    np.testing.assert_array_equal(t["L4"], t["L2"])
    np.testing.assert_array_equal(t["L6"], -t["L3"])
    assert t["L2"].tolist()[:4] == [90.0] * 4 and t["L3"].tolist()[:4] == [15.0, 22.5, 30.0, 60.0]
    assert np.all(t["L1"] == 195.0)


def test_infeasible_and_invalid_designs_give_nan_not_an_exception() -> None:
    # L1 = 10 cannot hold the strokes [L3, L1 - L3 - L5] (not a valid Design); L3 = L5 = 60 on the
    # prototype's rail leaves x_B5 - x_A5 >= 2 L3 = 120 mm, more than 2 c allows below y = 95.
    s = sw.grid_designs({"L1": [10.0, 195.0], "L3": [22.5, 60.0]}, constraints={"L5": "L3"})
    t = sw.sweep(s, PAPER_GRID)
    assert t["valid"].tolist() == [False, False, True, True]
    assert t["poses"].tolist() == [0, 0, 1059, 0]
    assert t["area_mm2"].tolist() == [0.0, 0.0, 1059.0, 0.0]
    for name in ("GEC_Tx", "mean_LCI", "worst_LCI", "y_min", "LECI_best_y"):
        v = t[name]
        assert np.isnan(v[[0, 1, 3]]).all() and np.isfinite(v[2]), name


def test_lhs_puts_one_design_in_each_stratum_and_is_seeded() -> None:
    a = sw.lhs_designs({"L2": (80.0, 130.0), "L1": (150.0, 250.0)}, 40, seed=7, constraints={"L4": "L2"})
    b = sw.lhs_designs({"L2": (80.0, 130.0), "L1": (150.0, 250.0)}, 40, seed=7, constraints={"L4": "L2"})
    _equal(a.columns, b.columns)
    for name, (lo, hi) in {"L2": (80.0, 130.0), "L1": (150.0, 250.0)}.items():
        strata = np.floor((a.columns[name] - lo) / (hi - lo) * 40).astype(int)
        assert sorted(strata.tolist()) == list(range(40)), name
    np.testing.assert_array_equal(a.columns["L4"], a.columns["L2"])


@pytest.mark.parametrize("call, match", [
    (lambda: sw.grid_designs({"L7": [1.0]}), "unknown parameter 'L7'"),
    (lambda: sw.grid_designs({}), "values is empty"),
    (lambda: sw.grid_designs({"L2": []}), r"values\['L2'\] is empty"),
    (lambda: sw.grid_designs({"L2": [-1.0]}), "L2"),
    (lambda: sw.lhs_designs({"L3": (30.0, 10.0)}, 5), r"bounds\['L3'\].*low must be < high"),
    (lambda: sw.lhs_designs({"L3": (0.0, 10.0)}, 5), r"bounds\['L3'\].*> 0 mm"),
    (lambda: sw.lhs_designs({"L3": (10.0, 20.0)}, 0), "n = 0"),
    (lambda: sw.grid_designs({"L2": [100.0]}, constraints={"L2": "L4"}), "L2 is both sampled"),
    (lambda: sw.grid_designs({"L2": [100.0]}, constraints={"L4": "L9"}), "unknown parameter 'L9'"),
    (lambda: sw.grid_designs({"L2": [100.0]}, constraints={"L4": "__import__('os')"}), "only parameter"),
    (lambda: sw.grid_designs({"L2": [100.0]}, constraints={"L4": "L5", "L5": "L4"}), "circular"),
    (lambda: sw.sweep([], PAPER_GRID), "designs is empty"),
    (lambda: sw.sweep([p2t.Design()], PAPER_GRID, ["GEC_Tz"]), "unknown objective 'GEC_Tz'"),
    (lambda: sw.sweep([p2t.Design()], {"step": 0.0}), "step"),
    (lambda: sw.sweep([p2t.Design()], {"stride": 1.0}), "unknown key 'stride'"),
    (lambda: sw.sweep([p2t.Design()], PAPER_GRID, chunksize=0), "chunksize"),
])
def test_bad_input_is_refused_by_name(call, match) -> None:
    with pytest.raises(ValueError, match=match):
        call()


def test_samples_designs_and_tables_pickle() -> None:
    s = _samples()
    s2 = pickle.loads(pickle.dumps(s))
    _equal(s.columns, s2.columns)
    assert s2.designs() == s.designs()
    t = sw.sweep(s, PAPER_GRID, ["poses", "GEC_Tx"])
    _equal(pickle.loads(pickle.dumps(t)), t)


def test_process_pool_equals_in_process_in_design_order() -> None:
    s = _samples()
    ref = sw.sweep(s, PAPER_GRID)
    with cf.ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("spawn")) as ex:
        got = sw.sweep(s, PAPER_GRID, executor=ex, chunksize=5)
    _equal(got, ref)


def test_a_forking_process_pool_is_refused_before_it_can_hang() -> None:
    with cf.ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("fork")) as ex:
        with pytest.raises(ValueError, match="fork"):
            sw.sweep(_samples(), PAPER_GRID, executor=ex)


def test_exact_area_approaches_the_grid_area() -> None:
    # ERRATA: exact area 1017.83 mm² with y <= 95, against 1059 nodes on the 1 mm grid.
    t = sw.sweep([p2t.Design.paper()], PAPER_GRID, ["area_mm2", "exact_area_mm2"])
    assert t["exact_area_mm2"][0] == pytest.approx(1017.83, abs=0.01)


def test_interrupted_sweep_resumes_from_its_results_file(tmp_path, monkeypatch) -> None:
    s = _samples()
    ref = sw.sweep(s, PAPER_GRID)
    path = tmp_path / "partial.jsonl"

    def stop_after_two(done: int, total: int) -> None:
        if done == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sw.sweep(s, PAPER_GRID, chunksize=4, progress=stop_after_two, results_file=path)
    assert len(path.read_text().splitlines()) == 1 + 2
    # Cut the last line short, as a kill during the write would.
    text = path.read_text()
    path.write_text(text[: len(text) - 20])
    calls = []
    real = sweep_run._evaluate_chunk
    monkeypatch.setattr(sweep_run, "_evaluate_chunk", lambda *a: calls.append(1) or real(*a))
    got = sw.sweep(s, PAPER_GRID, chunksize=4, results_file=path)
    assert len(calls) == 6 - 1  # 6 batches of 4; the first stayed, the cut one is redone
    _equal(got, ref)
    calls.clear()
    _equal(sw.sweep(s, PAPER_GRID, chunksize=4, results_file=path), ref)
    assert calls == []
    with pytest.raises(ValueError, match="holds another sweep"):
        sw.sweep(s, PAPER_GRID, ["poses"], chunksize=4, results_file=path)


# A results file as planar2t wrote it before sweeps.py became a package (header and the first of
# two batches): its fingerprint must still match, or every saved sweep would be refused.
_EARLIER_RESULTS = (
    '{"planar2t_sweep": 1, '
    '"fingerprint": "95308333944f14be01921c6d8956a6d989cf91cfa7fd22a8b4741b5f34720489", '
    '"designs": 2, "chunksize": 1, "objectives": ["poses", "GEC_Tx"]}\n'
    '{"chunk": 0, "rows": [[256.0, 1.821001453022128]]}\n'
)


def test_a_results_file_of_an_earlier_version_resumes(tmp_path, monkeypatch) -> None:
    path = tmp_path / "earlier.jsonl"
    path.write_text(_EARLIER_RESULTS)
    calls = []
    real = sweep_run._evaluate_chunk
    monkeypatch.setattr(sweep_run, "_evaluate_chunk", lambda *a: calls.append(1) or real(*a))
    s = sw.grid_designs({"L2": [100, 110]}, constraints={"L4": "L2"})
    t = sw.sweep(s, sw.GridSpec(step=2.0, y_max=95.0), ["poses", "GEC_Tx"], chunksize=1, results_file=path)
    assert len(calls) == 1  # batch 1 only: batch 0 is read from the file, not recomputed
    assert (int(t["poses"][0]), float(t["GEC_Tx"][0])) == (256, 1.821001453022128)
    assert path.read_text().startswith(_EARLIER_RESULTS)


#: What 0.1 wrote for the first batch of a sweep of GER(Tx/Ty), then spelled "GER_Tx/Ty".
_EARLIER_GER_RESULTS = (
    '{"planar2t_sweep": 1, '
    '"fingerprint": "209073697472b6959820c5ac6ca886f192c93d1c5292e1da0ee17b56820de168", '
    '"designs": 2, "chunksize": 1, "objectives": ["poses", "GER_Tx/Ty"]}\n'
    '{"chunk": 0, "rows": [[256.0, 1.6454266984854249]]}\n'
)


@pytest.mark.parametrize("spelling", ["GER_TxTy", "GER_Tx/Ty"])
def test_a_renamed_objective_resumes_a_file_of_0_1(tmp_path, monkeypatch, spelling) -> None:
    # planar2t.names: the objective is GER_TxTy now; 0.1's file still resumes under either name,
    # and the old name warns.
    path = tmp_path / "earlier.jsonl"
    path.write_text(_EARLIER_GER_RESULTS)
    calls = []
    real = sweep_run._evaluate_chunk
    monkeypatch.setattr(sweep_run, "_evaluate_chunk", lambda *a: calls.append(1) or real(*a))
    s = sw.grid_designs({"L2": [100, 110]}, constraints={"L4": "L2"})
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        t = sw.sweep(s, sw.GridSpec(step=2.0, y_max=95.0), ["poses", spelling], chunksize=1,
                     results_file=path)
    old = [x for x in w if "old spelling" in str(x.message)]
    assert bool(old) == (spelling == "GER_Tx/Ty")
    assert len(calls) == 1 and list(t)[-2:] == ["poses", "GER_TxTy"]
    assert t["GER_TxTy"].tolist() == [1.6454266984854249, 1.2329968059740235]


@pytest.mark.parametrize("module", ["run", "sampling"])
def test_docstring_examples(module) -> None:
    result = doctest.testmod(importlib.import_module(f"planar2t.sweeps.{module}"))
    assert result.attempted > 0 and result.failed == 0


def test_progress_callback_sees_every_batch() -> None:
    seen = []
    sw.sweep(_samples(), PAPER_GRID, ["poses"], chunksize=7, progress=lambda d, t: seen.append((d, t)))
    assert seen == [(k, 4) for k in range(1, 5)]


CONFIG = """
[sampling]
method = "{method}"
n = 12
seed = 3
[parameters]
L2 = {{ range = [90, 130], num = 4 }}
L3 = {{ range = [15, 30], num = 3 }}
[constraints]
L4 = "L2"
L5 = "L3"
L6 = "-L3"
[grid]
step = 2.0
y_max = 95
[objectives]
area_mm2 = "max"
GEC_Tx = "min"
mean_LCI = "min"
[executor]
kind = "{kind}"
workers = 2
"""


def _run(argv: list[str]) -> int:
    ap = argparse.ArgumentParser()
    add_sweep_command(ap.add_subparsers())
    args = ap.parse_args(argv)
    assert args.func is run_sweep
    return run_sweep(args)


@pytest.mark.parametrize("method, kind", [("grid", "inprocess"), ("lhs", "processes")])
def test_cli_writes_table_front_and_figure(tmp_path, capsys, method, kind) -> None:
    cfg = tmp_path / "sweep.toml"
    cfg.write_text(CONFIG.format(method=method, kind=kind))
    out = tmp_path / "out"
    assert _run(["sweep", str(cfg), "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["designs"] == 12
    assert summary["prototype"]["GEC_Tx"] == pytest.approx(p2t.global_indices(
        p2t.Design.paper(), p2t.design_grid(p2t.Design.paper(), step=2.0, y_max=95)).GEC_Tx)
    table = json.loads((out / "table.json").read_text())
    assert len(table["GEC_Tx"]) == 12
    front = (out / "pareto.csv").read_text().splitlines()
    assert len(front) == 1 + summary["pareto"] and summary["pareto"] >= 2
    assert (out / "pareto.png").stat().st_size > 10_000
    assert (out / "table.csv").read_text().splitlines()[0].startswith("design,valid,L1")


def test_cli_refuses_a_bad_config_with_status_2(tmp_path, capsys) -> None:
    cfg = tmp_path / "bad.toml"
    cfg.write_text(CONFIG.format(method="grid", kind="inprocess").replace('L3 = {', 'L9 = {'))
    assert _run(["sweep", str(cfg), "--out", str(tmp_path / "o")]) == 2
    assert "L9" in capsys.readouterr().err
