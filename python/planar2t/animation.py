"""Animated runs of the 2-PPa: a trajectory, a straight move (as :meth:`planar2t.Robot.move_to`
makes) or a run's CSV log, drawn frame by frame with :func:`planar2t.pose_drawing.draw_pose`.

Each frame shows the whole mechanism on the left and, on the right, the platform path at a scale
where it can be seen (the paper's circle has a radius of 1 mm on a 195 mm rail): for a log the
desired point (D) and the measured one (R, the FK of the encoders) with the trace so far and the
error; for a path the desired point alone. Written as GIF (pillow, which matplotlib installs) or,
when ``ffmpeg`` is on PATH, as MP4; the format follows the file name. Units: mm, s, model frame.

>>> import tempfile, pathlib
>>> import planar2t as p2t
>>> from planar2t.animation import animate
>>> out = pathlib.Path(tempfile.mkdtemp()) / "circle.gif"
>>> animate(p2t.Design.paper(), p2t.paper_circle(), out, max_frames=2, dpi=20).frames
2
"""

from __future__ import annotations

import math
import os
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ._core import Design
from ._mpl import new_figure
from .control import Trajectory
from .experiment import ExperimentResult
from .pose_drawing import VIOLATION, draw_pose

FloatArray = npt.NDArray[np.float64]

#: The file types :func:`animate` writes, by suffix.
FORMATS = (".gif", ".mp4")


@dataclass(frozen=True)
class Frames:
    """What is animated: the times, the desired platform points and, for a log, the measured ones.

    Attributes
    ----------
    t : ndarray, shape (N,)
        The times of the samples, s.
    desired : ndarray, shape (N, 2)
        The desired platform points (x_P, y_P), mm, model frame.
    measured : ndarray, shape (N, 2), or None
        For a run's log the measured points (the FK of the encoders), mm, model frame; None for
        a path.
    title : str
        What is animated (the path's name, or the run's path and controller).

    Examples
    --------
    >>> import planar2t as p2t
    >>> f = Frames.of(p2t.paper_circle())
    >>> f.t.shape, f.desired.shape, f.measured is None, f.title
    ((73,), (73, 2), True, 'circle')
    """

    t: FloatArray
    desired: FloatArray
    measured: FloatArray | None
    title: str

    @classmethod
    def of(cls, source: Any) -> Frames:
        """The frames of a path or of a run.

        Parameters
        ----------
        source : Trajectory, ExperimentResult, str or path-like
            A :class:`planar2t.Trajectory` (desired points only), an
            :class:`planar2t.experiment.ExperimentResult` (desired and measured), or a CSV
            file: a run's log (:func:`planar2t.run_trajectory`) or a path of rows t, x, y
            (s, mm).

        Returns
        -------
        Frames
            The frames; ``measured`` is None for a path.

        Raises
        ------
        ValueError
            When the file does not exist, or is neither a log nor a path.
        TypeError
            When ``source`` is of another type.

        Examples
        --------
        >>> import planar2t as p2t
        >>> Frames.of(p2t.paper_circle()).desired[0].tolist()  # mm
        [110.0, 90.0]
        """
        if isinstance(source, ExperimentResult):
            c = source.columns
            name = f"{source.metadata.get('path', 'run')}, {source.metadata.get('controller', '')}"
            return cls(c["t"], np.column_stack([c["desired_x"], c["desired_y"]]),
                       np.column_stack([c["fk_x"], c["fk_y"]]), name.strip(", "))
        if isinstance(source, Trajectory):
            return cls(source.t, source.xy, None, source.name)
        if isinstance(source, (str, os.PathLike)):
            p = Path(source)
            if not p.is_file():
                raise ValueError(f"path_or_log = {str(p)!r}: no such file")
            try:
                return cls.of(ExperimentResult.from_csv(p))
            except ValueError:
                return cls.of(Trajectory.from_csv(p))
        raise TypeError(f"path_or_log: expected a Trajectory, an ExperimentResult or a CSV "
                        f"file, got {type(source).__name__}")


