"""The exceptions of planar2t, defined in Python so that users can catch them without the extension.

The Rust core raises :class:`UnreachableError` through ``pyo3::import_exception!``; every other bad
argument is a plain :class:`ValueError` or :class:`TypeError` naming the parameter.
"""

from __future__ import annotations


class UnreachableError(ValueError):
    """A pose or a joint pair the mechanism cannot take.

    Raised by the scalar calls (:func:`planar2t.ik`, :func:`planar2t.fk`, ...); the batch calls
    return NaN and a reason code instead. A :class:`ValueError`, so ``except ValueError`` catches it.

    Parameters
    ----------
    message : str
        What was asked and which constraints failed.
    reason : int, optional
        Bit mask of the violated constraints (see :data:`planar2t.REASON_BITS`); 0 if unknown.

    Attributes
    ----------
    reason : int
        The bit mask.
    constraints : list of str
        The names of its bits, e.g. ``["stroke_A", "theta1"]``.

    Examples
    --------
    >>> import planar2t as p2t
    >>> try:
    ...     p2t.ik(p2t.Design.paper(), 500.0, 90.0)
    ... except p2t.UnreachableError as e:
    ...     print(e.reason, e.constraints)
    12 ['stroke_A', 'stroke_B']
    """

    def __init__(self, message: str, reason: int = 0) -> None:
        super().__init__(message)
        self.reason = int(reason)

    @property
    def constraints(self) -> list[str]:
        """The names of the violated constraints, in bit order."""
        from ._core import reason_names

        return reason_names(self.reason)
