"""Designs on disk: TOML files with one key per parameter of :class:`planar2t.Design` (mm, rad;
the angle ranges also as ``*_deg`` keys in degrees).

Unknown keys and bad values are refused with a message naming the key, the value and the rule.
A written file (tomli-w, so any ``name`` round-trips) holds only the parameters that were set;
the ones derived from them (L4 = L2, the strokes, ...) follow as comments, angles with degrees.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import tomli_w

from ._core import Design
from ._files import read_toml, shown

#: The keys a design file may hold, with their kinds.
KEYS: dict[str, str] = {
    "L1": "length",
    "L2": "length",
    "L3": "length",
    "L4": "length",
    "L5": "length",
    "L6": "length",
    "rod_diameter": "length",
    "x_A5_range": "range",
    "x_B5_range": "range",
    "theta1_range": "range",
    "theta2_range": "range",
    "limb_planes": "planes",
}


#: Angle ranges may be given in degrees under these keys instead (``theta1_range_deg = [5, 85]``).
DEG_KEYS: dict[str, str] = {"theta1_range_deg": "theta1_range", "theta2_range_deg": "theta2_range"}

#: What a parameter left out of a file becomes (the rule of :class:`Design`'s defaults).
DERIVED: dict[str, str] = {
    "L1": "the prototype's",
    "L2": "the prototype's",
    "L3": "the prototype's",
    "L4": "= L2",
    "L5": "= L3",
    "L6": "= −L3",
    "rod_diameter": "the prototype's",
    "x_A5_range": "[L3, L1 − L3 − L5]",
    "x_B5_range": "[L3 + L5, L1 − L5]",
    "theta1_range": "the prototype's, [π/36, 17π/36]",
    "theta2_range": "the prototype's, [19π/36, 35π/36]",
    "limb_planes": "two planes, (0, 1)",
}

#: The order in which :func:`minimal_settings` tries to leave a parameter to its default:
#: the derived ones first, so that what they derive from is still set when they are tried.
_DROP_ORDER = ("x_A5_range", "x_B5_range", "theta1_range", "theta2_range", "limb_planes",
               "rod_diameter", "L6", "L5", "L4", "L3", "L2", "L1")


#: limb_planes are stored as 32-bit signed integers by the core.
_PLANE_RANGE = (-(2**31), 2**31 - 1)


def _unknown_key(source: str, key: str) -> ValueError:
    known = [*KEYS, *DEG_KEYS, "name", "description"]
    close = difflib.get_close_matches(key, known, n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return ValueError(f"{source}: unknown key {shown(key)}{hint} (the keys are {', '.join(known)})")


def _real(source: str, key: str, v: Any, unit: str) -> float:
    """A finite float from a number of the file (booleans are not numbers here)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{source}: {key} = {shown(v)}: must be a number ({unit})")
    try:
        x = float(v)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        raise ValueError(f"{source}: {key} = {shown(v)}: must be a finite number ({unit})")
    return x


def _pair(source: str, key: str, v: Any, what: str) -> tuple[Any, Any]:
    if not isinstance(v, (list, tuple)) or len(v) != 2:
        raise ValueError(f"{source}: {key} = {shown(v)}: must be {what}")
    return v[0], v[1]


def design_settings(values: Mapping[str, Any], source: str = "design") -> dict[str, Any]:
    """The parameters a mapping sets, checked and normalised (floats, tuples, angles in rad);
    ``name`` and ``description`` are skipped (they must be strings). ``source`` names the
    mapping in errors, each of which also names the key."""
    if not isinstance(values, Mapping):
        raise TypeError(f"{source}: must be a mapping of parameter names, got {type(values).__name__}")
    for k in values:
        if k not in KEYS and k not in DEG_KEYS and k not in ("name", "description"):
            raise _unknown_key(source, k)
    for k in ("name", "description"):
        if k in values and not isinstance(values[k], str):
            raise ValueError(f"{source}: {k} = {shown(values[k])}: must be a string")
    for deg, rad in DEG_KEYS.items():
        if deg in values and rad in values:
            raise ValueError(f"{source}: {deg} and {rad} both given; give one of them")
    out: dict[str, Any] = {}
    for key, kind in KEYS.items():
        deg_key = next((k for k, r in DEG_KEYS.items() if r == key and k in values), None)
        if key not in values and deg_key is None:
            continue
        name = deg_key or key
        v = values[name]
        if kind == "length":
            out[key] = _real(source, key, v, "mm")
        elif kind == "range":
            unit = "deg" if deg_key else ("rad" if key.startswith("theta") else "mm")
            lo, hi = (_real(source, name, e, unit)
                      for e in _pair(source, name, v, f"[low, high], two numbers ({unit})"))
            out[key] = (math.radians(lo), math.radians(hi)) if deg_key else (lo, hi)
        else:
            planes = _pair(source, key, v, "[plane_A, plane_B], two integers")
            if not all(isinstance(e, int) and not isinstance(e, bool) for e in planes):
                raise ValueError(f"{source}: {key} = {shown(v)}: must be [plane_A, plane_B], two integers")
            lo, hi = _PLANE_RANGE
            if not all(lo <= e <= hi for e in planes):
                raise ValueError(
                    f"{source}: {key} = {shown(v)}: plane numbers must be integers from {lo} to {hi}"
                )
            out[key] = (int(planes[0]), int(planes[1]))
    return out