def move_trajectory(start: tuple[float, float], target: tuple[float, float], *,
                    speed: float = 1.0, step_s: float = 0.05) -> Trajectory:
    """The straight line :meth:`planar2t.Robot.move_to` follows, as a trajectory to animate.

    Parameters
    ----------
    start, target : tuple of float
        The platform points (x_P, y_P) at the start and at the end, mm, model frame.
    speed : float
        The platform's speed along the line, mm/s.
    step_s : float
        The sampling interval, s.

    Returns
    -------
    Trajectory
        N = max(2, ⌈distance / speed / step_s⌉ + 1) evenly spaced points from ``start`` to
        ``target``, at t = 0, step_s, …, (N − 1)·step_s s; named ``"move_to(x, y)"`` after the
        target.

    Raises
    ------
    ValueError
        When ``speed`` or ``step_s`` is not a positive finite number.

    Examples
    --------
    >>> m = move_trajectory((110.0, 90.0), (111.0, 90.0))  # 1 mm at 1 mm/s
    >>> m.xy.shape, float(m.t[-1]), m.name
    ((21, 2), 1.0, 'move_to(111, 90)')
    """
    for name, v in (("speed", speed), ("step_s", step_s)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} = {v!r}: must be a positive number")
    (x0, y0), (x1, y1) = start, target
    n = max(2, math.ceil(math.hypot(x1 - x0, y1 - y0) / speed / step_s) + 1)
    f = np.linspace(0.0, 1.0, n)
    xy = np.column_stack([x0 + f * (x1 - x0), y0 + f * (y1 - y0)])
    return Trajectory(f * (n - 1) * step_s, xy, f"move_to({x1:g}, {y1:g})")


def writer_for(out: str | Path, fps: float) -> Any:
    """The matplotlib movie writer for a file name: GIF by pillow, MP4 by ffmpeg (H.264).

    Parameters
    ----------
    out : str or path-like
        The animation's file; its suffix (.gif or .mp4, any case) chooses the writer.
    fps : float
        The frame rate, frames/s (below 1 allowed).

    Returns
    -------
    matplotlib.animation.PillowWriter or matplotlib.animation.FFMpegWriter
        The writer, not yet started.

    Raises
    ------
    ValueError
        Naming the file, for another suffix or for .mp4 without ``ffmpeg`` on PATH.

    Examples
    --------
    >>> type(writer_for("run.gif", 10.0)).__name__
    'PillowWriter'
    >>> writer_for("run.avi", 10.0)
    Traceback (most recent call last):
    ...
    ValueError: out = 'run.avi': the animation format follows the file name, one of .gif, .mp4
    """
    from matplotlib.animation import FFMpegWriter, PillowWriter

    suffix = Path(out).suffix.lower()
    # The stubs say int, but both writers take a float rate (pillow: 1000/fps ms per frame),
    # which real time below one frame per second needs.
    if suffix == ".gif":
        return PillowWriter(fps=fps)  # type: ignore[arg-type]
    if suffix == ".mp4":
        if shutil.which("ffmpeg") is None:
            raise ValueError(f"out = {str(out)!r}: MP4 needs ffmpeg on PATH (not found); "
                             "write a .gif instead")
        # yuv420p (what players expect of H.264) needs even frame sizes: round them down.
        return FFMpegWriter(fps=fps, codec="h264",  # type: ignore[arg-type]
                            extra_args=["-pix_fmt", "yuv420p",
                                        "-vf", "scale=trunc(iw/2)*2:trunc(ih/2)*2"])
    raise ValueError(f"out = {str(out)!r}: the animation format follows the file name, one "
                     f"of {', '.join(FORMATS)}")


@dataclass(frozen=True)
class Animation:
    """A written animation, as :func:`animate` returns it.

    Attributes
    ----------
    path : pathlib.Path
        The file written.
    frames : int
        The number of frames.
    fps : float
        The frame rate, frames/s.

    Examples
    --------
    >>> a = Animation(Path("circle.gif"), 3, 2.0)
    >>> a.frames / a.fps  # the animation's duration, s
    1.5
    """

    path: Path
    frames: int
    fps: float


