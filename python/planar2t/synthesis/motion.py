"""Motion patterns of the moving platform and their constraint wrench systems (Sec. II, eqs. 1–3).

A pattern is a set of elementary motions ``Tx, Ty, Tz`` (translations, twist ``[0; e]``) and
``Rx, Ry, Rz`` (rotations about axes through the origin, twist ``[e; 0]``). The 2T pattern of the
paper is ``{Tx, Ty}`` (eq. 2); its constraint wrench system is three couples and a force along Z
(eq. 3).

>>> p = MotionPattern.parse("Tx,Ty")
>>> p.labels, p.dof
(('Tx', 'Ty'), 2)
>>> p.constraint_description
'3 couples + 1 force along Z'
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..results import Result
from . import screw

#: The elementary motions, in canonical order, with their twists [s; s0].
MOTIONS: dict[str, NDArray[np.float64]] = {
    "Tx": np.array([0.0, 0, 0, 1, 0, 0]),
    "Ty": np.array([0.0, 0, 0, 0, 1, 0]),
    "Tz": np.array([0.0, 0, 0, 0, 0, 1]),
    "Rx": np.array([1.0, 0, 0, 0, 0, 0]),
    "Ry": np.array([0.0, 1, 0, 0, 0, 0]),
    "Rz": np.array([0.0, 0, 1, 0, 0, 0]),
}


@dataclass(frozen=True)
class MotionPattern(Result):
    """A platform motion pattern: labels, twist system (eq. 2), constraint wrenches (eq. 3).

    Build one with :meth:`parse`; ``twists`` (dof, 6) and ``wrenches`` (6 − dof, 6) are
    orthonormal bases, rows [s; s0].

    Examples
    --------
    >>> from planar2t.synthesis import MotionPattern
    >>> p = MotionPattern.parse("Ty, Tx")
    >>> p.name, p.dof, p.constraint_description
    ('{Tx, Ty}', 2, '3 couples + 1 force along Z')
    """

    labels: tuple[str, ...]
    twists: NDArray[np.float64] = field(repr=False, compare=False)
    #: Orthonormal basis of the constraint wrench system, the reciprocal of :attr:`twists` (eq. 3).
    wrenches: NDArray[np.float64] = field(repr=False, compare=False)

    @classmethod
    def parse(cls, pattern: str | Sequence[str]) -> MotionPattern:
        """A pattern from ``"Tx,Ty"`` or ``["Tx", "Ty"]``; unknown or repeated motions raise
        ValueError naming ``pattern``."""
        tokens = (
            [t.strip() for t in pattern.split(",")] if isinstance(pattern, str) else list(pattern)
        )
        if not tokens or any(t == "" for t in tokens):
            raise ValueError(
                f"pattern = {pattern!r}: give comma-separated motions from {', '.join(MOTIONS)}"
            )
        for t in tokens:
            if t not in MOTIONS:
                raise ValueError(
                    f"pattern = {pattern!r}: unknown motion {t!r}; the motions are "
                    f"{', '.join(MOTIONS)}"
                )
        if len(set(tokens)) != len(tokens):
            raise ValueError(f"pattern = {pattern!r}: a motion is repeated")
        labels = tuple(m for m in MOTIONS if m in tokens)
        twists = np.array([MOTIONS[m] for m in labels])
        return cls(labels, twists, screw.reciprocal(twists))

    @property
    def dof(self) -> int:
        """The number of independent motions."""
        return len(self.labels)

    @property
    def name(self) -> str:
        """``"{Tx, Ty}"``."""
        return "{" + ", ".join(self.labels) + "}"

    @property
    def constraint_description(self) -> str:
        """The constraint wrench system in words (``"3 couples + 1 force along Z"`` for 2T)."""
        return screw.describe(self.wrenches, "wrench")

    def is_motion(self, twists: NDArray[np.float64]) -> bool:
        """True when the twist system ``twists`` is exactly this pattern's."""
        return screw.same_system(twists, self.twists)
