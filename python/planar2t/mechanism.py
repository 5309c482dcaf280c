"""Any two-limb planar mechanism of P, R and Pa joints, described and analysed by the general
engine of the Rust core (``rust/src/mechanism/``): IK, FK, J_Q, J_X, J, singularities, LCI, the
error model and the workspace, with the same API shape as the 2-PPa's closed forms.

A limb is a serial chain from ``base`` to its platform attachment: a frame starts at ``base``
with orientation 0; a ``P`` joint moves it by q·(cos angle, sin angle), a ``Pa`` joint by
rod·(cos q, sin q) (q is the rods' angle), an ``R`` joint turns it by q; after each joint the
frame moves by the joint's ``offset`` (a link, in the frame's axes after the joint). The chain
closes at P + ``attach``. ``branch`` (+1 or −1) is the sign of the determinant of the limb's
Jacobian over its free joints and picks the IK's working branch (the 2-PPa: θ1 acute is +1,
θ2 obtuse −1). A 3-joint limb without R has an idle DOF: ``locked = (joint, value)`` holds one
passive joint at a value (the documented rule; the engine refuses an unresolved idle DOF).

Units: mm and rad. Reason codes use the 2-PPa's bits (:data:`REASON_BITS` names them for any
mechanism), so that the two engines' codes compare equal on the 2-PPa.

>>> import planar2t as p2t
>>> m = p2t.Mechanism.from_design(p2t.Design.paper())
>>> round(ik(m, 110.0, 90.0).actuated[0] + 17.5, 3)
83.911
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from . import _core
from ._arrays import NORMS, PATHS, as_pairs, real, reason_code, text
from ._core import Design, Grid
from .errors import UnreachableError
from .names import Columns, deprecated
from .results import Renamed, Result
from .workspace import _GlobalMeans

FloatArray = npt.NDArray[np.float64]
JointType = Literal["P", "R", "Pa"]

#: The map fields of :func:`workspace`: the actuated joints, then the local indices.
FIELDS: tuple[str, ...] = tuple(_core.MECHANISM_FIELDS)
#: Reason bits by name (the 2-PPa's bits, read for any mechanism).
REASON_BITS: dict[str, int] = dict(_core.MECHANISM_REASON_BITS)
#: A node is singularity-free when its margin (a |sine|) is at least this.
SINGULARITY_MARGIN: float = float(_core.MECHANISM_SINGULARITY_MARGIN)


def _pair(where: str, v: Any) -> tuple[float, float]:
    if (
        not isinstance(v, (list, tuple))
        or len(v) != 2
        or not all(isinstance(e, (int, float)) and not isinstance(e, bool) for e in v)
    ):
        raise ValueError(f"{where} = {v!r}: must be two numbers")
    return (float(v[0]), float(v[1]))


@dataclass(frozen=True)
class Joint:
    """One joint of a limb: a slider (P), a revolute (R) or a parallelogram (Pa).

    The values are checked when a :class:`Mechanism` is built, not here.

    Attributes
    ----------
    type : {"P", "R", "Pa"}
        The joint's kind. Its variable q is the slide (P, mm), the turn of the frame (R, rad) or
        the rods' angle (Pa, rad).
    range : tuple of float, default (−π, π)
        The limits (low, high) of q: mm for P, rad for R and Pa.
    angle : float, default 0.0
        P only: the slide's direction in the frame before the joint (rad); the frame moves by
        q·(cos angle, sin angle).
    rod : float, default 0.0
        Pa only: the rods' length ℓ (mm); the frame moves by ℓ·(cos q, sin q).
    half_bar : float, default 0.0
        Pa only: the half length of the two bars (mm); the rods sit at ±half_bar from the bar's
        centre (for the interference check).
    offset : tuple of float, default (0.0, 0.0)
        The link after the joint, (x, y) in the frame's axes after it (mm).

    Examples
    --------
    >>> j = Joint("Pa", range=(0.1, 1.5), rod=100.0, half_bar=22.5)
    >>> j.type, j.rod, j.offset
    ('Pa', 100.0, (0.0, 0.0))
    """

    type: JointType
    range: tuple[float, float] = (-math.pi, math.pi)
    angle: float = 0.0
    rod: float = 0.0
    half_bar: float = 0.0
    offset: tuple[float, float] = (0.0, 0.0)

    def to_dict(self) -> dict[str, Any]:
        """The joint as a ``[[limbs.joints]]`` table of :func:`mechanism_to_toml`.

        Returns
        -------
        dict
            ``type`` and ``range``; ``angle`` for P, ``rod`` and ``half_bar`` for Pa; ``offset``
            when it is not (0, 0).

        Examples
        --------
        >>> Joint("P", range=(0.0, 50.0)).to_dict()
        {'type': 'P', 'range': [0.0, 50.0], 'angle': 0.0}
        """
        d: dict[str, Any] = {"type": self.type, "range": list(self.range)}
        if self.type == "P":
            d["angle"] = self.angle
        if self.type == "Pa":
            d["rod"] = self.rod
            d["half_bar"] = self.half_bar
        if self.offset != (0.0, 0.0):
            d["offset"] = list(self.offset)
        return d

    def _args(self) -> tuple[str, float, float, tuple[float, float], tuple[float, float]]:
        return (
            self.type,
            self.rod if self.type == "Pa" else self.angle,
            self.half_bar,
            self.offset,
            self.range,
        )


@dataclass(frozen=True)
class Limb:
    """One limb: a serial chain of 1 to 3 joints from its base to the platform.

    The frame starts at ``base`` with orientation 0 and the chain closes at P + ``attach`` (see
    the module's docstring). The values are checked when a :class:`Mechanism` is built.

    Attributes
    ----------
    joints : tuple of Joint
        The joints, base to platform (1 to 3).
    base : tuple of float, default (0.0, 0.0)
        Where the chain starts, (x, y) (mm).
    attach : tuple of float, default (0.0, 0.0)
        Where the chain meets the platform, (x, y) from P (mm).
    actuated : int, default 0
        The index in ``joints`` of the actuated joint.
    locked : tuple of (int, float), optional
        (joint index, value): a passive joint held at a value (mm or rad), the rule for a 3-joint
        limb without R, whose idle DOF the engine refuses to leave unresolved.
    branch : {1, -1}, default 1
        The sign of det of the limb's Jacobian over its free joints: the IK's working branch
        (the 2-PPa: θ1 acute is +1, θ2 obtuse −1).
    plane : int, default 0
        The layer along Z of the limb's rods: rods of the two limbs touch only in one plane.
    carriage : float, default 0.0
        Half length of the limb's footprint on the rail (mm), for the base-collision check
        (for the 2-PPa Sec. IV-B's |x_B5 − x_A5| ≥ L3 + L5).

    Examples
    --------
    >>> a = Mechanism.from_design(Design.paper()).limbs[0]
    >>> a.letters, a.actuated, a.branch, a.carriage
    ('PPa', 0, 1, 22.5)
    """

    joints: tuple[Joint, ...]
    base: tuple[float, float] = (0.0, 0.0)
    attach: tuple[float, float] = (0.0, 0.0)
    actuated: int = 0
    locked: tuple[int, float] | None = None
    branch: int = 1
    plane: int = 0
    carriage: float = 0.0

    @property
    def letters(self) -> str:
        """The joints' types in chain order.

        Examples
        --------
        >>> Limb((Joint("R"), Joint("Pa", rod=50.0))).letters
        'RPa'
        """
        return "".join(j.type for j in self.joints)

    def to_dict(self) -> dict[str, Any]:
        """The limb as a ``[[limbs]]`` table of :func:`mechanism_to_toml`.

        Returns
        -------
        dict
            Every field, the pairs as lists and ``joints`` as :meth:`Joint.to_dict` tables;
            ``locked`` only when set.

        Examples
        --------
        >>> d = Limb((Joint("R"), Joint("Pa", rod=50.0))).to_dict()
        >>> d["branch"], [j["type"] for j in d["joints"]]
        (1, ['R', 'Pa'])
        """
        d: dict[str, Any] = {
            "base": list(self.base),
            "attach": list(self.attach),
            "actuated": self.actuated,
            "branch": self.branch,
            "plane": self.plane,
            "carriage": self.carriage,
            "joints": [j.to_dict() for j in self.joints],
        }
        if self.locked is not None:
            d["locked"] = [self.locked[0], self.locked[1]]
        return d

    def _args(self) -> tuple[Any, ...]:
        return (
            self.base,
            [j._args() for j in self.joints],
            self.attach,
            self.actuated,
            self.locked,
            self.branch,
            self.plane,
            self.carriage,
        )


@dataclass(frozen=True)
class Mechanism:
    """A two-limb planar mechanism, validated on construction by the core.

    Parameters
    ----------
    name : str
        The mechanism's name, e.g. ``"PPa-PPa"``.
    limbs : tuple of (Limb, Limb)
        Limb A (the left one), then limb B.
    rod_diameter : float, default 4.0
        The rods' diameter (mm), for the interference check (eq. 21).
    error_sources : tuple of (str, tuple of (int, float)), optional
        The error model's columns, each a name and its combination of the uniform sources as
        (index in :attr:`uniform_sources`, weight) terms; None keeps the uniform sources.

    Attributes
    ----------
    core : planar2t._core.Mechanism
        The core's validated mechanism, which every analysis calls.

    Raises
    ------
    ValueError
        A bad value, naming the limb, the joint and the parameter.

    Examples
    --------
    >>> m = Mechanism.from_design(Design.paper())
    >>> m.name, [lb.letters for lb in m.limbs], m.rod_diameter
    ('PPa-PPa', ['PPa', 'PPa'], 4.0)
    >>> Mechanism("one limb", m.limbs[:1])
    Traceback (most recent call last):
    ...
    ValueError: limbs: 1 given, a mechanism has two limbs (A and B)
    """

    name: str
    limbs: tuple[Limb, Limb]
    rod_diameter: float = 4.0
    error_sources: tuple[tuple[str, tuple[tuple[int, float], ...]], ...] | None = None
    core: _core.Mechanism = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if len(self.limbs) != 2:
            raise ValueError(f"limbs: {len(self.limbs)} given, a mechanism has two limbs (A and B)")
        for who, lb in zip(("limb A", "limb B"), self.limbs):
            _check_integers(who, lb)
        es = None if self.error_sources is None else [(n, list(t)) for n, t in self.error_sources]
        core = _core.Mechanism(self.name, [lb._args() for lb in self.limbs], self.rod_diameter, es)
        object.__setattr__(self, "core", core)

    @classmethod
    def from_design(cls, design: Design) -> Mechanism:
        """The 2-PPa of a :class:`Design` (Fig. 8) in this description.

        Each limb is a slider on the X axis (actuated, its stroke the range) and a parallelogram,
        θ1 acute and θ2 obtuse (ERRATA 1); the error sources are the paper's seven of eq. 39.
        Every analysis equals the closed forms'. Built by the core (``Mechanism::from_design``,
        the one place that maps a Design).

        Parameters
        ----------
        design : Design
            The robot's dimensions (mm).

        Returns
        -------
        Mechanism
            The 2-PPa, named ``"PPa-PPa"``.

        Examples
        --------
        >>> m = Mechanism.from_design(Design.paper())
        >>> m.error_source_names
        ['x_A5', 'x_B5', 'L2', 'L3', 'L4', 'L5', 'L6']
        """
        return cls.from_core(_core.Mechanism.from_design(design))

    @classmethod
    def from_core(cls, core: _core.Mechanism) -> Mechanism:
        """The description of a core mechanism.

        Parameters
        ----------
        core : planar2t._core.Mechanism
            A mechanism of the core, e.g. :attr:`Mechanism.core`.

        Returns
        -------
        Mechanism
            Its limbs, joints, rod diameter and error sources as Python dataclasses.

        Examples
        --------
        >>> m = Mechanism.from_design(Design.paper())
        >>> Mechanism.from_core(m.core) == m
        True
        """
        name, limbs, rod_diameter, sources = core.to_args()

        def limb(args: Any) -> Limb:
            base, joints, attach, actuated, locked, branch, plane, carriage = args
            js = tuple(
                Joint(
                    t,
                    range=tuple(r),
                    offset=tuple(o),
                    **({"rod": a, "half_bar": b} if t == "Pa" else {"angle": a}),
                )
                for t, a, b, o, r in joints
            )
            lk = None if locked is None else (int(locked[0]), float(locked[1]))
            return Limb(js, tuple(base), tuple(attach), actuated, lk, branch, plane, carriage)

        es = tuple((n, tuple((int(k), float(w)) for k, w in t)) for n, t in sources) or None
        return cls(name, (limb(limbs[0]), limb(limbs[1])), rod_diameter, es)

    @property
    def error_source_names(self) -> list[str]:
        """The names of the columns of :func:`error_jacobian`.

        Examples
        --------
        >>> Mechanism.from_design(Design.paper()).error_source_names[:3]
        ['x_A5', 'x_B5', 'L2']
        """
        return list(self.core.error_source_names)

    @property
    def uniform_sources(self) -> list[str]:
        """The names of the uniform error sources (one unit error each, mm).

        The actuated joints, a locked joint's value, then per limb its base point, each Pa rod
        length, each non-zero link offset and its attachment point; an angular joint enters as
        ℓ·δq, the displacement at its rod's tip.

        Examples
        --------
        >>> u = Mechanism.from_design(Design.paper()).uniform_sources
        >>> len(u), u[:5]
        (12, ['A.q0', 'B.q0', 'A.base_x', 'A.base_y', 'A.rod1'])
        """
        return list(self.core.uniform_source_names)

    @property
    def has_rows(self) -> bool:
        """True when both limbs are actuated by sliders on the rail: the row path applies.

        Examples
        --------
        >>> Mechanism.from_design(Design.paper()).has_rows
        True
        """
        return bool(self.core.has_rows)

    def replace_limb(self, i: int, **changes: Any) -> Mechanism:
        """A copy with some fields of one limb changed, validated anew.

        Parameters
        ----------
        i : int
            The limb: 0 for A, 1 for B.
        **changes
            :class:`Limb` fields and their new values, e.g. ``branch=-1``.

        Returns
        -------
        Mechanism
            The copy, with the same name, rod diameter and error sources.

        Raises
        ------
        ValueError
            A new value the core refuses, naming it.
        TypeError
            A name that is not a field of :class:`Limb`.

        Examples
        --------
        >>> m = Mechanism.from_design(Design.paper())
        >>> m.replace_limb(1, branch=1).limbs[1].branch
        1
        """
        limbs = list(self.limbs)
        limbs[i] = replace(limbs[i], **changes)
        return Mechanism(self.name, (limbs[0], limbs[1]), self.rod_diameter, self.error_sources)

    def to_dict(self) -> dict[str, Any]:
        """The mechanism as plain data: the layout :func:`mechanism_from_mapping` reads.

        Returns
        -------
        dict
            ``name``, ``rod_diameter`` (mm) and ``limbs`` (two :meth:`Limb.to_dict` tables); the
            error sources are not included.

        Examples
        --------
        >>> sorted(Mechanism.from_design(Design.paper()).to_dict())
        ['limbs', 'name', 'rod_diameter']
        """
        d: dict[str, Any] = {"name": self.name, "rod_diameter": self.rod_diameter}
        d["limbs"] = [lb.to_dict() for lb in self.limbs]
        return d


def _check_integers(who: str, lb: Limb) -> None:
    """The limb's integer fields, before the core converts them (where a negative index or a
    huge plane would be an OverflowError rather than a message)."""
    n = len(lb.joints)
    if not 1 <= n <= 3:
        raise ValueError(f"{who}.joints: {n} given, a limb has 1 to 3 joints")
    for name, v, low, high in (
        ("actuated", lb.actuated, 0, n - 1),
        ("plane", lb.plane, -(2**31), 2**31 - 1),
        ("locked[0]", None if lb.locked is None else lb.locked[0], 0, n - 1),
    ):
        if v is None:
            continue
        if isinstance(v, bool) or not isinstance(v, int) or not low <= v <= high:
            raise ValueError(f"{who}.{name} = {v!r}: must be an integer in [{low}, {high}]")
    if lb.branch not in (1, -1) or isinstance(lb.branch, bool):
        raise ValueError(f"{who}.branch = {lb.branch!r}: must be +1 or -1")


_JOINT_KEYS = {"type", "range", "angle", "rod", "half_bar", "offset"}
_LIMB_KEYS = {"joints", "base", "attach", "actuated", "locked", "branch", "plane", "carriage"}


def _number(where: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{where} = {v!r}: must be a number")
    return float(v)


def _integer(where: str, v: Any) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise ValueError(f"{where} = {v!r}: must be an integer")
    return v


def _unknown(where: str, values: Mapping[str, Any], keys: set[str]) -> None:
    extra = sorted(set(values) - keys)
    if extra:
        raise ValueError(f"{where}: unknown key {extra[0]!r}; the keys are {', '.join(sorted(keys))}")


def _joint_from(where: str, v: Any) -> Joint:
    if not isinstance(v, Mapping):
        raise ValueError(f"{where} = {v!r}: must be a table of joint keys")
    _unknown(where, v, _JOINT_KEYS)
    t = v.get("type")
    if t not in ("P", "R", "Pa"):
        raise ValueError(f'{where}.type = {t!r}: must be "P", "R" or "Pa"')
    kw: dict[str, Any] = {}
    for k in ("angle", "rod", "half_bar"):
        if k in v:
            kw[k] = _number(f"{where}.{k}", v[k])
    for k in ("range", "offset"):
        if k in v:
            kw[k] = _pair(f"{where}.{k}", v[k])
    return Joint(t, **kw)


def _limb_from(where: str, v: Any) -> Limb:
    if not isinstance(v, Mapping):
        raise ValueError(f"{where} = {v!r}: must be a table of limb keys")
    _unknown(where, v, _LIMB_KEYS)
    joints = v.get("joints")
    if not isinstance(joints, list) or not joints:
        raise ValueError(f"{where}.joints = {joints!r}: must be a list of 1 to 3 joint tables")
    kw: dict[str, Any] = {
        "joints": tuple(_joint_from(f"{where}.joints[{k}]", j) for k, j in enumerate(joints))
    }
    for k in ("base", "attach"):
        if k in v:
            kw[k] = _pair(f"{where}.{k}", v[k])
    for k in ("actuated", "branch", "plane"):
        if k in v:
            kw[k] = _integer(f"{where}.{k}", v[k])
    if "carriage" in v:
        kw["carriage"] = _number(f"{where}.carriage", v["carriage"])
    if "locked" in v:
        lk = v["locked"]
        if not isinstance(lk, (list, tuple)) or len(lk) != 2:
            raise ValueError(f"{where}.locked = {lk!r}: must be [joint index, value]")
        kw["locked"] = (_integer(f"{where}.locked[0]", lk[0]), _number(f"{where}.locked[1]", lk[1]))
    return Limb(**kw)


def mechanism_from_mapping(values: Mapping[str, Any], source: str = "mechanism") -> Mechanism:
    """A :class:`Mechanism` from plain data: the layout of :meth:`Mechanism.to_dict` and TOML.

    Parameters
    ----------
    values : Mapping
        ``limbs`` (a list of two limb tables, A then B, with the keys of :class:`Limb` and their
        ``joints`` tables with the keys of :class:`Joint`), ``name`` (default the limbs' letters,
        e.g. ``"PPa-PPa"``), ``rod_diameter`` (mm, default 4.0) and an ignored ``description``.
    source : str, default "mechanism"
        What to call the data in error messages, e.g. a file's name.

    Returns
    -------
    Mechanism
        The mechanism, with the uniform error sources.

    Raises
    ------
    ValueError
        Starting with ``source``: an unknown key, a value of the wrong type or one the core
        refuses, naming it.

    Examples
    --------
    >>> m = Mechanism.from_design(Design.paper())
    >>> mechanism_from_mapping(m.to_dict()).limbs == m.limbs
    True
    >>> mechanism_from_mapping({"limbs": []}, source="demo")
    Traceback (most recent call last):
    ...
    ValueError: demo: limbs = []: must be a list of two limb tables (A, B)
    """
    try:
        _unknown(source, values, {"name", "rod_diameter", "limbs", "description"})
        limbs = values.get("limbs")
        if not isinstance(limbs, list) or len(limbs) != 2:
            raise ValueError(f"limbs = {limbs!r}: must be a list of two limb tables (A, B)")
        a, b = (_limb_from(f"limbs[{i}]", lb) for i, lb in enumerate(limbs))
        name = values.get("name", f"{a.letters}-{b.letters}")
        if not isinstance(name, str):
            raise ValueError(f"name = {name!r}: must be a string")
        d = _number("rod_diameter", values.get("rod_diameter", 4.0))
        return Mechanism(name, (a, b), d)
    except ValueError as e:
        raise ValueError(f"{source}: {e}") from None


def load_mechanism(path: str | Path) -> Mechanism:
    """Reads a mechanism from a TOML file in the layout of :func:`mechanism_to_toml`.

    Parameters
    ----------
    path : str or Path
        A regular file of at most 1 MiB.

    Returns
    -------
    Mechanism
        The mechanism, with the uniform error sources.

    Raises
    ------
    ValueError
        Naming the file, as for design files: it cannot be read, is not TOML or holds a bad
        value (see :func:`mechanism_from_mapping`).

    Examples
    --------
    >>> import os, tempfile
    >>> m = Mechanism.from_design(Design.paper())
    >>> with tempfile.TemporaryDirectory() as d:
    ...     path = os.path.join(d, "2ppa.toml")
    ...     save_mechanism(m, path)
    ...     load_mechanism(path).limbs == m.limbs
    True
    """
    from ._files import read_toml

    values, source = read_toml(path, "mechanism file")
    return mechanism_from_mapping(values, source=source)


def _toml(v: Any) -> str:
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml(e) for e in v) + "]"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, float):
        return repr(v)
    return str(v)


def mechanism_to_toml(m: Mechanism) -> str:
    """The TOML text of a mechanism, lengths in mm and angles in rad.

    :func:`load_mechanism` reads it back to an equal one, save for the error sources: only the
    uniform ones come back.

    Parameters
    ----------
    m : Mechanism
        The mechanism.

    Returns
    -------
    str
        ``name`` and ``rod_diameter``, then a ``[[limbs]]`` table per limb, each followed by its
        ``[[limbs.joints]]`` tables.

    Examples
    --------
    >>> text = mechanism_to_toml(Mechanism.from_design(Design.paper()))
    >>> text.splitlines()[1], text.count("[[limbs.joints]]")
    ('name = "PPa-PPa"', 4)
    """
    d = m.to_dict()
    lines = ["# planar2t mechanism: lengths in mm, angles in rad", f"name = {_toml(d['name'])}"]
    lines.append(f"rod_diameter = {_toml(d['rod_diameter'])}")
    for limb in d["limbs"]:
        lines += ["", "[[limbs]]"]
        lines += [f"{k} = {_toml(v)}" for k, v in limb.items() if k != "joints"]
        for j in limb["joints"]:
            lines += ["", "[[limbs.joints]]"] + [f"{k} = {_toml(v)}" for k, v in j.items()]
    return "\n".join(lines) + "\n"


def save_mechanism(m: Mechanism, path: str | Path) -> None:
    """Writes a mechanism to a TOML file (the text of :func:`mechanism_to_toml`).

    Parameters
    ----------
    m : Mechanism
        The mechanism.
    path : str or Path
        The file, replaced if it exists.

    Returns
    -------
    None

    Raises
    ------
    OSError
        When the file cannot be written.

    Examples
    --------
    >>> import os, tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     path = os.path.join(d, "2ppa.toml")
    ...     save_mechanism(Mechanism.from_design(Design.paper()), path)
    ...     load_mechanism(path).name
    'PPa-PPa'
    """
    Path(path).write_text(mechanism_to_toml(m), encoding="utf-8")


# ------------------------------------------------------------------------------------------
# Analyses


@dataclass(frozen=True)
class MechanismIK(Result):
    """:func:`ik` at a platform point: every joint of both limbs and the limits it violates.

    Attributes
    ----------
    q_A, q_B : tuple of float
        The joints of limb A and limb B in chain order (mm for P, rad for R and Pa; a locked
        joint holds its value).
    actuated : tuple of (float, float)
        The actuated joint of A, then of B (mm or rad).
    reason : int
        0 inside the workspace, else the bits of :data:`REASON_BITS` the pose violates (joint
        limits, base collision, order, interference; Sec. IV-B).

    Examples
    --------
    >>> s = ik(Mechanism.from_design(Design.paper()), 20.0, 5.0)
    >>> s.reason, s.constraints
    (52, ['actuator_A', 'passive_A', 'passive_B'])
    """

    q_A: tuple[float, ...]
    q_B: tuple[float, ...]
    actuated: tuple[float, float]
    reason: int

    @property
    def constraints(self) -> list[str]:
        """The names of the violated constraints (:func:`reason_names` of ``reason``).

        Examples
        --------
        >>> ik(Mechanism.from_design(Design.paper()), 110.0, 90.0).constraints
        []
        """
        return reason_names(self.reason)


def ik(m: Mechanism, x_P: float, y_P: float) -> MechanismIK:
    """Inverse kinematics on the limbs' working branches (``Limb.branch``), by Newton.

    On the 2-PPa it equals the closed forms (eqs. 10, 13). Joint limits and collisions do not
    raise but are reported in ``reason``.

    Parameters
    ----------
    m : Mechanism
        The mechanism.
    x_P, y_P : float
        The platform point (mm).

    Returns
    -------
    MechanismIK
        Every joint of both limbs (mm or rad), the actuated ones and the reason code.

    Raises
    ------
    UnreachableError
        When a limb has no root on its working branch (Newton found none from any start).
    ValueError
        When ``x_P`` or ``y_P`` is not a finite number.

    Examples
    --------
    >>> s = ik(Mechanism.from_design(Design.paper()), 110.0, 90.0)
    >>> [round(q, 3) for q in s.actuated], s.reason  # x_A5, x_B5 of the closed forms
    ([66.411, 153.589], 0)
    """
    a, b, r = _core.mechanism_ik(m.core, real("x_P", x_P), real("y_P", y_P))
    act = (a[m.limbs[0].actuated], b[m.limbs[1].actuated])
    return MechanismIK(tuple(a), tuple(b), act, int(r))


@dataclass(frozen=True)
class MechanismIKBatch(Result):
    """:func:`ik_batch` of N points: the actuated joints and a reason code per point.

    Attributes
    ----------
    actuated : ndarray, shape (N, 2)
        The actuated joints of A and B (mm or rad); NaN where ``reason != 0``.
    reason : ndarray of uint32, shape (N,)
        0 where feasible, else the bits of :data:`REASON_BITS` that fail (a limb without a root
        sets its reach bit).

    Examples
    --------
    >>> b = ik_batch(Mechanism.from_design(Design.paper()), [[110.0, 90.0], [0.0, 500.0]])
    >>> b.reason.tolist(), reason_names(int(b.reason[1]))
    ([0, 3], ['reach_A', 'reach_B'])
    """

    actuated: FloatArray
    reason: npt.NDArray[np.uint32]

    @property
    def ok(self) -> npt.NDArray[np.bool_]:
        """True where the point is feasible, shape (N,).

        Examples
        --------
        >>> ik_batch(Mechanism.from_design(Design.paper()), [[110.0, 90.0], [0.0, 500.0]]).ok.tolist()
        [True, False]
        """
        return self.reason == 0

    def __iter__(self) -> Any:
        """Deprecated: 0.1 returned the tuple ``(actuated, reason)``."""
        deprecated("actuated, reason = ik_batch(...)", "ik_batch(...).actuated, .reason")
        return iter((self.actuated, self.reason))


def ik_batch(m: Mechanism, points: Any) -> MechanismIKBatch:
    """Batch IK of N platform points, in parallel in Rust (as :func:`ik` per point).

    Parameters
    ----------
    m : Mechanism
        The mechanism.
    points : array_like, shape (N, 2)
        Rows of (x_P, y_P) (mm).

    Returns
    -------
    MechanismIKBatch
        The actuated joints (N, 2) (mm or rad), NaN where infeasible, and a reason code (N,).

    Raises
    ------
    ValueError
        When ``points`` is not of shape (N, 2).

    Examples
    --------
    >>> b = ik_batch(Mechanism.from_design(Design.paper()), [[110.0, 90.0]])
    >>> b.actuated.shape, b.actuated.round(3).tolist(), b.reason.tolist()
    ((1, 2), [[66.411, 153.589]], [0])
    """
    act, reason = _core.mechanism_ik_batch(m.core, as_pairs("points", points))
    return MechanismIKBatch(np.asarray(act), np.asarray(reason))


def ik_branches(m: Mechanism, x_P: float, y_P: float) -> dict[tuple[int, int], MechanismIK]:
    """The IK on every pair of limb branches that reaches the point.

    The mechanism's own pair is its working mode; the others are the other assemblies of the
    same platform point.

    Parameters
    ----------
    m : Mechanism
        The mechanism.
    x_P, y_P : float
        The platform point (mm).

    Returns
    -------
    dict of (int, int) to MechanismIK
        {(branch of A, branch of B): :func:`ik` with those branches}; a pair whose limbs do not
        both reach the point is left out (empty: out of reach on every branch).

    Raises
    ------
    ValueError
        When ``x_P`` or ``y_P`` is not a finite number.

    Examples
    --------
    >>> sols = ik_branches(Mechanism.from_design(Design.paper()), 110.0, 90.0)
    >>> sorted(sols), [round(q, 3) for q in sols[(-1, 1)].actuated]
    ([(-1, -1), (-1, 1), (1, -1), (1, 1)], [153.589, 66.411])
    """
    out = {}
    for ba in (1, -1):
        for bb in (1, -1):
            cand = m.replace_limb(0, branch=ba).replace_limb(1, branch=bb)
            try:
                out[(ba, bb)] = ik(cand, x_P, y_P)
            except UnreachableError:
                continue
    return out


@dataclass(frozen=True)
class Assembly(Result):
    """One solution of the forward kinematics (:func:`fk`).

    Attributes
    ----------
    x_P, y_P : float
        The platform point (mm).
    q_A, q_B : tuple of float
        The joints of limb A and limb B in chain order (mm or rad).

    Examples
    --------
    >>> up = fk(Mechanism.from_design(Design.paper()), 66.411, 153.589)[0]
    >>> round(up.x_P, 2), round(up.y_P, 2)
    (110.0, 90.0)
    """

    x_P: float
    y_P: float
    q_A: tuple[float, ...]
    q_B: tuple[float, ...]


def fk(m: Mechanism, q_A: float, q_B: float) -> list[Assembly]:
    """Forward kinematics: every assembly for the actuated joints, by Newton from fixed seeds.

    Parameters
    ----------
    m : Mechanism
        The mechanism.
    q_A, q_B : float
        The actuated joints of limb A and limb B (mm for P, rad for R and Pa).

    Returns
    -------
    list of Assembly
        Highest y_P first (the first is the 2-PPa's "up" mode of eqs. 17–18); empty when the
        mechanism does not assemble. Joint limits are not checked.

    Raises
    ------
    ValueError
        When ``q_A`` or ``q_B`` is not a finite number.

    Examples
    --------
    >>> sols = fk(Mechanism.from_design(Design.paper()), 66.411, 153.589)
    >>> [(round(s.x_P, 2), round(s.y_P, 2)) for s in sols]
    [(110.0, 90.0), (110.0, -90.0)]
    """
    return [
        Assembly(p[0], p[1], tuple(a), tuple(b))
        for p, a, b in _core.mechanism_fk(m.core, real("q_A", q_A), real("q_B", q_B))
    ]


@dataclass(frozen=True)
class MechanismJacobians(Result):
    """:func:`jacobians` at a pose: J_Q, J_X, J, LCI and the singularity margins.

    J_Q q̇ + J_X ẋ = 0 (eqs. 19–20). Row i of J_X is the force part of limb i's actuation
    wrench (the row of adj(J_i) of its actuated joint, J_i the limb's Jacobian over its free
    joints) and J_Q = −diag(det J_A, det J_B); on the 2-PPa exactly eq. 19.

    Attributes
    ----------
    J_Q : tuple of (float, float)
        The diagonal of J_Q (in the units of det J_i: mm on the 2-PPa).
    J_X : ndarray, shape (2, 2)
        J_X, a row per limb (mm on the 2-PPa).
    J : ndarray, shape (2, 2)
        −J_Q⁻¹ J_X with q̇ = J ẋ; an angular actuator's row is multiplied by its rod's length, so
        that J is in mm/mm.
    LCI : float
        ‖J‖_F² / |det J| (eq. 23); infinite at a singularity.
    margin : float
        The smallest of the three margins below, in [0, 1]: 0 at a singularity.
    limb_margin : tuple of (float, float)
        Hadamard's ratio (|det| over the columns' norms) of each limb's Jacobian: 0 at a type-I
        singularity.
    J_X_margin : float
        Hadamard's ratio of J_X (|sin| of the angle between the actuation wrenches): 0 at a
        type-II singularity.

    Examples
    --------
    >>> j = jacobians(Mechanism.from_design(Design.paper()), 97.5, 0.0)
    >>> j.limb_margin, j.J_X_margin < 1e-9, j.singularity
    ((1.0, 1.0), True, 'type II')
    """

    J_Q: tuple[float, float]
    J_X: FloatArray
    J: FloatArray
    LCI: float
    margin: float
    limb_margin: tuple[float, float]
    J_X_margin: float

    @property
    def singularity(self) -> str:
        """The class of the pose: ``"none"``, ``"type I"``, ``"type II"`` or ``"combined"``.

        Type I where a limb's margin is at most 1e-9, type II where J_X's is, combined for both.

        Examples
        --------
        >>> jacobians(Mechanism.from_design(Design.paper()), 110.0, 90.0).singularity
        'none'
        """
        t1 = min(self.limb_margin) <= 1e-9
        t2 = self.J_X_margin <= 1e-9
        return {(False, False): "none", (True, False): "type I", (False, True): "type II"}.get(
            (t1, t2), "combined"
        )


def jacobians(m: Mechanism, x_P: float, y_P: float) -> MechanismJacobians:
    """The Jacobians at a platform point on the working branches, from the limbs' screws.

    Eqs. 19–20 for any mechanism of the family; on the 2-PPa J_Q = diag(−η₁, −η₂) and
    J_X = [[η₁, y_P], [η₂, y_P]] as in :func:`planar2t.jacobians`.

    Parameters
    ----------
    m : Mechanism
        The mechanism.
    x_P, y_P : float
        The platform point (mm).

    Returns
    -------
    MechanismJacobians
        J_Q (its diagonal), J_X (2, 2), J (2, 2), LCI and the singularity margins.

    Raises
    ------
    UnreachableError
        When a limb has no root at the point (as :func:`ik`).
    ValueError
        When ``x_P`` or ``y_P`` is not a finite number.

    Examples
    --------
    >>> j = jacobians(Mechanism.from_design(Design.paper()), 110.0, 90.0)
    >>> [round(v, 3) for v in j.J_Q], j.J_X.round(3).tolist()  # η₁ = √(L2² − y_P²)
    ([-43.589, 43.589], [[43.589, 90.0], [-43.589, 90.0]])
    >>> round(j.LCI, 3)
    2.549
    """
    d = _core.mechanism_jacobians(m.core, real("x_P", x_P), real("y_P", y_P))
    return MechanismJacobians(
        J_Q=tuple(d["J_Q"]),
        J_X=np.array(d["J_X"]),
        J=np.array(d["J"]),
        LCI=d["LCI"],
        margin=d["margin"],
        limb_margin=tuple(d["limb_margin"]),
        J_X_margin=d["J_X_margin"],
    )


def error_jacobian(m: Mechanism, x_P: float, y_P: float) -> FloatArray:
    """The error Jacobian J_E at a platform point (eqs. 26–29).

    Exact, by implicit differentiation of the limbs' closure.

    Parameters
    ----------
    m : Mechanism
        The mechanism.
    x_P, y_P : float
        The platform point (mm).

    Returns
    -------
    ndarray, shape (2, n_sources)
        Rows Tx and Ty; columns :attr:`Mechanism.error_source_names` (mm/mm). On the 2-PPa the
        paper's seven sources of eq. 39, equal to :func:`planar2t.error_jacobian`.

    Raises
    ------
    UnreachableError
        When a limb has no root at the point (as :func:`ik`).
    ValueError
        At a type-II singularity (the error model has no inverse there), or when ``x_P`` or
        ``y_P`` is not a finite number.

    Examples
    --------
    >>> je = error_jacobian(Mechanism.from_design(Design.paper()), 97.5, 80.0)
    >>> je.shape, je.round(3)[0].tolist()
    ((2, 7), [0.5, 0.5, 0.833, 0.5, -0.833, -0.5, 0.0])
    """
    return np.asarray(_core.mechanism_error_jacobian(m.core, real("x_P", x_P), real("y_P", y_P)))


def reason_names(code: int) -> list[str]:
    """The names of the bits set in a reason code.

    Parameters
    ----------
    code : int
        A reason code of :func:`ik`, :func:`ik_batch` or :func:`workspace`.

    Returns
    -------
    list of str
        The keys of :data:`REASON_BITS` whose bit is set, in the order of their bits.

    Raises
    ------
    ValueError
        When ``code`` is not an integer in [0, 2³²).

    Examples
    --------
    >>> reason_names(0), reason_names(REASON_BITS["reach_A"] | REASON_BITS["base_collision"])
    ([], ['reach_A', 'base_collision'])
    """
    code = reason_code(code)
    return [n for n, b in REASON_BITS.items() if code & b]


def reason_text(code: int) -> str:
    """The reason code in words: a sentence per bit set, joined by "; ".

    Parameters
    ----------
    code : int
        A reason code of :func:`ik`, :func:`ik_batch` or :func:`workspace`.

    Returns
    -------
    str
        The sentences in the order of the bits; "" for 0.

    Raises
    ------
    ValueError
        When ``code`` is not an integer in [0, 2³²).

    Examples
    --------
    >>> reason_text(REASON_BITS["actuator_A"])
    "limb A's actuated joint outside its range"
    """
    return str(_core.mechanism_reason_text(reason_code(code)))


def mechanism_grid(m: Mechanism, step: float = 1.0) -> Grid:
    """A grid covering every point the limbs can reach above the base (y_P ≥ 0).

    The bases' X span widened on both sides, and their highest Y raised, by the longest limb's
    reach (its Pa rods, link offsets, each slider's farthest limit and its attachment); x_P on
    half-integer multiples of ``step``, as in the paper's grid.

    Parameters
    ----------
    m : Mechanism
        The mechanism.
    step : float, default 1.0
        The node spacing (mm).

    Returns
    -------
    Grid
        x_P anchored at step/2, y_P at 0.

    Raises
    ------
    ValueError
        When ``step`` is not > 0.

    Examples
    --------
    >>> g = mechanism_grid(Mechanism.from_design(Design.paper()), step=5.0)
    >>> g.shape, float(g.x[0]), float(g.x[-1])  # (rows, columns); B's reach: stroke 172.5 + rod 100 mm
    ((55, 110), -272.5, 272.5)
    """
    reach = 0.0
    for lb in m.limbs:
        r = sum(
            (j.rod if j.type == "Pa" else 0.0)
            + math.hypot(*j.offset)
            + (max(abs(j.range[0]), abs(j.range[1])) if j.type == "P" else 0.0)
            for j in lb.joints
        )
        reach = max(reach, r + math.hypot(*lb.attach))
    xs = [lb.base[0] for lb in m.limbs]
    lo, hi = min(xs) - reach, max(xs) + reach
    top = max(lb.base[1] for lb in m.limbs) + reach
    return Grid((lo, hi), (0.0, top), step, 0.5 * step, 0.0)


SearchPath = Literal["rows", "nodes"]
Norm = Literal["spectral", "frobenius"]


@dataclass(frozen=True)
class MechanismWorkspace(Result):
    """:func:`workspace`: the per-node reason codes and maps of a grid search.

    Attributes
    ----------
    mechanism : Mechanism
        The mechanism searched.
    grid : Grid
        The grid searched, of ny rows and nx columns.
    reason : ndarray of uint32, shape (ny, nx)
        0 on workspace nodes, else the bits of :data:`REASON_BITS` that fail.
    maps : dict of str to ndarray, shape (ny, nx)
        Every field of :data:`FIELDS` by key, NaN off the workspace: q_A, q_B (the actuated
        joints, mm or rad), then LCI, LECI, LEC_Tx, LEC_Ty, LEP_Tx, LEP_Ty, LER_TxTy, LER_TyTx
        and the singularity margin (dimensionless).

    Examples
    --------
    >>> w = workspace(Mechanism.from_design(Design.paper()), Grid.paper())
    >>> w.reason.shape == w.maps["LCI"].shape == w.grid.shape
    True
    """

    mechanism: Mechanism
    grid: Grid
    reason: npt.NDArray[np.uint32]
    maps: dict[str, FloatArray] = field(repr=False)

    @property
    def mask(self) -> npt.NDArray[np.bool_]:
        """True on workspace nodes, shape (ny, nx).

        Examples
        --------
        >>> w = workspace(Mechanism.from_design(Design.paper()), Grid.paper())
        >>> bool(w.mask.any()), w.mask.shape == w.reason.shape
        (True, True)
        """
        return self.reason == 0

    @property
    def poses(self) -> int:
        """The number of workspace nodes (SODP).

        Examples
        --------
        >>> workspace(Mechanism.from_design(Design.paper()), Grid.paper()).poses  # as the closed forms'
        1059
        """
        return int(np.count_nonzero(self.mask))

    @property
    def area_mm2(self) -> float:
        """The workspace's area: poses × step² (mm²).

        Examples
        --------
        >>> m = Mechanism.from_design(Design.paper())
        >>> workspace(m, mechanism_grid(m, step=5.0)).area_mm2  # 50 nodes of 25 mm²
        1250.0
        """
        return self.poses * self.grid.step**2

    def reason_counts(self) -> dict[str, int]:
        """How many nodes fail each constraint.

        Returns
        -------
        dict of str to int
            For each key of :data:`REASON_BITS`, the nodes whose reason has that bit (a node
            failing several constraints counts under each).

        Examples
        --------
        >>> w = workspace(Mechanism.from_design(Design.paper()), Grid.paper())
        >>> w.reason_counts()["order"], w.reason_counts()["interference"]
        (0, 0)
        """
        return {n: int(np.count_nonzero(self.reason & b)) for n, b in REASON_BITS.items()}


def _path(m: Mechanism, path: SearchPath | None) -> str:
    """The search path: the row path by default where the mechanism has the row structure."""
    if path is None:
        return "rows" if m.has_rows else "nodes"
    if text("path", path, PATHS) == "rows" and not m.has_rows:
        raise ValueError(f"path = 'rows': {m.name} has no row structure (both limbs must slide on the rail)")
    return path


def workspace(
    m: Mechanism, grid: Grid | None = None, *, norm: Norm = "spectral", path: SearchPath | None = None
) -> MechanismWorkspace:
    """Searches a grid for the workspace and maps the actuated joints and the local indices.

    Parameters
    ----------
    m : Mechanism
        The mechanism.
    grid : Grid, optional
        Default :func:`mechanism_grid` of ``m`` (1 mm).
    norm : {"spectral", "frobenius"}, default "spectral"
        The norm of LECI.
    path : {"rows", "nodes"}, optional
        ``"rows"``: one solve per row, only for mechanisms whose limbs both slide on the rail
        (:attr:`Mechanism.has_rows`), the default for them; ``"nodes"``: every node, the
        default for the others. Both give the same result.

    Returns
    -------
    MechanismWorkspace
        The reason codes and the maps (ny, nx).

    Raises
    ------
    ValueError
        For ``path = "rows"`` on a mechanism without the row structure, an unknown ``norm`` or
        ``path``, or a grid too large to map.

    Examples
    --------
    >>> m = Mechanism.from_design(Design.paper())
    >>> w = workspace(m, mechanism_grid(m, step=5.0))
    >>> w.poses, w.maps["q_A"].shape
    (50, (55, 110))
    """
    g = grid if grid is not None else mechanism_grid(m)
    p = _path(m, path)
    reason, maps = _core.mechanism_workspace_map(m.core, g, text("norm", norm, NORMS), p)
    return MechanismWorkspace(m, g, reason, Columns(maps))


@dataclass(frozen=True)
class MechanismGlobalIndices(_GlobalMeans):
    """:func:`global_indices`: the global indices (eqs. 35–37) and the workspace figures.

    The fields it shares with :class:`planar2t.GlobalIndices` mean the same. With no workspace
    node (``poses == 0``) the means and ``smallest_margin`` are NaN and the ranges None.

    Attributes
    ----------
    poses : int
        The workspace nodes (SODP).
    area_mm2 : float
        poses × step² (mm²).
    GEC_Tx, GEC_Ty, GEP_Tx, GEP_Ty, GER_TxTy, GER_TyTx : float
        The global error coefficients, proportions and ratios (eqs. 35–37), means over the
        conditioned nodes.
    mean_LCI, mean_LECI : float
        LCI and LECI averaged over the conditioned nodes.
    LCI_range : (float, float) or None
        The smallest and largest LCI of the conditioned nodes.
    x_range, y_range : (float, float) or None
        The X and Y bounds of the workspace nodes (mm).
    conditioned : int
        The workspace nodes the means are taken over: those whose singularity margin is at
        least the bound ``min_margin`` given to :func:`global_indices`.
    smallest_margin : float
        The smallest singularity margin over the workspace nodes (not that bound; 0.1 called it
        ``min_margin``, still readable with a DeprecationWarning).

    Examples
    --------
    >>> gi = global_indices(Mechanism.from_design(Design.paper()), Grid.paper())
    >>> round(gi.GEC_Tx, 4), round(gi.GEC_Ty, 4), gi.conditioned == gi.poses  # Sec. IV-D
    (1.8565, 1.1585, True)
    """

    conditioned: int
    smallest_margin: float

    min_margin = Renamed("smallest_margin", "``min_margin`` is the bound given to :func:`global_indices`")

    @property
    def conditioned_fraction(self) -> float:
        """conditioned / poses (NaN without a workspace).

        With the bound ``min_margin`` = :data:`SINGULARITY_MARGIN`, the singularity-free
        fraction of the workspace.

        Examples
        --------
        >>> m = Mechanism.from_design(Design.paper())
        >>> global_indices(m, Grid.paper(), min_margin=SINGULARITY_MARGIN).conditioned_fraction
        1.0
        """
        return self.conditioned / self.poses if self.poses else float("nan")

    def to_dict(self) -> Columns[Any]:
        """The fields by key, and ``conditioned_fraction``.

        Returns
        -------
        Columns
            A dict of the fields (ranges as lists) and ``conditioned_fraction``.

        Examples
        --------
        >>> d = global_indices(Mechanism.from_design(Design.paper()), Grid.paper()).to_dict()
        >>> d["poses"], d["x_range"], d["conditioned_fraction"]
        (1059, [54.5, 140.5], 1.0)
        """
        d = super().to_dict()
        d["conditioned_fraction"] = self.conditioned_fraction
        return d


def global_indices(
    m: Mechanism,
    grid: Grid | None = None,
    *,
    norm: Norm = "spectral",
    path: SearchPath | None = None,
    min_margin: float = 0.0,
) -> MechanismGlobalIndices:
    """GEC, GEP, GER, mean LCI and LECI over the workspace nodes of a grid (eqs. 35–37).

    A streaming reduction in Rust (rows in parallel, no per-node arrays). On the 2-PPa it
    equals :func:`planar2t.global_indices` to rounding.

    Parameters
    ----------
    m : Mechanism
        The mechanism.
    grid : Grid, optional
        Default :func:`mechanism_grid` of ``m`` (1 mm).
    norm : {"spectral", "frobenius"}, default "spectral"
        The norm of LECI.
    path : {"rows", "nodes"}, optional
        As for :func:`workspace`.
    min_margin : float, default 0.0
        The means are taken over the workspace nodes whose singularity margin is at least this,
        in [0, 1]: 0 takes every node, the paper's eqs. 35–37 (a workspace crossing a
        singularity then has unbounded means).

    Returns
    -------
    MechanismGlobalIndices
        The means, the ranges and the workspace figures.

    Raises
    ------
    ValueError
        For ``min_margin`` outside [0, 1], or ``path``, ``norm`` as for :func:`workspace`.

    Examples
    --------
    >>> gi = global_indices(Mechanism.from_design(Design.paper()), Grid.paper(), min_margin=0.5)
    >>> gi.poses, gi.conditioned  # 1059 nodes, of which 448 have a margin ≥ 0.5
    (1059, 448)
    """
    g = grid if grid is not None else mechanism_grid(m)
    p = _path(m, path)
    r = _core.mechanism_global_indices(m.core, g, text("norm", norm, NORMS), p,
                                       real("min_margin", min_margin))
    return MechanismGlobalIndices(**_GlobalMeans._flat(r), conditioned=r["conditioned"],
                                  smallest_margin=r["min_margin"])


@dataclass(frozen=True)
class ErrorModelCheck(Result):
    """:func:`error_model_check`: the error model of eqs. 26–29 against Monte-Carlo.

    ``samples`` mechanisms are perturbed by normal errors δ of ``sigma`` mm in every uniform
    source; their platform displacements, by FK, are compared with J_E·δ.

    Attributes
    ----------
    samples : int
        The number of perturbed mechanisms.
    covariance : ndarray, shape (2, 2)
        The sample covariance of the displacements (Tx, Ty) (mm²).
    predicted : ndarray, shape (2, 2)
        σ² J_E J_Eᵀ (mm²), J_E over the uniform sources.
    max_linearisation_error : float
        max |exact − J_E δ| over the samples (mm): second order in sigma.

    Examples
    --------
    >>> c = error_model_check(Mechanism.from_design(Design.paper()), 110.0, 90.0, samples=200)
    >>> c.covariance.shape, c.max_linearisation_error < 1e-3
    ((2, 2), True)
    """

    samples: int
    covariance: FloatArray
    predicted: FloatArray
    max_linearisation_error: float


def error_model_check(
    m: Mechanism, x_P: float, y_P: float, *, sigma: float = 0.01, samples: int = 2000, seed: int = 0
) -> ErrorModelCheck:
    """Monte-Carlo check of the error Jacobian at a pose, over the uniform sources.

    Parameters
    ----------
    m : Mechanism
        The mechanism; its own ``error_sources`` are not used.
    x_P, y_P : float
        The platform point (mm).
    sigma : float, default 0.01
        The standard deviation of every source's error (mm).
    samples : int, default 2000
        The number of perturbed mechanisms, at least 2.
    seed : int, default 0
        The seed of :func:`numpy.random.default_rng`.

    Returns
    -------
    ErrorModelCheck
        The displacements' covariance against σ² J_E J_Eᵀ, and the linearisation error.

    Raises
    ------
    ValueError
        When ``sigma`` is not a positive number or ``samples`` not an integer ≥ 2, when some
        perturbed mechanisms do not assemble (``sigma`` too large), or at a type-II
        singularity.
    UnreachableError
        When a limb has no root at the point.

    Examples
    --------
    >>> import numpy as np
    >>> c = error_model_check(Mechanism.from_design(Design.paper()), 110.0, 90.0)
    >>> bool(np.allclose(np.diag(c.covariance), np.diag(c.predicted), rtol=0.15))
    True
    """
    if not (sigma > 0 and math.isfinite(sigma)):
        raise ValueError(f"sigma = {sigma!r}: must be a positive number (mm)")
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 2:
        raise ValueError(f"samples = {samples!r}: must be an integer >= 2")
    uniform = Mechanism(m.name, m.limbs, m.rod_diameter)
    je = error_jacobian(uniform, x_P, y_P)
    rng = np.random.default_rng(seed)
    delta = rng.normal(0.0, sigma, size=(samples, je.shape[1]))
    pts, ok = _core.mechanism_fk_perturbed(uniform.core, real("x_P", x_P), real("y_P", y_P),
                                           np.ascontiguousarray(delta))
    if not ok.all():
        raise ValueError(
            f"sigma = {sigma}: {int((~ok).sum())} perturbed mechanisms do not assemble; use a smaller sigma"
        )
    disp = pts - np.array([x_P, y_P])
    lin = delta @ je.T
    return ErrorModelCheck(
        samples=samples,
        covariance=np.cov(disp.T),
        predicted=sigma**2 * je @ je.T,
        max_linearisation_error=float(np.abs(disp - lin).max()),
    )
