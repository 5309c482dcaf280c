"""The design parameters a sweep varies, and the checks of what a user gives for them.

Parameter names (with a did-you-mean for a mistyped one), value lists, (low, high) bounds,
counts and seeds, and the limit of :data:`MAX_DESIGNS` designs per sweep: each refused with a
ValueError naming the parameter and the value. Units: mm.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np

from .._files import shown

#: The design parameters a sweep can vary (mm); every other parameter comes from the base design.
PARAMETERS: tuple[str, ...] = ("L1", "L2", "L3", "L4", "L5", "L6", "rod_diameter")
_LENGTHS = frozenset(PARAMETERS) - {"L6", "rod_diameter"}

#: The most designs one sweep takes. A sweep holds every design, its key and its row in memory:
#: 10^6 designs on the 1 mm grid take 1.9 GB and 60 s in-process (a 230 MB results file), so
#: 10^7 would not fit a 16 GB machine. A larger study is several sweeps: sub-ranges of one
#: parameter, or Latin hypercubes with different seeds, each with its own results file.
MAX_DESIGNS = 10**6


def _number(name: str, v: Any, unit: str = "mm") -> float:
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} = {shown(v)}: must be a number ({unit})")
    try:
        x = float(v)
    except OverflowError:  # an integer beyond float range
        x = math.inf
    if not math.isfinite(x):
        raise ValueError(f"{name} = {shown(v)}: must be a finite number ({unit})")
    return x


def suggestion(name: Any, known: Iterable[str]) -> str:
    """``; did you mean 'X'?`` for the known name closest to a mistyped one, else ``""``."""
    close = difflib.get_close_matches(name, list(known), n=1) if isinstance(name, str) else []
    return f"; did you mean {close[0]!r}?" if close else ""


def _check_parameter(name: Any, where: str) -> None:
    if name not in PARAMETERS:
        raise ValueError(f"{where}: unknown parameter {shown(name)}{suggestion(name, PARAMETERS)} "
                         f"(the parameters are {', '.join(PARAMETERS)})")


def check_design_count(n: int, where: str) -> None:
    """Refuses a sweep of more than :data:`MAX_DESIGNS` designs, before it is allocated."""
    if n > MAX_DESIGNS:
        raise ValueError(
            f"{where}: {n} designs, more than the limit of {MAX_DESIGNS} per sweep; split the sweep "
            "into several (sub-ranges of one parameter, or Latin hypercubes with other seeds), each "
            "with its own results file"
        )


def _check_length(name: str, lo: float, where: str) -> None:
    if name in _LENGTHS and lo <= 0.0:
        raise ValueError(f"{where} holds {lo:g}: {name} is a length, it must be > 0 mm")
    if name == "rod_diameter" and lo < 0.0:
        raise ValueError(f"{where} holds {lo:g}: rod_diameter must be >= 0 mm")


def check_values(name: str, values: Any, where: str) -> list[float]:
    """The values of parameter ``name`` to sweep, as floats: a non-empty list of finite numbers
    (mm), lengths > 0. ``where`` names the list in errors (``values['L2']``)."""
    _check_parameter(name, where)
    if isinstance(values, (str, bytes, Mapping)) or not isinstance(values, Iterable):
        raise ValueError(f"{where} = {shown(values)}: must be a list of numbers (mm)")
    vs = [_number(f"{where}[{i}]", v) for i, v in enumerate(values)]
    if not vs:
        raise ValueError(f"{where} is empty: give at least one value")
    _check_length(name, min(vs), where)
    return vs


def check_bounds(name: str, bounds: Any, where: str) -> tuple[float, float]:
    """The (low, high) bounds of parameter ``name`` (mm): two finite numbers, low < high,
    lengths > 0. ``where`` names them in errors (``bounds['L2']``)."""
    _check_parameter(name, where)
    if isinstance(bounds, (str, bytes, Mapping)) or not isinstance(bounds, Sequence) or len(bounds) != 2:
        raise ValueError(f"{where} = {shown(bounds)}: must be [low, high], two numbers (mm)")
    lo, hi = (_number(f"{where}[{i}]", v) for i, v in enumerate(bounds))
    if not lo < hi:
        raise ValueError(f"{where} = [{lo:g}, {hi:g}]: low must be < high")
    _check_length(name, lo, where)
    return lo, hi


def check_count(name: str, v: Any, low: int) -> int:
    """An integer >= ``low`` (a count or a seed; booleans and floats such as 1e6 are refused)."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)) or v < low:
        hint = f" (write {int(v)}, not {v!r})" if isinstance(v, float) and v.is_integer() and v >= low else ""
        raise ValueError(f"{name} = {shown(v)}: must be an integer >= {low}{hint}")
    return int(v)
