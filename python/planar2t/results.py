"""What every result of planar2t is: a frozen dataclass with ``to_dict()``.

A result's fields are named by :mod:`planar2t.names`; ``to_dict()`` gives them by those keys,
nested results as dicts, tuples as lists, NumPy scalars as Python numbers, and arrays (a batch's
columns, a map) as they are. The dict answers 0.1's spellings with a DeprecationWarning.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import fields
from typing import Any, ClassVar

from .names import Columns, deprecated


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


class Renamed:
    """An attribute of 0.1 under its new name: reading it warns and reads ``new``, until 0.3.

    Examples
    --------
    >>> import warnings
    >>> from planar2t import Design, singularity
    >>> s = singularity(Design.paper(), 97.5, 80.0)
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     old = s.det_JQ
    >>> old == s.det_JQ_normalised, w[0].category.__name__
    (True, 'DeprecationWarning')
    """

    def __init__(self, new: str, why: str = "") -> None:
        self.new = new
        self.__doc__ = f"Deprecated: :attr:`{new}`{f' ({why})' if why else ''}."

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        if obj is None:
            return self
        deprecated(f"{type(obj).__name__}.{self.name}", self.new)
        return getattr(obj, self.new)


class OldDict(Result):
    """A result that planar2t 0.1 returned as a dict: ``r[key]`` still reads it, with a
    DeprecationWarning naming the attribute, until 0.3.

    Examples
    --------
    >>> import warnings
    >>> from planar2t import RMSE
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     steps = RMSE(0.03, 0.04, 0.05, 0.01, 0.02, 100)["steps"]
    >>> steps, w[0].category.__name__
    (100, 'DeprecationWarning')
    """

    __slots__ = ()
    #: How 0.1 reached the dict, for the warning: ``"rmse()"``.
    _OLD_CALL: ClassVar[str] = ""
    #: 0.1's keys spelled otherwise now: old key → (attribute, conversion of its value or None).
    _OLD_KEYS: ClassVar[Mapping[str, tuple[str, Callable[[Any], Any] | None]]] = {}

    def __getitem__(self, key: str) -> Any:
        """Deprecated: 0.1's dict value of ``key`` (the ``to_dict()`` value); read the attribute."""
        new, convert = self._OLD_KEYS.get(key, (key, None))
        value = self._old_value(new)  # a KeyError, as 0.1's dict gave, comes before any warning
        deprecated(f"{self._OLD_CALL}[{key!r}]", f"{self._OLD_CALL}.{new}")
        return value if convert is None else convert(value)

    def _old_value(self, name: str) -> Any:
        """0.1's value of a key: the ``to_dict()`` value (0.1 gave plain dicts and lists)."""
        return self.to_dict()[name]
