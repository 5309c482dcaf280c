"""Monte-Carlo check of the first-order error model (eq. 38): exact FK of perturbed mechanisms."""

from __future__ import annotations

import numpy as np
import pytest

import planar2t as p2t
from planar2t import _core
from planar2t.montecarlo import (
    ERROR_SOURCES,
    montecarlo,
    montecarlo_figure,
    montecarlo_scan,
    montecarlo_scan_figure,
    sigma_vector,
)


@pytest.fixture(scope="module")
def poses() -> np.ndarray:
    """Every 8th node of the paper's global-index workspace (1059 nodes, y 67..95)."""
    return p2t.workspace(p2t.Design.paper(), p2t.Grid.paper(), indices=False).points()[::8]


def test_fk_perturbed_is_the_fk_of_the_perturbed_design() -> None:
    d = p2t.Design.paper()
    s = p2t.ik(d, 100.0, 80.0)
    delta = np.array([[0.3, -0.2, 0.5, 0.1, -0.4, 0.2, -0.3]])
    x, y, r = _core.fk_perturbed(d, np.array([[s.x_A5, s.x_B5]]), delta)
    moved = d.replace(L2=100.5, L3=22.6, L4=99.6, L5=22.7, L6=-22.8)
    f = p2t.fk(moved, s.x_A5 + 0.3, s.x_B5 - 0.2, check_limits=False)
    assert r[0] == 0 and x[0] == pytest.approx(f.x_P, abs=1e-12) and y[0] == pytest.approx(f.y_P, abs=1e-12)


def test_fk_perturbed_refuses_mismatched_or_bad_arrays() -> None:
    d = p2t.Design.paper()
    with pytest.raises(ValueError, match="one perturbation per joint pair"):
        _core.fk_perturbed(d, np.zeros((3, 2)) + 50, np.zeros((2, 7)))
    with pytest.raises(ValueError, match=r"shape \(N, 7\)"):
        _core.fk_perturbed(d, np.zeros((2, 2)), np.zeros((2, 6)))
    with pytest.raises(ValueError, match=r"perturbations\[1, 3\] = NaN"):
        e = np.zeros((2, 7))
        e[1, 3] = np.nan
        _core.fk_perturbed(d, np.zeros((2, 2)), e)


def test_prediction_with_equal_sigma_is_sigma_times_lec(poses) -> None:
    # Eq. 32 (ERRATA 4): LEC(i) = sqrt(sum_j J_E,ij^2), so one sigma for all sources gives σ·LEC(i).
    d = p2t.Design.paper()
    r = montecarlo(d, poses[:20], 0.02, 10)
    for k in range(20):
        e = p2t.error_indices(d, *poses[k])
        assert r.predicted_std[k] == pytest.approx([0.02 * e.LEC_Tx, 0.02 * e.LEC_Ty], rel=1e-12)


def test_prediction_with_one_source_is_that_column_of_the_error_jacobian(poses) -> None:
    d = p2t.Design.paper()
    r = montecarlo(d, poses[:5], {"L4": 0.1}, 10)
    for k in range(5):
        je = p2t.error_jacobian(d, *poses[k])
        assert r.predicted_std[k] == pytest.approx(0.1 * np.abs(je[:, 4]), rel=1e-12)


def test_small_sigma_agrees_with_the_first_order_model(poses) -> None:
    r = montecarlo(p2t.Design.paper(), poses, 1e-3, 2000, seed=1)
    se = r.sampling_error  # 1/sqrt(2(n-1)) = 1.6 %
    # Each pose: the sampled std is the predicted one within the sampling noise (5 s.e.).
    assert np.all(np.abs(r.ratio - 1.0) < 5 * se)
    # Averaged over 133 independent poses the noise drops to ~0.14 %.
    assert np.all(np.abs(np.mean(r.ratio, axis=0) - 1.0) < 0.005)
    # Against J_E·δ on the same draws, the exact error differs only by the nonlinearity, O(σ).
    assert np.max(np.abs(r.nonlinearity - 1.0)) < 2e-5
    assert np.all(r.failed == 0)


def test_agreement_degrades_at_large_sigma(poses) -> None:
    small, large = montecarlo_scan(p2t.Design.paper(), poses, [1e-3, 5.0], 2000, seed=1)
    dev_small = np.max(np.abs(small.nonlinearity - 1.0))
    dev_large = np.max(np.abs(large.nonlinearity - 1.0))
    # σ = 5 mm: the spread differs from the linear one by several percent at some poses, and the
    # second-order term shifts the mean (bias) by a sizeable part of a standard deviation in Ty.
    assert dev_large > 0.03 and dev_large > 1000 * dev_small
    assert np.nanmean(large.ratio[:, 0]) > 1.01
    assert np.max(np.abs(large.bias[:, 1] / large.predicted_std[:, 1])) > 0.2


def test_seeded_runs_repeat_and_differ_by_seed(poses) -> None:
    d = p2t.Design.paper()
    a = montecarlo(d, poses[:10], 0.01, 50, seed=4)
    b = montecarlo(d, poses[:10], 0.01, 50, seed=4)
    c = montecarlo(d, poses[:10], 0.01, 50, seed=5)
    np.testing.assert_array_equal(a.sample_std, b.sample_std)
    assert not np.array_equal(a.sample_std, c.sample_std)


def test_poses_outside_the_workspace_are_nan_rows() -> None:
    r = montecarlo(p2t.Design.paper(), [[97.5, 80.0], [5.0, 10.0]], 0.01, 20)
    assert np.isfinite(r.ratio[0]).all() and np.isnan(r.ratio[1]).all()
    assert r.summary().poses == 1


@pytest.mark.parametrize("kwargs, match", [
    ({"sigma": -1.0}, r"sigma\[x_A5\] = -1.0"),
    ({"sigma": 0.0}, "every source has sigma = 0"),
    ({"sigma": {"L7": 1.0}}, "unknown error source 'L7'"),
    ({"sigma": [1.0, 2.0]}, "7 numbers"),
    ({"n": 1}, "n = 1"),
])
def test_bad_arguments_are_refused_by_name(kwargs, match) -> None:
    args = {"sigma": 0.01, "n": 10} | kwargs
    with pytest.raises(ValueError, match=match):
        montecarlo(p2t.Design.paper(), [[97.5, 80.0]], **args)


def test_sigma_vector_orders_by_source() -> None:
    v = sigma_vector({"L6": 2.0, "x_A5": 1.0})
    assert v.tolist() == [1.0, 0, 0, 0, 0, 0, 2.0] and ERROR_SOURCES[-1] == "L6"


def test_figures_render(tmp_path, poses) -> None:
    rs = montecarlo_scan(p2t.Design.paper(), poses[::4], [1e-3, 0.1, 5.0], 200)
    montecarlo_figure(rs[0]).savefig(tmp_path / "map.png")
    montecarlo_scan_figure(rs).savefig(tmp_path / "scan.png")
    assert (tmp_path / "map.png").stat().st_size > 10_000 and (tmp_path / "scan.png").stat().st_size > 10_000
