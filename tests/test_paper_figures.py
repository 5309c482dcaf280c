"""Figs. 7-10 of the paper drawn from the kinematics: each singular case of Fig. 9 is drawn at a
configuration that satisfies its condition and carries the class computed for it, Fig. 10's
construction satisfies eq. 22's definitions, and every label stays on the canvas."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from figure_checks import outside_canvas

import planar2t as p2t
from planar2t import paper_figures as pf

#: Fig. 9 and Sec. IV-A: the class of each case.
PAPER_CLASSES = {"a": "type I", "b": "type I", "c": "type II", "d": "type II", "e": "type II",
                 "f": "combined", "g": "combined", "h": "combined", "i": "type II"}


def test_fig9_panels_carry_their_condition_and_computed_class():
    fig = pf.fig9_singularities()
    titles = [ax.get_title() for ax in fig.axes]
    for key, kind in PAPER_CLASSES.items():
        title = next(t for t in titles if t.startswith(f"({key})"))
        assert title.endswith(f": {kind}"), title
        assert pf.FIG9[key].label in title
    unbuilt = [ax for ax in fig.axes if any("not assemblable" in t.get_text() for t in ax.texts)]
    assert sorted(ax.get_title()[1] for ax in unbuilt) == ["f", "g", "h"]
    assert outside_canvas(fig) == []


@pytest.mark.parametrize("key", ["a", "b", "c", "d", "e", "i"])
def test_each_drawn_singular_configuration_satisfies_its_condition(key):
    case = pf.FIG9[key]
    d, pose = pf.singular_pose(case)
    (a1, a2), (a3, a4), _ = pose.rods[0]
    (b1, b2), (b3, b4), _ = pose.rods[1]
    slope_a, slope_b = np.arctan2(*(a4 - a3)[::-1]), np.arctan2(*(b4 - b3)[::-1])
    # The drawn rods have the angles of the case (mod 2π) and the lengths L2, L4.
    assert math.cos(slope_a - case.theta1) == pytest.approx(1.0)
    assert math.cos(slope_b - case.theta2) == pytest.approx(1.0)
    assert math.hypot(*(a4 - a3)) == pytest.approx(d.L2)
    assert math.hypot(*(b4 - b3)) == pytest.approx(d.L4)
    # Type I: det J_Q = η₁η₂ = 0; type II: det J_X = y(η₂ − η₁) = 0 (eq. 19).
    eta1 = pose.x_P - pose.x_A5 - d.L3 - d.L6
    eta2 = pose.x_P - pose.x_B5 + d.L5 + d.L6
    kind = PAPER_CLASSES[key]
    if kind == "type I":
        assert abs(eta1 * eta2) < 1e-9
    else:
        assert abs(pose.y_P * (eta2 - eta1)) < 1e-9


def test_fig10_construction_follows_eq22():
    d = pf.FIG10_DESIGN
    x, y = d.L1 / 2, 80.0
    c = pf.eq22_construction(d, x, y)
    pts = c.to_dict()
    assert list(pts) == [f.name for f in dataclasses.fields(c)]
    with pytest.warns(DeprecationWarning, match="eq22_construction"):  # 0.1's dict access
        np.testing.assert_array_equal(c["A4"], c.A4)
    ua, ub = pts["A4"] - pts["A3"], pts["B2"] - pts["B1"]
    # A3D1 ⟂ A3A4 with D1 on line B1B2; B1D3 ⟂ B1B2 with D3 on line A3A4.
    assert float((pts["D1"] - pts["A3"]) @ ua) == pytest.approx(0.0, abs=1e-9)
    assert pf.cross2(pts["D1"] - pts["B1"], ub) == pytest.approx(0.0, abs=1e-6)
    assert float((pts["D3"] - pts["B1"]) @ ub) == pytest.approx(0.0, abs=1e-9)
    assert pf.cross2(pts["D3"] - pts["A3"], ua) == pytest.approx(0.0, abs=1e-6)
    # |A4B2| = 2·L6 (ERRATA 7), the minimum of eq. 22, and the core's rod distance.
    a4b2 = math.hypot(*(pts["A4"] - pts["B2"]))
    assert a4b2 == pytest.approx(2 * d.L6)
    others = [math.hypot(*(pts[a] - pts[b])) for a, b in (("A3", "B1"), ("A3", "D1"),
                                                          ("B1", "D3"))]
    assert a4b2 <= min(others)
    assert p2t.rod_clearance(d, x, y).distance == pytest.approx(a4b2)
    fig = pf.fig10_interference()
    text = " ".join(t.get_text() for ax in fig.axes for t in ax.texts)
    assert "|A4B2| = 5.000 mm" in text and "eq. 21 holds" in text
    assert outside_canvas(fig) == []


def test_fig8_names_every_dimension():
    fig = pf.fig8_mechanism()
    text = " ".join(t.get_text() for ax in fig.axes for t in ax.texts)
    for name in ("L1 = 195", "L2 = 100", "L3 = 22.5", "L4 = 100", "L5 = 22.5", "L6 = -22.5",
                 "θ1 =", "θ2 =", "A6", "B6"):
        assert name in text, name
    assert outside_canvas(fig) == []


def test_fig7_has_every_workflow_step():
    fig = pf.fig7_workflow()
    text = [t.get_text() for t in fig.axes[0].texts if t.get_text()]
    assert [h for h, _ in pf.WORKFLOW] == text[0::2]
    assert outside_canvas(fig) == []
