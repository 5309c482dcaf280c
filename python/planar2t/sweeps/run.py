"""The sweep itself: checks its arguments, plans the batches, skips those a results file holds,
runs the rest on the executor with progress and logging, and assembles the table.
"""

from __future__ import annotations

import concurrent.futures as cf
import logging
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np

from .._core import Design, Grid
from .._files import shown
from ..names import OLD_SPELLING, Columns, current
from .evaluate import DEFAULT_OBJECTIVES, OBJECTIVES, GridSpec, _evaluate_chunk, _grid_spec
from .executors import _check_start_method, auto_chunksize, run_batches
from .parameters import PARAMETERS, check_count
from .progress import Progress, _Reporter
from .resume import _fingerprint, _ResultsFile
from .sampling import DesignSamples
from .tables import Table

# The package's name, as before the split into modules: users' logging configurations name it.
log = logging.getLogger("planar2t.sweeps")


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
    """Workspace and global indices of every design (eqs. 35–37), on any executor.

    Parameters
    ----------
    designs : DesignSamples or sequence of Design
        The designs, e.g. from :func:`grid_designs` or :func:`lhs_designs`.
    grid : GridSpec, mapping or Grid, optional
        A :class:`GridSpec` (each design gets its own grid; default 1 mm on half-integer x_P),
        a mapping of its fields, or one :class:`Grid` for all designs.
    objectives : sequence of str, optional
        Keys of :data:`OBJECTIVES` (default :data:`DEFAULT_OBJECTIVES`); 0.1's spellings
        ("GER_Tx/Ty") are accepted with a DeprecationWarning.
    executor : concurrent.futures.Executor, optional
        None runs the batches here one after another (the core is parallel inside each design);
        any executor runs them there (``ProcessPoolExecutor``, a Dask ``Client.get_executor()``).
    chunksize : int, optional
        Designs per task (default :func:`auto_chunksize`).
    norm : {"spectral", "frobenius"}, default "spectral"
        The norm of LECI.
    path : {"rows", "nodes"}, default "rows"
        As for :func:`planar2t.workspace`.
    progress : bool or callable, default False
        True for a progress bar (tqdm when installed), or a callable ``(done, total)`` called
        after each batch; an exception from it stops the sweep.
    results_file : path, optional
        A JSON-lines file of finished batches; a re-run of the same sweep resumes from it.

    Returns
    -------
    dict of str to ndarray, shape (n,)
        Columns in design order: ``design`` (index), ``valid`` (the parameters make a
        :class:`Design`), the parameters of :data:`PARAMETERS` (mm), then the objectives. A
        design without a workspace, or an invalid one, has NaN indices and zero poses and areas.

    Raises
    ------
    ValueError
        For an unknown objective, norm or path, an empty sweep, a results file of another sweep.
    TypeError
        When a design is not a :class:`Design`.

    Examples
    --------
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
    if isinstance(objectives, str):  # one objective named, not its letters (as workspace's fields)
        objectives = [objectives]
    objs = [current(o) for o in (DEFAULT_OBJECTIVES if objectives is None else objectives)]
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
        # Hashed as 0.1 spelled them ("GER_Tx/Ty"), so that its results files still resume.
        fp = _fingerprint(keys, g, [OLD_SPELLING.get(o, o) for o in objs], norm, path, chunksize)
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

    def arguments(k: int) -> tuple[Any, ...]:  # batch k's designs, then what every batch shares
        return items[starts[k] : starts[k] + chunksize], g, objs, norm, path

    try:
        run_batches(executor, todo, _evaluate_chunk, arguments, record)
    finally:
        reporter.close()
    log.info("sweep: %d designs evaluated", n)

    rows = [row for k in range(len(starts)) for row in done[k]]
    values = np.array(rows, dtype=np.float64).reshape(n, len(objs))
    table: Table = Columns({
        "design": np.arange(n, dtype=np.int64),
        "valid": np.array([d is not None for d in items]),
        **params,
    })
    for i, o in enumerate(objs):
        table[o] = values[:, i].astype(np.int64) if o == "poses" else values[:, i].copy()
    return table
