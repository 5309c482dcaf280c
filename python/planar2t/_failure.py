"""How a command fails: the one line on stderr, or with ``--json`` one JSON object, and the exit
status. Every command of the CLI (analysis and robot) reports its failure through :func:`fail`, so
that the text and the JSON forms say the same thing.

The text form is ``planar2t: <what>: <message>``; the JSON form is one line,
``{"error": <kind>, "message": <message>}`` plus ``"parameter"`` (the option, argument or
parameter at fault: ``--step``, ``x_P``, ``L2``) or ``"constraints"`` (the mechanism's violated
constraints) when they are known.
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

# argparse says "argument Y: ...", "argument --step: ..." or "the following arguments are required:
# XB5, ..."; our own checks start with the option; the core's (rust/src/error.rs, InvalidParameter)
# with "name = value: rule".
_PARAMETER = re.compile(
    r"^(?:argument (?P<arg>[^:\s]+(?:/[^:\s]+)*):|the following arguments are required: (?P<req>[^,\s]+)"
    r"|(?P<opt>--[a-z][\w-]*)\b|(?P<name>[A-Za-z_]\w*) = [^:]*:)")


#: The positional arguments' metavars (``planar2t ik X Y``, ``fk XA5 XB5``, ``move X Y``, ``draw X Y``)
#: and the quantities they are, as the help and the core's messages name them: a failure names
#: ``x_P`` whether argparse (``argument X: ...``) or the core (``x_P = nan: ...``) refused it.
QUANTITY_OF_METAVAR: dict[str, str] = {"X": "x_P", "Y": "y_P", "XA5": "x_A5", "XB5": "x_B5"}


def parameter_of(message: str) -> str | None:
    """The option (``--step``), argument (``x_P``) or parameter (``L2``) a bad-input message
    names first, or None."""
    m = _PARAMETER.match(message)
    if m is None:
        return None
    name = m.group("arg") or m.group("req") or m.group("opt") or m.group("name")
    return QUANTITY_OF_METAVAR.get(name, name)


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
