"""Pareto fronts: non-domination against a brute-force oracle, senses, NaN rows, the figure."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planar2t.pareto import pareto_figure, pareto_front


def _brute(f: np.ndarray) -> list[bool]:
    out = []
    for i in range(len(f)):
        if not np.isfinite(f[i]).all():
            out.append(False)
            continue
        out.append(not any(np.isfinite(f[j]).all() and np.all(f[j] <= f[i]) and np.any(f[j] < f[i])
                           for j in range(len(f))))
    return out


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6), st.integers(0, 6)), min_size=1, max_size=40),
       st.integers(2, 3))
def test_front_equals_the_brute_force_definition(rows, k) -> None:
    f = np.array(rows, dtype=float)[:, :k]
    table = {f"o{i}": f[:, i] for i in range(k)}
    got = pareto_front(table, {f"o{i}": "min" for i in range(k)})
    assert got.tolist() == _brute(f)


def test_max_sense_negates_and_nan_rows_never_enter() -> None:
    t = {"area": np.array([1.0, 2.0, np.nan, 3.0, 3.0]), "gec": np.array([1.0, 1.5, 0.1, 3.0, 2.0])}
    assert pareto_front(t, {"area": "max", "gec": "min"}).tolist() == [True, True, False, False, True]
    assert pareto_front(t, {"area": "min", "gec": "min"}).tolist() == [True, False, False, False, False]


def test_large_front_crosses_blocks() -> None:
    x = np.linspace(0, 1, 1500)
    t = {"a": x, "b": 1 - x, "c": np.zeros_like(x)}
    assert pareto_front(t, {"a": "min", "b": "min", "c": "min"}).all()


@pytest.mark.parametrize("senses, match", [
    ({"area": "max"}, "at least two"),
    ({"area": "max", "zz": "min"}, "'zz' is not a column"),
    ({"area": "max", "gec": "least"}, "must be 'min' or 'max'"),
])
def test_bad_senses_are_refused(senses, match) -> None:
    t = {"area": np.ones(3), "gec": np.ones(3)}
    with pytest.raises(ValueError, match=match):
        pareto_front(t, senses)


@pytest.mark.parametrize("k", [2, 3])
def test_figure_marks_the_reference(tmp_path, k) -> None:
    rng = np.random.default_rng(0)
    t = {f"o{i}": rng.random(50) for i in range(k)}
    senses = {f"o{i}": "min" for i in range(k)}
    fig = pareto_figure(t, senses, reference={f"o{i}": 0.5 for i in range(k)})
    labels = [line.get_label() for ax in fig.axes for line in ax.get_lines()]
    assert labels.count("paper prototype") == k * (k - 1) // 2
    fig.savefig(tmp_path / "p.png")
    assert (tmp_path / "p.png").stat().st_size > 5000


@settings(max_examples=25, deadline=None)
@given(st.integers(513, 1600), st.integers(2, 3), st.integers(0, 2**32 - 1))
def test_front_across_blocks_equals_the_definition(n, k, seed) -> None:
    # More rows than one block of the sweep, with many ties, against the O(n²) definition.
    rng = np.random.default_rng(seed)
    f = rng.integers(0, 8, (n, k)).astype(float)
    f[rng.integers(0, n, 5), 0] = np.nan
    ok = np.isfinite(f).all(axis=1)
    g = f[ok]
    want = np.zeros(n, dtype=bool)
    want[ok] = ~np.any(np.all(g[None] <= g[:, None], axis=2) & np.any(g[None] < g[:, None], axis=2), axis=1)
    table = {f"o{i}": f[:, i] for i in range(k)}
    assert (pareto_front(table, {f"o{i}": "min" for i in range(k)}) == want).all()
