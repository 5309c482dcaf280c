"""Where the package's log records go while a CLI command runs.

The library only logs (``logging.getLogger("planar2t.<module>")``) and is silent by default: the
package's ``__init__`` puts a NullHandler on "planar2t". The CLI decides: ``-v`` shows INFO on
stderr, ``-vv`` DEBUG. Without ``-v`` a long phase still shows on a terminal: the homing records
("planar2t.robot", which would otherwise leave a two-minute silence) become one progress line on
stderr, rewritten in place and cleared (:func:`end_progress`) before the command's output or
failure line, which would otherwise continue it on the terminal; ``-q`` turns that off.
"""

from __future__ import annotations

import contextlib
import logging
import sys
from collections.abc import Iterator
from typing import TextIO

#: The package's root logger.
ROOT = "planar2t"
#: The loggers whose INFO records are shown as a progress line on a terminal without ``-v``.
PROGRESS = ("planar2t.robot",)


class ProgressLine(logging.Handler):
    """Shows each record as the one line ``planar2t: <message>`` rewritten in place."""

    def __init__(self, stream: TextIO) -> None:
        super().__init__(logging.INFO)
        self.stream = stream
        self.shown = False

    def emit(self, record: logging.LogRecord) -> None:
        try:
            self.stream.write(f"\r\x1b[Kplanar2t: {record.getMessage()}")
            self.stream.flush()
            self.shown = True
        except (OSError, ValueError):  # a terminal gone: the command itself reports nothing more
            pass

    def clear(self) -> None:
        """Erases the line, so that the command's own output and failure line start clean."""
        if self.shown:
            self.shown = False
            with contextlib.suppress(OSError, ValueError):
                self.stream.write("\r\x1b[K")
                self.stream.flush()


#: The progress line of the running command, if one is shown.
_active: list[ProgressLine] = []


def end_progress() -> None:
    """Clears the progress line, if one is shown, before other output goes to the terminal."""
    for progress in _active:
        progress.clear()


def _is_tty(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, OSError, ValueError):  # a closed or replaced stderr
        return False


@contextlib.contextmanager
def logging_for(verbose: int, *, quiet: bool = False) -> Iterator[None]:
    """Routes the package's records to stderr for one command.

    Parameters
    ----------
    verbose : int
        How many ``-v``: 0 silent (a progress line on a terminal), 1 INFO, 2 or more DEBUG.
    quiet : bool
        ``-q``: no progress line either.
    """
    root = logging.getLogger(ROOT)
    added: list[tuple[logging.Logger, logging.Handler]] = []
    old_level = root.level
    progress: ProgressLine | None = None
    if verbose > 0:
        handler: logging.Handler = logging.StreamHandler(sys.stderr)
        handler.setFormatter(logging.Formatter("planar2t: %(levelname)s %(name)s: %(message)s"))
        root.setLevel(logging.DEBUG if verbose > 1 else logging.INFO)
        added.append((root, handler))
    elif not quiet and _is_tty(sys.stderr):
        progress = ProgressLine(sys.stderr)
        _active.append(progress)
        root.setLevel(logging.INFO)
        added += [(logging.getLogger(name), progress) for name in PROGRESS]
    for logger, h in added:
        logger.addHandler(h)
    try:
        yield
    finally:
        for logger, h in added:
            logger.removeHandler(h)
        root.setLevel(old_level)
        if progress is not None:
            progress.clear()
            _active.remove(progress)
