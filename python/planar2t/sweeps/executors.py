"""Where a sweep's batches run: in-process or on a ``concurrent.futures.Executor``
(``ProcessPoolExecutor``, a Dask ``Client.get_executor()``), with the batch size and worker
count that suit it and a refusal of the pools that would deadlock the core.
"""

from __future__ import annotations

import concurrent.futures as cf
import os
from collections.abc import Callable, Iterable
from typing import Any, TypeVar

#: What a batch's task returns.
T = TypeVar("T")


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


def run_batches(
    executor: cf.Executor | None,
    todo: Iterable[int],
    fn: Callable[..., T],
    args: Callable[[int], tuple[Any, ...]],
    record: Callable[[int, T], None],
) -> None:
    """Runs ``fn(*args(k))`` for every batch ``k`` of ``todo``: here one after another when
    ``executor`` is None, else on the executor; ``record(k, result)`` takes each result as it
    finishes. An exception from ``fn`` or ``record`` (Ctrl-C included) cancels what is queued."""
    if executor is None:
        for k in todo:
            record(k, fn(*args(k)))
        return
    # At most four tasks per worker in flight (all of them with the default chunksize):
    # a small chunksize does not mean thousands of submissions before the first result,
    # nor thousands of cancellations on Ctrl-C.
    queue = iter(todo)
    running: dict[cf.Future[T], int] = {}

    def submit() -> None:
        k = next(queue, None)
        if k is not None:
            running[executor.submit(fn, *args(k))] = k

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
