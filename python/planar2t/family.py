"""The synthesized family dimensioned and compared: every mechanism of :func:`synthesize` given a
documented default dimensioning of the prototype's footprint, analysed by the general engine,
and tabled side by side.

**Default dimensioning** (:func:`dimension`; :class:`Footprint` holds the numbers, the
prototype's by default: rail L1 = 195 mm, rod 100 mm, bar half length 22.5 mm, 4 mm rods).
Limb A is the first of the name and sits on the left, limb B mirrors it about x = L1/2. Joints
follow the limb's name in chain order (``PPa``: slider, then parallelogram). Per joint:

- a P first in its limb is the actuated slider on the rail (the X axis), with the prototype's
  strokes (A: [h, L1 − 2h], B: [2h, L1 − h], h the bar half length) and a carriage of half
  length h;
- a later P is a passive slider guide of the rod's length (travel [0, rod]) inclined at
  ``guide_angle`` (60°) for limb A and 120° for limb B (a further P runs along X, a third
  vertically, so that no two P of a limb are parallel);
- a Pa right after the rail slider is the prototype's parallelogram (θ ∈ [5°, 85°] for A,
  [95°, 175°] for B); a Pa first in its limb (or after a base R) is an actuated crank
  parallelogram whose fixed bar sits on the rail at x = h (A) or L1 − h (B), θ ∈ [5°, 175°];
  any other Pa is passive with the full angle range;
- an R first in its limb sits at x = h or L1 − h on the rail; an R followed by another R carries
  a link of the rod's length to it; the last R sits at the platform point. A limb's only R is
  held at 0 by the platform's orientation and is never the actuated joint;
- the actuated joint is the limb's first joint (the next one when the first is a lone R);
- the idle DOF of a 3-joint limb without R is locked: its last joint is held at mid-travel (a
  P) or vertical (a Pa, π/2), the documented rule of the engine;
- both limbs attach at the platform point P (the prototype's L6 = −L3) and lie in different
  planes (0 and 1), as the prototype's;
- the working branches are the pair (of four) with the most workspace nodes on a 5 mm grid;
  for the 2-PPa it is the paper's (θ1 acute, θ2 obtuse).

**Footprint** of the comparison: rail length × rod length (195 × 100 mm²); *area per footprint*
is the workspace area over it. Every mechanism is searched on one grid, x_P ∈ [−rod, L1 + rod],
y_P ∈ [0, 2·rod]. The means (LCI, GEC, GEP, GER) are taken over the *singularity-free*
workspace nodes (margin ≥ :data:`planar2t.mechanism.SINGULARITY_MARGIN`, a |sine| of 0.1): a
workspace that crosses a singularity would otherwise have unbounded means; the singularity-free
fraction says how much of the workspace that is. The error sources are the uniform ones of the
engine (every length of the description, one unit error each), so that all topologies are
judged alike; for the 2-PPa they are more than the paper's seven, hence larger GECs.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

from ._core import Design, Grid
from .mechanism import (
    REASON_BITS,
    SINGULARITY_MARGIN,
    Joint,
    Limb,
    Mechanism,
    MechanismGlobalIndices,
    global_indices,
    workspace,
)
from .synthesis import Mechanism as SynthesizedMechanism
from .synthesis import Synthesis, synthesize

#: Degrees to radians.
DEG = math.pi / 180.0

#: The topology sets of ``planar2t compare --topologies``.
TOPOLOGY_SETS = ("fig3", "all")


@dataclass(frozen=True)
class Footprint:
    """The dimensions every mechanism of the comparison shares (mm, rad).

    Parameters
    ----------
    rail : float, optional
        Length of the base rail (mm), at least 3·half_bar.
    rod : float, optional
        Rod length (mm) of limb A (and of limb B unless ``rod_B``).
    half_bar : float, optional
        Half length of the parallelograms' bars and of the carriages (mm).
    rod_diameter : float, optional
        Rod diameter for the interference check (mm).
    guide_angle : float, optional
        Inclination of limb A's passive slider guides (rad, in (0, π/2)); limb B's mirror it.
    rod_B : float, optional
        Limb B's rod length when it differs (mm).

    Raises
    ------
    ValueError
        A length that is not positive, a rail shorter than 3·half_bar, or a guide angle
        outside (0, π/2).

    Examples
    --------
    >>> from planar2t.family import Footprint
    >>> fp = Footprint()
    >>> fp.area_mm2, fp.grid(5.0).shape
    (19500.0, (41, 79))
    """

    rail: float = 195.0
    rod: float = 100.0
    half_bar: float = 22.5
    rod_diameter: float = 4.0
    guide_angle: float = 60.0 * DEG
    #: Limb B's rod length when it differs from limb A's (``rod``).
    rod_B: float | None = None

    def __post_init__(self) -> None:
        for name in ("rail", "rod", "half_bar") + (("rod_B",) if self.rod_B is not None else ()):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name} = {v!r}: must be a positive number (mm)")
        if self.rail < 3 * self.half_bar:
            raise ValueError(f"rail = {self.rail}: must be at least 3·half_bar = {3 * self.half_bar} mm")
        if not (0 < self.guide_angle < math.pi / 2):
            raise ValueError(f"guide_angle = {self.guide_angle!r}: must lie in (0, pi/2) rad")

    @classmethod
    def from_design(cls, d: Design) -> Footprint:
        """The footprint of a 2-PPa design: rail L1, rods L2 (and L4), bars 2·L3, its rods."""
        return cls(
            rail=d.L1,
            rod=d.L2,
            half_bar=d.L3,
            rod_diameter=d.rod_diameter,
            rod_B=None if d.L4 == d.L2 else d.L4,
        )

    @property
    def area_mm2(self) -> float:
        """rail × rod (mm²): the footprint the workspace area is divided by."""
        return self.rail * self.rod

    def grid(self, step: float) -> Grid:
        """The comparison's grid: x_P ∈ [−r, rail + r] on half-steps, y_P ∈ [0, 2r], r the
        longer rod."""
        r = max(self.rod, self.rod_B or 0.0)
        return Grid((-r, self.rail + r), (0.0, 2 * r), step, 0.5 * step, 0.0)


def limb_joints(name: str) -> list[str]:
    """A limb's joints in chain order.

    Parameters
    ----------
    name : str
        A limb written in the joints P, R and Pa, e.g. ``"PaPP"``.

    Returns
    -------
    list of str
        One entry per joint.

    Raises
    ------
    ValueError
        A name that is not made of P, R and Pa.

    Examples
    --------
    >>> from planar2t.family import limb_joints
    >>> limb_joints("PaPP")
    ['Pa', 'P', 'P']
    """
    tokens = re.findall(r"Pa|P|R", name)
    if "".join(tokens) != name or not tokens:
        raise ValueError(f"limb {name!r}: must be written in the joints P, R and Pa")
    return tokens


def _mirror_angle(a: float, side: int) -> float:
    return a if side == 0 else math.pi - a


def design_limb(name: str, side: int, fp: Footprint) -> Limb:
    """One limb of the default dimensioning (see the module's docstring).

    Parameters
    ----------
    name : str
        The limb, e.g. ``"PPa"``.
    side : {0, 1}
        0 for limb A (left), 1 for limb B (mirrored about x = L1/2).
    fp : Footprint
        The shared dimensions (mm, rad).

    Returns
    -------
    planar2t.mechanism.Limb
        Its joints with ranges (mm or rad), the actuated joint and any locked one.

    Raises
    ------
    ValueError
        A name that is not made of P, R and Pa, or joints the engine's Limb refuses.

    Examples
    --------
    >>> from planar2t.family import Footprint, design_limb
    >>> limb = design_limb("PPa", 0, Footprint())
    >>> [j.type for j in limb.joints], limb.actuated, limb.joints[0].range
    (['P', 'Pa'], 0, (22.5, 150.0))
    """
    letters = limb_joints(name)
    h, rail = fp.half_bar, fp.rail
    rod = fp.rod if side == 0 or fp.rod_B is None else fp.rod_B
    lone_r = letters.count("R") == 1
    foot_x = h if side == 0 else rail - h
    joints: list[Joint] = []
    guides = iter([fp.guide_angle, 0.0, math.pi / 2])
    base = (0.0, 0.0)
    for k, t in enumerate(letters):
        prev = letters[k - 1] if k else None
        if t == "P" and k == 0:
            stroke = (h, rail - 2 * h) if side == 0 else (2 * h, rail - h)
            joints.append(Joint("P", range=stroke))
        elif t == "P":
            joints.append(Joint("P", range=(0.0, rod), angle=_mirror_angle(next(guides), side)))
        elif t == "Pa" and prev == "P" and k == 1:
            rng = (5 * DEG, 85 * DEG) if side == 0 else (95 * DEG, 175 * DEG)
            joints.append(Joint("Pa", range=rng, rod=rod, half_bar=h))
        elif t == "Pa" and (k == 0 or (k == 1 and prev == "R" and lone_r)):
            base = (foot_x, 0.0)
            joints.append(Joint("Pa", range=(5 * DEG, 175 * DEG), rod=rod, half_bar=h))
        elif t == "Pa":
            joints.append(Joint("Pa", rod=rod, half_bar=h))
        else:
            if k == 0:
                base = (foot_x, 0.0)
            link = (rod, 0.0) if k + 1 < len(letters) and letters[k + 1] == "R" else (0.0, 0.0)
            joints.append(Joint("R", offset=link))
    actuated = 1 if letters[0] == "R" and lone_r else 0
    locked = None
    if len(letters) == 3 and "R" not in letters:
        last = joints[-1]
        locked = (2, 0.5 * (last.range[0] + last.range[1]) if last.type == "P" else math.pi / 2)
    carriage = h if letters[0] in ("P", "Pa") else 0.0
    return Limb(
        joints=tuple(joints), base=base, actuated=actuated, locked=locked, plane=side, carriage=carriage
    )


def _limb_names(m: SynthesizedMechanism | str) -> tuple[str, str]:
    names = m.split("-") if isinstance(m, str) else list(m.limb_names)
    if len(names) != 2:
        raise ValueError(f"mechanism {m if isinstance(m, str) else m.name!r}: the engine takes two limbs")
    return names[0], names[1]


def dimension(
    m: SynthesizedMechanism | str,
    footprint: Footprint | None = None,
    *,
    branches: tuple[int, int] | None = None,
) -> Mechanism:
    """The default dimensioning of a synthesized mechanism, for the general engine.

    Parameters
    ----------
    m : planar2t.synthesis.Mechanism or str
        A result of :func:`planar2t.synthesize`, or a name such as ``"PP-PaPa"`` (two limbs).
    footprint : Footprint, optional
        The shared dimensions; the prototype's by default.
    branches : tuple of two int, optional
        The working branches (±1 per limb); by default the pair with the most workspace nodes
        on a 5 mm grid.

    Returns
    -------
    planar2t.mechanism.Mechanism
        The dimensioned mechanism (mm, rad).

    Raises
    ------
    ValueError
        Not two limbs, or a limb or mechanism the engine refuses.

    Examples
    --------
    >>> from planar2t.family import dimension
    >>> m = dimension("PPa-PPa")  # the 2-PPa, in the paper's branches
    >>> m.name, [limb.branch for limb in m.limbs]
    ('PPa-PPa', [1, -1])
    """
    fp = footprint or Footprint()
    a_name, b_name = _limb_names(m)
    a, b = design_limb(a_name, 0, fp), design_limb(b_name, 1, fp)
    name = f"{a_name}-{b_name}"
    if branches is not None:
        return Mechanism(
            name, (replace(a, branch=branches[0]), replace(b, branch=branches[1])), fp.rod_diameter
        )
    best: tuple[int, Mechanism] | None = None
    for ba in (1, -1):
        for bb in (-1, 1):
            cand = Mechanism(name, (replace(a, branch=ba), replace(b, branch=bb)), fp.rod_diameter)
            n = global_indices(cand, fp.grid(5.0)).poses
            if best is None or n > best[0]:
                best = (n, cand)
    assert best is not None
    return best[1]


@dataclass(frozen=True)
class FamilyRow:
    """One mechanism of the comparison: its indices, or why it is not analysed.

    Parameters
    ----------
    name : str
        The mechanism's name, e.g. ``"PPa-PPa"``.
    group : str
        Its group in the synthesis (``"fig3"``, ...).
    mechanism : planar2t.mechanism.Mechanism or None
        The dimensioned mechanism; None when the engine cannot take it.
    indices : planar2t.mechanism.MechanismGlobalIndices or None
        Workspace area (mm²) and global indices over the singularity-free nodes.
    footprint_mm2 : float
        The footprint the area is divided by (mm²).
    note : str, optional
        Why a workspace is empty, a mechanism not analysable, or an idle DOF locked.

    Examples
    --------
    >>> from planar2t import family
    >>> row = family.analyse(family.dimension("PPa-PPa"), "fig3", step=5.0)
    >>> row.indices.poses, row.indices.area_mm2, round(row.area_per_footprint, 4)
    (50, 1250.0, 0.0641)
    """

    name: str
    group: str
    mechanism: Mechanism | None
    indices: MechanismGlobalIndices | None
    footprint_mm2: float
    note: str = ""

    @property
    def area_per_footprint(self) -> float:
        """Workspace area over the footprint (dimensionless); NaN when not analysed."""
        return self.indices.area_mm2 / self.footprint_mm2 if self.indices else float("nan")

    def to_dict(self) -> dict[str, Any]:
        """The row as plain values: name, group, note, and the indices with the branches."""
        d: dict[str, Any] = {"name": self.name, "group": self.group, "note": self.note}
        if self.indices is not None:
            d.update(self.indices.to_dict())
            d["area_per_footprint"] = self.area_per_footprint
            d["branches"] = [lb.branch for lb in self.mechanism.limbs] if self.mechanism else None
        return d


def _why_empty(m: Mechanism, fp: Footprint) -> str:
    """Which constraints the reachable nodes of an empty workspace fail, most frequent first."""
    w = workspace(m, fp.grid(5.0))
    reachable = int(((w.reason & (REASON_BITS["reach_A"] | REASON_BITS["reach_B"])) == 0).sum())
    if reachable == 0:
        return "the limbs reach no common point"
    counts = {k: v for k, v in w.reason_counts().items() if v and not k.startswith("reach")}
    top = sorted(counts, key=lambda k: -counts[k])[:3]
    return f"of {reachable} reachable nodes, fail: " + ", ".join(f"{k} {counts[k]}" for k in top)


def topologies(which: str, synthesis: Synthesis | None = None) -> list[SynthesizedMechanism]:
    """The synthesized mechanisms of a set.

    Parameters
    ----------
    which : {"fig3", "all"}
        The six of Fig. 3, or all 70 of the synthesis.
    synthesis : planar2t.synthesis.Synthesis, optional
        A synthesis to take them from; :func:`planar2t.synthesize` by default.

    Returns
    -------
    list of planar2t.synthesis.Mechanism
        In the synthesis's order.

    Raises
    ------
    ValueError
        ``which`` not one of :data:`TOPOLOGY_SETS`.

    Examples
    --------
    >>> from planar2t.family import topologies
    >>> len(topologies("fig3")), len(topologies("all")), topologies("fig3")[0].name
    (6, 70, 'PP-PP')
    """
    if which not in TOPOLOGY_SETS:
        raise ValueError(f"topologies = {which!r}: must be one of {', '.join(TOPOLOGY_SETS)}")
    s = synthesis or synthesize()
    return list(s.group("fig3")) if which == "fig3" else list(s.mechanisms)


def analyse(mech: Mechanism, group: str, footprint: Footprint | None = None, step: float = 1.0) -> FamilyRow:
    """One row of the comparison: a mechanism's indices on the footprint's grid, means over its
    singularity-free nodes; the note says why a workspace is empty and whether an idle DOF is
    locked.

    Parameters
    ----------
    mech : planar2t.mechanism.Mechanism
        A dimensioned mechanism (:func:`dimension`).
    group : str
        Its group, kept in the row.
    footprint : Footprint, optional
        The shared dimensions (its grid and area); the prototype's by default.
    step : float, optional
        Grid step (mm).

    Returns
    -------
    FamilyRow
        The mechanism's indices and note.

    Examples
    --------
    >>> from planar2t import family
    >>> row = family.analyse(family.dimension("PPa-PPa"), "fig3", step=5.0)
    >>> row.name, row.indices.poses, row.note
    ('PPa-PPa', 50, '')
    """
    fp = footprint or Footprint()
    gi = global_indices(mech, fp.grid(step), min_margin=SINGULARITY_MARGIN)
    note = "" if gi.poses else f"no workspace under this dimensioning ({_why_empty(mech, fp)})"
    if any(lb.locked for lb in mech.limbs):
        note = (note + "; " if note else "") + "idle DOF locked (last joint held)"
    return FamilyRow(mech.name, group, mech, gi, fp.area_mm2, note)


def compare(
    mechanisms: Sequence[SynthesizedMechanism],
    footprint: Footprint | None = None,
    step: float = 1.0,
) -> list[FamilyRow]:
    """Dimensions and analyses each mechanism on a ``step`` grid over its reach; a mechanism
    the engine cannot take, or one without workspace, is kept with the reason in ``note``.

    Parameters
    ----------
    mechanisms : sequence of planar2t.synthesis.Mechanism
        Results of the synthesis, e.g. :func:`topologies`.
    footprint : Footprint, optional
        The shared dimensions; the prototype's by default.
    step : float, optional
        Grid step (mm).

    Returns
    -------
    list of FamilyRow
        One per mechanism, in order.

    Examples
    --------
    >>> from planar2t import family
    >>> rows = family.compare(family.topologies("fig3")[:2], step=5.0)
    >>> [(r.name, r.indices.poses) for r in rows]
    [('PP-PP', 156), ('PP-PaPa', 379)]
    """
    fp = footprint or Footprint()
    rows = []
    for sm in mechanisms:
        try:
            mech = dimension(sm, fp)
        except ValueError as e:
            rows.append(FamilyRow(sm.name, sm.group, None, None, fp.area_mm2, f"not analysable: {e}"))
            continue
        rows.append(analyse(mech, sm.group, fp, step))
    return rows
