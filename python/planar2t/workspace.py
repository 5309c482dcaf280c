"""The reachable workspace by grid search (Sec. IV-B), with local index maps and the global
indices of eqs. 35–37.

The grid is a :class:`planar2t.Grid`. The paper's global indices use :meth:`Grid.paper` — 1 mm,
x_P on half-integers, y_P ≤ 95 mm (the unstated cap of ERRATA 8).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from . import _core
from ._arrays import NORMS, PATHS, real, text
from ._core import Design, Grid
from .names import Columns, _dof_dict, current, deprecated
from .results import Renamed, Result

FloatArray = npt.NDArray[np.float64]

#: The per-node maps a grid search can fill: the joints, then the local indices.
MAP_FIELDS: tuple[str, ...] = tuple(_core.MAP_FIELDS)
Path = Literal["rows", "nodes"]
Norm = Literal["spectral", "frobenius"]


def design_grid(
    design: Design,
    *,
    step: float = 1.0,
    x_anchor: float = 0.5,
    y_anchor: float = 0.0,
    y_max: float | None = None,
) -> Grid:
    """A grid covering every pose the design can reach: x_P ∈ [0, L1], 0 ≤ y_P ≤ min(L2, L4).

    Parameters
    ----------
    design : Design
        The robot's dimensions (mm).
    step : float, default 1.0
        The node spacing (mm).
    x_anchor, y_anchor : float, default 0.5 and 0.0
        Nodes lie at anchor + k·step (mm); 0.5 puts x_P on half-integers, as the paper's grid.
    y_max : float, optional
        A cap on y_P (mm); the paper's global indices use 95 (ERRATA 8).

    Returns
    -------
    Grid
        The grid.

    Raises
    ------
    ValueError
        When ``step`` is not > 0, ``y_max`` is not a finite number > 0, or the grid is too large.

    Examples
    --------
    >>> g = design_grid(Design.paper())
    >>> g.shape, g.step  # (rows, columns)
    ((101, 195), 1.0)
    """
    d = _design_arg(design)
    top = min(d.L2, d.L4)
    if y_max is not None:
        cap = real("y_max", y_max)
        if not (math.isfinite(cap) and cap > 0):  # a NaN cap must not vanish in min()
            raise ValueError(f"y_max = {cap!r}: must be a finite number > 0 mm, or None for no cap")
        top = min(top, cap)
    return Grid((0.0, d.L1), (0.0, top), step, x_anchor, y_anchor)


def _design_arg(design: Any) -> Design:
    """The design argument, or the prototype for None; a clear TypeError for anything else
    (``workspace("paper")``)."""
    if design is None:
        return Design.paper()
    if not isinstance(design, Design):
        raise TypeError(f"design must be a planar2t.Design (or None for the prototype), "
                        f"got {type(design).__name__} {design!r}")
    return design


def _grid_arg(grid: Any) -> Grid:
    if not isinstance(grid, Grid):
        raise TypeError(f"grid must be a planar2t.Grid (or None), got {type(grid).__name__} {grid!r}")
    return grid


@dataclass(frozen=True)
class Workspace(Result):
    """A grid search (Sec. IV-B): per-node reason codes and maps, NaN off the workspace.

    Attributes
    ----------
    design : Design
        The design searched.
    grid : Grid
        The grid searched, of ny rows and nx columns.
    reason : ndarray of uint32, shape (ny, nx)
        0 on workspace nodes, else the bits of :data:`planar2t.REASON_BITS` that fail.
    maps : dict of str to ndarray, shape (ny, nx)
        The fields asked for, by key (:data:`MAP_FIELDS`): x_A5, x_B5 (mm), theta1, theta2 (rad)
        and the local indices LCI, LECI, LEC_Tx, LEC_Ty, LEP_Tx, LEP_Ty, LER_TxTy, LER_TyTx and
        the singularity margin (dimensionless).

    Examples
    --------
    >>> w = workspace(Design.paper(), design_grid(Design.paper(), step=2.0), fields="LCI")
    >>> w.reason.shape, w.maps["LCI"].shape, w.points().shape
    ((51, 98), (51, 98), (304, 2))
    """

    design: Design
    grid: Grid
    reason: npt.NDArray[np.uint32]
    maps: dict[str, FloatArray] = field(repr=False)

    @property
    def x(self) -> FloatArray:
        """X of the grid columns, (nx,)."""
        return self.grid.x

    @property
    def y(self) -> FloatArray:
        """Y of the grid rows, (ny,)."""
        return self.grid.y

    @property
    def mask(self) -> npt.NDArray[np.bool_]:
        """True on workspace nodes, (ny, nx)."""
        return self.reason == 0

    @property
    def poses(self) -> int:
        """The number of workspace nodes (SODP of eqs. 35–37)."""
        return int(np.count_nonzero(self.mask))

    @property
    def area_mm2(self) -> float:
        """poses × step² (mm²)."""
        return self.poses * self.grid.step**2

    def points(self) -> FloatArray:
        """The workspace nodes as an (N, 2) array of (x_P, y_P)."""
        jj, ii = np.nonzero(self.mask)
        return np.column_stack([self.x[ii], self.y[jj]])

    def boundary(self) -> FloatArray:
        """Workspace nodes with a 4-neighbour off the workspace (or on the grid's edge), (M, 2)."""
        m = self.mask
        inner = np.zeros_like(m)
        inner[1:-1, 1:-1] = m[1:-1, 1:-1] & m[:-2, 1:-1] & m[2:, 1:-1] & m[1:-1, :-2] & m[1:-1, 2:]
        jj, ii = np.nonzero(m & ~inner)
        return np.column_stack([self.x[ii], self.y[jj]])

    def reason_counts(self) -> dict[str, int]:
        """How many nodes fail each constraint (a node may fail several).

        Returns
        -------
        dict of str to int
            Node counts by the constraint names of :data:`planar2t.REASON_BITS`.
        """
        return {
            name: int(np.count_nonzero(self.reason & bit))
            for name, bit in _core.REASON_BITS.items()
        }


def workspace(
    design: Design | None = None,
    grid: Grid | None = None,
    *,
    indices: bool = True,
    fields: Sequence[str] | None = None,
    norm: Norm = "spectral",
    path: Path = "rows",
) -> Workspace:
    """Searches a grid for the workspace of a design and maps the local indices on it.

    Parameters
    ----------
    design : Design, optional
        The robot's dimensions (mm); default the paper's prototype.
    grid : Grid, optional
        Default :func:`design_grid` of the design.
    indices : bool, default True
        Map the local indices too, not only the joints.
    fields : str or sequence of str, optional
        The maps to fill, from :data:`MAP_FIELDS`; overrides ``indices``. The maps are
        memory-bound, so asking for fewer is faster.
    norm : {"spectral", "frobenius"}, default "spectral"
        The norm of LECI (eq. 31, ERRATA 6).
    path : {"rows", "nodes"}, default "rows"
        "rows" uses the row structure (at fixed y_P the mechanism translates rigidly with x_P);
        "nodes" evaluates every node on its own (same result, for checking).

    Returns
    -------
    Workspace
        The reason codes and the maps, (ny, nx).

    Raises
    ------
    ValueError
        For an unknown field, norm or path.
    TypeError
        When ``design`` or ``grid`` is of the wrong type.
    MemoryError
        When the maps do not fit in memory (the message says how many bytes).

    Examples
    --------
    >>> w = workspace(Design.paper(), design_grid(Design.paper(), step=2.0), fields="LCI")
    >>> w.poses, w.area_mm2, list(w.maps)
    (304, 1216.0, ['LCI'])
    """
    d = _design_arg(design)
    g = design_grid(d) if grid is None else _grid_arg(grid)
    if isinstance(fields, str):  # one field named, not its letters
        fields = [fields]
    if fields is None and not indices:
        fields = MAP_FIELDS[:4]
    names: list[str] | None = None
    if fields is not None:
        try:
            given = list(fields)
        except TypeError:
            raise TypeError(f"fields must be a field name or a list of them (MAP_FIELDS), got "
                            f"{type(fields).__name__} {fields!r}") from None
        for k, f in enumerate(given):
            if not isinstance(f, str):
                raise TypeError(f"fields[{k}] must be a field name (a str of MAP_FIELDS), got "
                                f"{type(f).__name__} {f!r}")
        names = [current(f) for f in given]
    reason, maps = _core.workspace_map(d, g, names, text("norm", norm, NORMS),
                                       text("path", path, PATHS))
    return Workspace(d, g, reason, Columns(maps))


@dataclass(frozen=True)
class _GlobalMeans(Result):
    """What the global indices of the 2-PPa and of any mechanism share (eqs. 35–37), in the
    order ``to_dict()`` gives them; a subclass adds its own fields after these.

    The means are over the workspace nodes of a grid; when it holds none (``poses == 0``) the
    means are NaN and the ranges None: there is nothing to average or bound.
    """

    poses: int
    area_mm2: float
    GEC_Tx: float
    GEC_Ty: float
    GEP_Tx: float
    GEP_Ty: float
    GER_TxTy: float
    GER_TyTx: float
    mean_LCI: float
    mean_LECI: float
    LCI_range: tuple[float, float] | None
    x_range: tuple[float, float] | None
    y_range: tuple[float, float] | None

    @staticmethod
    def _span(r: Mapping[str, Any], key: str) -> tuple[float, float] | None:
        """A range of the core's reduction; None when nothing was reduced."""
        return (float(r[key][0]), float(r[key][1])) if r["poses"] else None

    @staticmethod
    def _flat(r: Mapping[str, Any]) -> dict[str, Any]:
        """The core's reduction as the common fields."""
        span = _GlobalMeans._span
        return {
            "poses": r["poses"], "area_mm2": r["area_mm2"],
            "GEC_Tx": r["GEC"][0], "GEC_Ty": r["GEC"][1],
            "GEP_Tx": r["GEP"][0], "GEP_Ty": r["GEP"][1],
            "GER_TxTy": r["GER"][0], "GER_TyTx": r["GER"][1],
            "mean_LCI": r["mean_LCI"], "mean_LECI": r["mean_LECI"],
            "LCI_range": span(r, "LCI_range"), "x_range": span(r, "x_range"), "y_range": span(r, "y_range"),
        }

    def _dofs(self, prefix: str) -> dict[str, float]:
        deprecated(prefix, f"{prefix}_Tx, {prefix}_Ty" if prefix != "GER" else "GER_TxTy, GER_TyTx")
        return _dof_dict(self.to_dict(), prefix)

    @property
    def GEC(self) -> dict[str, float]:
        """Deprecated: ``{"Tx": GEC_Tx, "Ty": GEC_Ty}``."""
        return self._dofs("GEC")

    @property
    def GEP(self) -> dict[str, float]:
        """Deprecated: ``{"Tx": GEP_Tx, "Ty": GEP_Ty}``."""
        return self._dofs("GEP")

    @property
    def GER(self) -> dict[str, float]:
        """Deprecated: ``{"Tx/Ty": GER_TxTy, "Ty/Tx": GER_TyTx}``."""
        return self._dofs("GER")


@dataclass(frozen=True)
class GlobalIndices(_GlobalMeans):
    """Global indices of the 2-PPa (eqs. 35–37) as means over the workspace nodes of a grid.

    Attributes
    ----------
    poses : int
        The workspace nodes (SODP).
    area_mm2 : float
        poses × step² (mm²).
    GEC_Tx, GEC_Ty, GEP_Tx, GEP_Ty, GER_TxTy, GER_TyTx : float
        The global error coefficients, proportions and ratios (eqs. 35–37).
    mean_LCI, mean_LECI : float
        LCI and LECI averaged over the nodes.
    LCI_range, LECI_range : (float, float) or None
        Their smallest and largest value; None when ``poses == 0``.
    x_range, y_range : (float, float) or None
        The nodes' X and Y bounds (mm); None when ``poses == 0``.
    LECI_best_y : float
        The height (mm) of the node with the smallest LECI.

    Examples
    --------
    >>> gi = global_indices()  # the prototype on the paper's grid
    >>> gi.poses, round(gi.GEP_Tx, 4), gi.y_range
    (1059, 0.8336, (67.0, 95.0))
    """

    LECI_range: tuple[float, float] | None
    LECI_best_y: float


def global_indices(
    design: Design | None = None,
    grid: Grid | None = None,
    *,
    norm: Norm = "spectral",
    path: Path = "rows",
) -> GlobalIndices:
    """GEC, GEP, GER per DOF and the workspace figures, as a streaming reduction (no per-node
    arrays).

    Parameters
    ----------
    design : Design, optional
        Default the paper's prototype.
    grid : Grid, optional
        Default :meth:`Grid.paper`, which reproduces the published 1.8565, 0.8336, 1.7093 (Tx)
        and 1.1585, 0.5305, 0.6606 (Ty) of Sec. IV-D.
    norm : {"spectral", "frobenius"}, default "spectral"
        The norm of LECI.
    path : {"rows", "nodes"}, default "rows"
        As for :func:`workspace`.

    Returns
    -------
    GlobalIndices
        The means over the workspace nodes (eqs. 35–37).

    Raises
    ------
    ValueError
        For an unknown norm or path, or a node reduction of more than 1e12 nodes.
    TypeError
        When ``design`` or ``grid`` is of the wrong type.

    Examples
    --------
    >>> gi = global_indices()
    >>> gi.poses, round(gi.GEC_Tx, 4), round(gi.GER_TyTx, 4)
    (1059, 1.8565, 0.6606)
    """
    d = _design_arg(design)
    g = Grid.paper() if grid is None else _grid_arg(grid)
    r = _core.global_indices_of(d, g, text("norm", norm, NORMS), text("path", path, PATHS))
    return GlobalIndices(
        **_GlobalMeans._flat(r),
        LECI_range=_GlobalMeans._span(r, "LECI_range"),
        LECI_best_y=r["LECI_best_y"],
    )


@dataclass(frozen=True)
class ExactWorkspace(Result):
    """The continuous workspace, without a grid.

    Attributes
    ----------
    exact_y_range : (float, float)
        The lowest and highest y_P of the workspace (mm).
    exact_area_mm2 : float
        Its area (mm²). ``area_mm2`` is the grid's (poses × step²) everywhere else, so 0.1's
        ``area_mm2`` and ``y_range`` here are deprecated spellings.

    Examples
    --------
    >>> round(exact_workspace().exact_area_mm2, 2)
    1251.1
    """

    exact_y_range: tuple[float, float]
    exact_area_mm2: float

    y_range = Renamed("exact_y_range")
    area_mm2 = Renamed("exact_area_mm2", "area_mm2 is the grid's everywhere else")


def exact_workspace(
    design: Design | None = None, *, y_max: float | None = None
) -> ExactWorkspace | None:
    """The workspace's Y bounds by bisection and its area by adaptive quadrature of the row
    widths; the grid area approaches it as the step shrinks.

    Parameters
    ----------
    design : Design, optional
        Default the paper's prototype.
    y_max : float, optional
        A cap on y_P (mm).

    Returns
    -------
    ExactWorkspace or None
        None when the design has no workspace.

    Raises
    ------
    ValueError
        When ``y_max`` is not > 0.

    Examples
    --------
    >>> e = exact_workspace()
    >>> [round(y, 3) for y in e.exact_y_range], round(e.exact_area_mm2, 1)
    ([66.144, 97.436], 1251.1)
    """
    d = _design_arg(design)
    r = _core.exact_workspace_of(d, None if y_max is None else real("y_max", y_max))
    return None if r is None else ExactWorkspace((r[0][0], r[0][1]), r[1])
