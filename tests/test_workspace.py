"""Sec. IV-B–D on grids: the paper's numbers under the ERRATA readings, and identities."""

from __future__ import annotations

import math

import numpy as np
import pytest

import planar2t as p2t


def test_paper_global_indices(paper: p2t.Design) -> None:
    # ERRATA, "Grid of the global indices": 1059 poses and the six published numbers.
    gi = p2t.global_indices(paper, p2t.Grid.paper())
    assert gi.poses == 1059
    assert (gi.y_range, gi.x_range) == ((67.0, 95.0), (54.5, 140.5))
    published = {"GEC_Tx": 1.8565, "GEP_Tx": 0.8336, "GER_TxTy": 1.7093,
                 "GEC_Ty": 1.1585, "GEP_Ty": 0.5305, "GER_TyTx": 0.6606}
    for key, value in published.items():
        assert round(getattr(gi, key), 4) == value, key
    assert gi.GEC_Tx == pytest.approx(1.856539, abs=5e-7)
    assert gi.GER_TyTx == pytest.approx(0.660614, abs=5e-7)
    # The best LECI of the workspace poses lies at Y = 77 (LECI 1.00262).
    assert gi.LECI_best_y == 77.0
    assert gi.LECI_range[0] == pytest.approx(1.00262, abs=5e-6)


def test_rows_and_nodes_paths_agree(paper: p2t.Design, asym: p2t.Design) -> None:
    for d in (paper, asym):
        g = p2t.design_grid(d, step=0.5)
        a = p2t.workspace(d, g, path="rows")
        b = p2t.workspace(d, g, path="nodes")
        np.testing.assert_array_equal(a.reason, b.reason)
        for k in a.maps:
            np.testing.assert_allclose(a.maps[k], b.maps[k], rtol=1e-12, equal_nan=True)
        ga, gb = p2t.global_indices(d, g, path="rows"), p2t.global_indices(d, g, path="nodes")
        assert ga.poses == gb.poses == a.poses
        assert ga.GEC_Tx == pytest.approx(gb.GEC_Tx, rel=1e-12)


def test_reduction_equals_the_mean_of_the_maps(asym: p2t.Design) -> None:
    g = p2t.design_grid(asym, step=0.5)
    w = p2t.workspace(asym, g)
    gi = p2t.global_indices(asym, g)
    m = w.mask
    assert gi.GEC_Tx == pytest.approx(w.maps["LEC_Tx"][m].mean(), rel=1e-12)
    assert gi.GEP_Ty == pytest.approx(w.maps["LEP_Ty"][m].mean(), rel=1e-12)
    assert gi.GER_TxTy == pytest.approx(w.maps["LER_TxTy"][m].mean(), rel=1e-12)
    assert gi.mean_LCI == pytest.approx(w.maps["LCI"][m].mean(), rel=1e-12)


def test_fig12a_lci_extremes(paper: p2t.Design) -> None:
    # Fig. 12(a): L2 = 100, y on a 1 mm grid 67..95: min 2.0001 at y = 71, max 3.3711 at y = 95.
    ys = np.arange(67.0, 96.0)
    v = np.array([p2t.lci(paper, 97.5, y) for y in ys])
    assert round(v.min(), 4) == 2.0001 and ys[v.argmin()] == 71.0
    assert round(v.max(), 4) == 3.3711 and ys[v.argmax()] == 95.0
    # The continuous minimum of eq. 25 is at y = L2/√2 ≈ 70.71, LCI = 2.
    assert p2t.lci_closed_form(100, 100, 100 / math.sqrt(2)) == pytest.approx(2.0)


def test_fig12b_and_c_lci_ranges(paper: p2t.Design) -> None:
    # Fig. 12(b): y = 95, L2 from 100 to 120: 2.0675 .. 3.3711.
    b = [p2t.lci(paper.replace(L2=L, L4=L), 97.5, 95.0) for L in range(100, 121)]
    assert (round(min(b), 4), round(max(b), 4)) == (2.0675, 3.3711)
    # Fig. 12(c): y 67..95, L2 100..120 on 1 mm: [2, 3.3711].
    c = [p2t.lci_closed_form(L, L, y) for L in range(100, 121) for y in range(67, 96)]
    assert (round(min(c), 4), round(max(c), 4)) == (2.0, 3.3711)


