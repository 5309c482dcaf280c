"""The 2-PPa drawn at a pose: the geometry drawn is the kinematics' (rods of the Rust core, IK),
an infeasible pose is drawn with its violated constraints in red, and every label stays on the
canvas, for the prototype and for other designs."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from figure_checks import outside_canvas
from matplotlib.colors import to_rgba

import planar2t as p2t
from planar2t.cli import main
from planar2t.pose_drawing import (
    VIOLATION,
    Pose,
    closest_rods,
    draw_joints,
    draw_pose,
    parallelogram_rods,
    pose_figure,
    pose_values,
    segment_closest,
)

PAPER = p2t.Design.paper()
OTHER = p2t.Design(L1=200.0, L2=100.0, L3=22.5, L4=110.0, L5=20.0, L6=-21.0)
COPLANAR = PAPER.replace(limb_planes=(0, 0))
RED = to_rgba(VIOLATION)


def red_patches(ax):
    return [p for p in ax.patches if to_rgba(p.get_edgecolor()) == RED
            or to_rgba(p.get_facecolor()) == RED]


@pytest.mark.parametrize("design", [PAPER, OTHER], ids=["paper", "other"])
def test_drawn_rods_are_the_kinematics_rods(design):
    # parallelogram_rods (Python, from the sliders) against the Rust core's rods (from the pose).
    for x, y in [(110.0, 90.0), (97.5, 70.0), (60.0, 95.0), (30.0, 50.0)]:
        q = p2t.ik(design, x, y, check_limits=False)
        assert np.allclose(parallelogram_rods(design, x, y, q.x_A5, q.x_B5),
                           p2t.rod_clearance(design, x, y).rods, atol=1e-12)
        c = Pose.configuration(design, x, q.theta1, q.theta2)
        assert c.y_P == pytest.approx(y) and c.x_A5 == pytest.approx(q.x_A5)
        assert c.x_B5 == pytest.approx(q.x_B5)
        # Every sloped rod has its length: L2 for limb A, L4 for limb B.
        for k, L in ((0, design.L2), (1, design.L4)):
            for j in range(2):
                a, b = c.rods[k][j]
                assert math.hypot(*(b - a)) == pytest.approx(L)


def test_configuration_refuses_limbs_that_do_not_meet():
    with pytest.raises(ValueError, match="do not meet"):
        Pose.configuration(PAPER, 97.5, 1.0, 2.0)


def test_a_pose_in_the_workspace_is_drawn_without_red():
    ax = draw_pose(PAPER, 110.0, 90.0)
    assert "in the workspace" in ax.get_title() and red_patches(ax) == []
    assert ax.get_xlabel() == "X (mm, model frame)"
    texts = [t.get_text() for t in ax.texts]
    assert any("A5 = 66.41" in t for t in texts) and any("B5 = 153.59" in t for t in texts)
    assert outside_canvas(ax.figure) == []


def test_an_infeasible_pose_is_drawn_with_its_violation_highlighted():
    # (110, 99): |x_B5 − x_A5| = 28.2 < L3 + L5 = 45, the base bars collide.
    ax = draw_pose(PAPER, 110.0, 99.0)
    assert "base_collision" in ax.get_title()
    assert len(red_patches(ax)) == 2  # both slider blocks
    assert any("violated: base_collision" in t.get_text() for t in ax.texts)
    # (20, 90): only x_A5 leaves its stroke: limb A's slider is red, limb B's not.
    ax = draw_pose(PAPER, 20.0, 90.0)
    assert "stroke_A" in ax.get_title() and len(red_patches(ax)) == 1


def test_interference_marks_the_closest_rods_with_their_measured_distance():
    # One plane: rods A3A4 and B1B2 cross (ERRATA 7), distance 0 < D = 4 mm.
    rods = p2t.rod_clearance(COPLANAR, 97.5, 80.0).rods
    dist, p, q, pair = closest_rods(rods)
    assert dist == 0.0 and pair == (1, 0) and np.allclose(p, q)
    ax = draw_pose(COPLANAR, 97.5, 80.0)
    assert "interference" in ax.get_title()
    assert any("0.00 mm apart" in t.get_text() for t in ax.texts)


def test_closest_rods_agree_with_the_core_segment_distance():
    # Two independent computations of eq. 21's distance: the Rust capsule distance and the
    # segment formula used for drawing, on a coplanar design where the rods stand apart.
    d = p2t.Design(L1=300.0, L2=100.0, L3=20.0, L4=100.0, L5=20.0, L6=2.5, limb_planes=(0, 0))
    for x, y in [(150.0, 80.0), (150.0, 60.0), (120.0, 90.0)]:
        rc = p2t.rod_clearance(d, x, y)
        assert closest_rods(rc.rods)[0] == pytest.approx(rc.distance, abs=1e-9)
    # And on crossing, touching and parallel pairs.
    assert segment_closest(([0, 0], [2, 2]), ([0, 2], [2, 0]))[0] == 0.0
    assert segment_closest(([0, 0], [1, 0]), ([2, 0], [3, 0]))[0] == pytest.approx(1.0)
    assert segment_closest(([0, 0], [4, 0]), ([1, 3], [3, 3]))[0] == pytest.approx(3.0)


def test_an_unreachable_pose_is_stated_not_refused():
    ax = draw_pose(PAPER, 110.0, 101.0)
    assert "reach_A" in ax.get_title()
    assert any("cannot be assembled" in t.get_text() for t in ax.texts)


def test_pose_figure_shows_the_values_computed_for_the_pose():
    v = pose_values(OTHER, 100.0, 80.0)
    assert v.LCI == pytest.approx(p2t.lci(OTHER, 100.0, 80.0))
    assert v.LECI == pytest.approx(p2t.error_indices(OTHER, 100.0, 80.0).LECI)
    s = p2t.singularity(OTHER, 100.0, 80.0)
    assert v.margin == pytest.approx(s.margin) and v.kind == s.kind
    q = p2t.ik(OTHER, 100.0, 80.0)
    assert (v.theta1, v.theta2) == pytest.approx((q.theta1, q.theta2))  # rad, as everywhere
    fig = pose_figure(OTHER, 100.0, 80.0)
    text = " ".join(t.get_text() for ax in fig.axes for t in ax.texts)
    assert f"LCI = {v.LCI:.4f}" in text and f"LECI = {v.LECI:.4f}" in text
    # Degrees only in the label meant for reading.
    assert f"θ1 = {math.degrees(q.theta1):.2f}°, θ2 = {math.degrees(q.theta2):.2f}°" in text
    assert outside_canvas(fig) == []
    assert outside_canvas(pose_figure(PAPER, 110.0, 99.0)) == []


def test_pose_values_of_an_unreachable_pose_have_no_indices():
    v = pose_values(PAPER, 110.0, 101.0)
    assert "reach_A" in v.violated and v.LCI is None and v.kind is None and math.isnan(v.theta1)


def test_pose_values_answer_0_1_keys_with_a_warning():
    v = pose_values(PAPER, 110.0, 90.0)
    with pytest.warns(DeprecationWarning, match="theta1_deg"):
        assert v["theta1_deg"] == pytest.approx(math.degrees(v.theta1))
    with pytest.warns(DeprecationWarning, match="kind"):
        assert v["singularity"] == v.kind == "none"
    with pytest.warns(DeprecationWarning):
        assert v["violated"] == []


def test_draw_joints_draws_the_forward_kinematics():
    q = p2t.ik(PAPER, 110.0, 90.0)
    ax = draw_joints(PAPER, q.x_A5, q.x_B5)
    assert "P = (110, 90)" in ax.get_title()


@pytest.mark.parametrize("x, y", [(math.nan, 90.0), (110.0, math.inf)])
def test_bad_coordinates_are_refused_naming_them(x, y):
    with pytest.raises(ValueError, match="x_P" if math.isnan(x) else "y_P"):
        draw_pose(PAPER, x, y)


def test_cli_draws_a_pose_and_lists_what_it_violates(tmp_path, capsys):
    out = tmp_path / "pose.svg"
    assert main(["draw", "110", "99", "--out", str(out), "--json"]) == 0
    v = json.loads(capsys.readouterr().out)
    assert v["violated"] == ["base_collision"] and v["file"] == str(out)
    assert v["LCI"] == pytest.approx(p2t.lci(PAPER, 110.0, 99.0))
    # The keys of planar2t.names: the angles in rad, the class as Singularity.kind names it.
    q = p2t.ik(PAPER, 110.0, 99.0, check_limits=False)
    assert list(v) == ["x_P", "y_P", "x_A5", "x_B5", "theta1", "theta2", "LCI", "LECI", "kind",
                       "margin", "violated", "file"]
    assert (v["theta1"], v["theta2"]) == pytest.approx((q.theta1, q.theta2))
    assert v["kind"] == p2t.singularity(PAPER, 110.0, 99.0).kind
    assert b"<svg" in out.read_bytes()[:2000]
    q = p2t.ik(PAPER, 110.0, 90.0)
    assert main(["draw", str(q.x_A5), str(q.x_B5), "--joints", "--alone",
                 "--out", str(tmp_path / "j.png")]) == 0
    text = capsys.readouterr().out
    assert "110.0000, 90.0000" in text and "in the workspace" in text


def test_cli_draw_refuses_bad_input_with_exit_status_2(tmp_path, capsys):
    assert main(["draw", "110", "90", "--out", str(tmp_path / "p.bmp")]) == 2
    assert "format follows the file name" in capsys.readouterr().err
    assert main(["draw", "nan", "90", "--out", str(tmp_path / "p.png")]) == 2
    assert "x_P" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())
