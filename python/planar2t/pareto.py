"""Pareto fronts of a sweep table: the designs no other design beats on every objective at once,
and their figure with a reference design (the paper's prototype) marked.

Senses are ``"min"`` or ``"max"`` per objective column. Rows with a NaN objective (no workspace,
invalid parameters) never enter a front.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

Sense = Literal["min", "max"]

#: Rows of the dominance test compared at once: bounds the (block × n × k) temporary.
_BLOCK = 512


def _objective_matrix(table: Mapping[str, np.ndarray], senses: Mapping[str, str]) -> npt.NDArray[np.float64]:
    """The objectives as an (n, k) matrix to minimise (maximised columns negated)."""
    if len(senses) < 2:
        raise ValueError(f"senses names {len(senses)} objective(s): a Pareto front needs at least two")
    cols = []
    for name, sense in senses.items():
        if name not in table:
            raise ValueError(f"senses: objective {name!r} is not a column of the table; "
                             f"the columns are {', '.join(table)}")
        if sense not in ("min", "max"):
            raise ValueError(f"senses[{name!r}] = {sense!r}: must be 'min' or 'max'")
        v = np.asarray(table[name], dtype=np.float64)
        cols.append(v if sense == "min" else -v)
    return np.column_stack(cols)


def _dominated(a: npt.NDArray[np.float64], by: npt.NDArray[np.float64]) -> npt.NDArray[np.bool_]:
    """Which rows of ``a`` some row of ``by`` dominates (≤ everywhere, < somewhere)."""
    if len(by) == 0 or len(a) == 0:
        return np.zeros(len(a), dtype=bool)
    le = np.all(by[None, :, :] <= a[:, None, :], axis=2)
    lt = np.any(by[None, :, :] < a[:, None, :], axis=2)
    return np.any(le & lt, axis=1)


def pareto_front(table: Mapping[str, np.ndarray], senses: Mapping[str, Sense]) -> npt.NDArray[np.bool_]:
    """A boolean mask of the non-dominated rows: no other row is at least as good on every
    objective and strictly better on one. Equal rows do not dominate each other.

    Parameters
    ----------
    table : mapping of str to ndarray, shape (n,)
        Columns of a sweep table (any units), one value per design.
    senses : mapping of str to {"min", "max"}
        The objective columns (at least two) and whether each is minimised or maximised.

    Returns
    -------
    ndarray of bool, shape (n,)
        True for the rows on the front; rows with a NaN objective are never on it.

    Raises
    ------
    ValueError
        Fewer than two objectives, an objective that is not a column, or a sense other than
        ``"min"``/``"max"``.

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t import pareto_front
    >>> t = {"area": np.array([1.0, 2.0, 2.0, 3.0]), "gec": np.array([1.0, 1.5, 2.0, 3.0])}
    >>> pareto_front(t, {"area": "max", "gec": "min"}).tolist()
    [True, True, False, True]
    """
    f = _objective_matrix(table, senses)
    idx = np.flatnonzero(np.isfinite(f).all(axis=1))
    # A dominating row comes first in lexicographic order, and whatever dominates a row, some
    # row of the front does (dominance is transitive). So rows are taken in that order, a block
    # at a time, and compared with the front found so far and with their own block only: the
    # work is n·(front + block), not n², however large the sweep.
    idx = idx[np.lexsort(f[idx].T[::-1])]
    front = np.zeros(len(f), dtype=bool)
    kept = np.empty((0, f.shape[1]))
    for s in range(0, len(idx), _BLOCK):
        rows = idx[s : s + _BLOCK]
        # Against the front first: it dismisses most rows, so the block's own comparison is
        # between the few that remain.
        rows = rows[~_dominated(f[rows], kept)]
        a = f[rows]
        keep = ~_dominated(a, a)
        front[rows[keep]] = True
        kept = np.concatenate([kept, a[keep]])
    return front


def pareto_figure(
    table: Mapping[str, np.ndarray],
    senses: Mapping[str, Sense],
    *,
    front: npt.NDArray[np.bool_] | None = None,
    reference: Mapping[str, Any] | None = None,
    reference_label: str = "paper prototype",
) -> Any:
    """Every feasible design (grey) and the Pareto front (coloured) for each pair of objectives
    — one panel for two objectives, the lower triangle of a matrix for more — with ``reference``
    (a row of objective values, e.g. the prototype's) as a star.

    Parameters
    ----------
    table : mapping of str to ndarray, shape (n,)
        Columns of a sweep table.
    senses : mapping of str to {"min", "max"}
        The objectives, at least two, as for :func:`pareto_front`.
    front : ndarray of bool, shape (n,), optional
        A precomputed front; computed here by default.
    reference : mapping of str to float, optional
        Objective values of a design to mark.
    reference_label : str, optional
        Its legend entry.

    Returns
    -------
    matplotlib.figure.Figure
        Drawn without pyplot (Agg); its title counts the front and the feasible designs.

    Raises
    ------
    ValueError
        As :func:`pareto_front`.

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t import pareto_figure
    >>> t = {"area": np.array([1.0, 2.0, 2.0, 3.0]), "gec": np.array([1.0, 1.5, 2.0, 3.0])}
    >>> fig = pareto_figure(t, {"area": "max", "gec": "min"}, reference={"area": 2.0, "gec": 1.2})
    >>> fig.get_suptitle()
    '3 non-dominated of 4 feasible designs'
    """
    from matplotlib.figure import Figure

    f = _objective_matrix(table, senses)
    mask = pareto_front(table, senses) if front is None else np.asarray(front, dtype=bool)
    names = list(senses)
    k = len(names)
    feasible = np.isfinite(f).all(axis=1)
    pairs = [(i, j) for i in range(1, k) for j in range(i)]
    size = 5.5 if k == 2 else 3.2 * (k - 1)
    fig = Figure(figsize=(size, size * (0.8 if k == 2 else 1.0)), layout="constrained")
    axes = fig.subplots(k - 1, k - 1, squeeze=False)
    for i in range(1, k):
        for j in range(k - 1):
            if j >= i:
                axes[i - 1][j].set_visible(False)
    for i, j in pairs:
        ax = axes[i - 1][j]
        x, y = np.asarray(table[names[j]], float), np.asarray(table[names[i]], float)
        ax.scatter(x[feasible & ~mask], y[feasible & ~mask], s=8, c="0.75", label="designs")
        order = np.argsort(x[mask])
        ax.plot(x[mask][order], y[mask][order], "o", ms=4, c="C0", label="Pareto front")
        if k == 2:
            ax.plot(x[mask][order], y[mask][order], "-", lw=0.8, c="C0")
        if reference is not None:
            ax.plot([float(reference[names[j]])], [float(reference[names[i]])], "*", ms=14, c="C3",
                    mec="k", label=reference_label)
        ax.set_xlabel(f"{names[j]} ({senses[names[j]]})")
        ax.set_ylabel(f"{names[i]} ({senses[names[i]]})")
        if (i, j) == pairs[0]:
            ax.legend(fontsize=8)
    fig.suptitle(f"{int(mask.sum())} non-dominated of {int(feasible.sum())} feasible designs")
    return fig
