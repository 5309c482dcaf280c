"""Sweep tables (dicts of (n,) NumPy columns): row selection, and CSV and JSON files."""

from __future__ import annotations

import csv
import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

#: A sweep's result: one (n,) column per name, rows in design order.
Table = dict[str, np.ndarray]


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
