"""Joint types of the synthesis (eq. 4) placed in the XOY plane, and their qualification test
against a platform's constraint wrench system (eqs. 5–7).

- ``P``: a prismatic joint along a direction ``s_P`` in XOY: twist ``[0; s_P]``.
- ``R``: a revolute joint with axis along Z through a point ``r`` of XOY: ``[e_z; r × e_z]``.
- ``Pa``: a parallelogram whose moving bar translates along a circle; its velocity is
  perpendicular to the rods (at angle θ to X), ``s_Pa = (−sin θ, cos θ, 0)``: twist ``[0; s_Pa]``,
  a direction that changes with the configuration.

Twists are taken at generic configurations: random placements drawn from a seeded generator,
several samples, lengths in mm (R points in a 200 mm square, the prototype's scale).

>>> import numpy as np
>>> JOINTS["R"].twist(np.random.default_rng(0)).shape
(6,)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..results import Result
from . import screw

#: Half the side of the square (mm) in which R axes are placed.
R_PLACEMENT_MM = 100.0

#: Two prismatic directions count as parallel below this |sin| of their angle (Sec. II's rule).
PARALLEL_SIN = 1e-3


def _p_twist(rng: np.random.Generator) -> NDArray[np.float64]:
    phi = rng.uniform(0.0, np.pi)
    return np.array([0.0, 0.0, 0.0, np.cos(phi), np.sin(phi), 0.0])


def _r_twist(rng: np.random.Generator) -> NDArray[np.float64]:
    x, y = rng.uniform(-R_PLACEMENT_MM, R_PLACEMENT_MM, size=2)
    # [s_R; r_R × s_R] with s_R = e_z, r_R = (x, y, 0): r × e_z = (y, −x, 0)  (eq. 4)
    return np.array([0.0, 0.0, 1.0, y, -x, 0.0])


def _pa_twist(rng: np.random.Generator) -> NDArray[np.float64]:
    theta = rng.uniform(0.0, np.pi)
    return np.array([0.0, 0.0, 0.0, -np.sin(theta), np.cos(theta), 0.0])


@dataclass(frozen=True)
class JointType:
    """A one-DOF joint type of the alphabet.

    Parameters
    ----------
    letter : str
        Its letter in limb names: ``"P"``, ``"R"`` or ``"Pa"``.
    name : str
        Its name (``"prismatic"``, ...).
    description : str
        Its twist in words.
    fixed_direction : bool
        True for a joint with a fixed direction whose parallelism Sec. II rules out (P).

    Examples
    --------
    >>> from planar2t.synthesis import JOINTS
    >>> JOINTS["Pa"].name, JOINTS["P"].fixed_direction
    ('parallelogram', True)
    """

    letter: str
    name: str
    description: str
    #: True for a joint with a fixed direction whose parallelism is ruled out by Sec. II (P).
    fixed_direction: bool

    def twist(self, rng: np.random.Generator) -> NDArray[np.float64]:
        """The joint's twist [s; s0] (rad/s, mm/s per unit rate) at a random generic placement."""
        return _SAMPLERS[self.letter](rng)


_SAMPLERS = {"P": _p_twist, "R": _r_twist, "Pa": _pa_twist}

#: The known joint types, by letter.
JOINTS: dict[str, JointType] = {
    "P": JointType("P", "prismatic", "slider along a direction in XOY, twist [0; s_P]", True),
    "R": JointType(
        "R", "revolute", "axis along Z through a point of XOY, twist [e_z; r × e_z]", False
    ),
    "Pa": JointType(
        "Pa", "parallelogram", "bar translating along a circle, twist [0; s_Pa(θ)]", False
    ),
}


def parse_alphabet(alphabet: str | Sequence[str]) -> tuple[str, ...]:
    """Joint letters from ``"P,R,Pa"`` or a sequence; the order given is the naming and ordering
    order of limbs.

    Parameters
    ----------
    alphabet : str or sequence of str
        Comma-separated letters of :data:`JOINTS`, or a sequence of them.

    Returns
    -------
    tuple of str
        The letters in the order given.

    Raises
    ------
    ValueError
        An unknown or repeated letter, naming ``alphabet``.

    Examples
    --------
    >>> from planar2t.synthesis import parse_alphabet
    >>> parse_alphabet("P, R, Pa"), parse_alphabet(["Pa", "P"])
    (('P', 'R', 'Pa'), ('Pa', 'P'))
    """
    letters = (
        [t.strip() for t in alphabet.split(",")] if isinstance(alphabet, str) else list(alphabet)
    )
    if not letters or any(t == "" for t in letters):
        raise ValueError(
            f"alphabet = {alphabet!r}: give comma-separated joint letters from {', '.join(JOINTS)}"
        )
    for t in letters:
        if t not in JOINTS:
            raise ValueError(
                f"alphabet = {alphabet!r}: unknown joint {t!r}; the joints are {', '.join(JOINTS)}"
            )
    if len(set(letters)) != len(letters):
        raise ValueError(f"alphabet = {alphabet!r}: a joint letter is repeated")
    return tuple(letters)


