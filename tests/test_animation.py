"""Animations of a trajectory, a straight move and a run's CSV log: GIFs with the expected
frames, the format taken from the file name, no half-written file, and `run --animate`."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from figure_checks import synthetic_run
from PIL import Image

import planar2t as p2t
from planar2t.animation import Frames, animate, move_trajectory
from planar2t.cli import main

PAPER = p2t.Design.paper()


def test_a_trajectory_animates_as_a_gif_with_one_frame_per_step(tmp_path):
    out = tmp_path / "circle.gif"
    path = p2t.Trajectory(p2t.paper_circle().t[:5], p2t.paper_circle().xy[:5], "circle")
    a = animate(PAPER, path, out, dpi=30)
    assert a.path == out and a.frames == 5
    with Image.open(out) as im:
        assert im.format == "GIF" and im.n_frames == 5
    assert [p.name for p in tmp_path.iterdir()] == ["circle.gif"]  # no partial file left


def test_frames_are_chosen_evenly_and_keep_the_last(tmp_path):
    a = animate(PAPER, p2t.paper_circle(), tmp_path / "c.gif", max_frames=4, dpi=30)
    assert a.frames == 4
    # Real time by default: 4 frames over the run's 2π s.
    assert a.fps == pytest.approx(3 / (2 * np.pi))


def test_a_log_file_animates_desired_against_measured(tmp_path):
    log = tmp_path / "run.csv"
    synthetic_run(PAPER, steps=6).to_csv(log)
    f = Frames.of(log)
    assert f.measured is not None
    assert np.allclose(f.measured - f.desired, [0.01, -0.005])
    assert animate(PAPER, log, tmp_path / "run.gif", dpi=30).frames == 6


def test_a_trajectory_csv_is_read_as_a_path(tmp_path):
    path = tmp_path / "path.csv"
    p2t.Trajectory(np.array([0.0, 1.0, 2.0]), np.array([[100.0, 85.0], [101.0, 85.0],
                                                       [102.0, 85.0]])).to_csv(path)
    f = Frames.of(path)
    assert f.measured is None and f.desired.shape == (3, 2)


def test_move_trajectory_is_a_straight_line_at_the_speed():
    m = move_trajectory((110.0, 90.0), (112.0, 88.0), speed=2.0, step_s=0.1)
    assert np.allclose(m.xy[0], [110, 90]) and np.allclose(m.xy[-1], [112, 88])
    steps = np.hypot(*np.diff(m.xy, axis=0).T)
    assert np.allclose(steps, steps[0]) and steps[0] <= 2.0 * 0.1 + 1e-12
    with pytest.raises(ValueError, match="speed"):
        move_trajectory((0, 0), (1, 1), speed=0.0)


def test_the_format_follows_the_file_name(tmp_path):
    with pytest.raises(ValueError, match=r"\.gif"):
        animate(PAPER, p2t.paper_circle(), tmp_path / "c.avi")
    if shutil.which("ffmpeg") is None:
        with pytest.raises(ValueError, match="ffmpeg"):
            animate(PAPER, p2t.paper_circle(), tmp_path / "c.mp4")
    else:
        a = animate(PAPER, p2t.paper_circle(), tmp_path / "c.mp4", max_frames=3, dpi=30)
        assert a.path.stat().st_size > 0
    assert not any(tmp_path.iterdir())


def test_bad_sources_are_refused_naming_them(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        animate(PAPER, tmp_path / "missing.csv", tmp_path / "x.gif")
    with pytest.raises(TypeError, match="path_or_log"):
        animate(PAPER, 42, tmp_path / "x.gif")
    with pytest.raises(ValueError, match="max_frames"):
        animate(PAPER, p2t.paper_circle(), tmp_path / "x.gif", max_frames=1)


def test_run_animate_writes_the_run_and_refuses_a_bad_name_before_moving(tmp_path, capsys):
    assert main(["run", "circle", "--animate", str(tmp_path / "x.avi")]) == 2
    assert "format follows the file name" in capsys.readouterr().err
    # A short stretch of the circle, to keep the test quick.
    path = tmp_path / "arc.csv"
    circle = p2t.paper_circle()
    p2t.Trajectory(circle.t[:6], circle.xy[:6], "arc").to_csv(path)
    gif, fig = tmp_path / "run.gif", tmp_path / "run.svg"
    assert main(["run", str(path), "--json", "--animate", str(gif), "--plot", str(fig),
                 "--time-scale", "4"]) == 0
    with Image.open(gif) as im:
        assert im.n_frames == 6
    assert b"<svg" in fig.read_bytes()[:2000]
