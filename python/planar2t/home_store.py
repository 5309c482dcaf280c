"""Homing that outlives a process, and is never assumed: a state file plus a token in servo RAM.

The multi-turn count of a servo survives as long as it stays powered, so a home found by one
command stays true for the next one, unless the servo was power-cycled or rebooted in between.
Those two are exactly what resets RAM. So when a robot is homed, a random 32-bit token is written
to RAM of both servos (Indirect Data 53–56, addresses 658–661: plain RAM while Indirect Address
53–56 keep their defaults, which point at them) and saved, with the encoder reference of each
axis, in a JSON file under a key naming the port and the servos (ID, model number, firmware).
A later command restores the home only if it reads the same token back from both servos; a
power cycle or reboot leaves 0 there, and the home is reported lost, not assumed.

The file is ``$PLANAR2T_STATE``, else ``$XDG_STATE_HOME/planar2t/homes.json``, else
``~/.local/state/planar2t/homes.json``; it is replaced atomically (write, fsync, rename).
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ._files import read_bytes

#: Indirect Data 53 (MX(2.0) and X series): the first of the four token bytes.
TOKEN_ADDRESS = 658
TOKEN_SIZE = 4


def default_path() -> Path:
    """Where homes are kept unless a path is given (see the module docstring)."""
    if os.environ.get("PLANAR2T_STATE"):
        return Path(os.environ["PLANAR2T_STATE"])
    base = os.environ.get("XDG_STATE_HOME") or os.path.join(os.path.expanduser("~"), ".local",
                                                            "state")
    return Path(base) / "planar2t" / "homes.json"


def new_token() -> int:
    """A random non-zero 32-bit token (0 is what RAM holds after power-on)."""
    return secrets.randbits(32) | 1


class HomeStore:
    """Saved homes, one per key. ``path``: the JSON file (default :func:`default_path`)."""

    def __init__(self, path: str | Path | None = None) -> None:
        self.path = Path(path) if path is not None else default_path()

    def _load(self) -> dict[str, Any]:
        # A file that is not a state file is refused, never replaced by put(): it may be the
        # user's (a mistyped --state or $PLANAR2T_STATE).
        if not os.path.lexists(self.path):
            return {}
        name = f"home state file {str(self.path)!r}"
        try:
            data = json.loads(read_bytes(self.path, "home state file").decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as e:
            raise ValueError(f"{name}: not JSON ({e}); if it is a planar2t state file, delete it "
                             "and home again; else choose another --state") from None
        if not isinstance(data, dict):
            raise ValueError(f"{name}: holds {type(data).__name__}, not a planar2t state file (an "
                             "object of homes); choose another --state")
        return data

    def get(self, key: str) -> dict[str, Any] | None:
        """The saved entry of ``key`` (token, refs, transmission), or None."""
        entry = self._load().get(key)
        return entry if isinstance(entry, dict) else None

    def put(self, key: str, entry: dict[str, Any] | None) -> None:
        """Save (or with ``None`` forget) the entry of ``key``; other keys are kept."""
        data = self._load()
        if entry is None:
            if key not in data:
                return
            del data[key]
        else:
            data[key] = entry
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=self.path.parent, prefix=".homes.", suffix=".tmp")
        except OSError as e:
            raise ValueError(f"cannot write the home state file {self.path}: "
                             f"{e.strerror or e}") from None
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                json.dump(data, fh, indent=1)
                fh.flush()
                os.fsync(fh.fileno())
            os.replace(tmp, self.path)
        except BaseException as exc:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            if isinstance(exc, OSError):
                raise ValueError(f"cannot write the home state file {self.path}: "
                                 f"{exc.strerror or exc}") from None
            raise


def robot_key(url: str, servos: Sequence[tuple[int, int, int]]) -> str:
    """The key of a robot: its port (resolved when it is a device path) and ``(id, model
    number, firmware)`` of each servo."""
    where = os.path.realpath(url) if url.startswith("/") else url
    return where + "|" + ",".join(f"{i}:{m}:{f}" for i, m, f in servos)
