"""The dimensional optimiser: NSGA-II finds the known optimum of problems built to have one, the
per-topology driver resumes from its cache, and the prototype's verdict is computed."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

import planar2t as p2t
from planar2t import optimise as op

pytest.importorskip("pymoo")


def test_nsga2_finds_the_pareto_set_of_a_built_problem() -> None:
    # f1 = (x − 1)² + (y − ¼)², f2 = (x − 3)² + (y − ¼)²: the Pareto set is 1 ≤ x ≤ 3, y = ¼.
    def evaluate(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        g = (X[:, 1] - 0.25) ** 2
        F = np.column_stack([(X[:, 0] - 1) ** 2 + g, (X[:, 0] - 3) ** 2 + g])
        return F, np.zeros((len(X), 1)) - 1.0

    X, F = op.nsga2(evaluate, [(0.0, 5.0), (0.0, 1.0)], 2, population=30, generations=40, seed=3)
    assert len(X) >= 10
    assert np.all((X[:, 0] > 0.95) & (X[:, 0] < 3.05))
    # Every member lies within 0.05 of the true front f2 = (2 − √f1)², which it spans.
    x = np.linspace(1.0, 3.0, 2001)
    true = np.column_stack([(x - 1) ** 2, (x - 3) ** 2])
    gap = np.sqrt(((F[:, None, :] - true[None, :, :]) ** 2).sum(axis=2)).min(axis=1)
    assert gap.max() < 0.05
    assert F[:, 0].min() < 0.05 and F[:, 1].min() < 0.05


def test_nsga2_finds_the_best_lci_height_of_the_prototype() -> None:
    # Eq. 25: LCI = L²/(y·sqrt(L² − y²)) is smallest, 2, at y = L/√2 = 70.71 mm (Sec. IV-C).
    d = p2t.Design.paper()

    def evaluate(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        F = np.array([[p2t.lci(d, 97.5, float(y))] for y in X[:, 0]])
        return F, np.zeros((len(X), 1)) - 1.0

    X, F = op.nsga2(evaluate, [(20.0, 95.0)], 1, population=16, generations=25, seed=0)
    assert abs(X[0, 0] - 100 / math.sqrt(2)) < 0.5
    assert F[0, 0] == pytest.approx(2.0, abs=1e-4)


def test_optimise_resumes_from_its_cache(tmp_path: Path) -> None:
    cache = tmp_path / "cache.jsonl"
    a = op.optimise("PPa-PPa", population=6, generations=2, seed=1, cache_file=cache)
    lines = cache.read_text().splitlines()
    assert len(lines) == a.evaluations == 12
    b = op.optimise("PPa-PPa", population=6, generations=2, seed=1, cache_file=cache)
    assert cache.read_text().splitlines() == lines
    np.testing.assert_array_equal(a.F, b.F)
    # Every front member is feasible and carries the objectives in their senses.
    assert np.all(a.F[:, 0] >= op.MIN_POSES * op.STEP**2)
    assert json.loads(lines[0])["objectives"]["conditioned"] >= 0


def test_the_prototypes_verdict() -> None:
    p = op.prototype_point()
    # The prototype's singularity-free workspace: its area on the 5 mm grid, LCI ≥ 2 (eq. 25).
    assert isinstance(p, op.Objectives)
    assert p.area_mm2 == p.conditioned * op.STEP**2 > 1000 and p.mean_LCI > 2.0
    front = op.Front(
        "PPa-PPa", ("rod_A",), np.array([[90.0]]), np.array([[p.area_mm2 * 2, 2.1, 1.0]]), 1, (1, -1)
    )
    v = op.verdict({"PPa-PPa": front}, p)
    assert v.dominated_by == 1 and v.front_size == 1
    assert v.best_per_objective["area_mm2"].topology == "PPa-PPa"
    assert v.best_dominating == {"rod_A": 90.0, "area_mm2": p.area_mm2 * 2, "mean_LCI": 2.1, "GEC_max": 1.0}
    assert op.dominates([2.0, 1.0, 1.0], [1.0, 1.0, 1.0]) and not op.dominates(
        [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]
    )
    # Without a PPa-PPa front there is nothing to dominate the prototype.
    other = op.verdict({"PP-PP": dataclasses.replace(front, name="PP-PP")}, p)
    assert other.front_size is None and other.dominated_by is None and other.best_dominating is None
    assert other.best_per_objective["mean_LCI"] == op.Best("PP-PP", 2.1)


def test_the_verdicts_dict_access_of_0_1_still_works_with_a_warning() -> None:
    p = op.Objectives(1250.0, 2.66, 3.0, 50)
    front = op.Front("PP-PP", ("rod_A",), np.array([[90.0]]), np.array([[2e3, 2.1, 1.0]]), 1, (1, -1))
    v = op.verdict({"PP-PP": front}, p)
    with pytest.warns(DeprecationWarning, match=r"\['best_per_objective'\]"):
        assert v["best_per_objective"]["area_mm2"] == {"topology": "PP-PP", "value": 2e3}
    with pytest.warns(DeprecationWarning):
        assert v["prototype"] == {"area_mm2": 1250.0, "mean_LCI": 2.66, "GEC_max": 3.0, "conditioned": 50}
    with pytest.warns(DeprecationWarning):
        assert "front_size" not in v  # 0.1's dict left out what there was not
    with pytest.raises(KeyError):
        v["front_size"]
    with pytest.warns(DeprecationWarning):
        assert p["area_mm2"] == 1250.0


def test_the_optimisation_section_reads_the_verdict() -> None:
    from planar2t.compare_cli import optimise_section

    p = op.Objectives(1250.0, 2.66, 3.0, 50)
    front = op.Front("PPa-PPa", ("rod_A", "rod_B", "half_bar"), np.array([[90.0, 95.0, 20.0]]),
                     np.array([[2e3, 2.1, 1.0]]), 7, (1, -1))
    text = optimise_section({"PPa-PPa": front}, op.verdict({"PPa-PPa": front}, p))
    assert "area 1250 mm², mean LCI 2.660, worst GEC 3.000" in text
    assert "- 1 of the 1 members of its own (PPa-PPa) front dominate it." in text
    assert "rods 90.0 / 95.0 mm, bar half length 20.0 mm: area 2000 mm²" in text
    assert "- Best GEC_max over all fronts: **PPa-PPa** (1.000)." in text
    assert "| PPa-PPa | 1 | 7 | 2000 | 2.100 | 1.000 |" in text


def test_bad_budgets_are_refused_by_name() -> None:
    with pytest.raises(ValueError, match="population"):
        op.optimise("PPa-PPa", population=2)
    with pytest.raises(ValueError, match="generations"):
        op.optimise("PPa-PPa", generations=0)


def test_optimise_runs_on_a_process_pool(tmp_path: Path) -> None:
    # The spawn pool of `planar2t sweep`: the evaluations are pickled to the workers and back.
    from planar2t.exploration_cli import executor_from_config

    with executor_from_config({"kind": "processes", "workers": 1}) as ex:
        a = op.optimise("PP-PP", population=4, generations=1, executor=ex)
    b = op.optimise("PP-PP", population=4, generations=1)
    np.testing.assert_array_equal(a.F, b.F)


def test_a_damaged_cache_costs_evaluations_not_records(tmp_path: Path) -> None:
    # A cut last line (an interrupted write) and records of the wrong shape are skipped; the next
    # record starts on a line of its own instead of merging into the cut one.
    from planar2t.optimise import _Cache

    path = tmp_path / "cache.jsonl"
    path.write_text('{"key": "a", "objectives": {"area": 1.0}}\n["not", "a", "record"]\n{"objectives": {}}\n'
                    '{"key": "b", "objec', encoding="utf-8")
    c = _Cache(path)
    assert c.rows == {"a": {"area": 1.0}}
    c.add("c", {"area": 3.0})
    assert _Cache(path).rows == {"a": {"area": 1.0}, "c": {"area": 3.0}}
