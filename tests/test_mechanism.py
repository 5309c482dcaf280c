"""The general engine (planar2t.mechanism) against the 2-PPa's closed forms, its oracle, and
against identities on the mechanisms that have no closed form: FK(IK), finite differences of J
and J_E, Monte-Carlo, an independent feasibility check, rows = nodes, and bad input by name."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import planar2t as p2t
from planar2t import _core
from planar2t import family as fam
from planar2t import mechanism as pm

DESIGNS = [
    p2t.Design.paper(),
    p2t.Design(L1=220.0, L2=90.0, L3=15.0, L4=120.0, L5=25.0, L6=7.0, limb_planes=(0, 0)),
    p2t.Design(L1=300.0, L2=140.0, L3=30.0, L4=110.0, L5=20.0, L6=-40.0, rod_diameter=6.0),
]
POINTS = [(80.0, 40.0), (97.5, 77.0), (110.0, 90.0), (130.0, 60.0), (60.0, 20.0)]


@pytest.mark.parametrize("d", DESIGNS)
def test_ik_jacobians_and_error_model_equal_the_closed_forms(d: p2t.Design) -> None:
    m = pm.Mechanism.from_design(d)
    for x, y in POINTS:
        q = p2t.ik(d, x, y, check_limits=False)
        s = pm.ik(m, x, y)
        if y in (d.L2, d.L4):
            # The branch boundary: a double root, whose angle Newton resolves to about sqrt(eps)
            # only (the residual is quadratic in it), and the slider to L2 times that.
            assert s.actuated == pytest.approx((q.x_A5, q.x_B5), abs=1e-5)
            assert (s.q_A[1], s.q_B[1]) == pytest.approx((q.theta1, q.theta2), abs=1e-6)
            continue
        assert s.q_A == pytest.approx((q.x_A5, q.theta1), rel=1e-12, abs=1e-9)
        assert s.q_B == pytest.approx((q.x_B5, q.theta2), rel=1e-12, abs=1e-9)
        j, oracle = pm.jacobians(m, x, y), p2t.jacobians(d, x, y)
        np.testing.assert_allclose(j.J, oracle.J, rtol=1e-9)
        np.testing.assert_allclose(np.diag(j.J_Q), oracle.J_Q, rtol=1e-9)
        np.testing.assert_allclose(j.J_X, oracle.J_X, rtol=1e-9)
        assert j.LCI == pytest.approx(p2t.lci(d, x, y), rel=1e-9)
        np.testing.assert_allclose(
            pm.error_jacobian(m, x, y), p2t.error_jacobian(d, x, y), rtol=1e-9, atol=1e-12
        )
        up = p2t.fk(d, q.x_A5, q.x_B5, check_limits=False)
        first = pm.fk(m, q.x_A5, q.x_B5)[0]
        assert (first.x_P, first.y_P) == pytest.approx((up.x_P, up.y_P), abs=1e-9)
    assert m.error_source_names == ["x_A5", "x_B5", "L2", "L3", "L4", "L5", "L6"]


@pytest.mark.parametrize("d", DESIGNS)
def test_batch_ik_equals_the_closed_forms(d: p2t.Design) -> None:
    pts = np.array([[x, y] for x in np.linspace(20.0, 200.0, 19) for y in np.linspace(-5.0, 130.0, 28)])
    b = pm.ik_batch(pm.Mechanism.from_design(d), pts)
    act, reason = b.actuated, b.reason
    oracle = p2t.ik_batch(d, pts)
    ok = (pts[:, 1] != d.L2) & (pts[:, 1] != d.L4)  # the branch boundary, a double root
    np.testing.assert_array_equal(reason[ok], oracle.reason[ok])
    np.testing.assert_allclose(act[ok, 0], oracle.x_A5[ok], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(act[ok, 1], oracle.x_B5[ok], rtol=1e-12, atol=1e-9)
    reach = pm.REASON_BITS["reach_A"] | pm.REASON_BITS["reach_B"]
    assert np.count_nonzero(reason == 0) > 0 and np.count_nonzero((reason & reach) == 0) > 100
    with pytest.raises(ValueError, match="points"):
        pm.ik_batch(pm.Mechanism.from_design(d), np.zeros((3, 3)))


def test_ik_branches_are_the_four_working_modes_of_the_2ppa() -> None:
    d = p2t.Design.paper()
    m = pm.Mechanism.from_design(d)
    sols = pm.ik_branches(m, 97.5, 60.0)
    assert set(sols) == {(1, 1), (1, -1), (-1, 1), (-1, -1)}
    assert sols[(1, -1)] == pm.ik(m, 97.5, 60.0)
    # θ1 → π − θ1 flips limb A's branch; the slider moves by 2·L2·cos θ1 (eq. 10).
    a, b = sols[(1, -1)], sols[(-1, -1)]
    assert b.q_A[1] == pytest.approx(math.pi - a.q_A[1], abs=1e-12)
    assert a.q_A[0] - b.q_A[0] == pytest.approx(-2 * 100 * math.cos(a.q_A[1]), abs=1e-9)
    # A PP limb has one root: only the branch its geometry fixes reaches.
    assert {k[0] for k in pm.ik_branches(fam.dimension("PP-PP"), 97.5, 60.0)} == {1}


def test_the_description_round_trips_through_the_core() -> None:
    for m in [pm.Mechanism.from_design(DESIGNS[1]), fam.dimension("PPaPa-PRR", branches=(1, -1))]:
        back = pm.Mechanism.from_core(m.core)
        assert back == m and back.error_sources == m.error_sources
        assert _core.mechanism_ik(back.core, 97.5, 50.0) == _core.mechanism_ik(m.core, 97.5, 50.0)


@pytest.mark.parametrize("d", DESIGNS)
def test_workspace_reasons_equal_the_closed_forms(d: p2t.Design) -> None:
    m = pm.Mechanism.from_design(d)
    # Below the branch boundary |y| = min(L2, L4), where the double root leaves x_A5 = x_P to
    # rounding only and the strict order constraint may flip (the Rust tests allow exactly that).
    g = p2t.design_grid(d, step=2.0, y_max=min(d.L2, d.L4) - 1.0)
    oracle = p2t.workspace(d, g, indices=False, path="nodes")
    for path in ("nodes", "rows"):
        w = pm.workspace(m, g, path=path)
        np.testing.assert_array_equal(w.reason, oracle.reason)
        np.testing.assert_allclose(w.maps["q_A"], oracle.maps["x_A5"], rtol=1e-12, atol=1e-9)


def test_the_published_global_indices_come_out_of_the_general_engine() -> None:
    m = pm.Mechanism.from_design(p2t.Design.paper())
    gi = pm.global_indices(m, p2t.Grid.paper())
    oracle = p2t.global_indices()
    assert gi.poses == oracle.poses == 1059
    for k in ("GEC_Tx", "GEC_Ty", "GEP_Tx", "GEP_Ty", "GER_TxTy", "GER_TyTx"):
        assert getattr(gi, k) == pytest.approx(getattr(oracle, k), rel=1e-9)
    # Sec. IV-D prints GEC 1.8565 (Tx) and 1.1585 (Ty).
    assert round(gi.GEC_Tx, 4) == 1.8565 and round(gi.GEC_Ty, 4) == 1.1585


FIG3 = [m.name for m in fam.topologies("fig3")]
#: All 70 of the synthesis (Fig. 3, Fig. 5, Table 1, Table 2), with their default dimensioning.
ALL = [m.name for m in fam.topologies("all")]
REACH = pm.REASON_BITS["reach_A"] | pm.REASON_BITS["reach_B"]


@pytest.fixture(scope="module")
def fig3() -> dict[str, pm.Mechanism]:
    return {name: fam.dimension(name) for name in ALL}


def _points(m: pm.Mechanism, n: int) -> list[tuple[float, float]]:
    """n workspace nodes of a 5 mm grid; where the default dimensioning leaves no workspace,
    nodes both limbs reach (the identities below hold whatever the joint limits)."""
    w = pm.workspace(m, fam.Footprint().grid(5.0))
    ok = w.mask if w.poses else (w.reason & REACH) == 0
    jj, ii = np.nonzero(ok)
    pick = np.linspace(0, len(ii) - 1, n).astype(int) if len(ii) else []
    return [(float(w.grid.x[ii[k]]), float(w.grid.y[jj[k]])) for k in pick]


@pytest.mark.parametrize("name", ALL)
def test_fk_of_ik_and_j_against_finite_differences(fig3: dict[str, pm.Mechanism], name: str) -> None:
    m = fig3[name]
    h = 1e-6
    points = _points(m, 6)
    if not points:
        # The default dimensioning leaves the limbs no common point (the compare table says so):
        # every node of the grid fails a reach bit.
        w = pm.workspace(m, fam.Footprint().grid(5.0))
        assert np.all(w.reason & REACH)
    for x, y in points:
        s = pm.ik(m, x, y)
        j = pm.jacobians(m, x, y)
        if j.margin < 1e-2:
            # A type-II singularity inside the workspace (PP-PPa, where limb B's rod turns parallel
            # to limb A's actuation wrench, θ2 = 150°): the FK has a
            # double root there and J is unbounded; checked elsewhere by its margin.
            assert j.LCI > 1e2
            continue
        roots = pm.fk(m, *s.actuated)
        assert any(abs(r.x_P - x) + abs(r.y_P - y) < 1e-8 for r in roots), (name, x, y)
        # J is in mm/mm: an angular actuator's rate times its rod (Pa) or link (R) length.
        acts = [lb.joints[lb.actuated] for lb in m.limbs]
        tip = [a.rod if a.type == "Pa" else math.hypot(*a.offset) if a.type == "R" else 1.0 for a in acts]
        for c, (dx, dy) in enumerate([(h, 0.0), (0.0, h)]):
            fd = (np.array(pm.ik(m, x + dx, y + dy).actuated) - pm.ik(m, x - dx, y - dy).actuated) / (2 * h)
            np.testing.assert_allclose(j.J[:, c], fd * tip, rtol=1e-5, atol=1e-6)


def _feasible(m: pm.Mechanism, s: pm.MechanismIK, x: float) -> bool:
    """The constraints recomputed from the IK's joints, independently of the engine's check:
    every moving joint within its range, the rail footprints apart, the platform between the
    sliders (the rods lie in different planes by default: no interference)."""
    tol = 1e-9
    for lb, q in zip(m.limbs, (s.q_A, s.q_B)):
        for k, (jt, v) in enumerate(zip(lb.joints, q)):
            if lb.locked is not None and lb.locked[0] == k:
                continue
            if not (jt.range[0] - tol <= v <= jt.range[1] + tol):
                return False
    rail = [lb.joints[0].type == "P" and lb.joints[0].angle == 0.0 and lb.base[1] == 0.0 for lb in m.limbs]
    fixed = [lb.joints[0].type != "P" and lb.base[1] == 0.0 for lb in m.limbs]
    foot = [lb.base[0] + (q[0] if r else 0.0) for lb, q, r in zip(m.limbs, (s.q_A, s.q_B), rail)]
    if (
        all(r or f for r, f in zip(rail, fixed))
        and abs(foot[1] - foot[0]) < sum(lb.carriage for lb in m.limbs) - tol
    ):
        return False
    return not (all(rail) and not foot[0] < x < foot[1])


@pytest.mark.parametrize("name", ALL)
def test_reason_codes_against_an_independent_feasibility_check(
    fig3: dict[str, pm.Mechanism], name: str
) -> None:
    m = fig3[name]
    g = fam.Footprint().grid(9.0)
    w = pm.workspace(m, g)
    checked = 0
    for j in range(0, len(g.y), 2):
        for i in range(0, len(g.x), 2):
            x, y = float(g.x[i]), float(g.y[j])
            try:
                s = pm.ik(m, x, y)
            except p2t.UnreachableError as e:
                assert w.reason[j, i] == e.reason != 0
                assert set(e.constraints) <= {"reach_A", "reach_B", "other_branch_A", "other_branch_B"}
                continue
            assert s.reason == w.reason[j, i]
            assert (s.reason == 0) == _feasible(m, s, x), (name, x, y, s.constraints)
            checked += 1
    assert checked > 10 or not np.any((w.reason & REACH) == 0)


@pytest.mark.parametrize("name", [n for n in ALL if fam.dimension(n, branches=(1, 1)).has_rows])
def test_rows_equal_nodes_where_a_row_structure_exists(fig3: dict[str, pm.Mechanism], name: str) -> None:
    m = fig3[name]
    g = fam.Footprint().grid(3.0)
    a, b = pm.workspace(m, g, path="rows"), pm.workspace(m, g, path="nodes")
    np.testing.assert_array_equal(a.reason, b.reason)
    for k in pm.FIELDS:
        np.testing.assert_allclose(a.maps[k], b.maps[k], rtol=1e-9, equal_nan=True)
    ga, gb = pm.global_indices(m, g, path="rows"), pm.global_indices(m, g, path="nodes")
    assert ga.poses == gb.poses and ga.mean_LCI == pytest.approx(gb.mean_LCI, rel=1e-9, nan_ok=True)


@pytest.mark.parametrize("name", ["PaPa-PaPa", "PP-PPa", "PaPP-RRR", "PPa-PaPaPa"])
def test_error_jacobian_against_finite_differences_and_monte_carlo(
    fig3: dict[str, pm.Mechanism], name: str
) -> None:
    m = fig3[name]
    x, y = next(p for p in _points(m, 12) if pm.jacobians(m, *p).margin > 0.2)
    je = pm.error_jacobian(m, x, y)
    n = je.shape[1]
    h = 1e-6
    delta = np.vstack([np.eye(n) * h, -np.eye(n) * h])
    pts, ok = _core.mechanism_fk_perturbed(m.core, x, y, delta)
    assert ok.all()
    np.testing.assert_allclose((pts[:n] - pts[n:]).T / (2 * h), je, rtol=1e-5, atol=1e-7)
    c = pm.error_model_check(m, x, y, sigma=0.01, samples=20000, seed=1)
    scale = np.sqrt(np.outer(np.diag(c.predicted), np.diag(c.predicted)))
    np.testing.assert_allclose(c.covariance / scale, c.predicted / scale, atol=0.05)
    assert c.max_linearisation_error < 1e-3


def test_toml_round_trip(tmp_path: Path, fig3: dict[str, pm.Mechanism]) -> None:
    for m in [*fig3.values(), fam.dimension("PPaPa-PRR", branches=(1, -1))]:
        path = tmp_path / f"{m.name}.toml"
        pm.save_mechanism(m, path)
        assert pm.load_mechanism(path) == m


def test_every_synthesized_mechanism_is_dimensioned() -> None:
    # The idle DOF of every 3-joint qualified limb is locked by the default rule; R-limbs are square.
    for sm in fam.topologies("all"):
        m = fam.dimension(sm, branches=(1, 1))
        assert m.name == sm.name
        idle = [len(lb.joints) == 3 and "R" not in lb.letters for lb in m.limbs]
        assert [lb.locked is not None for lb in m.limbs] == idle


def test_bad_descriptions_are_refused_by_name() -> None:
    pa = pm.Joint("Pa", rod=100.0, half_bar=20.0)
    with pytest.raises(ValueError, match=r"limb B \(PaPaPa\).*idle DOF"):
        pm.Mechanism("x", (pm.Limb((pa, pa)), pm.Limb((pa, pa, pa))))
    with pytest.raises(ValueError, match=r"limb A.joints\[1\].rod = -1"):
        pm.Mechanism("x", (pm.Limb((pa, pm.Joint("Pa", rod=-1.0))), pm.Limb((pa, pa))))
    with pytest.raises(ValueError, match="actuated"):
        pm.Mechanism("x", (pm.Limb((pa, pa), actuated=5), pm.Limb((pa, pa))))
    with pytest.raises(ValueError, match="branch"):
        pm.Mechanism("x", (pm.Limb((pa, pa), branch=0), pm.Limb((pa, pa))))
    with pytest.raises(ValueError, match="unknown key 'rods'"):
        pm.mechanism_from_mapping({"limbs": [{"joints": [{"type": "P"}], "rods": 1}, {}]})
    with pytest.raises(ValueError, match=r"type = 'Q'"):
        pm.mechanism_from_mapping({"limbs": [{"joints": [{"type": "Q"}]}, {"joints": [{"type": "P"}]}]})
    m = pm.Mechanism.from_design(p2t.Design.paper())
    with pytest.raises(p2t.UnreachableError, match="Newton found no root") as e:
        pm.ik(m, 97.5, 150.0)
    assert e.value.reason == pm.REASON_BITS["reach_A"] | pm.REASON_BITS["reach_B"]
    with pytest.raises(ValueError, match="x_P"):
        pm.ik(m, math.nan, 50.0)
    assert pm.fk(m, 0.0, 250.0) == []
    with pytest.raises(ValueError, match="no row structure"):
        pm.workspace(fam.dimension("PaPa-PaPa", branches=(-1, 1)), path="rows")


_num = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6))


@settings(max_examples=150, deadline=None)
@given(
    kind=st.sampled_from(["P", "R", "Pa", "Q", 3]),
    a=_num,
    b=_num,
    lo=_num,
    hi=_num,
    actuated=st.integers(-2, 4),
    branch=st.integers(-2, 2),
)
def test_any_description_constructs_or_is_refused_by_name(
    kind: object, a: float, b: float, lo: float, hi: float, actuated: int, branch: int
) -> None:
    joint = {"type": kind, "angle": a, "rod": b, "half_bar": 1.0, "range": [lo, hi]}
    pa = {"type": "Pa", "rod": 100.0, "half_bar": 20.0}
    first = {"joints": [joint, pa], "actuated": actuated, "branch": branch}
    values = {"limbs": [first, {"joints": [pa, pa]}]}
    try:
        m = pm.mechanism_from_mapping(values)
    except ValueError as e:
        assert str(e).startswith("mechanism: ") and "=" in str(e)
        return
    try:
        pm.ik(m, 97.5, 60.0)
    except ValueError:
        pass


@settings(max_examples=150, deadline=None)
@given(x=_num, y=_num)
def test_any_point_solves_or_raises_a_value_error(x: float, y: float) -> None:
    m = fam.dimension("PaPa-PaPa", branches=(-1, 1))
    try:
        s = pm.ik(m, x, y)
    except ValueError as e:
        assert "x_P" in str(e) or "y_P" in str(e)
        return
    assert all(math.isfinite(v) for v in s.q_A + s.q_B)


@pytest.mark.parametrize(("r_limb", "pa_limb"), [("PPa-PRR", "PPa-PPa"), ("PP-PaRR", "PP-PaPa")])
def test_an_r_pair_held_by_the_platform_is_a_parallelogram(
    fig3: dict[str, pm.Mechanism], r_limb: str, pa_limb: str
) -> None:
    # With the platform's orientation held, R–link–R translates the platform along a circle of
    # the link's length: the joint of a Pa of that rod. The two mechanisms are one kinematically
    # (the R joints' full ranges differ from the Pa's only off the workspace: the order and the
    # strokes bind first).
    g = fam.Footprint().grid(3.0)
    a, b = pm.workspace(fig3[r_limb], g), pm.workspace(fig3[pa_limb], g)
    np.testing.assert_array_equal(a.mask, b.mask)
    passive = pm.REASON_BITS["passive_A"] | pm.REASON_BITS["passive_B"]
    keep = np.uint32(0xFFFFFFFF ^ passive)
    np.testing.assert_array_equal(a.reason & keep, b.reason & keep)
    assert a.poses > 100
    for k in ("q_A", "q_B", "LCI", "LEC_Tx", "LEC_Ty"):
        np.testing.assert_allclose(a.maps[k], b.maps[k], rtol=1e-9, atol=1e-9, equal_nan=True)
