"""Figures of the circle experiment in the style of Figs. 15 and 16 (matplotlib, Agg).

Four panels from an :class:`~planar2t.experiment.ExperimentResult`: (a) the platform path, desired
(D) and real (R, FK of the encoders); (b) the X and Y errors over time; (c) desired and real pulses
of motor 1 and motor 2; (d) the joint errors. Units: mm, s, pulses. Positions are in the model
frame: the paper plots the same circle at X + 17.5 mm and prints its centre's Y as 152.95 − 1
(ERRATA 9), where the model frame has 90 − 1.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from ._mpl import new_figure, save_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from .experiment import ExperimentResult


def experiment_figure(result: ExperimentResult, title: str | None = None) -> Figure:
    """The 4-panel figure of a run: Fig. 15 for the open loop, Fig. 16 for the PID.

    Panels: (a) the platform path, desired (D) and real (R, the FK of the encoders); (b) the X
    and Y errors against time; (c) the desired and present pulses of motors 1 and 2; (d) the
    joint errors. The title gives the run's RMSE
    (:meth:`planar2t.experiment.ExperimentResult.rmse`, the numbers of Table 3) and says when
    the run was cut off. Positions are in the model frame (ERRATA 9).

    Parameters
    ----------
    result : ExperimentResult
        The run's log (:func:`planar2t.run_trajectory`, or
        :meth:`planar2t.experiment.ExperimentResult.from_csv`), columns of shape (steps,): t in
        s, positions in mm, pulses.
    title : str, optional
        The figure's title; None for the path, the controller and the RMSE (mm).

    Returns
    -------
    matplotlib.figure.Figure
        Four axes (2 × 2); on its own Agg canvas (no pyplot).

    Examples
    --------
    >>> import numpy as np
    >>> import planar2t as p2t
    >>> from planar2t.experiment import COLUMNS, ExperimentResult
    >>> c = p2t.paper_circle()  # a log without a robot: measured = desired − 0.01 mm in Y
    >>> cols = {n: np.zeros(c.steps) for n in COLUMNS}
    >>> cols.update(t=c.t, desired_x=c.xy[:, 0], desired_y=c.xy[:, 1], fk_x=c.xy[:, 0],
    ...             fk_y=c.xy[:, 1] - 0.01)
    >>> run = ExperimentResult(cols, {"path": "circle", "controller": "open"})
    >>> fig = experiment_figure(run)
    >>> len(fig.axes), fig.get_suptitle()
    (4, 'circle, controller open: RMSE X 0.0000, Y 0.0100, M1 0.0000, M2 0.0000 mm')
    """
    c = result.columns
    t = c["t"]
    fig = new_figure((11, 8))
    ax = fig.subplots(2, 2)
    a = ax[0, 0]
    a.plot(c["desired_x"], c["desired_y"], "-", label="D")
    a.plot(c["fk_x"], c["fk_y"], ".--", ms=3, label="R")
    a.set(xlabel="X (mm, model frame; paper's X − 17.5)", ylabel="Y (mm, model frame)",
          title="(a) path; the paper's frame starts at (127.5, 152.95), ERRATA 9",
          aspect="equal")
    a.legend()
    b = ax[0, 1]
    b.plot(t, c["desired_x"] - c["fk_x"], label="X error")
    b.plot(t, c["desired_y"] - c["fk_y"], label="Y error")
    b.set(xlabel="t (s)", ylabel="error (mm)", title="(b) platform errors")
    b.legend()
    p = ax[1, 0]
    for m in ("1", "2"):
        p.plot(t, c[f"desired_pulses_{m}"], "-", label=f"M{m} D")
        p.plot(t, c[f"present_pulses_{m}"], ".", ms=3, label=f"M{m} R")
    p.set(xlabel="t (s)", ylabel="pulses", title="(c) motor pulses")
    p.legend()
    d = ax[1, 1]
    d.plot(t, c["desired_x_A5"] - c["present_x_A5"], label="M1")
    d.plot(t, c["desired_x_B5"] - c["present_x_B5"], label="M2")
    d.set(xlabel="t (s)", ylabel="error (mm)", title="(d) joint errors")
    d.legend()
    r = result.rmse()
    name = result.metadata.get("controller", "run")
    fig.suptitle(title or f"{result.metadata.get('path', 'path')}, controller {name}: RMSE X "
                 f"{r.rmse_x:.4f}, Y {r.rmse_y:.4f}, M1 {r.rmse_motor1:.4f}, "
                 f"M2 {r.rmse_motor2:.4f} mm" + ("" if result.completed else " (cut off)"))
    return fig


def save_experiment_figure(result: ExperimentResult, path: str | Path, title: str | None = None,
                           also: Sequence[str] = ()) -> Path:
    """Writes :func:`experiment_figure` of a run to a file, in the format of its suffix.

    Parameters
    ----------
    result : ExperimentResult
        The run's log.
    path : str or path-like
        The file: .png, .svg or .pdf (its folder is created if missing).
    title : str, optional
        The figure's title; None for the default of :func:`experiment_figure`.
    also : sequence of str
        More formats ("png", "svg", "pdf") written beside ``path`` with those suffixes.

    Returns
    -------
    pathlib.Path
        ``path`` (the files of ``also`` are not listed).

    Raises
    ------
    ValueError
        When the suffix of ``path``, or a format of ``also``, is not png, svg or pdf.

    Examples
    --------
    >>> import numpy as np
    >>> import planar2t as p2t
    >>> from planar2t.experiment import COLUMNS, ExperimentResult
    >>> c = p2t.paper_circle()  # a log without a robot: measured = desired − 0.01 mm in Y
    >>> cols = {n: np.zeros(c.steps) for n in COLUMNS}
    >>> cols.update(t=c.t, desired_x=c.xy[:, 0], desired_y=c.xy[:, 1], fk_x=c.xy[:, 0],
    ...             fk_y=c.xy[:, 1] - 0.01)
    >>> run = ExperimentResult(cols, {"path": "circle", "controller": "open"})
    >>> import tempfile
    >>> out = save_experiment_figure(run, tempfile.mkdtemp() + "/circle.svg")
    >>> out.name, out.stat().st_size > 0
    ('circle.svg', True)
    """
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    save_figure(experiment_figure(result, title), out, also=also)
    return out


def write_experiment_figures(results: dict[str, ExperimentResult], out_dir: str | Path,
                             fmt: str = "png", also: Sequence[str] = ()) -> list[Path]:
    """Writes one figure per run (:func:`experiment_figure`), named after the paper's figures.

    Parameters
    ----------
    results : dict of str to ExperimentResult
        The runs by name: ``"open"`` is written as ``fig15_open.<fmt>`` (Fig. 15), ``"pid"`` as
        ``fig16_pid.<fmt>`` (Fig. 16), any other name as ``experiment_<name>.<fmt>``.
    out_dir : str or path-like
        The folder (created if missing).
    fmt : str
        The format: "png", "svg" or "pdf".
    also : sequence of str
        More formats written beside each figure.

    Returns
    -------
    list of pathlib.Path
        The figures written, one per run in the order of ``results`` (without those of
        ``also``).

    Raises
    ------
    ValueError
        When ``fmt`` or a format of ``also`` is not png, svg or pdf.

    Examples
    --------
    >>> import numpy as np
    >>> import planar2t as p2t
    >>> from planar2t.experiment import COLUMNS, ExperimentResult
    >>> c = p2t.paper_circle()  # a log without a robot: measured = desired − 0.01 mm in Y
    >>> cols = {n: np.zeros(c.steps) for n in COLUMNS}
    >>> cols.update(t=c.t, desired_x=c.xy[:, 0], desired_y=c.xy[:, 1], fk_x=c.xy[:, 0],
    ...             fk_y=c.xy[:, 1] - 0.01)
    >>> run = ExperimentResult(cols, {"path": "circle", "controller": "open"})
    >>> import tempfile
    >>> [p.name for p in write_experiment_figures({"open": run}, tempfile.mkdtemp(), fmt="svg")]
    ['fig15_open.svg']
    """
    names = {"open": "fig15_open", "pid": "fig16_pid"}
    return [save_experiment_figure(r, Path(out_dir) / f"{names.get(k, 'experiment_' + k)}.{fmt}",
                                   also=also) for k, r in results.items()]
