"""Argument conversion shared by the API: array-likes of real numbers to float64 (N, 2), and
scalar numbers and choice strings checked by name before they reach the core."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

#: The choices of the ``norm``, ``path`` and ``mode`` arguments.
NORMS = ("spectral", "frobenius")
PATHS = ("rows", "nodes")
MODES = ("up", "down")


def as_pairs(name: str, value: Any) -> npt.NDArray[np.float64]:
    """``value`` as a C-contiguous float64 array of shape (N, 2).

    Lists, tuples and integer or floating arrays of any memory order are converted (a copy only
    when needed); complex, boolean, object and string data are refused with a TypeError naming
    ``name``; a wrong shape or an empty array with a ValueError. NaN and inf are refused by the
    core, which names the first offending row.
    """
    if isinstance(value, np.ndarray):
        arr = value
    else:
        try:
            arr = np.asarray(value)
        except (TypeError, ValueError) as e:
            raise TypeError(f"{name} must be an array of shape (N, 2) of real numbers: {e}") from None
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{name} must hold real numbers (integer or float), got dtype {arr.dtype}")
    if arr.ndim == 1 and arr.shape[0] == 2:
        raise ValueError(f"{name} must have shape (N, 2), got {arr.shape}; for one point use [[x, y]]")
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{name} must have shape (N, 2), got {arr.shape}")
    if arr.shape[0] == 0:
        raise ValueError(f"{name} is empty: shape {arr.shape}; give at least one point")
    return np.ascontiguousarray(arr, dtype=np.float64)


def real(name: str, value: Any) -> float:
    """``value`` as a float when it is a real number (Python or NumPy int or float), else a
    TypeError naming ``name``: a bool, a string or a list is not a coordinate.

    >>> real("x_P", 97), real("y_P", np.float32(80.0))
    (97.0, 80.0)
    """
    kind = type(value)
    # The common cases first, by exact type (a bool's is not int): ik() and fk() are hot scalar
    # calls, and the isinstance checks below cost 1 µs, four times the call itself.
    if kind is float or kind is int:
        return float(value)
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        return float(value)  # a 0-d array of a number, e.g. from a reduction
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__} {value!r}")
    return float(value)


def text(name: str, value: Any, choices: tuple[str, ...]) -> str:
    """``value`` when it is a string (the core names a string it does not know), else a
    TypeError naming ``name`` and the choices.

    >>> text("norm", "spectral", ("spectral", "frobenius"))
    'spectral'
    """
    if not isinstance(value, str):
        raise TypeError(f"{name} must be one of {', '.join(map(repr, choices))}, got "
                        f"{type(value).__name__} {value!r}")
    return value


def reason_code(code: Any) -> int:
    """A reason code as the core reads it: an integer in [0, 2³²), or a ValueError naming it.

    Parameters
    ----------
    code : int
        A reason code (Python or NumPy integer).

    Returns
    -------
    int
        The code.

    Raises
    ------
    ValueError
        When it is not an integer in [0, 2³²) (a bool, a float, a negative number).

    Examples
    --------
    >>> reason_code(np.uint32(3))
    3
    """
    if isinstance(code, (bool, np.bool_)) or not isinstance(code, (int, np.integer)) \
            or not 0 <= int(code) < 2**32:
        raise ValueError(f"code = {code!r}: a reason code is an integer in [0, 2**32)")
    return int(code)