def design_from_mapping(values: Mapping[str, Any], source: str = "design") -> Design:
    """A :class:`Design` from a mapping of parameter names, as a design file holds them.

    Parameters
    ----------
    values : Mapping[str, Any]
        Keys of :data:`KEYS` (lengths in mm, ranges as ``[low, high]`` in mm or rad) or of
        :data:`DEG_KEYS` (angle ranges in degrees), plus optional ``name`` and ``description``
        strings. Left-out parameters take their defaults (:data:`DERIVED`).
    source : str, optional
        What to call the mapping in error messages (a file name, a table).

    Returns
    -------
    Design
        The validated design.

    Raises
    ------
    ValueError
        An unknown key (with the closest known one), a value of the wrong kind, or a design the
        core refuses; the message names ``source``, the key and the value.
    TypeError
        ``values`` is not a mapping.

    Examples
    --------
    >>> from planar2t import design_from_mapping
    >>> d = design_from_mapping({"L2": 120.0, "theta1_range_deg": [10, 80]})
    >>> d.L2, d.L4
    (120.0, 120.0)
    """
    kwargs = design_settings(values, source)
    try:
        return Design(**kwargs)
    except ValueError as e:
        raise ValueError(f"{source}: {e}") from None


def load_design(path: str | Path) -> Design:
    """Reads a design from a TOML file.

    Parameters
    ----------
    path : str or Path
        A TOML file with keys as in :data:`KEYS` or :data:`DEG_KEYS` (mm, rad, or degrees for
        the ``*_deg`` keys); missing keys take their defaults (:data:`DERIVED`).

    Returns
    -------
    Design
        The design the file describes.

    Raises
    ------
    ValueError
        Naming the file: a path that is empty, missing, not a regular file or larger than
        1 MiB, text that is not UTF-8 or not TOML, and every bad key or value (named too).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import planar2t as p2t
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "long.toml"
    >>> _ = path.write_text("L2 = 120.0")
    >>> p2t.load_design(path).L4
    120.0
    """
    values, source = read_toml(path, "design file")
    return design_from_mapping(values, source=source)


def load_design_settings(path: str | Path) -> tuple[Design, dict[str, Any], str | None]:
    """A design file's design, the parameters it sets (normalised) and its ``name``."""
    values, source = read_toml(path, "design file")
    return design_from_mapping(values, source), design_settings(values, source), values.get("name")


def minimal_settings(design: Design) -> dict[str, Any]:
    """The fewest parameters that give back ``design``: each one that its default (derived from
    the others) reproduces is left out."""
    settings: dict[str, Any] = dict(design.to_dict())
    for key in _DROP_ORDER:
        trial = {k: v for k, v in settings.items() if k != key}
        try:
            same = Design(**trial) == design
        except ValueError:
            same = False
        if same:
            settings = trial
    return settings


def _toml_value(value: Any) -> str:
    # tomli-w formats (and escapes) each scalar; a pair stays on one line.
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_toml_value(e) for e in value) + "]"
    return tomli_w.dumps({"v": value})[len("v = "):].rstrip("\n")


def _toml_line(key: str, value: Any) -> str:
    return f"{key} = {_toml_value(value)}"


def settings_to_toml(design: Design, settings: Mapping[str, Any], name: str | None = None) -> str:
    """TOML text of the parameters ``settings`` sets, then, as comments, what the others derive to
    for ``design``; angle ranges carry their degrees in a comment. Written with tomli-w, so any
    ``name`` (quotes, backslashes, non-ASCII) round-trips."""
    lines = ["# planar2t design: lengths in mm, angles in rad (or *_deg keys in degrees)"]
    if name is not None:
        lines.append(_toml_line("name", name))
    values = design.to_dict()
    for key in KEYS:
        if key in settings:
            line = _toml_line(key, settings[key])
            if key in DEG_KEYS.values():
                line += f"  # [{', '.join(f'{math.degrees(a):.6g}' for a in settings[key])}] deg"
            lines.append(line)
    derived = [k for k in KEYS if k not in settings]
    if derived:
        lines.append("# not set, so derived:")
        for key in derived:
            shown = _toml_line(key, values[key])
            if key in DEG_KEYS.values():
                shown += f" = [{', '.join(f'{math.degrees(a):.6g}' for a in values[key])}] deg"
            lines.append(f"#   {shown}  ({DERIVED[key]})")
    return "\n".join(lines) + "\n"


def design_to_toml(design: Design, name: str | None = None) -> str:
    """The TOML text of a design with only the parameters its defaults do not reproduce.

    The parameters left out follow as comments with the values they derive to (angles also in
    degrees); :func:`load_design` reads the text back to an equal design.

    Parameters
    ----------
    design : Design
        The design to write.
    name : str, optional
        A ``name`` key to put first (any string round-trips).

    Returns
    -------
    str
        TOML text, lengths in mm and angles in rad.

    Examples
    --------
    >>> import planar2t as p2t
    >>> text = p2t.design_to_toml(p2t.design_from_mapping({"L2": 120.0}))
    >>> text.splitlines()[1]
    'L2 = 120.0'
    """
    return settings_to_toml(design, minimal_settings(design), name)


def save_design(design: Design, path: str | Path, name: str | None = None) -> None:
    """Writes a design to a TOML file, as :func:`design_to_toml` formats it.

    The text goes to a temporary file beside ``path`` first, so a failed write leaves any
    existing file whole.

    Parameters
    ----------
    design : Design
        The design to write.
    path : str or Path
        The file to write (replaced if it exists).
    name : str, optional
        A ``name`` key for the file.

    Raises
    ------
    ValueError
        The file cannot be written; the message names it and the reason.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import planar2t as p2t
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "paper.toml"
    >>> p2t.save_design(p2t.Design.paper(), path, name="prototype")
    >>> p2t.load_design(path) == p2t.Design.paper()
    True
    """
    p = Path(path)
    tmp = p.with_name(f".{p.name}.tmp")
    try:
        tmp.write_text(design_to_toml(design, name), encoding="utf-8")
        tmp.replace(p)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        raise ValueError(f"design file {str(p)!r}: cannot write: {e.strerror or e}") from None
