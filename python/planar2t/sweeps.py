"""Dimensional sweeps: many designs' workspaces and global indices, on any executor.

The paper leaves optimal dimensional design as future work; a sweep is its first step. Designs
come from a full grid or a Latin hypercube over any subset of L1…L6 and the rod diameter, with
constraints such as ``{"L4": "L2"}`` (:func:`grid_designs`, :func:`lhs_designs`), or from any list
of :class:`planar2t.Design`. :func:`sweep` evaluates each design on its own grid (the global
indices of eqs. 35–37 as a streaming reduction, parallel over rows with rayon inside the core) and
spreads batches of designs over a ``concurrent.futures.Executor``: in-process by default, a
``ProcessPoolExecutor``, or a Dask ``distributed.Client(...).get_executor()``. The result is a
dict of NumPy columns in design order. Units: mm.

A sweep with ``results_file`` appends each finished batch to a JSON-lines file; running the same
sweep again skips the batches already there, so an interrupted sweep resumes. A sweep holds at
most :data:`MAX_DESIGNS` designs, checked before anything is allocated.
"""

from __future__ import annotations

import ast
import concurrent.futures as cf
import csv
import difflib
import hashlib
import itertools
import json
import logging
import math
import operator
import os
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence, Sized
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from ._core import Design, Grid
from ._files import shown
from .workspace import GlobalIndices, Norm, design_grid, exact_workspace, global_indices
from .workspace import Path as SearchPath

log = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
Table = dict[str, np.ndarray]
Progress = bool | Callable[[int, int], None]

#: The design parameters a sweep can vary (mm); every other parameter comes from the base design.
PARAMETERS: tuple[str, ...] = ("L1", "L2", "L3", "L4", "L5", "L6", "rod_diameter")
_LENGTHS = frozenset(PARAMETERS) - {"L6", "rod_diameter"}

#: The most designs one sweep takes. A sweep holds every design, its key and its row in memory:
#: 10^6 designs on the 1 mm grid take 1.9 GB and 60 s in-process (a 230 MB results file), so
#: 10^7 would not fit a 16 GB machine. A larger study is several sweeps: sub-ranges of one
#: parameter, or Latin hypercubes with different seeds, each with its own results file.
MAX_DESIGNS = 10**6

#: The longest constraint expression (characters); a longer one is a mistake, and a deep one
#: would exhaust the recursion of the parser and of the evaluation.
MAX_EXPRESSION = 500

#: The objectives a sweep computes, with their meaning (mm, mm², dimensionless indices).
OBJECTIVES: dict[str, str] = {
    "poses": "workspace nodes of the grid (SODP of eqs. 35-37)",
    "area_mm2": "poses x step^2 (mm^2)",
    "y_min": "lowest workspace node y_P (mm)",
    "y_max": "highest workspace node y_P (mm)",
    "y_span": "y_max - y_min (mm)",
    "x_min": "leftmost workspace node x_P (mm)",
    "x_max": "rightmost workspace node x_P (mm)",
    "mean_LCI": "mean LCI over the workspace (eq. 23)",
    "best_LCI": "smallest LCI",
    "worst_LCI": "largest LCI",
    "mean_LECI": "mean LECI (eq. 31)",
    "worst_LECI": "largest LECI",
    "LECI_best_y": "y_P of the smallest LECI (mm)",
    "GEC_Tx": "global error coefficient along Tx (eq. 35)",
    "GEC_Ty": "global error coefficient along Ty",
    "GEP_Tx": "global error proportion along Tx (eq. 36)",
    "GEP_Ty": "global error proportion along Ty",
    "GER_Tx/Ty": "global error ratio Tx/Ty (eq. 37)",
    "GER_Ty/Tx": "global error ratio Ty/Tx",
    "exact_area_mm2": "area of the continuous workspace below the grid's y_max (mm^2, no grid)",
}
#: What a sweep computes when no objectives are named: everything but the grid-free area.
DEFAULT_OBJECTIVES: tuple[str, ...] = tuple(k for k in OBJECTIVES if k != "exact_area_mm2")