def sample_limb_twists(
    letters: Sequence[str], rng: np.random.Generator
) -> NDArray[np.float64]:
    """The twists (g, 6) of a limb's joints at one generic configuration, honouring Sec. II's rule
    that two P joints of one limb are not parallel (so no three are): placements that break it are
    drawn again."""
    while True:
        t = np.array([JOINTS[j].twist(rng) for j in letters]).reshape(len(letters), 6)
        dirs = [t[i, 3:5] for i, j in enumerate(letters) if JOINTS[j].fixed_direction]
        if all(
            abs(a[0] * b[1] - a[1] * b[0]) > PARALLEL_SIN
            for k, a in enumerate(dirs)
            for b in dirs[k + 1 :]
        ):
            return t


#: Canonical wrenches tried to name a failed constraint: couples about the axes, then forces along
#: the axes through the origin.
CANONICAL_WRENCHES: dict[str, NDArray[np.float64]] = {
    "couple about X": np.array([0.0, 0, 0, 1, 0, 0]),
    "couple about Y": np.array([0.0, 0, 0, 0, 1, 0]),
    "couple about Z": np.array([0.0, 0, 0, 0, 0, 1]),
    "force along X": np.array([1.0, 0, 0, 0, 0, 0]),
    "force along Y": np.array([0.0, 1, 0, 0, 0, 0]),
    "force along Z": np.array([0.0, 0, 1, 0, 0, 0]),
}


@dataclass(frozen=True)
class JointQualification(Result):
    """The result of eqs. 5–7 for one joint type: does every constraint wrench of the platform do
    zero virtual work on the joint's twist, at every sampled configuration?

    Parameters
    ----------
    letter : str
        The joint type.
    qualified : bool
        Whether it passes.
    max_virtual_power : float
        max |$_joint ∘ $_wrench| over samples and the wrench basis (relative to unit screws).
    violated : tuple of str
        Canonical constraints of the system that the joint violates.

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t.synthesis import MotionPattern, qualify_joint
    >>> q = qualify_joint("R", MotionPattern.parse("Tx,Ty").wrenches, np.random.default_rng(0), 5)
    >>> q.qualified, q.violated
    (False, ('couple about Z',))
    """

    letter: str
    qualified: bool
    #: max |$_joint ∘ $_wrench| over samples and the wrench basis (mm, relative to unit screws).
    max_virtual_power: float
    #: Canonical constraints of the system that the joint violates ("couple about Z" for R in 2T).
    violated: tuple[str, ...]


def qualify_joint(
    letter: str, wrenches: NDArray[np.float64], rng: np.random.Generator, samples: int
) -> JointQualification:
    """Eqs. 5–7: the joint qualifies when ``$_joint ∘ $_w ≡ 0`` for every constraint wrench
    ``$_w`` of the platform, at every one of ``samples`` generic placements. Zero is judged
    relative to the screws' sizes: ``|a ∘ b| ≤ tol · |a| · |b|``.

    Parameters
    ----------
    letter : str
        A joint letter of :data:`JOINTS`.
    wrenches : ndarray, shape (k, 6)
        The platform's constraint wrench system (eq. 3), rows [f; m].
    rng : numpy.random.Generator
        Source of the generic placements.
    samples : int
        Number of placements tried.

    Returns
    -------
    JointQualification
        Whether it qualifies, the largest virtual power and the constraints it violates.

    Examples
    --------
    For the 2T pattern a parallelogram qualifies, a revolute joint does not:

    >>> import numpy as np
    >>> from planar2t.synthesis import MotionPattern, qualify_joint
    >>> w = MotionPattern.parse("Tx,Ty").wrenches
    >>> [qualify_joint(j, w, np.random.default_rng(0), 5).qualified for j in ("P", "R", "Pa")]
    [True, False, True]
    """
    twists = np.array([JOINTS[letter].twist(rng) for _ in range(samples)])
    scale = np.linalg.norm(twists, axis=1)[:, None] * np.linalg.norm(wrenches, axis=1)[None, :]
    power = np.abs(screw.reciprocal_products(twists, wrenches))
    qualified = bool(np.all(power <= screw.TOL * scale))
    violated = tuple(
        name
        for name, w in CANONICAL_WRENCHES.items()
        if screw.contains(wrenches, w)
        and np.any(
            np.abs(screw.reciprocal_products(twists, w))
            > screw.TOL * np.linalg.norm(twists, axis=1)
        )
    )
    return JointQualification(letter, qualified, float(power.max(initial=0.0)), violated)
