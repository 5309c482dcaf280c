"""A sweep's progress: a tqdm bar when installed (else one line on stderr) or a callback."""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

#: What ``sweep(progress=...)`` takes: True for a bar, False for none, or a callable
#: ``(done, total)`` called after each batch.
Progress = bool | Callable[[int, int], None]


class _Reporter:
    """Tells the bar, the stderr line or the callback of each finished batch."""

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