# ---------------------------------------------------------------------------------------------
# Designs


@dataclass(frozen=True)
class DesignSamples:
    """Sampled design parameters: one (n,) column per name of :data:`PARAMETERS` (mm). The
    other parameters (angle ranges, limb planes) come from ``base``; the slider strokes follow
    the lengths by the paper's rule (``Design(L1=…, …)``)."""

    columns: dict[str, FloatArray]
    base: Design = field(default_factory=Design.paper)

    def __len__(self) -> int:
        return len(self.columns["L1"])

    def row(self, k: int) -> dict[str, Any]:
        """The parameters of design ``k``."""
        return {p: float(self.columns[p][k]) for p in PARAMETERS}

    def design(self, k: int) -> Design | None:
        """Design ``k``, or None when its parameters break a rule of :class:`Design`."""
        try:
            return Design(
                **self.row(k),
                theta1_range=self.base.theta1_range,
                theta2_range=self.base.theta2_range,
                limb_planes=self.base.limb_planes,
            )
        except ValueError:
            return None

    def designs(self) -> list[Design | None]:
        """Every design in order (None for an invalid parameter set)."""
        return [self.design(k) for k in range(len(self))]


def _number(name: str, v: Any, unit: str = "mm") -> float:
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} = {shown(v)}: must be a number ({unit})")
    try:
        x = float(v)
    except OverflowError:  # an integer beyond float range
        x = math.inf
    if not math.isfinite(x):
        raise ValueError(f"{name} = {shown(v)}: must be a finite number ({unit})")
    return x


def suggestion(name: Any, known: Iterable[str]) -> str:
    """``; did you mean 'X'?`` for the known name closest to a mistyped one, else ``""``."""
    close = difflib.get_close_matches(name, list(known), n=1) if isinstance(name, str) else []
    return f"; did you mean {close[0]!r}?" if close else ""


def _check_parameter(name: Any, where: str) -> None:
    if name not in PARAMETERS:
        raise ValueError(f"{where}: unknown parameter {shown(name)}{suggestion(name, PARAMETERS)} "
                         f"(the parameters are {', '.join(PARAMETERS)})")


def check_design_count(n: int, where: str) -> None:
    """Refuses a sweep of more than :data:`MAX_DESIGNS` designs, before it is allocated."""
    if n > MAX_DESIGNS:
        raise ValueError(
            f"{where}: {n} designs, more than the limit of {MAX_DESIGNS} per sweep; split the sweep "
            "into several (sub-ranges of one parameter, or Latin hypercubes with other seeds), each "
            "with its own results file"
        )


def _check_length(name: str, lo: float, where: str) -> None:
    if name in _LENGTHS and lo <= 0.0:
        raise ValueError(f"{where} holds {lo:g}: {name} is a length, it must be > 0 mm")
    if name == "rod_diameter" and lo < 0.0:
        raise ValueError(f"{where} holds {lo:g}: rod_diameter must be >= 0 mm")


def check_values(name: str, values: Any, where: str) -> list[float]:
    """The values of parameter ``name`` to sweep, as floats: a non-empty list of finite numbers
    (mm), lengths > 0. ``where`` names the list in errors (``values['L2']``)."""
    _check_parameter(name, where)
    if isinstance(values, (str, bytes, Mapping)) or not isinstance(values, Iterable):
        raise ValueError(f"{where} = {shown(values)}: must be a list of numbers (mm)")
    vs = [_number(f"{where}[{i}]", v) for i, v in enumerate(values)]
    if not vs:
        raise ValueError(f"{where} is empty: give at least one value")
    _check_length(name, min(vs), where)
    return vs


