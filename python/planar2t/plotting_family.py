"""Figures of the family comparison (:mod:`planar2t.family`): the workspaces side by side,
coloured by LCI, the comparison's indices as bars, one panel per index, and the optimiser's
Pareto fronts (:mod:`planar2t.optimise`). Figures are drawn on the Agg backend and returned
(nothing is shown).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

from ._mpl import new_figure
from .family import FamilyRow, Footprint
from .mechanism import SINGULARITY_MARGIN, workspace
from .optimise import OBJECTIVES, Front

#: The indices of :func:`fig_family_indices`: (label, how to read it off a row).
INDEX_PANELS: tuple[tuple[str, str], ...] = (
    ("workspace area / footprint", "area_per_footprint"),
    ("mean LCI (lower is better)", "mean_LCI"),
    ("GEC Tx (lower is better)", "GEC_Tx"),
    ("GEC Ty (lower is better)", "GEC_Ty"),
    (f"singularity-free fraction (margin >= {SINGULARITY_MARGIN})", "conditioned_fraction"),
)


def row_value(row: FamilyRow, key: str) -> float:
    """One index of a comparison row, by its key in :data:`INDEX_PANELS`.

    Parameters
    ----------
    row : FamilyRow
        A row of :func:`planar2t.family.compare` (or :func:`planar2t.family.analyse`).
    key : str
        ``"area_per_footprint"`` (the workspace area over the footprint rail × rod,
        dimensionless) or an attribute of the row's global indices
        (:class:`planar2t.mechanism.MechanismGlobalIndices`: ``"mean_LCI"``, ``"GEC_Tx"``, ...).

    Returns
    -------
    float
        The value; NaN for a mechanism without indices or without workspace.

    Raises
    ------
    AttributeError
        When ``key`` names no index (and the row has a workspace).

    Examples
    --------
    >>> import planar2t as p2t
    >>> from planar2t.family import analyse
    >>> from planar2t.mechanism import Mechanism
    >>> row = analyse(Mechanism.from_design(p2t.Design.paper()), "fig3", step=5.0)
    >>> round(row_value(row, "mean_LCI"), 4), row_value(row, "conditioned_fraction")
    (2.6636, 1.0)
    """
    gi = row.indices
    if gi is None or gi.poses == 0:
        return math.nan
    if key == "area_per_footprint":
        return row.area_per_footprint
    return float(getattr(gi, key))


def fig_family_workspaces(
    rows: Sequence[FamilyRow], footprint: Footprint | None = None, *, step: float = 2.0
) -> Figure:
    """The workspace of each analysed mechanism on the comparison's grid, coloured by LCI.

    One panel per row that has a mechanism (three panels to a line), on the footprint's grid
    (:meth:`planar2t.family.Footprint.grid`), coloured on [2, 10] with LCI clipped at 10; the
    rail is drawn from 0 to its length, each title gives the workspace area (mm²), and one
    colour bar serves all.

    Parameters
    ----------
    rows : sequence of FamilyRow
        The comparison's rows (:func:`planar2t.family.compare`); rows without a mechanism are
        left out.
    footprint : Footprint, optional
        The shared dimensions (mm, rad) whose grid is searched; None for the default
        :class:`planar2t.family.Footprint` (the prototype's).
    step : float
        The grid step, mm.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per mechanism shown (x_P, y_P in mm) and the colour bar's; no axes when no row
        has a mechanism. On its own Agg canvas (no pyplot).

    Raises
    ------
    ValueError
        When ``step`` is not a positive number of mm.

    Examples
    --------
    >>> import planar2t as p2t
    >>> from planar2t.family import analyse
    >>> from planar2t.mechanism import Mechanism
    >>> row = analyse(Mechanism.from_design(p2t.Design.paper()), "fig3", step=5.0)
    >>> fig = fig_family_workspaces([row], step=5.0)
    >>> len(fig.axes), fig.axes[0].get_title()
    (2, 'PPa-PPa: 1250 mm²')
    """
    fp = footprint or Footprint()
    shown = [r for r in rows if r.mechanism is not None]
    n = max(len(shown), 1)
    cols = min(3, n)
    nrows = math.ceil(n / cols)
    fig = new_figure(figsize=(4.2 * cols, 3.0 * nrows), layout="constrained")
    g = fp.grid(step)
    image = None
    for k, r in enumerate(shown):
        ax = fig.add_subplot(nrows, cols, k + 1)
        assert r.mechanism is not None
        w = workspace(r.mechanism, g)
        lci = np.where(w.mask, np.minimum(w.maps["LCI"], 10.0), np.nan)
        image = ax.imshow(
            lci,
            origin="lower",
            extent=(g.x[0], g.x[-1], g.y[0], g.y[-1]),
            vmin=2.0,
            vmax=10.0,
            cmap="viridis",
            aspect="equal",
        )
        ax.plot([0.0, fp.rail], [0.0, 0.0], color="k", lw=3)
        ax.set_title(f"{r.name}: {w.area_mm2:.0f} mm²", fontsize=9)
        ax.set_xlabel("x_P (mm)", fontsize=8)
        ax.set_ylabel("y_P (mm)", fontsize=8)
        ax.tick_params(labelsize=7)
    if image is not None:
        fig.colorbar(image, ax=fig.axes, label="LCI (clipped at 10)", shrink=0.8)
    return fig


def fig_family_indices(rows: Sequence[FamilyRow]) -> Figure:
    """The comparison's indices as horizontal bars, one panel per index of :data:`INDEX_PANELS`.

    Parameters
    ----------
    rows : sequence of FamilyRow
        The comparison's rows (:func:`planar2t.family.compare`); only those with a workspace are
        drawn, one bar each, named on the first panel.

    Returns
    -------
    matplotlib.figure.Figure
        Five axes, one per index (:func:`row_value`); on its own Agg canvas (no pyplot).

    Examples
    --------
    >>> import planar2t as p2t
    >>> from planar2t.family import analyse
    >>> from planar2t.mechanism import Mechanism
    >>> row = analyse(Mechanism.from_design(p2t.Design.paper()), "fig3", step=5.0)
    >>> fig = fig_family_indices([row])
    >>> [ax.get_title() for ax in fig.axes][:2]
    ['workspace area / footprint', 'mean LCI (lower is better)']
    """
    shown = [r for r in rows if r.indices is not None and r.indices.poses > 0]
    fig = new_figure(figsize=(3.2 * len(INDEX_PANELS), 0.35 * max(len(shown), 4) + 1.5), layout="constrained")
    names = [r.name for r in shown]
    y = np.arange(len(shown))
    for k, (label, key) in enumerate(INDEX_PANELS):
        ax = fig.add_subplot(1, len(INDEX_PANELS), k + 1)
        vals = np.array([row_value(r, key) for r in shown])
        ax.barh(y, vals, color="tab:blue")
        ax.set_yticks(y, names if k == 0 else [""] * len(names), fontsize=7)
        ax.invert_yaxis()
        ax.set_title(label, fontsize=8)
        ax.tick_params(axis="x", labelsize=7)
    return fig


def fig_fronts(fronts: Mapping[str, Front], prototype: Mapping[str, float] | None = None) -> Figure:
    """The Pareto fronts of all topologies on one figure, the prototype starred.

    Two panels: the singularity-free workspace area (mm², maximised) against the mean LCI, and
    against the worst GEC (both minimised), the objectives of :data:`planar2t.optimise.OBJECTIVES`.

    Parameters
    ----------
    fronts : mapping of str to Front
        The fronts by topology name, each from :func:`planar2t.optimise.optimise`; ``Front.F``
        has shape (n, 3), columns in :data:`planar2t.optimise.OBJECTIVES` order. An empty front
        is left out.
    prototype : mapping of str to float, optional
        The prototype's objectives by name (``area_mm2`` in mm², ``mean_LCI``, ``GEC_max``), as
        :func:`planar2t.optimise.prototype_point` gives them, drawn as a star (the dimensions of
        Sec. IV-B); None draws no star.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes; on its own Agg canvas (no pyplot).

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t.optimise import Front
    >>> F = np.array([[3000.0, 2.5, 1.5], [2500.0, 2.3, 1.4]])  # area, mean LCI, worst GEC
    >>> front = Front("PPa-PPa", ("L2",), np.array([[100.0], [110.0]]), F, 2, (1, -1))
    >>> fig = fig_fronts({"PPa-PPa": front}, {"area_mm2": 2800.0, "mean_LCI": 2.4, "GEC_max": 1.45})
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['mean_LCI (minimised)', 'GEC_max (minimised)']
    """
    fig = new_figure(figsize=(11.0, 4.2), layout="constrained")
    keys = list(OBJECTIVES)
    for k, other in enumerate(keys[1:]):
        ax = fig.add_subplot(1, 2, k + 1)
        for name, fr in fronts.items():
            if len(fr.F):
                order = np.argsort(fr.F[:, 0])
                ax.plot(fr.F[order, 0], fr.F[order, k + 1], "o-", ms=4, lw=0.8, label=name)
        if prototype is not None:
            ax.plot(prototype[keys[0]], prototype[other], "k*", ms=14, label="prototype (Sec. IV-B)")
        ax.set_xlabel("singularity-free workspace area (mm², maximised)")
        ax.set_ylabel(f"{other} (minimised)")
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(fontsize=7)
    return fig
