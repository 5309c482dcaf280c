"""Files that a user names (design files, sweep configs, the home state file): read within
limits, so that any path or content gives the parsed data or a ValueError naming the file, never
a hang, a MemoryError or a RecursionError; and values shown short in the messages about them.
"""

from __future__ import annotations

import os
import reprlib
import stat
import sys
from pathlib import Path
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as tomllib

#: The largest file read (bytes). A design file is a few hundred bytes, a sweep config or a home
#: state file a few kilobytes; the limit keeps ``/dev/zero`` or a mistaken data file from filling
#: memory.
MAX_BYTES = 1 << 20

_short = reprlib.Repr()
_short.maxlevel = 3
_short.maxlist = _short.maxtuple = _short.maxdict = 6
_short.maxstring = _short.maxother = 60
_short.maxlong = 40


def shown(value: Any) -> str:
    """``repr(value)`` cut to a readable length (deep or long values end in ``...``)."""
    return _short.repr(value)


def check_path(path: Any, what: str) -> Path:
    """``path`` as a Path, refusing what names no file (None, an empty string)."""
    if isinstance(path, bytes) or not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"{what} must be a path (str or os.PathLike), got {type(path).__name__}")
    if os.fspath(path) == "":
        raise ValueError(f"{what}: the path is '' (empty); name a file")
    return Path(path)


def read_bytes(path: str | os.PathLike[str], what: str, limit: int = MAX_BYTES) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes. The type is checked before the
    file is opened (opening a FIFO waits for a writer) and at most ``limit + 1`` bytes are read
    (a file may grow after the check)."""
    p = check_path(path, what)
    name = f"{what} {str(p)!r}"
    try:
        st = os.stat(p)
        if not stat.S_ISREG(st.st_mode):
            raise ValueError(f"{name}: not a regular file (a directory, device or pipe)")
        if st.st_size > limit:
            raise ValueError(f"{name}: {st.st_size} bytes, more than the limit of {limit} bytes")
        with open(p, "rb") as f:
            data = f.read(limit + 1)
    except OSError as e:
        raise ValueError(f"{name}: {e.strerror or e}") from None
    if len(data) > limit:
        raise ValueError(f"{name}: more than the limit of {limit} bytes")
    return data


def parse(data: bytes, source: str) -> dict[str, Any]:
    """The TOML document in ``data``; ``source`` names it in errors."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        column = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
        raise ValueError(
            f"{source}: not UTF-8 text: byte 0x{data[e.start]:02x} at line {line}, column {column}"
        ) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{source}: not valid TOML: {e}") from None
    except RecursionError:
        # tomllib descends once per nested array or inline table.
        raise ValueError(f"{source}: arrays or tables nested too deeply to read") from None
    except ValueError as e:  # e.g. an integer beyond Python's digit limit
        raise ValueError(f"{source}: not readable TOML: {e}") from None


def read_toml(path: str | os.PathLike[str], what: str) -> tuple[dict[str, Any], str]:
    """The TOML mapping of the file at ``path`` and the name to give it in messages
    (``what 'path'``); ``what`` says what the file is ("design file", "config file")."""
    data = read_bytes(path, what)
    source = f"{what} {str(path)!r}"
    return parse(data, source), source