def check_bounds(name: str, bounds: Any, where: str) -> tuple[float, float]:
    """The (low, high) bounds of parameter ``name`` (mm): two finite numbers, low < high,
    lengths > 0. ``where`` names them in errors (``bounds['L2']``)."""
    _check_parameter(name, where)
    if isinstance(bounds, (str, bytes, Mapping)) or not isinstance(bounds, Sequence) or len(bounds) != 2:
        raise ValueError(f"{where} = {shown(bounds)}: must be [low, high], two numbers (mm)")
    lo, hi = (_number(f"{where}[{i}]", v) for i, v in enumerate(bounds))
    if not lo < hi:
        raise ValueError(f"{where} = [{lo:g}, {hi:g}]: low must be < high")
    _check_length(name, lo, where)
    return lo, hi


def check_count(name: str, v: Any, low: int) -> int:
    """An integer >= ``low`` (a count or a seed; booleans and floats such as 1e6 are refused)."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)) or v < low:
        hint = f" (write {int(v)}, not {v!r})" if isinstance(v, float) and v.is_integer() and v >= low else ""
        raise ValueError(f"{name} = {shown(v)}: must be an integer >= {low}{hint}")
    return int(v)


_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv}
_UNARY: dict[type, Callable[[Any], Any]] = {ast.USub: operator.neg, ast.UAdd: operator.pos}


def _parse_constraint(target: str, expr: str | float) -> tuple[ast.expr | float, set[str]]:
    """An expression over parameter names, numbers, + − × / and parentheses, and its names."""
    if not isinstance(expr, str):
        return _number(f"constraints[{target!r}]", expr), set()
    if len(expr) > MAX_EXPRESSION:
        raise ValueError(f"constraints[{target!r}]: an expression of {len(expr)} characters; "
                         f"at most {MAX_EXPRESSION}")
    try:
        tree = ast.parse(expr, mode="eval").body
    except (SyntaxError, RecursionError, MemoryError):  # MemoryError: the parser's nesting limit
        raise ValueError(f"constraints[{target!r}] = {shown(expr)}: not an expression") from None
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name):
            _check_parameter(node.id, f"constraints[{target!r}] = {expr!r}")
            names.add(node.id)
        elif isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise ValueError(f"constraints[{target!r}] = {expr!r}: {node.value!r} is not a number")
        elif not isinstance(node, (ast.BinOp, ast.UnaryOp, ast.Load, *_BINARY, *_UNARY)):
            raise ValueError(
                f"constraints[{target!r}] = {expr!r}: only parameter names, numbers, + - * / and "
                "parentheses are allowed"
            )
    return tree, names


def _evaluate(node: ast.expr | float, cols: Mapping[str, FloatArray]) -> Any:
    # NumPy scalars, so that 1/0 between constants is inf (refused after) as between columns.
    if isinstance(node, float):
        return np.float64(node)
    if isinstance(node, ast.Constant):
        return np.float64(node.value)  # type: ignore[arg-type]  # only numbers pass the parser
    if isinstance(node, ast.Name):
        return cols[node.id]
    if isinstance(node, ast.UnaryOp):
        return _UNARY[type(node.op)](_evaluate(node.operand, cols))
    assert isinstance(node, ast.BinOp)
    return _BINARY[type(node.op)](_evaluate(node.left, cols), _evaluate(node.right, cols))


def _complete(
    sampled: dict[str, FloatArray], base: Design | None, constraints: Mapping[str, str | float] | None
) -> DesignSamples:
    """Adds the constrained and the fixed parameters to the sampled columns."""
    b = base if base is not None else Design.paper()
    n = len(next(iter(sampled.values())))
    rules: dict[str, tuple[ast.expr | float, set[str]]] = {}
    exprs = {} if constraints is None else constraints
    if not isinstance(exprs, Mapping):
        raise ValueError(f"constraints = {shown(exprs)}: must be a mapping of parameter names")
    for target, expr in exprs.items():
        _check_parameter(target, "constraints")
        if target in sampled:
            raise ValueError(f"constraints: {target} is both sampled and constrained; give it one of the two")
        rules[target] = _parse_constraint(target, expr)
    cols = dict(sampled)
    for p in PARAMETERS:
        if p not in cols and p not in rules:
            cols[p] = np.full(n, float(getattr(b, p)))
    # Constraints may refer to one another: evaluate them in dependency order.
    todo = dict(rules)
    while todo:
        ready = [t for t, (_, names) in todo.items() if names <= cols.keys()]
        if not ready:
            raise ValueError(f"constraints: circular definition among {', '.join(sorted(todo))}")
        for t in ready:
            with np.errstate(all="ignore"):
                value = _evaluate(todo.pop(t)[0], cols)
            cols[t] = np.broadcast_to(np.asarray(value, dtype=np.float64), (n,)).copy()
            bad = np.flatnonzero(~np.isfinite(cols[t]))
            if bad.size:
                raise ValueError(
                    f"constraints[{t!r}] = {shown(exprs[t])} is {cols[t][bad[0]]} for design {bad[0]} "
                    "(a division by zero or an overflow)"
                )
    return DesignSamples({p: np.ascontiguousarray(cols[p], dtype=np.float64) for p in PARAMETERS}, b)


def grid_designs(
    values: Mapping[str, Sequence[float]],
    *,
    base: Design | None = None,
    constraints: Mapping[str, str | float] | None = None,
) -> DesignSamples:
    """Every combination of the given parameter values (mm), the last parameter varying fastest.

    Parameters not named come from ``constraints`` (expressions over parameter names, e.g.
    ``{"L4": "L2", "L5": "L3", "L6": "-L3"}``) or from ``base`` (default: the prototype).

    >>> s = grid_designs({"L2": [100, 110], "L3": [20, 22.5]}, constraints={"L4": "L2"})
    >>> len(s), s.columns["L4"].tolist()
    (4, [100.0, 100.0, 110.0, 110.0])
    """
    if not values:
        raise ValueError("values is empty: name at least one parameter to sweep")
    if all(isinstance(vs, Sized) and not isinstance(vs, (str, bytes)) for vs in values.values()):
        # Counted before the values are converted, as the product is before it is made.
        check_design_count(math.prod(len(vs) for vs in values.values()), "values")
    axes = {name: check_values(name, vs, f"values[{shown(name)}]") for name, vs in values.items()}
    check_design_count(math.prod(len(vs) for vs in axes.values()), "values")
    rows = np.array(list(itertools.product(*axes.values())), dtype=np.float64)
    sampled = {name: rows[:, i].copy() for i, name in enumerate(axes)}
    return _complete(sampled, base, constraints)


def lhs_designs(
    bounds: Mapping[str, tuple[float, float]],
    n: int,
    *,
    seed: int = 0,
    base: Design | None = None,
    constraints: Mapping[str, str | float] | None = None,
) -> DesignSamples:
    """``n`` designs from a Latin hypercube over the given (low, high) bounds (mm): each
    parameter's range is cut into n equal strata and each stratum holds one design, drawn with
    ``np.random.default_rng(seed)``. Other parameters as in :func:`grid_designs`."""
    n = check_count("n", n, 1)
    check_design_count(n, "n")
    seed = check_count("seed", seed, 0)
    if not bounds:
        raise ValueError("bounds is empty: name at least one parameter to sweep")
    checked = {name: check_bounds(name, b, f"bounds[{shown(name)}]") for name, b in bounds.items()}
    rng = np.random.default_rng(seed)
    sampled: dict[str, FloatArray] = {}
    for name, (lo, hi) in checked.items():
        u = (rng.permutation(int(n)) + rng.random(int(n))) / int(n)
        sampled[name] = lo + u * (hi - lo)
    return _complete(sampled, base, constraints)


# ---------------------------------------------------------------------------------------------
# Grids and evaluation


@dataclass(frozen=True)
class GridSpec:
    """How to lay each design's pose grid: :func:`planar2t.design_grid` with these arguments
    (x_P ∈ [0, L1], 0 ≤ y_P ≤ min(L2, L4, y_max)). The paper's global indices use
    ``GridSpec(step=1.0, x_anchor=0.5, y_max=95.0)`` (ERRATA 8)."""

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
            out.append(0.0 if w is None else float(w.area_mm2))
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
        "GEC_Tx": r.GEC["Tx"],
        "GEC_Ty": r.GEC["Ty"],
        "GEP_Tx": r.GEP["Tx"],
        "GEP_Ty": r.GEP["Ty"],
        "GER_Tx/Ty": r.GER["Tx/Ty"],
        "GER_Ty/Tx": r.GER["Ty/Tx"],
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


# ---------------------------------------------------------------------------------------------
# The sweep


def _worker_count(executor: cf.Executor | None) -> int:
    if executor is None:
        return 1
    n = getattr(executor, "_max_workers", None)
    if isinstance(n, int) and n > 0:
        return n
    client = getattr(executor, "_client", None)  # a distributed ClientExecutor
    if client is not None:
        try:
            return max(1, sum(client.nthreads().values()))
        except Exception:  # noqa: BLE001 - a client that cannot answer: fall back
            pass
    return os.cpu_count() or 1


def auto_chunksize(n: int, executor: cf.Executor | None) -> int:
    """Designs per task: 64 in-process (progress and resume granularity); on a pool about four
    tasks per worker (load balance) but at most 4096 designs (a task of ~0.2 s at 1 mm)."""
    if executor is None:
        return max(1, min(n, 64))
    return max(1, min(4096, -(-n // (4 * _worker_count(executor)))))


def _check_start_method(executor: cf.Executor) -> None:
    """A forked worker inherits the parent's rayon pool without its threads and hangs in the
    core's first parallel loop; refuse such a pool up front."""
    ctx = getattr(executor, "_mp_context", None)
    if isinstance(executor, cf.ProcessPoolExecutor) and ctx is not None and ctx.get_start_method() == "fork":
        raise ValueError(
            "executor: a ProcessPoolExecutor with the 'fork' start method deadlocks the core's rayon "
            "pool in the workers; use ProcessPoolExecutor(mp_context=multiprocessing.get_context('spawn')) "
            "or 'forkserver'"
        )