def test_exact_workspace_and_convergence(paper: p2t.Design) -> None:
    # ERRATA: y ∈ [66.1438, 97.4359], area 1251.10 mm² (1017.83 with y ≤ 95).
    ex = p2t.exact_workspace(paper)
    assert ex is not None
    assert (round(ex.exact_y_range[0], 4), round(ex.exact_y_range[1], 4)) == (66.1438, 97.4359)
    assert round(ex.exact_area_mm2, 2) == 1251.10
    capped = p2t.exact_workspace(paper, y_max=95.0)
    assert capped is not None and round(capped.exact_area_mm2, 2) == 1017.83
    # The grid area approaches it as the step shrinks. Its error is dominated by where the last
    # row falls below the top edge, which is ~105 mm wide (x_P ∈ [L3 + c, L1 − L3 − c], c = L3):
    # |error| ≤ (105 + perimeter-ish slack) · step.
    for step in (1.0, 0.1, 0.01):
        gi = p2t.global_indices(paper, p2t.design_grid(paper, step=step, x_anchor=0.0))
        assert abs(gi.area_mm2 - ex.exact_area_mm2) <= 120.0 * step, (step, gi.area_mm2)
        assert ex.exact_y_range[0] <= gi.y_range[0] and gi.y_range[1] <= ex.exact_y_range[1]
        assert gi.y_range[1] > ex.exact_y_range[1] - step - 1e-9


def test_workspace_is_symmetric_about_97_5(paper: p2t.Design) -> None:
    w = p2t.workspace(paper, p2t.Grid((0.0, 195.0), (0.0, 100.0), 0.5))
    np.testing.assert_array_equal(w.reason != 0, (w.reason != 0)[:, ::-1])
    assert w.x[0] + w.x[-1] == 195.0


def test_local_indices_do_not_depend_on_x(paper: p2t.Design, asym: p2t.Design) -> None:
    for d in (paper, asym):
        w = p2t.workspace(d, p2t.design_grid(d, step=0.5), path="nodes")
        for name in ("LCI", "LECI", "LEC_Tx", "LEP_Ty", "LER_TxTy", "theta1", "margin"):
            rows = w.maps[name]
            for j in np.nonzero(w.mask.any(axis=1))[0]:
                r = rows[j][w.mask[j]]
                assert np.ptp(r) <= 1e-12 * abs(r).max(), (name, j)


def test_error_jacobian_is_the_fk_derivative(asym: p2t.Design) -> None:
    # ERRATA: J_E (eq. 38) = d FK / d [x_A5, x_B5, L2, L3, L4, L5, L6].
    x, y = p2t.workspace(asym, p2t.design_grid(asym, step=1.0)).points()[5]
    q = p2t.ik(asym, x, y)
    je = p2t.error_jacobian(asym, x, y)
    h = 1e-6
    base = dict(asym.to_dict())
    for k, src in enumerate(["x_A5", "x_B5", "L2", "L3", "L4", "L5", "L6"]):
        def f(s: float, src: str = src) -> np.ndarray:
            xa, xb, kw = q.x_A5, q.x_B5, dict(base)
            if src == "x_A5":
                xa += s
            elif src == "x_B5":
                xb += s
            else:
                kw[src] += s
            r = p2t.fk(p2t.Design(**kw), xa, xb, check_limits=False)
            return np.array([r.x_P, r.y_P])

        np.testing.assert_allclose((f(h) - f(-h)) / (2 * h), je[:, k], atol=1e-6, err_msg=src)


