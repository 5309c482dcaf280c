"""Resuming a sweep: its fingerprint and its JSON-lines results file, one line per finished batch.

The file format is fixed: a header ``{"planar2t_sweep": 1, "fingerprint": ..., "designs": ...,
"chunksize": ..., "objectives": [...]}``, then ``{"chunk": K, "rows": [...]}`` per batch; files
written by earlier versions resume as long as the fingerprint is computed the same way.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .._files import shown


def _fingerprint(items: Sequence[Any], grid: Any, objectives: Sequence[str], norm: str, path: str,
                 chunksize: int) -> str:
    """SHA-256 of all that decides a batch's rows: the grid, the objectives, norm, path,
    chunksize and every design (with its sampled parameters, for :class:`DesignSamples`).
    Results files hold it, so it must not change: it hashes reprs, and the repr of a
    :class:`GridSpec` names its class, not the module it lives in."""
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