def _fingerprint(items: Sequence[Any], grid: Any, objectives: Sequence[str], norm: str, path: str,
                 chunksize: int) -> str:
    h = hashlib.sha256()
    for x in (repr(grid), repr(list(objectives)), norm, path, str(chunksize)):
        h.update(x.encode())
    for d in items:
        h.update(repr(d).encode())
    return h.hexdigest()


class _ResultsFile:
    """JSON lines: a header naming the sweep, then one line per finished batch.

    Resuming reads the file strictly and never rewrites it: a file that is not this sweep's, or
    holds a line it cannot read as a batch of this sweep, is refused with the line and what is
    wrong. The one exception is a last line without its newline that does not parse: that is a
    write cut short by an interruption, and it is cut off so that the batch is redone."""

    _advice = "delete it or choose another results file"

    def __init__(self, path: Path, header: dict[str, Any], sizes: Sequence[int], width: int) -> None:
        self.path = path
        self.name = f"results file {str(path)!r}"
        self.done: dict[int, list[list[float]]] = {}
        try:
            if path.exists() and path.stat().st_size > 0:
                self._resume(header, sizes, width)
            else:
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_text(json.dumps(header) + "\n", encoding="utf-8")
        except OSError as e:
            raise ValueError(f"{self.name}: {e.strerror or e}") from None

    def _resume(self, header: dict[str, Any], sizes: Sequence[int], width: int) -> None:
        if not self.path.is_file():
            raise ValueError(f"{self.name}: not a regular file")
        first_line: dict[int, int] = {}
        end = 0  # the end of the last line read whole
        whole = True
        with self.path.open("rb") as f:
            for number, raw in enumerate(f, start=1):
                whole = raw.endswith(b"\n")
                try:
                    rec = json.loads(raw.decode("utf-8"))
                except (UnicodeDecodeError, json.JSONDecodeError) as e:
                    if not whole and number > 1:
                        break  # an interrupted write: cut it off, its batch is redone
                    if not whole:
                        what = "header cut at line 1"
                    elif isinstance(e, UnicodeDecodeError):
                        what = f"line {number} is not UTF-8 text"
                    elif not raw.strip():
                        what = f"line {number} is empty"
                    else:
                        what = f"line {number} is not JSON ({e.msg} at column {e.colno})"
                    raise ValueError(f"{self.name}: {what}; {self._advice}") from None
                if number == 1:
                    self._check_header(rec, header)
                else:
                    k, rows = self._check_batch(rec, number, sizes, width)
                    if k in first_line:
                        raise ValueError(f"{self.name}: line {number}: batch {k} again (first at "
                                         f"line {first_line[k]}); {self._advice}")
                    first_line[k] = number
                    self.done[k] = rows
                end += len(raw)
            else:
                if not whole:  # a whole record whose newline was cut: complete it
                    with self.path.open("ab") as out:
                        out.write(b"\n")
                return
        with self.path.open("r+b") as out:
            out.truncate(end)

    def _check_header(self, rec: Any, header: dict[str, Any]) -> None:
        if not isinstance(rec, dict) or rec.get("planar2t_sweep") != 1:
            raise ValueError(f"{self.name}: line 1 is not a planar2t sweep header; {self._advice}")
        if rec.get("fingerprint") != header["fingerprint"]:
            raise ValueError(f"{self.name} holds another sweep (other designs, grid, objectives or "
                             f"chunksize); {self._advice}")

    def _check_batch(self, rec: Any, number: int, sizes: Sequence[int], width: int
                     ) -> tuple[int, list[list[float]]]:
        at = f"{self.name}: line {number}"
        if not isinstance(rec, dict) or set(rec) != {"chunk", "rows"}:
            raise ValueError(f'{at}: not a batch {{"chunk": K, "rows": [...]}}; {self._advice}')
        k, rows = rec["chunk"], rec["rows"]
        if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k < len(sizes):
            raise ValueError(f"{at}: chunk = {shown(k)}, expected a batch number from 0 to "
                             f"{len(sizes) - 1}; {self._advice}")
        if not isinstance(rows, list) or len(rows) != sizes[k]:
            got = f"{len(rows)} rows" if isinstance(rows, list) else f"rows = {shown(rows)}"
            raise ValueError(f"{at}: batch {k} has {got}, expected {sizes[k]}; {self._advice}")
        for i, row in enumerate(rows):
            if not isinstance(row, list) or len(row) != width:
                got = f"{len(row)} fields" if isinstance(row, list) else shown(row)
                raise ValueError(f"{at}: row {i} of batch {k} has {got}, expected {width}; {self._advice}")
            for v in row:
                if isinstance(v, bool) or not isinstance(v, (int, float)):
                    raise ValueError(f"{at}: row {i} of batch {k} holds {shown(v)}, not a number; "
                                     f"{self._advice}")
        return k, rows

    def add(self, k: int, rows: list[list[float]]) -> None:
        try:
            with self.path.open("a", encoding="utf-8") as f:
                f.write(json.dumps({"chunk": k, "rows": rows}) + "\n")
        except OSError as e:
            raise ValueError(f"{self.name}: cannot write: {e.strerror or e}") from None
        self.done[k] = rows