def test_error_indices_closed_forms(paper: p2t.Design) -> None:
    x, y = 97.5, 80.0
    je = p2t.error_jacobian(paper, x, y)
    e = p2t.error_indices(paper, x, y)
    sv = np.linalg.svd(je, compute_uv=False)
    assert e.LECI == pytest.approx(sv[0] / sv[-1], rel=1e-12)
    assert e.LECI == pytest.approx(np.linalg.norm(je, 2) * np.linalg.norm(np.linalg.pinv(je), 2))
    lec = np.linalg.norm(je, axis=1)
    assert (e.LEC_Tx, e.LEC_Ty) == pytest.approx(tuple(lec), rel=1e-12)
    assert e.LEP_Tx == pytest.approx(lec[0] / np.linalg.norm(je), rel=1e-12)
    assert e.LER_TxTy == pytest.approx(lec[0] / lec[1], rel=1e-12)
    # Symmetric design: the rows are orthogonal, so LECI = max(LER, 1/LER) (ERRATA).
    assert e.LECI == pytest.approx(max(e.LER_TxTy, e.LER_TyTx), rel=1e-12)
    assert e.LAECI is None and e.LLECI == e.LECI
    fro = p2t.error_indices(paper, x, y, norm="frobenius")
    assert fro.LECI == pytest.approx(np.linalg.norm(je) * np.linalg.norm(np.linalg.pinv(je)))


def test_general_error_model() -> None:
    # A 2-DOF example with both linear and angular sources: J_E = J_XE⁻¹ [J_LES J_AES].
    rng = np.random.default_rng(3)
    jxe = rng.normal(size=(2, 2)) + 3 * np.eye(2)
    jles, jaes = rng.normal(size=(2, 4)), rng.normal(size=(2, 3))
    m = p2t.error_model(jxe, jles, jaes)
    np.testing.assert_allclose(m.J_E, np.linalg.solve(jxe, np.hstack([jles, jaes])))
    np.testing.assert_allclose(m.J_AE, np.linalg.solve(jxe, jaes))
    assert m.LAECI == pytest.approx(np.linalg.cond(m.J_AE))
    assert m.LLECI == pytest.approx(np.linalg.cond(m.J_LE))
    np.testing.assert_allclose(m.LEC, np.linalg.norm(m.J_E, axis=1))
    only_linear = p2t.error_model(jxe, jles)
    assert only_linear.LAECI is None and only_linear.J_AE is None
    with pytest.raises(ValueError, match="J_XE"):
        p2t.error_model(np.zeros((2, 2)), jles)
    with pytest.raises(ValueError, match="J_LES"):
        p2t.error_model(jxe, np.ones((3, 4)))


def test_interference_for_coplanar_limbs(paper: p2t.Design) -> None:
    # ERRATA 7: for the prototype (limbs in two planes) the check never binds and eq. 22 reads
    # |A4B2| = 2|L6| = 45 mm; in one plane its inner rods cross, so nothing is left.
    g = p2t.design_grid(paper)
    assert p2t.workspace(paper, g).reason_counts()["interference"] == 0
    from planar2t import _core

    assert _core.interference(paper, 97.5, 80.0) == (math.inf, 45.0)
    one_plane = paper.replace(limb_planes=(0, 0))
    w = p2t.workspace(one_plane, g)
    assert w.poses == 0
    assert w.reason_counts()["interference"] >= p2t.workspace(paper, g).poses
    # L6 > 0 in one plane: the rods' closest points are A4 and B2, 2·L6 apart.
    wide = p2t.Design(L1=300, L3=20, L5=20, L6=2.5, limb_planes=(0, 0))
    narrow = wide.replace(L6=1.5)
    assert p2t.workspace(wide, p2t.design_grid(wide)).poses > 0
    assert p2t.workspace(narrow, p2t.design_grid(narrow)).poses == 0


def test_boundary_and_points(paper: p2t.Design) -> None:
    w = p2t.workspace(paper)
    b = w.boundary()
    assert 0 < len(b) < w.poses
    assert set(map(tuple, b)) <= set(map(tuple, w.points()))


def test_rod_clearance_is_public(paper: p2t.Design) -> None:
    r = p2t.rod_clearance(paper, 97.5, 80.0)
    assert (r.distance, r.eq22, r.interferes) == (math.inf, 45.0, False)
    # Rod A3A4 runs from A3 = (x_A5 + L3, 0) to A4 = (x_P − L6, y_P).
    s = p2t.ik(paper, 97.5, 80.0)
    np.testing.assert_allclose(r.rods[0, 1], [[s.x_A5 + 22.5, 0.0], [97.5 + 22.5, 80.0]])
    assert p2t.rod_clearance(paper.replace(limb_planes=(0, 0)), 97.5, 80.0).interferes
