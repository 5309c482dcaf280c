"""One design's objectives: its pose grid, its global indices (eqs. 35-37) and workspace
figures through the public :mod:`planar2t.workspace` layer, and the batch task an executor runs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from .._core import Design, Grid
from .._files import shown
from ..names import GLOBAL_ERROR_INDICES, QUANTITIES
from ..workspace import GlobalIndices, Norm, design_grid, exact_workspace, global_indices
from ..workspace import Path as SearchPath
from .parameters import _number, suggestion

#: The objectives a sweep computes, with their meaning and unit from :data:`planar2t.names.QUANTITIES`.
OBJECTIVES: dict[str, str] = {
    k: QUANTITIES[k].meaning + "".join(f" ({x})" for x in (QUANTITIES[k].unit, QUANTITIES[k].equation) if x)
    for k in ("poses", "area_mm2", "y_min", "y_max", "y_span", "x_min", "x_max", "mean_LCI",
              "best_LCI", "worst_LCI", "mean_LECI", "worst_LECI", "LECI_best_y",
              "GEC_Tx", "GEC_Ty", "GEP_Tx", "GEP_Ty", "GER_TxTy", "GER_TyTx", "exact_area_mm2")
}

#: What a sweep computes when no objectives are named: everything but the grid-free area.
DEFAULT_OBJECTIVES: tuple[str, ...] = tuple(k for k in OBJECTIVES if k != "exact_area_mm2")


@dataclass(frozen=True)
class GridSpec:
    """How to lay each design's pose grid: :func:`planar2t.design_grid` with these arguments
    (x_P ∈ [0, L1], 0 ≤ y_P ≤ min(L2, L4, y_max)). The paper's global indices use
    ``GridSpec(step=1.0, x_anchor=0.5, y_max=95.0)`` (ERRATA 8).

    Attributes
    ----------
    step : float
        The node spacing (mm).
    x_anchor, y_anchor : float
        Nodes at anchor + k·step (mm).
    y_max : float or None
        A cap on y_P (mm).

    Examples
    --------
    >>> GridSpec(step=2.0, y_max=95.0).for_design(Design.paper()).shape
    (48, 98)
    """

    step: float = 1.0
    x_anchor: float = 0.5
    y_anchor: float = 0.0
    y_max: float | None = None

    def __post_init__(self) -> None:
        for name in ("step", "x_anchor", "y_anchor", "y_max"):
            if name != "y_max" or self.y_max is not None:
                _number(f"grid {name}", getattr(self, name))
        if not self.step > 0.0:
            raise ValueError(f"grid step = {self.step:g}: must be > 0 mm")
        if self.y_max is not None and not self.y_max > 0.0:
            raise ValueError(f"grid y_max = {self.y_max:g}: must be > 0 mm")

    def for_design(self, design: Design) -> Grid:
        """The grid of one design: :func:`planar2t.design_grid` with these settings."""
        return design_grid(design, step=self.step, x_anchor=self.x_anchor, y_anchor=self.y_anchor,
                           y_max=self.y_max)


def _grid_spec(grid: GridSpec | Grid | Mapping[str, Any] | None) -> GridSpec | Grid:
    if grid is None:
        return GridSpec()
    if isinstance(grid, (GridSpec, Grid)):
        return grid
    if isinstance(grid, Mapping):
        keys = ("step", "x_anchor", "y_anchor", "y_max")
        unknown = [k for k in grid if k not in keys]
        if unknown:
            raise ValueError(f"grid: unknown key {shown(unknown[0])}{suggestion(unknown[0], keys)} "
                             f"(the keys are {', '.join(keys)})")
        kw = {k: (None if v is None else _number(f"grid {k}", v)) for k, v in grid.items()}
        return GridSpec(**kw)  # type: ignore[arg-type]  # keys checked above
    raise TypeError(f"grid must be a GridSpec, a Grid or a mapping, got {type(grid).__name__}")


def _finite_or_nan(v: float) -> float:
    return v if math.isfinite(v) else math.nan


#: Objectives that are zero, not NaN, for a design without a workspace.
_COUNTS = frozenset({"poses", "area_mm2", "exact_area_mm2"})
_INDICES = tuple(o for o in OBJECTIVES if o not in _COUNTS)


def evaluate_design(
    design: Design | None,
    grid: GridSpec | Grid,
    objectives: Sequence[str],
    norm: Norm = "spectral",
    path: SearchPath = "rows",
) -> list[float]:
    """The objectives of one design; without a workspace (or for None, an invalid parameter
    set) the counts and areas are 0 and every index is NaN."""
    if design is None:
        return [0.0 if o in _COUNTS else math.nan for o in objectives]
    g = grid if isinstance(grid, Grid) else grid.for_design(design)
    r = global_indices(design, g, norm=norm, path=path)
    values = _indices(r)
    out = []
    for o in objectives:
        if o == "exact_area_mm2":
            y_top = g.y[-1]
            w = exact_workspace(design, y_max=float(y_top)) if y_top > 0 else None
            out.append(0.0 if w is None else float(w.exact_area_mm2))
        elif o == "poses":
            out.append(float(r.poses))
        elif o == "area_mm2":
            out.append(float(r.area_mm2))
        else:
            out.append(_finite_or_nan(values[o]))
    return out


def _indices(r: GlobalIndices) -> dict[str, float]:
    """The objectives other than the counts and areas: NaN for a design without a workspace."""
    if r.poses == 0:
        return dict.fromkeys(_INDICES, math.nan)
    assert r.y_range is not None and r.x_range is not None  # poses > 0: every range is set
    assert r.LCI_range is not None and r.LECI_range is not None
    return {
        "y_min": r.y_range[0],
        "y_max": r.y_range[1],
        "y_span": r.y_range[1] - r.y_range[0],
        "x_min": r.x_range[0],
        "x_max": r.x_range[1],
        "mean_LCI": r.mean_LCI,
        "best_LCI": r.LCI_range[0],
        "worst_LCI": r.LCI_range[1],
        "mean_LECI": r.mean_LECI,
        "worst_LECI": r.LECI_range[1],
        "LECI_best_y": r.LECI_best_y,
        **{k: getattr(r, k) for k in GLOBAL_ERROR_INDICES},
    }


def _evaluate_chunk(
    designs: Sequence[Design | None],
    grid: GridSpec | Grid,
    objectives: Sequence[str],
    norm: Norm,
    path: SearchPath,
) -> list[list[float]]:
    """The task an executor runs: one batch of designs, one row of objectives per design."""
    return [evaluate_design(d, grid, objectives, norm, path) for d in designs]
