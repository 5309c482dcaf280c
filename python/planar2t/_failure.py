"""How a command fails: the one line on stderr, or with ``--json`` one JSON object, and the exit
status. Every command of the CLI (analysis and robot) reports its failure through :func:`fail`, so
that the text and the JSON forms say the same thing.

The text form is ``planar2t: <what>: <message>``; the JSON form is one line,
``{"error": <kind>, "message": <message>}`` plus ``"parameter"`` (the option or argument at
fault) or ``"constraints"`` (the mechanism's violated constraints) when they are known.
"""

from __future__ import annotations

import json
import re
import sys
from typing import Literal

from ._logs import end_progress

Kind = Literal["bad_input", "unreachable", "safety", "hardware", "interrupted", "internal"]

#: Each kind's exit status (an interruption's is 128 + the signal's number, given by the caller)
#: and the word its text line starts with.
KINDS: dict[str, tuple[int | None, str]] = {
    "bad_input": (2, "error: "),
    "unreachable": (3, "unreachable: "),
    "safety": (4, "refused: "),
    "hardware": (5, "hardware: "),
    "interrupted": (None, ""),  # the message says "interrupted by SIGINT"
    "internal": (70, "internal error: "),
}

# argparse says "argument Y: ..." or "argument --step: ..."; our own checks start with the option.
_PARAMETER = re.compile(r"^(?:argument (?P<arg>[^:\s]+(?:/[^:\s]+)*):|(?P<opt>--[a-z][\w-]*)\b)")


def parameter_of(message: str) -> str | None:
    """The option or argument a bad-input message names first, or None."""
    m = _PARAMETER.match(message)
    return None if m is None else m.group("arg") or m.group("opt")


def fail(as_json: bool, kind: Kind, message: str, *, code: int | None = None,
         parameter: str | None = None, constraints: list[str] | None = None) -> int:
    """Writes the failure to stderr and returns its exit status.

    Parameters
    ----------
    as_json : bool
        ``--json`` was given: one JSON object instead of the text line.
    kind : str
        One of :data:`KINDS`.
    message : str
        What went wrong, on one line, without the "planar2t: " prefix.
    code : int, optional
        The exit status; required for "interrupted" (128 + the signal's number), else the kind's.
    parameter : str, optional
        The option or argument at fault (bad input); found in ``message`` when not given.
    constraints : list of str, optional
        The violated constraints (unreachable), e.g. ``["stroke_A", "theta1"]``.

    Returns
    -------
    int
        The exit status.
    """
    default, word = KINDS[kind]
    status = code if code is not None else default
    if status is None:
        raise ValueError(f"code is required for a failure of kind {kind!r}")
    end_progress()
    if as_json:
        obj: dict[str, object] = {"error": kind, "message": message}
        if parameter is None and kind == "bad_input":
            parameter = parameter_of(message)
        if parameter is not None:
            obj["parameter"] = parameter
        if constraints is not None:
            obj["constraints"] = list(constraints)
        print(json.dumps(obj), file=sys.stderr)
    else:
        print(f"planar2t: {word}{message}", file=sys.stderr)
    return status
