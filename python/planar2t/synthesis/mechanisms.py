"""Mechanisms: limbs joining a predefined base and platform, their platform twist system, DOF,
motion type and mobility.

For limbs with twist systems ``T_i`` and wrench systems ``W_i = T_i^r``:

- the platform's twist system is ``∩ T_i`` (eq. 2), checked equal to ``(∪ W_i)^r`` (eq. 1);
- the loop mobility follows the modified Grübler–Kutzbach formula
  ``M = d(n − g − 1) + Σ f_i + ν − ζ`` with ``g`` one-DOF joints (``Σ f_i = g``), ``n = g − k + 2``
  links for ``k`` limbs, the order ``d = 6 − λ`` where ``λ`` (the common constraints) is the
  dimension of the wrench system reciprocal to *all* joints (λ = 4, d = 2 for Fig. 3),
  ``ν = Σ (dim W_i − λ) − (dim ∪W_i − λ)`` the redundant constraints, and ``ζ = 0``: as in the
  paper, ``M`` counts the idle (passive) DOFs, reported separately as ``M − DOF``;
- and numerically, as the dimension of the joint-rate null space of the loop closure at generic
  configurations (``screw.loop_mobility``); both must agree.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..results import Result
from . import screw
from .joints import sample_limb_twists
from .limbs import Limb, motion_type
from .motion import MotionPattern


@dataclass(frozen=True)
class Mobility(Result):
    """The terms of the modified Grübler–Kutzbach formula and the numerical mobility.

    Examples
    --------
    >>> from planar2t.synthesis import synthesize
    >>> synthesize().mechanism("PPa-PPa").mobility
    Mobility(common_constraints=4, order=2, links=4, joints=4, redundant=0, formula=2, numeric=2)
    """

    #: Common constraints λ.
    common_constraints: int
    #: Order d = 6 − λ.
    order: int
    #: Links n (base and platform included).
    links: int
    #: One-DOF joints g.
    joints: int
    #: Redundant constraints ν.
    redundant: int
    #: M by the formula (ζ = 0).
    formula: int
    #: M as the null-space dimension of the loop closure.
    numeric: int


@dataclass(frozen=True)
class Mechanism(Result):
    """A parallel mechanism with predefined base and platform, at generic configurations.

    ``twists`` (DOF, 6) is the platform's twist system at one sampled configuration.

    Examples
    --------
    >>> from planar2t.synthesis import synthesize
    >>> m = synthesize().mechanism("PPa-PPa")
    >>> m.group, m.limb_names, m.platform_twist, m.dof, m.idle_dof
    ('fig3', ('PPa', 'PPa'), ('Tx', 'Ty'), 2, 0)
    """

    name: str
    group: str
    limbs: tuple[Limb, ...]
    #: Motion type of the platform's twist system, e.g. ("Tx", "Ty").
    platform_twist: tuple[str, ...]
    platform_twist_description: str
    platform_wrench_description: str
    dof: int
    mobility: Mobility
    #: ∩ T_i equals (∪ W_i)^r at every sample.
    systems_agree: bool
    #: Every sample gave the same platform twist, DOF and mobility.
    stable: bool
    #: max |t ∘ w| over the platform twist basis and the union of the limbs' wrench systems.
    max_reciprocity_residual: float
    twists: NDArray[np.float64] = field(repr=False, compare=False)

    @property
    def loop_mobility(self) -> int:
        """M of the modified Grübler–Kutzbach formula (checked equal to the numerical value)."""
        return self.mobility.formula

    @property
    def idle_dof(self) -> int:
        """Loop DOFs that do not move the platform: M − DOF."""
        return self.mobility.formula - self.dof

    @property
    def limb_names(self) -> tuple[str, ...]:
        """The limbs' names, base-to-platform limbs in listing order."""
        return tuple(limb.name for limb in self.limbs)


def mechanism_name(limbs: Sequence[Limb]) -> str:
    """``"PPa-PPa"``: the limbs' names joined by hyphens, as in the paper's tables."""
    return "-".join(limb.name for limb in limbs)


@dataclass(frozen=True)
class _Run:
    """One generic configuration's results."""

    platform: NDArray[np.float64]
    union: NDArray[np.float64]
    agree: bool
    residual: float
    mobility: Mobility

    @property
    def signature(self) -> tuple[object, ...]:
        return (motion_type(screw.motion_labels(self.platform)), self.mobility)


def _sample(limbs: Sequence[Limb], rng: np.random.Generator) -> _Run:
    joint_twists = [sample_limb_twists(limb.joints, rng) for limb in limbs]
    limb_twists = [screw.span(t) for t in joint_twists]
    limb_wrenches = [screw.reciprocal(t) for t in limb_twists]
    platform = screw.intersection(limb_twists)  # eq. 2
    union = screw.union(limb_wrenches)  # eq. 1
    agree = screw.same_system(platform, screw.reciprocal(union))
    residual = float(np.abs(screw.reciprocal_products(platform, union)).max(initial=0.0))
    all_joints = np.vstack(joint_twists)
    lam = 6 - screw.rank(all_joints)
    g, k = all_joints.shape[0], len(limbs)
    n = g - k + 2
    nu = sum(w.shape[0] - lam for w in limb_wrenches) - (union.shape[0] - lam)
    order = 6 - lam
    formula = order * (n - g - 1) + g + nu
    mob = Mobility(lam, order, n, g, nu, formula, screw.loop_mobility(joint_twists))
    return _Run(platform, union, agree, residual, mob)


def analyse_mechanism(
    limbs: Sequence[Limb], group: str, rng: np.random.Generator, samples: int
) -> Mechanism:
    """The platform twist and wrench systems, DOF, motion type and mobility of limbs joining one
    base to one platform, at ``samples`` generic configurations (each limb placed anew).

    Parameters
    ----------
    limbs : sequence of Limb
        The limbs, as :func:`synthesize` classifies them.
    group : str
        The group to record.
    rng : numpy.random.Generator
        Source of the generic configurations.
    samples : int
        Configurations tried; ``stable`` says whether they agreed.

    Returns
    -------
    Mechanism
        Platform twist (eq. 2) and wrench (eq. 1) systems, DOF and mobility.

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t.synthesis import analyse_mechanism, synthesize
    >>> ppa = next(lb for lb in synthesize().limbs if lb.name == "PPa")
    >>> m = analyse_mechanism([ppa, ppa], "fig3", np.random.default_rng(0), 3)
    >>> m.name, m.platform_twist, m.loop_mobility
    ('PPa-PPa', ('Tx', 'Ty'), 2)
    """
    runs = [_sample(limbs, rng) for _ in range(samples)]
    first = runs[0]
    return Mechanism(
        name=mechanism_name(limbs),
        group=group,
        limbs=tuple(limbs),
        platform_twist=tuple(screw.motion_labels(first.platform)),
        platform_twist_description=screw.describe(first.platform, "twist"),
        platform_wrench_description=screw.describe(first.union, "wrench"),
        dof=first.platform.shape[0],
        mobility=first.mobility,
        systems_agree=all(r.agree for r in runs),
        stable=len({r.signature for r in runs}) == 1,
        max_reciprocity_residual=max(r.residual for r in runs),
        twists=first.platform,
    )


def covers_pattern(mechanism: Mechanism, pattern: MotionPattern) -> bool:
    """True when the platform's twist system is exactly the pattern."""
    return pattern.is_motion(mechanism.twists)
