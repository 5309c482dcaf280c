"""What every result of planar2t is: a frozen dataclass with ``to_dict()``.

A result's fields are named by :mod:`planar2t.names`; ``to_dict()`` gives them by those keys,
nested results as dicts, tuples as lists, NumPy scalars as Python numbers, and arrays (a batch's
columns, a map) as they are. The dict answers 0.1's spellings with a DeprecationWarning.
"""

from __future__ import annotations

from dataclasses import fields
from typing import Any

from .names import Columns


def _plain(v: Any) -> Any:
    """A value as ``to_dict()`` gives it (see the module's docstring)."""
    to_dict = getattr(v, "to_dict", None)
    if callable(to_dict):
        return to_dict()
    if isinstance(v, tuple):
        return [_plain(x) for x in v]
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    item = getattr(v, "item", None)
    if callable(item) and getattr(v, "ndim", None) == 0:
        return item()
    return v


class Result:
    """The base of every result class: ``to_dict()`` over the dataclass fields.

    Examples
    --------
    >>> from planar2t import Design, singularity
    >>> sorted(singularity(Design.paper(), 97.5, 80.0).to_dict())
    ['cases', 'det_JQ_normalised', 'det_JX_normalised', 'kind', 'margin']
    """

    __slots__ = ()

    def to_dict(self) -> Columns[Any]:
        """The fields by key (see :mod:`planar2t.names`).

        Returns
        -------
        dict
            ``{key: value}`` in field order; arrays as they are.
        """
        return Columns({f.name: _plain(getattr(self, f.name)) for f in fields(self)})  # type: ignore[arg-type]
