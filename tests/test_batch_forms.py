"""The batch forms of the per-pose functions equal the scalar calls to the bit (issue 16).

The oracle is the scalar function at each row: where it returns, the batch row holds the same
float64 values bit for bit; where it raises, the batch row is NaN with the reason the scalar
call gives (its ``UnreachableError.reason``, or ``REASON_SINGULAR`` where it refuses a singular
pose). Points are drawn at random with the unreachable heights and the singular ones (y_P = 0,
y_P = ±L2, ±L4) mixed in.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import planar2t as p2t

DESIGNS = {
    "paper": p2t.Design.paper(),
    # L2 ≠ L4, both limbs in one plane: type I apart from type II, rods that can interfere.
    "asymmetric": p2t.Design(L1=220.0, L2=90.0, L3=15.0, L4=120.0, L5=25.0, L6=7.0, limb_planes=(0, 0)),
}

SPECIAL_Y = [0.0, -0.0, 5e-324, 90.0, -90.0, 100.0, -100.0, 120.0, 80.0, 1e3]
xs = st.floats(-400.0, 400.0) | st.floats(-1e12, 1e12) | st.just(0.0)
ys = st.floats(-150.0, 150.0) | st.sampled_from(SPECIAL_Y)
point_lists = st.lists(st.tuples(xs, ys), min_size=1, max_size=30)


def bits(v: Any) -> bytes:
    return np.ascontiguousarray(v, dtype=np.float64).tobytes()


def floats(values: tuple[Any, ...]) -> list[Any]:
    return [v for v in values if not isinstance(v, str)]


# name: (scalar call giving a tuple of values, batch call, batch row i as the same tuple)
Case = tuple[Callable[..., tuple[Any, ...]], Callable[..., Any], Callable[[Any, int], tuple[Any, ...]]]


def _indices(e: p2t.ErrorIndices) -> tuple[float, ...]:
    return (e.LECI, e.LEC_Tx, e.LEC_Ty, e.LEP_Tx, e.LEP_Ty, e.LER_TxTy, e.LER_TyTx)


CASES: dict[str, Case] = {
    "jacobians": (
        lambda d, x, y: (lambda j: (j.J_Q, j.J_X, j.J))(p2t.jacobians(d, x, y)),
        p2t.jacobians_batch,
        lambda b, i: (b.J_Q[i], b.J_X[i], b.J[i]),
    ),
    "lci": (lambda d, x, y: (p2t.lci(d, x, y),), p2t.lci_batch, lambda b, i: (b.LCI[i],)),
    "error_jacobian": (
        lambda d, x, y: (p2t.error_jacobian(d, x, y),), p2t.error_jacobian_batch, lambda b, i: (b.J_E[i],)
    ),
    "error_indices": (
        lambda d, x, y: _indices(p2t.error_indices(d, x, y)),
        p2t.error_indices_batch,
        lambda b, i: (b.LECI[i], b.LEC_Tx[i], b.LEC_Ty[i], b.LEP_Tx[i], b.LEP_Ty[i], b.LER_TxTy[i],
                      b.LER_TyTx[i]),
    ),
    "error_indices_frobenius": (
        lambda d, x, y: _indices(p2t.error_indices(d, x, y, norm="frobenius")),
        lambda d, p: p2t.error_indices_batch(d, p, norm="frobenius"),
        lambda b, i: (b.LECI[i], b.LEC_Tx[i], b.LEC_Ty[i], b.LEP_Tx[i], b.LEP_Ty[i], b.LER_TxTy[i],
                      b.LER_TyTx[i]),
    ),
    "singularity": (
        lambda d, x, y: (lambda s: (s.kind, s.cases, s.det_JQ_normalised, s.det_JX_normalised,
                                    s.margin))(p2t.singularity(d, x, y)),
        p2t.singularity_batch,
        lambda b, i: (str(b.kind[i]), str(b.cases[i]), b.det_JQ_normalised[i], b.det_JX_normalised[i],
                      b.margin[i]),
    ),
    "rod_clearance": (
        lambda d, x, y: (lambda r: (r.distance, r.eq22, r.rods))(p2t.rod_clearance(d, x, y)),
        p2t.rod_clearance_batch,
        lambda b, i: (b.distance[i], b.eq22[i], b.rods[i]),
    ),
}


def check_rows(case: str, d: p2t.Design, pts: np.ndarray, rows: range | list[int] | None = None) -> None:
    scalar, batch, row = CASES[case]
    b = batch(d, pts)
    assert b.reason.dtype == np.uint32 and b.reason.shape == (len(pts),)
    for i in rows if rows is not None else range(len(pts)):
        x, y = float(pts[i, 0]), float(pts[i, 1])
        got = row(b, i)
        try:
            want = scalar(d, x, y)
        except p2t.UnreachableError as e:
            assert int(b.reason[i]) == e.reason != 0, (case, x, y)
        except ValueError:  # the scalar call refuses a singular pose
            assert int(b.reason[i]) == p2t.REASON_SINGULAR, (case, x, y)
        else:
            assert int(b.reason[i]) == 0, (case, x, y, p2t.reason_names(int(b.reason[i])))
            assert [v for v in want if isinstance(v, str)] == [v for v in got if isinstance(v, str)]
            assert [bits(v) for v in floats(want)] == [bits(v) for v in floats(got)], (case, x, y)
            continue
        assert all(np.isnan(v).all() for v in floats(got)), (case, x, y)
        assert not b.ok[i]


@pytest.mark.parametrize("design", DESIGNS)
@pytest.mark.parametrize("case", CASES)
@settings(max_examples=60, deadline=None, derandomize=True)
@given(pts=point_lists)
def test_batch_rows_equal_the_scalar_calls_to_the_bit(
    case: str, design: str, pts: list[tuple[float, float]]
) -> None:
    check_rows(case, DESIGNS[design], np.array(pts, dtype=np.float64))


@pytest.mark.parametrize("case", CASES)
def test_the_parallel_path_equals_the_scalar_calls(case: str) -> None:
    # Above the threshold of 4096 points, across the 8192-point chunks of the workers.
    rng = np.random.default_rng(16)
    n = 2 * 8192 + 77
    pts = np.column_stack([rng.uniform(-50.0, 250.0, n), rng.uniform(-120.0, 120.0, n)])
    pts[::101, 1] = 0.0
    pts[::103, 1] = 100.0
    check_rows(case, DESIGNS["paper"], pts, [*range(0, n, 37), 8191, 8192, n - 1])


def test_every_kind_of_row_is_drawn() -> None:
    # The special heights give each outcome the equality test distinguishes, on the paper's design.
    d = p2t.Design.paper()
    j = p2t.jacobians_batch(d, [[97.5, 80.0], [97.5, 100.0], [97.5, 120.0]])
    reach = p2t.REASON_BITS["reach_A"] | p2t.REASON_BITS["reach_B"]
    assert j.reason.tolist() == [0, p2t.REASON_SINGULAR, reach]
    e = p2t.error_jacobian_batch(d, [[97.5, 0.0]])
    assert e.reason.tolist() == [p2t.REASON_SINGULAR]
    s = p2t.singularity_batch(d, [[97.5, 0.0], [97.5, 120.0]])
    assert (s.kind.tolist(), s.cases.tolist(), s.reason[0]) == (["type II", ""], ["d", ""], 0)
    assert p2t.reason_names(p2t.REASON_SINGULAR) == ["singular"]


def test_the_rods_move_with_x_and_the_distances_do_not() -> None:
    d = DESIGNS["asymmetric"]
    r = p2t.rod_clearance_batch(d, [[100.0, 60.0], [130.0, 60.0]])
    assert bits(r.distance[0]) == bits(r.distance[1]) and np.isfinite(r.distance[0])
    assert np.allclose(r.rods[1, ..., 0] - r.rods[0, ..., 0], 30.0)
    assert r.interferes.dtype == np.bool_ and r.rod_diameter == d.rod_diameter


def test_results_are_frozen() -> None:
    b = p2t.lci_batch(p2t.Design.paper(), [[97.5, 80.0]])
    with pytest.raises(AttributeError):
        b.LCI = np.zeros(1)  # type: ignore[misc]
    assert bits(p2t.error_indices_batch(p2t.Design.paper(), [[97.5, 80.0]]).LLECI) == bits(
        p2t.error_indices(p2t.Design.paper(), 97.5, 80.0).LLECI)


@pytest.mark.parametrize("fn", [CASES[c][1] for c in CASES], ids=list(CASES))
def test_bad_points_name_the_parameter(fn: Callable[..., Any]) -> None:
    d = p2t.Design.paper()
    with pytest.raises(ValueError, match=r"points\[1, 0\] = NaN: must be a finite number"):
        fn(d, [[97.5, 80.0], [np.nan, 80.0]])
    with pytest.raises(ValueError, match=r"points\[0, 1\] = 2000000000000: must be .* within ±1e12 mm"):
        fn(d, [[97.5, 2e12]])
    with pytest.raises(ValueError, match=r"points must have shape \(N, 2\)"):
        fn(d, np.zeros((3, 3)))
    with pytest.raises(ValueError, match="points is empty"):
        fn(d, np.zeros((0, 2)))
    with pytest.raises(TypeError, match="points must hold real numbers"):
        fn(d, [["a", "b"]])


def test_bad_options_name_the_parameter() -> None:
    d = p2t.Design.paper()
    with pytest.raises(ValueError, match='norm = "max": must be'):
        p2t.error_indices_batch(d, [[97.5, 80.0]], norm="max")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="tol = -1"):
        p2t.singularity_batch(d, [[97.5, 80.0]], tol=-1.0)
