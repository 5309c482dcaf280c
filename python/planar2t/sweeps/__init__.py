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

One module per job; this package re-exports their public names:

- :mod:`.parameters`: the parameters a sweep varies and the checks of their values;
- :mod:`.expressions`: the constraint expressions, parsed and evaluated without ``eval``;
- :mod:`.sampling`: grids and Latin hypercubes of designs (:class:`DesignSamples`);
- :mod:`.evaluate`: one design's objectives on its grid (:class:`GridSpec`, :data:`OBJECTIVES`);
- :mod:`.executors`: batch sizes, worker counts and running batches on an executor;
- :mod:`.resume`: the results file and the fingerprint that lets a sweep resume;
- :mod:`.progress`: the progress bar or callback;
- :mod:`.tables`: row selection, CSV and JSON files of a table;
- :mod:`.run`: :func:`sweep`, which puts them together.
"""

from __future__ import annotations

from .evaluate import DEFAULT_OBJECTIVES, OBJECTIVES, GridSpec, evaluate_design
from .executors import auto_chunksize
from .expressions import MAX_EXPRESSION
from .parameters import (
    MAX_DESIGNS,
    PARAMETERS,
    check_bounds,
    check_count,
    check_design_count,
    check_values,
    suggestion,
)
from .progress import Progress
from .resume import resume_state
from .run import sweep
from .sampling import DesignSamples, grid_designs, lhs_designs
from .tables import Table, select, write_csv, write_json

__all__ = [
    "DEFAULT_OBJECTIVES",
    "MAX_DESIGNS",
    "MAX_EXPRESSION",
    "OBJECTIVES",
    "PARAMETERS",
    "DesignSamples",
    "GridSpec",
    "Progress",
    "Table",
    "auto_chunksize",
    "check_bounds",
    "check_count",
    "check_design_count",
    "check_values",
    "evaluate_design",
    "grid_designs",
    "lhs_designs",
    "resume_state",
    "select",
    "suggestion",
    "sweep",
    "write_csv",
    "write_json",
]