def animate(design: Design, path_or_log: Any, out: str | Path, *, fps: float | None = None,
            max_frames: int = 150, dpi: int = 72) -> Animation:
    """Writes the animation of a path or a run on a design to a GIF or MP4 file.

    Each frame draws the mechanism (:func:`planar2t.pose_drawing.draw_pose`, at the measured
    point for a log) and the zoomed path. The frames are at most ``max_frames`` samples, evenly
    chosen and always including the first and the last. The file appears only when complete
    (written beside it, then renamed).

    Parameters
    ----------
    design : Design
        The design drawn.
    path_or_log : Trajectory, ExperimentResult, str or path-like
        What is animated (see :meth:`Frames.of`).
    out : str or path-like
        The file: .gif (pillow) or .mp4 (needs ``ffmpeg`` on PATH); its folder is created.
    fps : float, optional
        The frame rate, frames/s; None for real time (the frames over the path's duration, at
        most 25; 10 for a path of zero duration).
    max_frames : int
        The most frames drawn, at least 2.
    dpi : int
        The resolution, dots per inch (the figure is 12 × 4.8 inches).

    Returns
    -------
    Animation
        The file written, its number of frames and frame rate.

    Raises
    ------
    ValueError
        When ``max_frames`` is not an integer >= 2, ``fps`` is not positive, the suffix of
        ``out`` is not .gif or .mp4 (or .mp4 without ffmpeg), or a CSV file given does not exist
        or is neither a log nor a path.
    TypeError
        When ``path_or_log`` is of another type.

    Examples
    --------
    >>> import tempfile
    >>> import planar2t as p2t
    >>> move = move_trajectory((110.0, 90.0), (111.0, 90.0))  # 21 points over 1 s
    >>> a = animate(p2t.Design.paper(), move, tempfile.mkdtemp() + "/move.gif", max_frames=2, dpi=20)
    >>> a.frames, a.fps, a.path.name  # real time: the first and the last point, 1 s apart
    (2, 1.0, 'move.gif')
    """
    frames = Frames.of(path_or_log)
    if not (isinstance(max_frames, int) and max_frames >= 2):
        raise ValueError(f"max_frames = {max_frames!r}: must be an integer >= 2")
    n = frames.t.size
    idx = np.unique(np.linspace(0, n - 1, min(n, max_frames)).round().astype(int))
    span = float(frames.t[-1] - frames.t[0])
    real_time = (idx.size - 1) / span if span > 0 else 10.0
    rate = fps if fps is not None else min(25.0, real_time)
    if not (math.isfinite(rate) and rate > 0):
        raise ValueError(f"fps = {fps!r}: must be a positive number")
    target = Path(out)
    writer = writer_for(target, rate)
    target.parent.mkdir(parents=True, exist_ok=True)
    partial = target.with_name(f".{target.stem}.partial{target.suffix}")
    fig = new_figure((12.0, 4.8))
    ax0, ax1 = fig.subplots(1, 2, width_ratios=[2.0, 1.0])
    shown = frames.measured if frames.measured is not None else frames.desired
    try:
        with writer.saving(fig, str(partial), dpi):
            for k in idx:
                _clear(ax0)
                _clear(ax1)
                draw_pose(design, float(shown[k, 0]), float(shown[k, 1]), ax0)
                _path_panel(ax1, frames, int(k), ax0)
                writer.grab_frame()
                # The layout of the first frame serves them all (re-solving it per frame would
                # cost more than the drawing).
                fig.set_layout_engine("none")
        partial.replace(target)
    finally:
        partial.unlink(missing_ok=True)
    return Animation(target, int(idx.size), rate)


def _clear(ax: Any) -> None:
    """Removes what a frame drew but keeps the axes (their ticks need not be rebuilt, which
    ``ax.clear()`` would force at a cost larger than the drawing's)."""
    for artist in [*ax.patches, *ax.lines, *ax.texts, *ax.collections]:
        artist.remove()
    if ax.get_legend() is not None:
        ax.get_legend().remove()


def _path_panel(ax: Any, frames: Frames, k: int, note_ax: Any) -> None:
    """The path around the platform at a readable scale, the current point(s) and the trace;
    the numbers go into ``note_ax`` (the mechanism's axes, which has room top right)."""
    d = frames.desired
    ax.plot(d[:, 0], d[:, 1], "--", color="0.6", lw=1, label="desired path (D)")
    ax.plot([d[k, 0]], [d[k, 1]], "o", color="C0", ms=6, label="desired point")
    pts = [d]
    text = f"t = {frames.t[k]:.2f} s, step {k}\nD = ({d[k, 0]:.3f}, {d[k, 1]:.3f}) mm"
    if frames.measured is not None:
        m = frames.measured
        pts.append(m)
        ax.plot(m[: k + 1, 0], m[: k + 1, 1], "-", color=VIOLATION, lw=1, label="measured trace")
        ax.plot([m[k, 0]], [m[k, 1]], "x", color=VIOLATION, ms=8, mew=2,
                label="measured (R, FK of encoders)")
        err = math.hypot(d[k, 0] - m[k, 0], d[k, 1] - m[k, 1])
        text += f"\nR = ({m[k, 0]:.3f}, {m[k, 1]:.3f}) mm\n|D − R| = {err:.4f} mm"
    allp = np.vstack(pts)
    allp = allp[np.all(np.isfinite(allp), axis=1)]
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    half = max(float((hi - lo).max()) / 2 * 1.25, 0.5)
    c = (lo + hi) / 2
    ax.set_xlim(c[0] - half, c[0] + half)
    ax.set_ylim(c[1] - half * 1.6, c[1] + half * 1.05)
    ax.set_aspect("equal")
    note_ax.text(0.99, 0.97, text, transform=note_ax.transAxes, fontsize=8, family="monospace",
                 va="top", ha="right")
    ax.legend(loc="lower right", fontsize=7)
    ax.set_xlabel("x_P (mm, model frame)")
    ax.set_ylabel("y_P (mm, model frame)")
    ax.set_title(f"{frames.title}: platform path (zoomed)", fontsize=9)
