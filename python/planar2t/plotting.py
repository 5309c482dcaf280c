"""matplotlib figures of the paper's Sec. IV for any design: Fig. 11 (the workspace, infeasible
nodes coloured by their failing constraint), Fig. 12 a–c (LCI), Fig. 13 a–c (error indices) and
a singularity-margin map.

Every figure has a companion ``*_data`` function returning the numbers behind it as a dict of
equal-length 1-D arrays (columns: :func:`write_csv` writes them), and every ``fig_*`` function
takes the design (default: the paper's prototype), optionally that data, and returns a
:class:`matplotlib.figure.Figure` drawn on the Agg backend (nothing is shown). Where the paper
states a value (LCI 2.0001 / 3.3711, best LECI at y_P = 77 mm, the global indices) the prototype's
figures carry it for comparison. Units: mm and rad; the indices are dimensionless.

>>> from planar2t import plotting
>>> paths = plotting.save_all("figures")  # doctest: +SKIP
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from . import names
from ._mpl import FIGURE_FORMATS, figure_format, new_figure, save_figure
from .indices import error_indices, lci_closed_form
from .kinematics import REASON_BITS, singularity
from .published import printed
from .workspace import Design, design_grid, exact_workspace, global_indices, workspace

Data = dict[str, npt.NDArray[Any]]

#: The paper's cap on y_P behind its published indices and the ranges of Fig. 12 (ERRATA 8).
PAPER_Y_MAX = 95.0
#: Values the paper states (Sec. IV-C, IV-D), annotated on the prototype's figures.
PAPER_VALUES: dict[str, Any] = {
    "LCI_min": 2.0001,
    "LCI_max": 3.3711,
    "LCI_min_y": 71.0,
    "LCI_L2_range": (2.0675, 3.3711),
    "LECI_best_y": 77.0,
}
#: The L2 sweep of Fig. 12(b, c), mm.
PAPER_L2 = np.arange(100.0, 121.0)

DIMENSIONLESS = "(–)"


def _design(design: Design | None) -> Design:
    return design if design is not None else Design.paper()


def _is_paper(d: Design) -> bool:
    return bool(d == Design.paper())


def heights(
    design: Design | None = None, *, step: float = 1.0, y_max: float = PAPER_Y_MAX
) -> np.ndarray:
    """The platform heights y_P (mm) of the profile figures (Figs. 12(a), 13).

    The multiples of ``step`` inside the y_P range of the design's exact workspace
    (:func:`planar2t.exact_workspace`), capped at ``y_max``: for the prototype 67, 68, …, 95 mm
    as in Fig. 12(a). A workspace too thin for three multiples is sampled at 29 evenly spaced
    heights from its bottom to its top instead.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype (:meth:`planar2t.Design.paper`).
    step : float
        The spacing of the heights, mm.
    y_max : float
        The cap on y_P, mm (default 95, the paper's cap, ERRATA 8).

    Returns
    -------
    ndarray, shape (n,)
        The heights y_P, mm, increasing.

    Raises
    ------
    ValueError
        When the design has no workspace below ``y_max``.

    Examples
    --------
    >>> y = heights()
    >>> float(y[0]), float(y[-1]), y.size
    (67.0, 95.0, 29)
    >>> heights(step=5.0).tolist()
    [70.0, 75.0, 80.0, 85.0, 90.0, 95.0]
    """
    d = _design(design)
    w = exact_workspace(d, y_max=y_max)
    if w is None:
        raise ValueError(f"the design has no workspace below y_P = {y_max} mm: {d!r}")
    lo, hi = w.exact_y_range
    y = np.arange(math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9) + 1) * step
    if y.size < 3:  # a thin workspace: sample it evenly instead
        y = np.linspace(lo, hi, 29)
    return y


# ---------------------------------------------------------------------------------------------
# Fig. 11: the workspace by grid search, coloured by the failing constraint.


def main_reason(reason: npt.NDArray[np.uint32]) -> npt.NDArray[np.int64]:
    """The "main" failing constraint of each node: the index of its lowest set reason bit.

    Bit order (that of :data:`planar2t.REASON_BITS`) puts reach before strokes, angles, base
    bars, order and interference, so a node is filed under the most basic constraint it fails;
    Fig. 11 (:func:`fig_workspace`) colours the nodes by it.

    Parameters
    ----------
    reason : ndarray of uint32, any shape
        Reason codes (bit masks of the failed constraints, 0 in the workspace), as
        :func:`planar2t.workspace` returns them.

    Returns
    -------
    ndarray of int64, the shape of ``reason``
        Per node the index into :data:`planar2t.REASON_BITS` of its lowest failed bit; −1 on
        workspace nodes (reason 0).

    Examples
    --------
    >>> import numpy as np
    >>> main_reason(np.array([0, 1, 6, 512], dtype=np.uint32)).tolist()  # 6 = reach_B | stroke_A
    [-1, 0, 1, 9]
    """
    out = np.full(reason.shape, -1, dtype=np.int64)
    for k, bit in reversed(list(enumerate(REASON_BITS.values()))):
        out[(reason & bit) != 0] = k
    return out


def workspace_data(design: Design | None = None, *, step: float = 0.5) -> Data:
    """The data of Fig. 11: the reason code of every node of the design's grid.

    The grid is :func:`planar2t.design_grid`: x_P ∈ [0, L1] at 0.5 mm plus multiples of the
    step (half-integers at 1 mm, as the paper's grid), 0 ≤ y_P ≤ min(L2, L4); it is searched by
    :func:`planar2t.workspace`.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    step : float
        The grid step, mm.

    Returns
    -------
    dict of str to ndarray, each of shape (M,)
        One entry per node (M nodes, x_P fastest): ``x_P``, ``y_P`` (mm), ``reason`` (uint32 bit
        mask of the failed constraints, 0 in the workspace) and ``main_reason`` (int64, index
        into :data:`planar2t.REASON_BITS`, −1 in the workspace; :func:`main_reason`).

    Raises
    ------
    ValueError
        When ``step`` is not a positive number of mm.
    TypeError
        When ``design`` is not a :class:`planar2t.Design` or None.

    Examples
    --------
    >>> data = workspace_data(step=5.0)
    >>> list(data), data["x_P"].shape
    (['x_P', 'y_P', 'reason', 'main_reason'], (819,))
    >>> int((data["reason"] == 0).sum())  # workspace nodes on the 5 mm grid
    51
    """
    d = _design(design)
    w = workspace(d, design_grid(d, step=step), indices=False)
    X, Y = np.meshgrid(w.x, w.y)
    return {
        "x_P": X.ravel(),
        "y_P": Y.ravel(),
        "reason": w.reason.ravel(),
        "main_reason": main_reason(w.reason).ravel(),
    }


def _as_map(data: Data, key: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Long-format columns x_P, y_P, key back to (x, y, map (ny, nx))."""
    x, y = np.unique(data["x_P"]), np.unique(data["y_P"])
    return x, y, np.asarray(data[key]).reshape(y.size, x.size)


#: One colour per constraint of :data:`planar2t.REASON_BITS`, none of them green (green is the
#: workspace), neighbours in the bit order far apart in hue.
_REASON_COLOURS = [
    "#bdbdbd",  # reach_A
    "#8c8c8c",  # reach_B
    "#fdae6b",  # stroke_A
    "#e6550d",  # stroke_B
    "#6baed6",  # theta1
    "#08519c",  # theta2
    "#c51b7d",  # base_collision
    "#756bb1",  # order
    "#de2d26",  # interference
    "#3f3f3f",  # no_assembly
]
WORKSPACE_GREEN = "#1b7837"
#: Categories with fewer nodes than this share of the view get markers on top, to be seen.
_THIN = 0.015


def _workspace_box(x: np.ndarray, y: np.ndarray, inside: np.ndarray, pad: float
                   ) -> tuple[float, float, float, float]:
    """The workspace's bounding box grown by ``pad`` mm, clipped to the grid; the whole grid
    when the workspace is empty."""
    if not inside.any():
        return float(x[0]), float(x[-1]), float(y[0]), float(y[-1])
    jj, ii = np.nonzero(inside)
    return (max(float(x[ii.min()]) - pad, float(x[0])), min(float(x[ii.max()]) + pad, float(x[-1])),
            max(float(y[jj.min()]) - pad, float(y[0])), min(float(y[jj.max()]) + pad, float(y[-1])))


def fig_workspace(
    design: Design | None = None, *, step: float = 0.5, data: Data | None = None,
    pad: float = 15.0,
) -> Figure:
    """Fig. 11: the reachable workspace in the XOY plane, by grid search.

    Infeasible nodes are coloured by their main failing constraint (:func:`main_reason`), with
    a legend (node counts) and the workspace's area (nodes × step², mm²). The view is the
    workspace grown by ``pad`` mm; the paper's cap y_P = 95 mm (ERRATA 8) when in view and,
    when the workspace found is mirror-symmetric, its axis (the paper's x_P = 97.5 mm on the
    prototype) are marked.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    step : float
        The grid step, mm. With ``data`` it must be that data's step: it sizes the cells and
        the area.
    data : dict of str to ndarray, optional
        The columns of :func:`workspace_data` to draw; None computes them for ``design`` and
        ``step``.
    pad : float
        The margin shown around the workspace, mm.

    Returns
    -------
    matplotlib.figure.Figure
        One axes (x_P, y_P in mm), the legend below it; on its own Agg canvas (no pyplot).

    Raises
    ------
    ValueError
        When ``step`` is not a positive number of mm (and ``data`` is None).

    Examples
    --------
    >>> fig = fig_workspace(step=5.0)
    >>> len(fig.axes), fig.axes[0].get_title().startswith("Reachable workspace (Fig. 11)")
    (1, True)
    """
    d = _design(design)
    data = data if data is not None else workspace_data(d, step=step)
    x, y, main = _as_map(data, "main_reason")
    names = list(REASON_BITS)
    present = sorted(set(np.unique(main).tolist()) - {-1})
    # Category 0 is the workspace, then one colour per failing constraint present.
    cat = np.zeros(main.shape, dtype=np.int64)
    for n, k in enumerate(present, start=1):
        cat[main == k] = n
    colours = [WORKSPACE_GREEN] + [_REASON_COLOURS[k % len(_REASON_COLOURS)] for k in present]
    cmap = ListedColormap(colours)
    norm = BoundaryNorm(np.arange(len(colours) + 1) - 0.5, len(colours))
    fig = new_figure((9.0, 5.0))
    ax = fig.add_subplot()
    h = step / 2
    ax.imshow(
        cat,
        origin="lower",
        extent=(x[0] - h, x[-1] + h, y[0] - h, y[-1] + h),
        cmap=cmap,
        norm=norm,
        interpolation="nearest",
        aspect="equal",
    )
    inside = main == -1
    x0, x1, y0, y1 = _workspace_box(x, y, inside, pad)
    poses = int(np.count_nonzero(inside))
    handles: list[Any] = [
        Patch(color=colours[0], label=f"workspace ({poses} nodes, {poses * step * step:.0f} mm²)")
    ]
    view = (x >= x0)[None, :] & (x <= x1)[None, :] & (y >= y0)[:, None] & (y <= y1)[:, None]
    for c, k in zip(colours[1:], present):
        sel = main == k
        count = int(np.count_nonzero(sel))
        label = f"fails {names[k]} ({count} nodes)"
        if 0 < np.count_nonzero(sel & view) < _THIN * np.count_nonzero(view):
            jj, ii = np.nonzero(sel & view)
            ax.scatter(x[ii], y[jj], s=6, marker="s", color=c, edgecolors="black",
                       linewidths=0.3, zorder=3)
            label += ", marked ▪"
        handles.append(Patch(color=c, label=label))
    if y0 <= PAPER_Y_MAX <= y1:
        ax.axhline(PAPER_Y_MAX, color="black", ls="--", lw=1.0)
        handles.append(Line2D([], [], color="black", ls="--",
                              label=f"y_P = {PAPER_Y_MAX:g} mm: the paper's cap (ERRATA 8)"))
    # The axis is drawn where the workspace found is symmetric: about the grid's middle.
    if inside.any() and np.array_equal(inside, inside[:, ::-1]):
        axis = float(x[0] + x[-1]) / 2
        ax.axvline(axis, color="white", ls="-.", lw=1.0)
        label = f"symmetry axis x_P = {axis:g} mm"
        if _is_paper(d):
            label += " (paper: 97.5)"
        handles.append(Line2D([], [], color="0.3", ls="-.", label=label))
    ax.set_xlim(x0 - h, x1 + h)
    ax.set_ylim(y0 - h, y1 + h)
    fig.legend(handles=handles, loc="outside lower center", fontsize=8, ncol=2)
    ax.set_xlabel("x_P (mm, model frame)")
    ax.set_ylabel("y_P (mm, model frame)")
    ax.set_title(f"Reachable workspace (Fig. 11): grid step {step:g} mm, shown ± {pad:g} mm "
                 "around it", fontsize=10)
    return fig


# ---------------------------------------------------------------------------------------------
# Fig. 12: LCI (eqs. 23–25), independent of x_P.


def lci_vs_y_data(design: Design | None = None, *, y: Sequence[float] | None = None) -> Data:
    """The data of Fig. 12(a): LCI (eq. 24) against y_P at the design's L2 and L4.

    LCI does not depend on x_P (eqs. 23–25), so it comes from :func:`planar2t.lci_closed_form`.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    y : sequence of float, optional
        The heights y_P, mm; None for :func:`heights` (67…95 mm for the prototype).

    Returns
    -------
    dict of str to ndarray, each of shape (n,)
        ``y_P`` (mm) and ``LCI`` (dimensionless).

    Raises
    ------
    ValueError
        When a height is outside 0 < |y_P| < min(L2, L4), or (``y`` None) the design has no
        workspace.

    Examples
    --------
    >>> lci_vs_y_data(y=[71.0, 95.0])["LCI"].round(4).tolist()  # the paper's min and max
    [2.0001, 3.3711]
    """
    d = _design(design)
    ys = np.asarray(y, dtype=float) if y is not None else heights(d)
    return {"y_P": ys, "LCI": np.array([lci_closed_form(d.L2, d.L4, v) for v in ys])}


def _sweep(d: Design, L2: float) -> Design:
    # The paper's sweep keeps L2 = L4 (eq. 25); an asymmetric design sweeps L2 alone (eq. 24).
    return d.replace(L2=L2, L4=L2) if d.L2 == d.L4 else d.replace(L2=L2)


def lci_vs_l2_data(
    design: Design | None = None, *, y_P: float = PAPER_Y_MAX, L2: Sequence[float] | None = None
) -> Data:
    """The data of Fig. 12(b): LCI against L2 at a fixed height.

    For a symmetric design (L2 = L4) L4 follows L2 (eq. 25, the paper's case); otherwise L4
    stays at the design's value (eq. 24).

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    y_P : float
        The height, mm (default 95, as in the paper).
    L2 : sequence of float, optional
        The rod lengths L2, mm; None for :data:`PAPER_L2` (100, 101, …, 120 mm).

    Returns
    -------
    dict of str to ndarray, each of shape (n,)
        ``L2``, ``L4`` (mm) and ``LCI`` (dimensionless).

    Raises
    ------
    ValueError
        When ``y_P`` is outside 0 < |y_P| < min(L2, L4) for a length of the sweep.

    Examples
    --------
    >>> lci_vs_l2_data(L2=[100.0, 120.0])["LCI"].round(4).tolist()  # the paper's range
    [3.3711, 2.0675]
    """
    d = _design(design)
    ls = np.asarray(L2, dtype=float) if L2 is not None else PAPER_L2
    dd = [_sweep(d, v) for v in ls]
    return {
        "L2": ls,
        "L4": np.array([e.L4 for e in dd]),
        "LCI": np.array([lci_closed_form(e.L2, e.L4, y_P) for e in dd]),
    }


def lci_surface_data(
    design: Design | None = None,
    *,
    y: Sequence[float] | None = None,
    L2: Sequence[float] | None = None,
) -> Data:
    """The data of Fig. 12(c): LCI over (y_P, L2), in long format.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    y : sequence of float, optional
        The heights y_P, mm; None for :func:`heights`.
    L2 : sequence of float, optional
        The rod lengths L2, mm; None for :data:`PAPER_L2` (100…120 mm). L4 follows L2 for a
        symmetric design, as in :func:`lci_vs_l2_data`.

    Returns
    -------
    dict of str to ndarray, each of shape (n_L2 · n_y,)
        ``y_P``, ``L2``, ``L4`` (mm) and ``LCI`` (dimensionless), y_P varying fastest.

    Raises
    ------
    ValueError
        When a height is outside 0 < |y_P| < min(L2, L4) for a length of the sweep, or (``y``
        None) the design has no workspace.

    Examples
    --------
    >>> data = lci_surface_data(y=[71.0, 95.0], L2=[100.0, 120.0])
    >>> data["y_P"].tolist(), data["L2"].tolist()
    ([71.0, 95.0, 71.0, 95.0], [100.0, 100.0, 120.0, 120.0])
    >>> data["LCI"].round(4).tolist()
    [2.0001, 3.3711, 2.0965, 2.0675]
    """
    d = _design(design)
    ys = np.asarray(y, dtype=float) if y is not None else heights(d)
    ls = np.asarray(L2, dtype=float) if L2 is not None else PAPER_L2
    rows: list[tuple[float, float, float, float]] = []
    for v in ls:
        e = _sweep(d, v)
        rows += [(u, e.L2, e.L4, lci_closed_form(e.L2, e.L4, u)) for u in ys]
    a = np.array(rows)
    return {"y_P": a[:, 0], "L2": a[:, 1], "L4": a[:, 2], "LCI": a[:, 3]}


def _mark_extremes(ax: Any, x: np.ndarray, v: np.ndarray, xunit: str) -> None:
    """Marks the minimum and maximum with labels placed towards the axes' interior (left of a
    point in the right half, right of it otherwise; above a minimum, below a maximum)."""
    mid = (float(x.min()) + float(x.max())) / 2
    for k, label, dy in [(int(np.argmin(v)), "min", 14), (int(np.argmax(v)), "max", -16)]:
        right = float(x[k]) <= mid
        ax.plot(x[k], v[k], "o", color="C3", ms=6, zorder=3)
        ax.annotate(
            f"{label} {v[k]:.4f} at {x[k]:g} {xunit}",
            (x[k], v[k]),
            textcoords="offset points",
            xytext=(8 if right else -8, dy),
            ha="left" if right else "right",
            fontsize=8,
            color="C3",
            bbox={"facecolor": "white", "edgecolor": "none", "pad": 1, "alpha": 0.8},
        )
    lo, hi = float(v.min()), float(v.max())
    ax.set_ylim(lo - 0.12 * (hi - lo), hi + 0.12 * (hi - lo))


def fig_lci_vs_y(design: Design | None = None, *, data: Data | None = None) -> Figure:
    """Fig. 12(a): LCI against y_P, its minimum and maximum marked.

    On the prototype the paper's values are drawn too: min 2.0001, max 3.3711, rising after
    y_P = 71 mm (Sec. IV-C).

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    data : dict of str to ndarray, optional
        The columns ``y_P`` (mm) and ``LCI`` of :func:`lci_vs_y_data` for this design; None
        computes them.

    Returns
    -------
    matplotlib.figure.Figure
        One axes (y_P in mm, LCI), the legend below it; on its own Agg canvas (no pyplot).

    Raises
    ------
    ValueError
        When ``data`` is None and the design has no workspace.

    Examples
    --------
    >>> fig = fig_lci_vs_y()
    >>> len(fig.axes), fig.axes[0].get_title()
    (1, 'LCI against y_P (Fig. 12(a))')
    """
    d = _design(design)
    data = data if data is not None else lci_vs_y_data(d)
    fig = new_figure((6.4, 4.6))
    ax = fig.add_subplot()
    ax.plot(
        data["y_P"], data["LCI"], "-o", ms=3, label=f"planar2t, L2 = {d.L2:g} mm, L4 = {d.L4:g} mm"
    )
    _mark_extremes(ax, data["y_P"], data["LCI"], "mm")
    if _is_paper(d):
        for key in ("LCI_min", "LCI_max"):
            ax.axhline(PAPER_VALUES[key], color="0.5", ls=":", lw=1)
        ax.axvline(PAPER_VALUES["LCI_min_y"], color="0.5", ls=":", lw=1)
        ax.plot(
            [],
            [],
            color="0.5",
            ls=":",
            label="paper: min 2.0001, max 3.3711 (rises after y_P = 71 mm)",
        )
    ax.set_xlabel("y_P (mm)")
    ax.set_ylabel(f"LCI {DIMENSIONLESS}")
    ax.set_title("LCI against y_P (Fig. 12(a))")
    fig.legend(fontsize=8, loc="outside lower center")
    return fig


def fig_lci_vs_l2(
    design: Design | None = None, *, y_P: float = PAPER_Y_MAX, data: Data | None = None
) -> Figure:
    """Fig. 12(b): LCI against L2 at a fixed height, its minimum and maximum marked.

    On the prototype at y_P = 95 mm the paper's range 2.0675 – 3.3711 (Sec. IV-C) is drawn too.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    y_P : float
        The height, mm (default 95, as in the paper); with ``data`` it must be that data's.
    data : dict of str to ndarray, optional
        The columns ``L2`` (mm) and ``LCI`` of :func:`lci_vs_l2_data`; None computes them.

    Returns
    -------
    matplotlib.figure.Figure
        One axes (L2 in mm, LCI), the legend below it; on its own Agg canvas (no pyplot).

    Raises
    ------
    ValueError
        When ``data`` is None and ``y_P`` is outside 0 < |y_P| < min(L2, L4) for a length of
        the sweep.

    Examples
    --------
    >>> fig = fig_lci_vs_l2()
    >>> len(fig.axes), fig.axes[0].get_title()
    (1, 'LCI against L2 (Fig. 12(b))')
    """
    d = _design(design)
    data = data if data is not None else lci_vs_l2_data(d, y_P=y_P)
    fig = new_figure((6.4, 4.6))
    ax = fig.add_subplot()
    follows = "L4 = L2" if d.L2 == d.L4 else f"L4 = {d.L4:g} mm"
    ax.plot(data["L2"], data["LCI"], "-o", ms=3, label=f"planar2t, y_P = {y_P:g} mm, {follows}")
    _mark_extremes(ax, data["L2"], data["LCI"], "mm")
    if _is_paper(d) and y_P == PAPER_Y_MAX:
        lo, hi = PAPER_VALUES["LCI_L2_range"]
        for v in (lo, hi):
            ax.axhline(v, color="0.5", ls=":", lw=1)
        ax.plot([], [], color="0.5", ls=":", label=f"paper: {lo} – {hi}")
    ax.set_xlabel("L2 (mm)")
    ax.set_ylabel(f"LCI {DIMENSIONLESS}")
    ax.set_title("LCI against L2 (Fig. 12(b))")
    fig.legend(fontsize=8, loc="outside lower center")
    return fig


def fig_lci_surface(design: Design | None = None, *, data: Data | None = None) -> Figure:
    """Fig. 12(c): LCI over (y_P, L2) as a heat map with contours, not the paper's 3-D surface.

    The colour levels are the deciles of the map; its minimum and maximum are red dots, and on
    the prototype the title gives the paper's range [2, 3.3711] beside planar2t's.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    data : dict of str to ndarray, optional
        The long-format columns ``y_P``, ``L2`` (mm) and ``LCI`` of :func:`lci_surface_data`
        (every y_P for every L2, y_P fastest); None computes them.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the map (y_P, L2 in mm) and its colour bar; on its own Agg canvas.

    Raises
    ------
    ValueError
        When ``data`` is None and the design has no workspace.

    Examples
    --------
    >>> fig = fig_lci_surface()
    >>> len(fig.axes), fig.axes[0].get_title().startswith("LCI over y_P and L2 (Fig. 12(c))")
    (2, True)
    """
    d = _design(design)
    data = data if data is not None else lci_surface_data(d)
    ys, ls = np.unique(data["y_P"]), np.unique(data["L2"])
    v = np.asarray(data["LCI"]).reshape(ls.size, ys.size)
    fig = new_figure((6.6, 4.8))
    ax = fig.add_subplot()
    # LCI climbs steeply only near the top of the workspace: quantile levels give every colour
    # band a share of the map instead of one dark tone over most of it.
    levels = np.unique(np.round(np.quantile(v, np.linspace(0.0, 1.0, 11)), 4))
    levels[0], levels[-1] = min(levels[0], v.min()), max(levels[-1], v.max())
    mesh = ax.contourf(ys, ls, v, levels=levels, cmap="viridis",
                       norm=BoundaryNorm(levels, ncolors=256))
    cs = ax.contour(ys, ls, v, levels=levels[1:-1], colors="white", linewidths=0.5)
    ax.clabel(cs, fontsize=7, fmt="%.3f")
    fig.colorbar(mesh, ax=ax, label=f"LCI {DIMENSIONLESS} (levels at deciles)")
    for flat in (np.argmin(v), np.argmax(v)):
        i, j = np.unravel_index(flat, v.shape)
        ax.plot(ys[j], ls[i], "o", color="C3", ms=7, mec="white", clip_on=False, zorder=4)
    note = f"planar2t: LCI in [{v.min():.4f}, {v.max():.4f}] (red dots)"
    if _is_paper(d):
        note += "; paper: [2, 3.3711]"
    ax.set_xlabel("y_P (mm)")
    ax.set_ylabel("L2 (mm)" if d.L2 != d.L4 else "L2 = L4 (mm)")
    ax.set_title(f"LCI over y_P and L2 (Fig. 12(c))\n{note}", fontsize=10)
    return fig


# ---------------------------------------------------------------------------------------------
# Fig. 13: error indices (eqs. 31–34, ERRATA 4–6), independent of x_P.


def error_profile_data(design: Design | None = None, *, y: Sequence[float] | None = None) -> Data:
    """The data of Fig. 13: LECI, LEC, LEP and LER of both DOFs against y_P (eqs. 31–34).

    The indices do not depend on x_P (the 2-PPa translates rigidly with it), so they are
    evaluated at x_P = L1/2 by :func:`planar2t.error_indices`.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    y : sequence of float, optional
        The heights y_P, mm; None for :func:`heights`.

    Returns
    -------
    dict of str to ndarray, each of shape (n,)
        ``y_P`` (mm), then ``LECI``, ``LEC_Tx``, ``LEC_Ty``, ``LEP_Tx``, ``LEP_Ty``,
        ``LER_TxTy`` and ``LER_TyTx`` (dimensionless).

    Raises
    ------
    ValueError
        :class:`planar2t.UnreachableError` when a limb cannot reach a height; ValueError when
        (``y`` None) the design has no workspace.

    Examples
    --------
    >>> data = error_profile_data(y=[77.0])
    >>> round(float(data["LEC_Tx"][0]), 4), round(float(data["LEC_Ty"][0]), 4)
    (1.4927, 1.4888)
    """
    d = _design(design)
    ys = np.asarray(y, dtype=float) if y is not None else heights(d)
    e = [error_indices(d, d.L1 / 2, v) for v in ys]
    return {
        "y_P": ys,
        "LECI": np.array([k.LECI for k in e]),
        "LEC_Tx": np.array([k.LEC_Tx for k in e]),
        "LEC_Ty": np.array([k.LEC_Ty for k in e]),
        "LEP_Tx": np.array([k.LEP_Tx for k in e]),
        "LEP_Ty": np.array([k.LEP_Ty for k in e]),
        "LER_TxTy": np.array([k.LER_TxTy for k in e]),
        "LER_TyTx": np.array([k.LER_TyTx for k in e]),
    }


def leci_data(design: Design | None = None, *, y: Sequence[float] | None = None) -> Data:
    """The data of Fig. 13(a): LECI (eq. 31) against y_P.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    y : sequence of float, optional
        The heights y_P, mm; None for :func:`heights`.

    Returns
    -------
    dict of str to ndarray, each of shape (n,)
        ``y_P`` (mm) and ``LECI`` (dimensionless).

    Raises
    ------
    ValueError
        As :func:`error_profile_data`.

    Examples
    --------
    >>> data = leci_data()
    >>> float(data["y_P"][data["LECI"].argmin()])  # the paper's best height (Sec. IV-D)
    77.0
    """
    p = error_profile_data(design, y=y)
    return {"y_P": p["y_P"], "LECI": p["LECI"]}


def fig_leci(
    design: Design | None = None, *, data: Data | None = None, step: float = 1.0
) -> Figure:
    """Fig. 13(a): LECI over the workspace (left) and against y_P (right), the best height marked.

    The map is :func:`planar2t.workspace` on :func:`planar2t.design_grid` with ``step``, capped
    at y_P = 95 mm (ERRATA 8); the best height (least LECI) of ``data`` is a red line on it. On
    the prototype the paper's best y_P = 77 mm (Sec. IV-D) is marked too.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    data : dict of str to ndarray, optional
        The columns ``y_P`` (mm) and ``LECI`` of :func:`leci_data`; None computes them.
    step : float
        The grid step of the map, mm.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes: the map (x_P, y_P in mm), the profile (y_P in mm, LECI) and the map's
        colour bar (absent when the workspace is empty); on its own Agg canvas.

    Raises
    ------
    ValueError
        When ``step`` is not a positive number of mm, or as :func:`leci_data` when ``data`` is
        None.

    Examples
    --------
    >>> fig = fig_leci(step=5.0)
    >>> len(fig.axes), fig.axes[1].get_title()
    (3, 'LECI against y_P')
    """
    d = _design(design)
    data = data if data is not None else leci_data(d)
    w = workspace(d, design_grid(d, step=step, y_max=PAPER_Y_MAX), indices=True)
    fig = new_figure((11.0, 4.6))
    ax0, ax1 = fig.subplots(1, 2, width_ratios=[1.6, 1.0])
    y, v = data["y_P"], data["LECI"]
    k = int(np.argmin(v))
    rows = np.nonzero(w.mask.any(axis=1))[0]
    cols = np.nonzero(w.mask.any(axis=0))[0]
    if w.mask.any():
        sl = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
        # viridis: the largest LECI (the top row) is light, not a black band like a border.
        mesh = ax0.pcolormesh(w.x[sl[1]], w.y[sl[0]], w.maps["LECI"][sl], shading="nearest",
                              cmap="viridis", rasterized=True)
        fig.colorbar(mesh, ax=ax0, location="bottom", shrink=0.8, label=f"LECI {DIMENSIONLESS}")
    ax0.axhline(y[k], color="C3", lw=1.2, label=f"planar2t best: y_P = {y[k]:g} mm")
    if _is_paper(d) and cols.size:
        # A line would hide under ours (both at 77 mm): the paper's height is an arrow head
        # on the map's left edge.
        ax0.plot([float(w.x[cols[0]]) - 1.5 * step], [PAPER_VALUES["LECI_best_y"]], ">",
                 color="white", mec="black", ms=8, clip_on=False, ls="none",
                 label="paper: best at y_P = 77 mm")
    ax0.legend(fontsize=7, loc="upper left", framealpha=0.9)
    ax0.set_aspect("equal")
    ax0.set_xlabel("x_P (mm, model frame)")
    ax0.set_ylabel("y_P (mm, model frame)")
    ax0.set_title(f"LECI over the workspace (Fig. 13(a)), {step:g} mm grid, y_P ≤ "
                  f"{PAPER_Y_MAX:g} mm", fontsize=10)
    ax1.plot(y, v, "-o", ms=3, label="planar2t")
    ax1.plot(y[k], v[k], "o", color="C3", ms=6, label=f"best: {v[k]:.5f} at y_P = {y[k]:g} mm")
    if _is_paper(d):
        ax1.axvline(
            PAPER_VALUES["LECI_best_y"], color="0.5", ls=":", label="paper: best at y_P = 77 mm"
        )
    ax1.set_xlabel("y_P (mm)")
    ax1.set_ylabel(f"LECI {DIMENSIONLESS}")
    ax1.set_title("LECI against y_P", fontsize=10)
    ax1.legend(fontsize=8, loc="upper center")
    return fig


def fig_error_indices(
    design: Design | None = None, *, dof: str = "Tx", data: Data | None = None
) -> Figure:
    """Fig. 13(b) or 13(c): LEC, LEP and LER of one DOF against y_P, with their global means.

    The global means GEC, GEP, GER (eqs. 35–37) are planar2t's
    (:func:`planar2t.global_indices` on a 1 mm :func:`planar2t.design_grid` capped at
    y_P = 95 mm), dashed; on the prototype the paper's printed values (1.8565 / 0.8336 / 1.7093
    for Tx, 1.1585 / 0.5305 / 0.6606 for Ty) are diamonds at the right edge.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    dof : {"Tx", "Ty"}
        The DOF: "Tx" draws Fig. 13(b) (LER Tx/Ty), "Ty" Fig. 13(c) (LER Ty/Tx).
    data : dict of str to ndarray, optional
        The columns of :func:`error_profile_data` (``y_P`` in mm and the indices); None
        computes them.

    Returns
    -------
    matplotlib.figure.Figure
        One axes (y_P in mm, the indices), the legend below it; on its own Agg canvas.

    Raises
    ------
    ValueError
        When ``dof`` is neither "Tx" nor "Ty", or as :func:`error_profile_data` when ``data``
        is None.

    Examples
    --------
    >>> fig = fig_error_indices(dof="Ty")
    >>> len(fig.axes), fig.axes[0].get_title().splitlines()[0]
    (1, 'Error indices along Ty (Fig. 13(c))')
    """
    if dof not in ("Tx", "Ty"):
        raise ValueError(f"dof = {dof!r}: must be 'Tx' or 'Ty'")
    d = _design(design)
    data = data if data is not None else error_profile_data(d)
    other = "Ty" if dof == "Tx" else "Tx"
    ratio = f"{dof}{other}"
    g = global_indices(d, design_grid(d, step=1.0, y_max=PAPER_Y_MAX))
    fig = new_figure((6.6, 5.2))
    ax = fig.add_subplot()
    y = data["y_P"]
    series = [
        (names.label(f"{local}_{suffix}"), data[f"{local}_{suffix}"], f"G{local[1:]}_{suffix}")
        for local, suffix in (("LEC", dof), ("LEP", dof), ("LER", ratio))
    ]
    paper = _is_paper(d)
    right = float(y[-1]) + 0.04 * float(y[-1] - y[0])
    for n, (name, v, key) in enumerate(series):
        mean = getattr(g, key)
        ax.plot(y, v, "-o", ms=3, color=f"C{n}", label=f"{name}; {names.label(key)} = {mean:.4f}")
        ax.axhline(mean, color=f"C{n}", ls="--", lw=0.9)
        if paper:
            # Ours and the paper's agree to the printed digits, so lines would lie on one
            # another: the paper's value is a diamond at the right edge instead.
            pv = printed(key).value
            ax.plot([right], [pv], "D", color=f"C{n}", mec="black", ms=7, clip_on=False,
                    label=f"paper {names.label(key)} = {printed(key).text}", zorder=4)
    ax.set_xlim(float(y[0]) - 0.5, right + 0.8)
    ax.set_xlabel("y_P (mm)")
    ax.set_ylabel(f"LEC, LEP, LER {DIMENSIONLESS}")
    sub = "b" if dof == "Tx" else "c"
    how = "dashed: planar2t's global means" + ("; ◆ at the right: the paper's" if paper else "")
    ax.set_title(f"Error indices along {dof} (Fig. 13({sub}))\n{how}", fontsize=10)
    fig.legend(fontsize=7, ncol=3, loc="outside lower center")
    return fig


# ---------------------------------------------------------------------------------------------
# Singularity margin.


def margin_data(design: Design | None = None, *, step: float = 0.5) -> Data:
    """The data of the singularity-margin map: the margin and the workspace on every node.

    The margin is that of :func:`planar2t.singularity` (Sec. IV-A, Fig. 9; 0 at a singularity).
    It depends on y_P only (the angles do), so it is evaluated once per row, at x_P = L1/2, and
    spread along it.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    step : float
        The step of :func:`planar2t.design_grid`, mm.

    Returns
    -------
    dict of str to ndarray, each of shape (M,)
        One entry per node (M nodes, x_P fastest): ``x_P``, ``y_P`` (mm), ``margin``
        (dimensionless; NaN outside 0 < y_P ≤ min(L2, L4), i.e. on the row y_P = 0) and
        ``workspace`` (int8, 1 on workspace nodes, else 0).

    Raises
    ------
    ValueError
        When ``step`` is not a positive number of mm.

    Examples
    --------
    >>> data = margin_data(step=5.0)
    >>> data["margin"].shape, int(data["workspace"].sum())
    ((819,), 51)
    """
    d = _design(design)
    w = workspace(d, design_grid(d, step=step), indices=True)
    top = min(d.L2, d.L4)
    row = np.array([singularity(d, d.L1 / 2, v).margin if 0 < v <= top else np.nan for v in w.y])
    m = np.broadcast_to(row[:, None], w.mask.shape)
    X, Y = np.meshgrid(w.x, w.y)
    return {
        "x_P": X.ravel(),
        "y_P": Y.ravel(),
        "margin": m.ravel().copy(),
        "workspace": w.mask.ravel().astype(np.int8),
    }


def fig_singularity_margin(
    design: Design | None = None, *, step: float = 0.5, data: Data | None = None
) -> Figure:
    """The singularity margin as a heat map over the reachable region, the workspace outlined.

    It shows that the workspace keeps away from every singularity of Fig. 9 (Sec. IV-A): the
    legend gives the margin's range inside the workspace.

    Parameters
    ----------
    design : Design, optional
        The design; None for the paper's prototype.
    step : float
        The grid step, mm (used when ``data`` is None).
    data : dict of str to ndarray, optional
        The columns of :func:`margin_data`; None computes them for ``design`` and ``step``.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the map (x_P, y_P in mm) and its colour bar; on its own Agg canvas.

    Raises
    ------
    ValueError
        When ``data`` is None and ``step`` is not a positive number of mm.

    Examples
    --------
    >>> fig = fig_singularity_margin(step=5.0)
    >>> len(fig.axes), fig.axes[0].get_title().startswith("Singularity margin")
    (2, True)
    """
    d = _design(design)
    data = data if data is not None else margin_data(d, step=step)
    x, y, m = _as_map(data, "margin")
    inside = np.asarray(data["workspace"]).reshape(m.shape)
    fig = new_figure((8.0, 5.2))
    ax = fig.add_subplot()
    # Rasterized: as vectors the 0.5 mm mesh would be some 10⁵ rectangles in an SVG.
    mesh = ax.pcolormesh(x, y, m, shading="nearest", cmap="cividis", vmin=0.0, rasterized=True)
    fig.colorbar(mesh, ax=ax, location="bottom", shrink=0.7,
                 label=f"singularity margin {DIMENSIONLESS}: min(|cos θ|, |sin θ|, "
                       "|η₁ − η₂|/(L2 + L4)), 0 at a singularity")
    if inside.any():
        ax.contour(x, y, inside.astype(float), levels=[0.5], colors="red", linewidths=1.2)
        ws = m[inside.astype(bool)]
        ax.plot(
            [],
            [],
            color="red",
            label=f"workspace outline; margin there {ws.min():.3f} – {ws.max():.3f}",
        )
        ax.legend(loc="lower right", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x_P (mm, model frame)")
    ax.set_ylabel("y_P (mm, model frame)")
    ax.set_title("Singularity margin over the reachable region (Sec. IV-A), dimensionless")
    return fig


# ---------------------------------------------------------------------------------------------
# All figures.

#: Every figure by name: (figure function, data function); both take the design first.
FIGURES: dict[str, tuple[Callable[..., Figure], Callable[..., Data]]] = {
    "fig11_workspace": (fig_workspace, workspace_data),
    "fig12a_lci_y": (fig_lci_vs_y, lci_vs_y_data),
    "fig12b_lci_L2": (fig_lci_vs_l2, lci_vs_l2_data),
    "fig12c_lci_surface": (fig_lci_surface, lci_surface_data),
    "fig13a_leci": (fig_leci, leci_data),
    "fig13b_error_Tx": (
        lambda d=None, **kw: fig_error_indices(d, dof="Tx", **kw),
        error_profile_data,
    ),
    "fig13c_error_Ty": (
        lambda d=None, **kw: fig_error_indices(d, dof="Ty", **kw),
        error_profile_data,
    ),
    "singularity_margin": (fig_singularity_margin, margin_data),
}


def write_csv(data: Mapping[str, Any], path: str | Path) -> Path:
    """Writes a figure's data as CSV: a header row of the column names, then one row per entry.

    Parameters
    ----------
    data : mapping of str to array_like
        The columns (as the ``*_data`` functions return them), each flattened; all of one
        length.
    path : str or path-like
        The CSV file to write (replaced if it exists).

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError
        When the columns differ in length.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> out = write_csv(lci_vs_y_data(y=[71.0, 95.0]), pathlib.Path(tempfile.mkdtemp()) / "a.csv")
    >>> out.read_text().splitlines()[0]
    'y_P,LCI'
    """
    cols = {k: np.asarray(v).ravel() for k, v in data.items()}
    n = {v.size for v in cols.values()}
    if len(n) != 1:
        raise ValueError(f"columns of unequal length: { {k: v.size for k, v in cols.items()} }")
    p = Path(path)
    with p.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        w.writerows(zip(*(v.tolist() for v in cols.values())))
    return p


def save_all(
    out: str | Path,
    design: Design | None = None,
    *,
    csv: bool = False,
    dpi: int = 120,
    formats: Sequence[str] = ("png",),
) -> list[Path]:
    """Writes every figure of :data:`FIGURES` (Figs. 11, 12 a–c, 13 a–c, the singularity margin).

    Parameters
    ----------
    out : str or path-like
        A folder (created if missing: each figure as ``<name>.<format>`` for each of
        ``formats``) or a file-name pattern holding ``{name}``, whose suffix gives the one
        format (``"figures/{name}.svg"``; ``formats`` is then ignored).
    design : Design, optional
        The design; None for the paper's prototype.
    csv : bool
        Also write each figure's data beside it as ``<name>.csv`` (:func:`write_csv`).
    dpi : int
        The resolution of raster formats, dots per inch.
    formats : sequence of str
        The formats for a folder, each "png", "svg" or "pdf".

    Returns
    -------
    list of pathlib.Path
        The files written: the figures (each in every format, in :data:`FIGURES` order), then
        the CSVs.

    Raises
    ------
    ValueError
        When a format is unknown, ``formats`` is empty, or the pattern's suffix is not
        .png, .svg or .pdf.

    Examples
    --------
    >>> import tempfile
    >>> paths = save_all(tempfile.mkdtemp() + "/{name}.png", dpi=20)
    >>> len(paths), paths[0].name
    (8, 'fig11_workspace.png')
    >>> save_all(tempfile.mkdtemp(), formats=("gif",))
    Traceback (most recent call last):
    ...
    ValueError: formats = ['gif']: each one of png, svg, pdf
    """
    pattern = str(out)
    if "{name}" in pattern:
        fmts = [figure_format(pattern)]
        folder = Path(pattern.format(name="x")).parent
    else:
        fmts = list(formats)
        bad = [f for f in fmts if f not in FIGURE_FORMATS]
        if bad or not fmts:
            raise ValueError(f"formats = {fmts!r}: each one of {', '.join(FIGURE_FORMATS)}")
        folder = Path(out)
        pattern = str(folder / ("{name}." + fmts[0]))
    d = _design(design)
    folder.mkdir(parents=True, exist_ok=True)
    figures, csvs = [], []
    for name, (fig_fn, data_fn) in FIGURES.items():
        data = data_fn(d)
        fig = fig_fn(d, data=data)
        figures += save_figure(fig, pattern.format(name=name), dpi=dpi, also=fmts[1:])
        if csv:
            csvs.append(write_csv(data, folder / f"{name}.csv"))
    return figures + csvs
