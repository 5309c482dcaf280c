"""Every public function of the 2-PPa and the general engine, fed anything (issue 13).

The contract under test: a call either returns a result whose scalars are finite numbers, or
raises ``ValueError`` / ``TypeError`` (``UnreachableError`` is a ``ValueError``) with a message.
Never a ``PanicException`` from Rust (a ``BaseException`` that ``except Exception`` misses),
an ``OverflowError``, a ``ZeroDivisionError``, an ``AttributeError``, a NaN or an infinity in a
scalar result. Batch results may hold NaN, but exactly where their reason code is not 0.

The examples sum to more than 10⁵ per run (``FUZZ_SCALE`` scales them; the derandomised
database-free profile makes a CI run repeatable).
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import planar2t as p2t
from planar2t import family
from planar2t import mechanism as mech

SCALE = float(os.environ.get("FUZZ_SCALE", "1"))


def examples(n: int) -> Any:
    return settings(max_examples=max(1, int(n * SCALE)), deadline=None, derandomize=True,
                    database=None, suppress_health_check=list(HealthCheck))


#: Numbers as a user, a file or a bug might give them: ordinary, extreme, non-finite.
extreme = st.sampled_from([0.0, -0.0, 1e-300, -1e-300, 5e-324, 1e-7, 1e12, 1e13, 1e16, 1e200, 1e300,
                           -1e300, 1.7976931348623157e308, math.inf, -math.inf, math.nan])
number = st.one_of(st.floats(-300, 300), st.floats(allow_nan=True, allow_infinity=True), extreme)
length = st.one_of(st.floats(1e-3, 400), number)
argument = st.one_of(number, st.integers(-10**30, 10**30), st.booleans(), st.none(),
                     st.text(max_size=3), st.just([1.0, 2.0]))
#: The exceptions a bad argument may raise.
ALLOWED = (ValueError, TypeError)


def finite_scalars(obj: Any) -> None:
    """Every float reachable in a result (dataclass fields, dicts, tuples; not arrays) is finite."""
    if isinstance(obj, bool) or obj is None or isinstance(obj, (int, str, np.ndarray)):
        return
    if isinstance(obj, float):
        assert math.isfinite(obj), obj
        return
    if hasattr(obj, "to_dict"):
        obj = obj.to_dict()
    if isinstance(obj, dict):
        for v in obj.values():
            finite_scalars(v)
    elif isinstance(obj, (list, tuple)):
        for v in obj:
            finite_scalars(v)


def outcome(f: Callable[[], Any]) -> Any:
    """The result of ``f()``, None when it raised an allowed error; anything else fails."""
    try:
        r = f()
    except ALLOWED as e:
        assert str(e), f"{type(e).__name__} without a message"
        return None
    finite_scalars(r)
    return r


@st.composite
def designs(draw: Any) -> p2t.Design:
    """Designs from anything: most draws are refused by name, the rest are valid designs, tiny,
    huge and tied ones included."""
    keys = ["L1", "L2", "L3", "L4", "L5", "L6", "rod_diameter"]
    kw = {k: draw(st.one_of(length, st.floats(1e-6, 1e9))) for k in keys if draw(st.booleans())}
    if draw(st.booleans()):
        kw["limb_planes"] = (0, draw(st.integers(-1, 1)))
    try:
        return p2t.Design(**kw)
    except ALLOWED:
        return p2t.Design.paper() if draw(st.booleans()) else p2t.Design(L1=300, L2=100, L3=20,
                                                                         L4=100, L5=20, L6=2.0,
                                                                         limb_planes=(0, 0))


@examples(15000)
@given(st.dictionaries(st.sampled_from(["L1", "L2", "L3", "L4", "L5", "L6", "rod_diameter",
                                        "x_A5_range", "x_B5_range", "theta1_range", "theta2_range",
                                        "limb_planes"]),
                       st.one_of(argument, st.tuples(argument, argument)), max_size=5))
def test_design_from_anything(kw: dict[str, Any]) -> None:
    d = outcome(lambda: p2t.Design(**kw))
    if d is not None:
        assert d == p2t.Design(**d.to_dict())


@examples(8000)
@given(st.tuples(argument, argument), st.tuples(argument, argument), argument, argument, argument)
def test_grid_from_anything(xr: Any, yr: Any, step: Any, xa: Any, ya: Any) -> None:
    g = outcome(lambda: p2t.Grid(xr, yr, step, xa, ya))
    if g is not None:
        assert g.nx >= 1 and g.ny >= 1 and np.isfinite(g.x).all() and np.isfinite(g.y).all()


POSE_FUNCTIONS: dict[str, Callable[[p2t.Design, Any, Any], Any]] = {
    "ik": lambda d, x, y: p2t.ik(d, x, y),
    "ik_unchecked": lambda d, x, y: p2t.ik(d, x, y, check_limits=False),
    "fk_up": lambda d, x, y: p2t.fk(d, x, y),
    "fk_down": lambda d, x, y: p2t.fk(d, x, y, mode="down", check_limits=False),
    "jacobians": p2t.jacobians,
    "singularity": p2t.singularity,
    "lci": p2t.lci,
    "error_jacobian": p2t.error_jacobian,
    "error_indices": p2t.error_indices,
    "error_indices_frobenius": lambda d, x, y: p2t.error_indices(d, x, y, norm="frobenius"),
    "rod_clearance": lambda d, x, y: _measured(d, p2t.rod_clearance(d, x, y)),
}


def _measured(d: p2t.Design, r: p2t.RodClearance) -> p2t.RodClearance:
    """An infinite rod distance means the limbs lie in different planes, and only that; the
    rest of the result is finite."""
    assert math.isinf(r.distance) == (d.limb_planes[0] != d.limb_planes[1]), (d.limb_planes, r)
    return dataclasses.replace(r, distance=0.0) if math.isinf(r.distance) else r


@pytest.mark.parametrize("name", sorted(POSE_FUNCTIONS))
@examples(5000)
@given(d=designs(), x=st.one_of(number, argument), y=st.one_of(st.floats(-150, 150), number))
def test_per_pose_functions(name: str, d: p2t.Design, x: Any, y: Any) -> None:
    r = outcome(lambda: POSE_FUNCTIONS[name](d, x, y))
    if r is not None and isinstance(r, np.ndarray):
        assert np.isfinite(r).all()


@examples(5000)
@given(st.tuples(*[argument] * 5))
def test_closed_forms(a: tuple[Any, ...]) -> None:
    outcome(lambda: p2t.lci_closed_form(a[0], a[1], a[2]))
    outcome(lambda: p2t.classify_singularity(a[0], a[1], a[2], a[3], tol=a[4]))


matrices = hnp.arrays(np.float64, st.tuples(st.integers(1, 3), st.integers(1, 4)),
                      elements=st.one_of(st.floats(-10, 10), extreme))


@examples(8000)
@given(matrices, matrices, st.one_of(st.none(), matrices), st.sampled_from(["spectral", "frobenius"]))
def test_error_model(jxe: np.ndarray, jles: np.ndarray, jaes: np.ndarray | None, norm: Any) -> None:
    r = outcome(lambda: p2t.error_model(jxe, jles, jaes, norm=norm))
    if r is not None:
        for key in ("LECI", "LLECI"):
            assert math.isfinite(getattr(r, key)) and getattr(r, key) >= 1.0 - 1e-9


points = hnp.arrays(np.float64, st.tuples(st.integers(1, 12), st.just(2)),
                    elements=st.one_of(st.floats(-200, 200), extreme))


@examples(8000)
@given(designs(), points, st.booleans())
def test_batches(d: p2t.Design, pts: np.ndarray, check: bool) -> None:
    for f in (p2t.ik_batch, p2t.fk_batch):
        b = outcome(lambda f=f: f(d, pts, check_limits=check))
        if b is not None:
            values = b.x_A5 if f is p2t.ik_batch else b.x_P
            assert (np.isnan(values) == (b.reason != 0)).all()


@examples(3000)
@given(designs(), st.one_of(st.floats(0.05, 50), number), st.one_of(st.none(), number),
       st.sampled_from(["rows", "nodes"]))
def test_grids_maps_and_reductions(d: p2t.Design, step: Any, y_max: Any, path: Any) -> None:
    g = outcome(lambda: p2t.design_grid(d, step=step, y_max=y_max))
    outcome(lambda: p2t.exact_workspace(d, y_max=y_max))
    if g is None or g.nx * g.ny > 200_000:
        return
    w = outcome(lambda: p2t.workspace(d, g, path=path, fields=["LCI", "LECI"]))
    try:
        gi = p2t.global_indices(d, g, path=path)
    except ALLOWED:
        return
    if gi.poses == 0:  # documented: nothing to average (NaN means) or bound (None ranges)
        assert gi.y_range is None and math.isnan(gi.GEC_Tx)
    else:
        finite_scalars(gi)
    if w is not None:
        assert w.poses == gi.poses


@examples(1500)
@given(designs(), points, st.one_of(st.floats(1e-6, 1.0), number), st.integers(-2, 40))
def test_montecarlo(d: p2t.Design, pts: np.ndarray, sigma: Any, n: int) -> None:
    r = outcome(lambda: p2t.montecarlo(d, pts[:3], sigma=sigma, n=n))
    if r is not None:
        assert r.predicted_std.shape == (len(pts[:3]), 2)


FAMILY = [family.dimension(t) for t in family.topologies("fig3")]


@examples(3000)
@given(st.sampled_from(range(len(FAMILY))), st.one_of(number, argument),
       st.one_of(st.floats(-150, 150), number))
def test_general_engine(k: int, x: Any, y: Any) -> None:
    m = FAMILY[k]
    outcome(lambda: mech.ik(m, x, y))
    outcome(lambda: mech.jacobians(m, x, y))
    outcome(lambda: mech.error_jacobian(m, x, y))
    outcome(lambda: mech.fk(m, x, y))
