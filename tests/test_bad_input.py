"""Bad input as a user sends it: a ValueError or TypeError naming the parameter, never a panic,
a crash or a silent NaN in a scalar result."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import planar2t as p2t
from planar2t import _core

PAPER = p2t.Design.paper()
finite = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e6, max_value=1e6)
anything = st.floats(allow_nan=True, allow_infinity=True)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_scalars_name_the_parameter(bad: float) -> None:
    for call, name in [
        (lambda: p2t.ik(PAPER, bad, 90.0), "x_P"),
        (lambda: p2t.ik(PAPER, 110.0, bad), "y_P"),
        (lambda: p2t.fk(PAPER, bad, 150.0), "x_A5"),
        (lambda: p2t.fk(PAPER, 66.0, bad), "x_B5"),
        (lambda: p2t.lci(PAPER, 110.0, bad), "y_P"),
        (lambda: p2t.singularity(PAPER, bad, 90.0), "x_P"),
        (lambda: p2t.error_indices(PAPER, bad, 90.0), "x_P"),
    ]:
        with pytest.raises(ValueError) as e:
            call()
        assert name in str(e.value)


def test_unreachable_scalar_poses_name_the_constraint() -> None:
    with pytest.raises(p2t.UnreachableError) as e:
        p2t.ik(PAPER, 110.0, 150.0)
    assert e.value.constraints == ["reach_A", "reach_B"] and "L2" in str(e.value)
    with pytest.raises(p2t.UnreachableError) as e:
        p2t.ik(PAPER, 30.0, 80.0)
    assert "stroke_A" in e.value.constraints and "x_A5" in str(e.value)
    assert isinstance(e.value, ValueError)
    with pytest.raises(p2t.UnreachableError, match="no assembly"):
        p2t.fk(PAPER, 0.0, 250.0, check_limits=False)


@pytest.mark.parametrize(
    "points, exc, words",
    [
        (np.zeros((3, 3)), ValueError, ["points", "(N, 2)"]),
        (np.zeros(2), ValueError, ["points", "[[x, y]]"]),
        (np.zeros((0, 2)), ValueError, ["points", "empty"]),
        (np.zeros((2, 2), dtype=complex), TypeError, ["points", "complex"]),
        (np.array([["a", "b"]]), TypeError, ["points"]),
        (np.array([[True, False]]), TypeError, ["points", "bool"]),
        (np.array([[1.0, math.nan]]), ValueError, ["points[0, 1]", "finite"]),
        (np.array([[1.0, 2.0], [math.inf, 2.0]]), ValueError, ["points[1, 0]"]),
        ([[1.0, 2.0], [3.0]], TypeError, ["points"]),
    ],
)
def test_bad_arrays(points: object, exc: type, words: list[str]) -> None:
    with pytest.raises(exc) as e:
        p2t.ik_batch(PAPER, points)
    for w in words:
        assert w in str(e.value), str(e.value)


def test_the_extension_itself_refuses_what_the_wrapper_would_convert() -> None:
    # planar2t._core takes float64 C-contiguous (N, 2) only, and says so by name.
    with pytest.raises(TypeError, match="points must be a float64"):
        _core.ik_batch(PAPER, np.zeros((3, 2), dtype=np.float32))
    with pytest.raises(TypeError, match="C-contiguous"):
        _core.ik_batch(PAPER, np.asfortranarray(np.ones((3, 2))))
    with pytest.raises(TypeError, match="joints must be a float64"):
        _core.fk_batch(PAPER, [[1.0, 2.0]])


def test_every_array_reader_refuses_a_coordinate_beyond_1e12_mm() -> None:
    # One reader of (N, K) rows checks every array of points, joints or perturbations alike:
    # finite and within ±1e12 mm, named by row and column. The copying readers (the general
    # engine's batch IK, the Monte-Carlo FK) once checked finiteness only.
    far = np.array([[50.0, 10.0], [60.0, 1e13]])
    near = np.full((2, 2), 50.0)
    mech = _core.Mechanism.from_design(PAPER)
    k = len(mech.uniform_source_names)
    deltas = np.zeros((2, k))
    deltas[1, k - 1] = -1e13
    perturbations = np.zeros((2, 7))
    perturbations[0, 3] = 1e13
    calls = [
        ("points[1, 1]", lambda: _core.ik_batch(PAPER, far)),
        ("points[1, 1]", lambda: _core.jacobians_batch(PAPER, far)),
        ("points[1, 1]", lambda: _core.mechanism_ik_batch(mech, far)),
        ("joints[1, 1]", lambda: _core.fk_perturbed(PAPER, far, np.zeros((2, 7)))),
        ("perturbations[0, 3]", lambda: _core.fk_perturbed(PAPER, near, perturbations)),
        (f"deltas[1, {k - 1}]", lambda: _core.mechanism_fk_perturbed(mech, 110.0, 90.0, deltas)),
    ]
    for name, call in calls:
        with pytest.raises(ValueError) as e:
            call()
        assert str(e.value).startswith(f"{name} = "), str(e.value)
        assert str(e.value).endswith(": must be a finite number within ±1e12 mm"), str(e.value)
    # 1e12 itself is a coordinate (a result or an infeasible row, not an error).
    edge = np.array([[1e12, 10.0]])
    assert _core.mechanism_ik_batch(mech, edge)[1].shape == (1,)
    # And the same type and shape rules, with the same words, whatever K is.
    with pytest.raises(TypeError, match=r"perturbations must be a float64 ndarray of shape \(N, 7\), got"):
        _core.fk_perturbed(PAPER, near, np.zeros((2, 7), dtype=np.float32))
    with pytest.raises(TypeError, match="deltas must be C-contiguous"):
        _core.mechanism_fk_perturbed(mech, 110.0, 90.0, np.asfortranarray(np.zeros((2, k))))
    with pytest.raises(ValueError, match="points is empty"):
        _core.mechanism_ik_batch(mech, np.zeros((0, 2)))


def test_memory_order_and_integer_input_are_converted() -> None:
    pts = np.array([[110, 90], [97, 80], [120, 85]])
    c = p2t.ik_batch(PAPER, pts.astype(float))
    for variant in (pts, np.asfortranarray(pts.astype(float)), pts.astype(float)[::1, ::1].T.T,
                    np.repeat(pts.astype(float), 2, axis=0)[::2]):
        v = p2t.ik_batch(PAPER, variant)
        np.testing.assert_array_equal(v.x_A5, c.x_A5)


def test_bad_grids_and_modes() -> None:
    with pytest.raises(ValueError, match="step"):
        p2t.Grid((0, 10), (0, 10), 0.0)
    with pytest.raises(ValueError, match="empty"):
        p2t.Grid((0.2, 0.3), (0, 10), 1.0)
    with pytest.raises(ValueError, match="x_range"):
        p2t.Grid((10, 0), (0, 10), 1.0)
    with pytest.raises(ValueError, match="y_anchor"):
        p2t.Grid((0, 10), (0, 10), 1.0, 0.0, math.nan)
    with pytest.raises(ValueError, match="at most"):
        p2t.workspace(PAPER, p2t.Grid((0, 1e5), (0, 1e4), 1.0))
    with pytest.raises(ValueError, match="mode"):
        p2t.fk(PAPER, 66.0, 150.0, mode="sideways")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="norm"):
        p2t.error_indices(PAPER, 110.0, 90.0, norm="max")  # type: ignore[arg-type]


@settings(max_examples=200, deadline=None)
@given(hnp.arrays(np.float64, st.tuples(st.integers(1, 40), st.just(2)), elements=finite))
def test_batch_ik_never_raises_on_finite_points(pts: np.ndarray) -> None:
    b = p2t.ik_batch(PAPER, pts)
    ok = b.reason == 0
    assert np.isfinite(b.x_A5[ok]).all() and np.isnan(b.x_A5[~ok]).all()
    # Every feasible point is one the scalar call accepts, every other one it refuses.
    for (x, y), r in zip(pts[:5], b.reason[:5], strict=False):
        if r == 0:
            assert math.isfinite(p2t.ik(PAPER, x, y).x_A5)
        else:
            with pytest.raises(p2t.UnreachableError):
                p2t.ik(PAPER, x, y)


@settings(max_examples=200, deadline=None)
@given(hnp.arrays(np.float64, st.tuples(st.integers(1, 20), st.just(2)), elements=anything))
def test_batch_fk_on_any_floats_is_a_result_or_a_named_error(q: np.ndarray) -> None:
    try:
        b = p2t.fk_batch(PAPER, q)
    except ValueError as e:
        # Beyond ±1e12 mm (or not finite) an input is refused by name.
        assert "joints[" in str(e) and not (np.abs(q) <= 1e12).all()
        return
    assert (np.abs(q) <= 1e12).all()
    assert (np.isnan(b.x_P) == (b.reason != 0)).all()


@settings(max_examples=300, deadline=None)
@given(st.tuples(*[anything] * 6))
def test_any_design_lengths_give_a_design_or_a_named_error(v: tuple) -> None:
    names = ["L1", "L2", "L3", "L4", "L5", "L6"]
    try:
        d = p2t.Design(**dict(zip(names, v, strict=False)))
    except ValueError as e:
        assert str(e).split(" ")[0] in names + ["x_A5_range", "x_B5_range"], str(e)
        return
    assert all(math.isfinite(getattr(d, n)) for n in names)


@pytest.mark.parametrize("code", [-1, 2**32, 1.5, True, "3", None])
def test_a_reason_code_out_of_range_is_a_named_error(code: object) -> None:
    from planar2t import mechanism as pm
    for f in (p2t.reason_names, pm.reason_names, pm.reason_text):
        with pytest.raises(ValueError, match="code = "):
            f(code)  # type: ignore[arg-type]
    assert p2t.reason_names(np.uint32(3)) == ["reach_A", "reach_B"]


SCALAR_CALLS = {
    "ik": lambda v: p2t.ik(PAPER, v, 90.0),
    "fk": lambda v: p2t.fk(PAPER, v, 153.6),
    "jacobians": lambda v: p2t.jacobians(PAPER, 97.5, v),
    "singularity": lambda v: p2t.singularity(PAPER, v, 80.0),
    "lci": lambda v: p2t.lci(PAPER, v, 80.0),
    "lci_closed_form": lambda v: p2t.lci_closed_form(100.0, 100.0, v),
    "error_jacobian": lambda v: p2t.error_jacobian(PAPER, v, 80.0),
    "error_indices": lambda v: p2t.error_indices(PAPER, 97.5, v),
    "rod_clearance": lambda v: p2t.rod_clearance(PAPER, v, 80.0),
    "classify_singularity": lambda v: p2t.classify_singularity(80.0, 80.0, v, 2.0),
}


@pytest.mark.parametrize("name", sorted(SCALAR_CALLS))
@pytest.mark.parametrize("value", [True, "97.5", [80.0], None])
def test_a_coordinate_that_is_not_a_number_is_a_named_type_error(name: str, value: object) -> None:
    # A bool is not x_P = 1 and "97.5" is not 97.5: both are refused by name.
    with pytest.raises(TypeError, match=r"(x_P|y_P|x_A5|theta1) must be a real number"):
        SCALAR_CALLS[name](value)


def test_choices_and_fields_of_the_wrong_type_are_named() -> None:
    from planar2t import mechanism as pm
    pts = [[97.5, 80.0]]
    with pytest.raises(TypeError, match="norm must be one of 'spectral', 'frobenius'"):
        p2t.error_indices_batch(PAPER, pts, norm=True)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="mode must be one of 'up', 'down'"):
        p2t.fk_batch(PAPER, pts, mode=1)  # type: ignore[arg-type]
    grid = p2t.design_grid(PAPER, step=8.0)
    with pytest.raises(TypeError, match=r"fields\[0\] must be a field name"):
        p2t.workspace(PAPER, grid, fields=[1])  # type: ignore[list-item]
    with pytest.raises(TypeError, match="fields must be a field name or a list"):
        p2t.workspace(PAPER, grid, fields=1)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="path must be one of 'rows', 'nodes'"):
        p2t.global_indices(PAPER, grid, path=None)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="min_margin must be a real number"):
        pm.global_indices(pm.Mechanism.from_design(PAPER), grid, min_margin=True)  # type: ignore[arg-type]
    # One objective named as a string is that objective, as one field is for workspace.
    t = p2t.sweep([PAPER], p2t.GridSpec(step=8.0), "GEC_Tx")  # type: ignore[arg-type]
    assert "GEC_Tx" in t and "G" not in t