def resume_state(results_file: str | os.PathLike[str]) -> tuple[int, int]:
    """(batches saved, batches in all) of a sweep's results file, e.g. to tell a user how far an
    interrupted sweep got; (0, 0) for a file without a readable header."""
    try:
        with open(results_file, "rb") as f:
            header = json.loads(f.readline().decode("utf-8"))
            saved = sum(1 for line in f if line.endswith(b"\n"))
        total = -(-int(header["designs"]) // int(header["chunksize"]))
    except (OSError, ValueError, KeyError, TypeError, ZeroDivisionError):
        return 0, 0
    return saved, total


class _Reporter:
    def __init__(self, progress: Progress, total: int, done: int) -> None:
        self.callback = progress if callable(progress) else None
        self.total, self.done = total, done
        self.bar: Any = None
        if progress is True:
            try:
                from tqdm.auto import tqdm

                self.bar = tqdm(total=total, initial=done, unit="batch", desc="sweep")
            except ImportError:
                self.bar = None
        self.plain = progress is True and self.bar is None

    def step(self) -> None:
        self.done += 1
        if self.bar is not None:
            self.bar.update(1)
        elif self.plain:
            print(f"\rsweep: {self.done}/{self.total} batches", end="", file=sys.stderr, flush=True)
        if self.callback is not None:
            self.callback(self.done, self.total)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        elif self.plain:
            print(file=sys.stderr)


def sweep(
    designs: DesignSamples | Sequence[Design],
    grid: GridSpec | Grid | Mapping[str, Any] | None = None,
    objectives: Sequence[str] | None = None,
    *,
    executor: cf.Executor | None = None,
    chunksize: int | None = None,
    norm: Literal["spectral", "frobenius"] = "spectral",
    path: Literal["rows", "nodes"] = "rows",
    progress: Progress = False,
    results_file: str | os.PathLike[str] | None = None,
) -> Table:
    """Workspace and global indices of every design, as a dict of (n,) NumPy columns in design
    order: ``design`` (index), ``valid`` (the parameters make a :class:`Design`), the parameters
    of :data:`PARAMETERS`, then the ``objectives`` (names of :data:`OBJECTIVES`; default
    :data:`DEFAULT_OBJECTIVES`). A design without a workspace, or an invalid one, has NaN
    indices and zero poses and areas.

    ``grid``: a :class:`GridSpec` (each design gets its own grid; default 1 mm on half-integer
    x_P), a mapping of its fields, or one :class:`Grid` for all designs. ``executor``: None runs
    the batches here one after another (the core is parallel inside each design); any
    ``concurrent.futures.Executor`` runs them there (``ProcessPoolExecutor``, a Dask
    ``Client.get_executor()``, …). ``chunksize``: designs per task (default
    :func:`auto_chunksize`). ``progress``: True for a progress bar (tqdm when installed), or a
    callable ``(done, total)`` called after each batch — an exception from it stops the sweep.
    ``results_file``: a JSON-lines file of finished batches; a re-run of the same sweep resumes.

    >>> t = sweep([Design.paper()], GridSpec(y_max=95.0), ["GEC_Tx", "area_mm2"])
    >>> round(float(t["GEC_Tx"][0]), 4), float(t["area_mm2"][0])
    (1.8565, 1059.0)
    """
    if isinstance(designs, DesignSamples):
        items: list[Design | None] = designs.designs()
        params = {p: designs.columns[p].copy() for p in PARAMETERS}
        keys: Sequence[Any] = [(designs.row(k), d) for k, d in enumerate(items)]
    else:
        items = list(designs)
        for k, d in enumerate(items):
            if not isinstance(d, Design):
                raise TypeError(f"designs[{k}] must be a planar2t.Design, got {type(d).__name__}")
        params = {p: np.array([float(getattr(d, p)) for d in items]) for p in PARAMETERS}
        keys = items
    n = len(items)
    if n == 0:
        raise ValueError("designs is empty: give at least one design")
    objs = list(DEFAULT_OBJECTIVES if objectives is None else objectives)
    if not objs:
        raise ValueError("objectives is empty: name at least one objective")
    for o in objs:
        if o not in OBJECTIVES:
            raise ValueError(
                f"objectives: unknown objective {o!r}; the objectives are {', '.join(OBJECTIVES)}"
            )
    if len(set(objs)) != len(objs):
        raise ValueError(f"objectives: {objs} names an objective twice")
    if norm not in ("spectral", "frobenius"):
        raise ValueError(f"norm = {norm!r}: must be 'spectral' or 'frobenius'")
    if path not in ("rows", "nodes"):
        raise ValueError(f"path = {path!r}: must be 'rows' or 'nodes'")
    g = _grid_spec(grid)
    if executor is not None:
        _check_start_method(executor)
    if chunksize is None:
        chunksize = auto_chunksize(n, executor)
    chunksize = check_count("chunksize", chunksize, 1)
    starts = list(range(0, n, chunksize))

    store = None
    if results_file is not None:
        fp = _fingerprint(keys, g, objs, norm, path, chunksize)
        header = {"planar2t_sweep": 1, "fingerprint": fp, "designs": n, "chunksize": chunksize,
                  "objectives": objs}
        sizes = [min(chunksize, n - start) for start in starts]
        store = _ResultsFile(Path(results_file), header, sizes, len(objs))
        done: dict[int, list[list[float]]] = store.done
    else:
        done = {}
    todo = [k for k in range(len(starts)) if k not in done]
    reporter = _Reporter(progress, len(starts), len(starts) - len(todo))
    log.info("sweep: %d designs in %d batches of %d, %d to compute (%s)%s", n, len(starts),
             chunksize, len(todo), "in process" if executor is None else type(executor).__name__,
             f", {len(starts) - len(todo)} resumed from {shown(results_file)}"
             if len(todo) < len(starts) and results_file is not None else "")

    def record(k: int, rows: list[list[float]]) -> None:
        if store is not None:
            store.add(k, rows)
        else:
            done[k] = rows
        reporter.step()
        log.debug("sweep: batch %d done (%d of %d)", k, reporter.done, reporter.total)

    def batch(k: int) -> list[Design | None]:
        return items[starts[k] : starts[k] + chunksize]

    try:
        if executor is None:
            for k in todo:
                record(k, _evaluate_chunk(batch(k), g, objs, norm, path))
        else:
            # At most four tasks per worker in flight (all of them with the default chunksize):
            # a small chunksize does not mean thousands of submissions before the first result,
            # nor thousands of cancellations on Ctrl-C.
            queue = iter(todo)
            running: dict[cf.Future[list[list[float]]], int] = {}

            def submit() -> None:
                k = next(queue, None)
                if k is not None:
                    running[executor.submit(_evaluate_chunk, batch(k), g, objs, norm, path)] = k

            for _ in range(4 * _worker_count(executor)):
                submit()
            try:
                while running:
                    finished, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
                    for f in finished:
                        record(running.pop(f), f.result())
                        submit()
            finally:
                for f in running:
                    f.cancel()
    finally:
        reporter.close()
    log.info("sweep: %d designs evaluated", n)

    rows = [row for k in range(len(starts)) for row in done[k]]
    values = np.array(rows, dtype=np.float64).reshape(n, len(objs))
    table: Table = {
        "design": np.arange(n, dtype=np.int64),
        "valid": np.array([d is not None for d in items]),
        **params,
    }
    for i, o in enumerate(objs):
        table[o] = values[:, i].astype(np.int64) if o == "poses" else values[:, i].copy()
    return table


# ---------------------------------------------------------------------------------------------
# Tables on disk


def select(table: Mapping[str, np.ndarray], rows: Any) -> Table:
    """The rows ``rows`` (a boolean mask or indices) of every column."""
    return {k: np.asarray(v)[rows] for k, v in table.items()}


def _cell(v: Any) -> Any:
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    x = float(v)
    return x if math.isfinite(x) else None


def write_csv(table: Mapping[str, np.ndarray], path: str | os.PathLike[str]) -> None:
    """One row per design; floats written exactly (repr), NaN as an empty cell."""
    names = list(table)
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(names)
        for k in range(len(table[names[0]])):
            cells = [_cell(table[c][k]) for c in names]
            w.writerow(["" if c is None else repr(c) if isinstance(c, float) else c for c in cells])


def write_json(table: Mapping[str, np.ndarray], path: str | os.PathLike[str]) -> None:
    """The columns as JSON lists (NaN as null)."""
    data = {k: [_cell(v) for v in np.asarray(col).tolist()] for k, col in table.items()}
    Path(path).write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
