"""Files the command line writes: checked before the work that fills them, and a failure to
write one turned into an error that names it (the CLI prints "cannot write F: why", exit 2)."""

from __future__ import annotations

import contextlib
import errno
import os
from collections.abc import Iterator
from pathlib import Path


class OutputError(OSError):
    """A file that could not be written; ``str()`` names it and says why."""

    def __init__(self, path: str | Path, code: int | None, why: str) -> None:
        super().__init__(code, why, str(path))

    def __str__(self) -> str:
        return f"cannot write {self.filename}: {self.strerror}"


def _error(path: str | Path, e: OSError) -> OutputError:
    return OutputError(path, e.errno, e.strerror or str(e))


def check_writable(path: str | Path, option: str) -> Path:
    """``path`` as a Path once it is known to be writable: ValueError for an empty name (it names
    ``option``), :class:`OutputError` for a missing folder, a folder in its place or a refusal by
    the file system. A file that does not exist yet is created and removed again, so that the
    check asks the file system itself (a read-only mount, /proc) rather than guessing."""
    if not str(path).strip():
        raise ValueError(f"{option} must name a file, got {str(path)!r}")
    p = Path(path)
    if p.is_dir():
        raise OutputError(p, errno.EISDIR, "it is a folder")
    if not p.parent.is_dir():
        raise OutputError(p, errno.ENOENT, f"no folder {str(p.parent)!r}")
    if p.exists() or p.is_symlink():  # a dangling link: writing creates its target
        if p.exists() and not os.access(p, os.W_OK):
            raise OutputError(p, errno.EACCES, os.strerror(errno.EACCES))
        return p
    try:
        os.close(os.open(p, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except OSError as e:
        raise _error(p, e) from None
    os.unlink(p)
    return p


@contextlib.contextmanager
def writing(path: str | Path) -> Iterator[None]:
    """Turns an OSError raised while writing ``path`` into an :class:`OutputError` naming it (a
    full disk fails on the buffered write's flush, where Python's error names no file)."""
    try:
        yield
    except OutputError:
        raise
    except OSError as e:  # a BrokenPipeError included: a FIFO's reader gone, not stdout
        raise _error(path, e) from e
