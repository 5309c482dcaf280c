"""Limbs: combinations (not permutations, Sec. II) of joint types, their twist and wrench systems,
and their class for a motion pattern.

- *qualified*: every joint passes eqs. 5–7 and the limb's twist system is the whole pattern
  (at least as many independent joints as the pattern's DOF: ``6 − 4 = 2`` for 2T);
- *supporting*: some joint fails eqs. 5–7 (the "unqualified supporting legs" of the R class), but
  the limb's twist system contains the pattern, so a qualified limb can complete the constraint;
- *rejected*: neither (e.g. PR: its twist system holds only one translation).

Names follow the paper's convention, read off its lists (PaPP, RPP, PaRR, PRPa): joints that
occur once come first, then repeated ones; ties in alphabet order. Limbs are ordered as the paper
lists them: by number of joints, number of distinct joint types, which types, then their counts.

>>> limb_name(("P", "Pa", "Pa"), ("P", "R", "Pa")), limb_name(("P", "P", "Pa"), ("P", "R", "Pa"))
('PPaPa', 'PaPP')
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from itertools import combinations_with_replacement
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from ..results import Result
from . import screw
from .joints import JointQualification, sample_limb_twists
from .motion import MotionPattern

LimbClass = Literal["qualified", "supporting", "rejected"]


def motion_type(labels: Sequence[str]) -> tuple[str, ...]:
    """Motion labels with configuration-dependent directions folded: ``T(0.6, 0.8, 0)`` → ``T*``.
    Two generic configurations agree on this even where the directions themselves differ."""
    return tuple(lab if len(lab) == 2 else lab[0] + "*" for lab in labels)


def limb_name(joints: Sequence[str], alphabet: Sequence[str]) -> str:
    """The paper's name of a joint combination: single joints first, then repeated ones.

    Parameters
    ----------
    joints : sequence of str
        The joint letters, in any order.
    alphabet : sequence of str
        The alphabet, whose order breaks ties.

    Returns
    -------
    str
        The limb's name.

    Examples
    --------
    >>> from planar2t.synthesis import limb_name
    >>> limb_name(("P", "P", "Pa"), ["P", "R", "Pa"]), limb_name(("Pa", "P"), ["P", "R", "Pa"])
    ('PaPP', 'PPa')
    """
    counts = Counter(joints)
    order = sorted(counts, key=lambda j: (counts[j], alphabet.index(j)))
    return "".join(j * counts[j] for j in order)


def limb_order_key(joints: Sequence[str], alphabet: Sequence[str]) -> tuple[object, ...]:
    """The paper's listing order: (joints, distinct types, which types, their counts)."""
    counts = Counter(joints)
    kinds = sorted(alphabet.index(j) for j in counts)
    return (len(joints), len(kinds), kinds, [counts[alphabet[k]] for k in kinds])


def joint_combinations(
    alphabet: Sequence[str], n_joints: int
) -> list[tuple[str, ...]]:
    """Every multiset of ``n_joints`` joints from ``alphabet`` (Sec. II: combinations, not
    permutations), in the paper's order.

    Parameters
    ----------
    alphabet : sequence of str
        The joint letters.
    n_joints : int
        Joints per limb.

    Returns
    -------
    list of tuple of str
        The combinations, in the paper's listing order.

    Examples
    --------
    >>> from planar2t.synthesis import joint_combinations
    >>> joint_combinations(["P", "R", "Pa"], 2)
    [('P', 'P'), ('R', 'R'), ('Pa', 'Pa'), ('P', 'R'), ('P', 'Pa'), ('R', 'Pa')]
    """
    combos = combinations_with_replacement(alphabet, n_joints)
    return sorted(combos, key=lambda c: limb_order_key(c, alphabet))


@dataclass(frozen=True)
class Limb(Result):
    """One limb: its joints, its systems at a generic configuration and its class.

    ``kind`` is ``"qualified"`` (all its joints pass eqs. 5–7), ``"supporting"`` or
    ``"rejected"``; ``twists`` (dof, 6) and ``wrenches`` (wrench_dim, 6) are orthonormal bases
    of the limb's twist system and its reciprocal at one generic configuration, rows [s; s0].

    Examples
    --------
    >>> from planar2t.synthesis import synthesize
    >>> limb = next(lb for lb in synthesize().limbs if lb.name == "PPa")
    >>> limb.kind, limb.dof, limb.motion, limb.wrench_dim
    ('qualified', 2, ('Tx', 'Ty'), 4)
    """

    name: str
    joints: tuple[str, ...]
    kind: LimbClass
    #: Joints that fail eqs. 5–7 for the pattern.
    unqualified_joints: tuple[str, ...]
    dof: int
    #: Motion type of the limb's twist system, e.g. ("Tx", "Ty", "Rz").
    motion: tuple[str, ...]
    twist_description: str
    wrench_description: str
    #: Dimension of the limb's constraint wrench system (4 for qualified 2T limbs).
    wrench_dim: int
    #: Why the limb has its class, in words.
    reason: str
    #: True when every sample gave the same dimensions and motion type.
    stable: bool
    twists: NDArray[np.float64] = field(repr=False, compare=False)
    wrenches: NDArray[np.float64] = field(repr=False, compare=False)

    @property
    def n_joints(self) -> int:
        """The number of one-DOF joints."""
        return len(self.joints)


def analyse_limb(
    joints: tuple[str, ...],
    alphabet: Sequence[str],
    pattern: MotionPattern,
    qualification: dict[str, JointQualification],
    rng: np.random.Generator,
    samples: int,
) -> Limb:
    """A limb's twist system (span of its joints' twists), wrench system (its reciprocal) and
    class, at ``samples`` generic configurations (the first one is kept as the limb's systems)."""
    per_sample = []
    for _ in range(samples):
        t = screw.span(sample_limb_twists(joints, rng))
        w = screw.reciprocal(t)
        per_sample.append((t, w, tuple(screw.motion_labels(t)), screw.contains(t, pattern.twists)))
    signature = {(s[0].shape[0], s[1].shape[0], motion_type(s[2]), s[3]) for s in per_sample}
    t, w, motion, covers = per_sample[0]
    bad = tuple(j for j in dict.fromkeys(joints) if not qualification[j].qualified)
    if covers and not bad:
        kind: LimbClass = "qualified"
        reason = f"every joint passes eqs. 5-7 and the limb moves in {pattern.name}"
    elif covers:
        kind = "supporting"
        violated = sorted({v for j in bad for v in qualification[j].violated})
        reason = (
            f"{', '.join(bad)} fail{'s' if len(bad) == 1 else ''} eqs. 5-7 "
            f"({', '.join(violated)}), but the limb's twist system contains {pattern.name}"
        )
    else:
        kind = "rejected"
        reason = (
            f"its twist system ({screw.describe(t, 'twist')}) does not contain {pattern.name}"
        )
    return Limb(
        name=limb_name(joints, alphabet),
        joints=joints,
        kind=kind,
        unqualified_joints=bad,
        dof=t.shape[0],
        motion=motion,
        twist_description=screw.describe(t, "twist"),
        wrench_description=screw.describe(w, "wrench"),
        wrench_dim=w.shape[0],
        reason=reason,
        stable=len(signature) == 1,
        twists=t,
        wrenches=w,
    )
