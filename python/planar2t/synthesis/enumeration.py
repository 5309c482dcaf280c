"""The synthesis engine (Sec. II, Fig. 7): joints → qualified and supporting limbs → mechanisms.

Everything is computed from the rules, at generic configurations:

1. the platform's constraint wrench system for the motion pattern (eq. 3);
2. each joint type's qualification (eqs. 5–7);
3. every combination of ``min_joints..max_joints`` joints (combinations, not permutations), with
   no two P joints of a limb parallel; each is qualified, supporting or rejected (``limbs``);
4. every combination of ``n_limbs`` limbs between the predefined base and platform: accepted when
   at least one limb is qualified (Sec. II: "the other chain must completely obey the rules") and
   the platform's twist system is exactly the pattern; otherwise kept with the reason in
   ``excluded`` (that is where the 2-joint R-limbs go: they leave the platform 1 DOF).

>>> s = synthesize()
>>> [len(s.group(g)) for g in ("fig3", "fig5", "table1", "table2")]
[6, 10, 12, 42]
>>> s.group("fig3")[-1].name
'PPa-PPa'
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import combinations_with_replacement
from math import comb
from typing import Any

import numpy as np
import numpy.random  # noqa: F401 - loaded now: a Ctrl-C inside its lazy import is lost

from ..results import Result
from .joints import JointQualification, parse_alphabet, qualify_joint
from .limbs import Limb, analyse_limb, joint_combinations
from .mechanisms import Mechanism, analyse_mechanism, mechanism_name
from .motion import MotionPattern

#: The largest number of joints per limb the engine enumerates.
MAX_JOINTS_LIMIT = 6

#: The largest number of candidate mechanisms the engine analyses.
MAX_CANDIDATES = 20000


@dataclass(frozen=True)
class Exclusion(Result):
    """A candidate mechanism that is not a solution, and why.

    Examples
    --------
    >>> from planar2t.synthesis import synthesize
    >>> e = synthesize().excluded[0]
    >>> e.name, e.dof, e.reason.startswith("the platform has 1 DOF")
    ('PP-RR', 1, True)
    """

    name: str
    limbs: tuple[str, ...]
    platform_twist: tuple[str, ...]
    dof: int
    reason: str


@dataclass(frozen=True)
class Synthesis(Result):
    """The result of a type synthesis run (:func:`synthesize`).

    Holds the pattern and the run's settings, the qualification of each joint type, every
    joint combination as a :class:`Limb`, the accepted mechanisms and the excluded candidates.

    Examples
    --------
    >>> from planar2t.synthesis import synthesize
    >>> s = synthesize()
    >>> {g: len(ms) for g, ms in s.groups.items()}, len(s.limbs_of("qualified"))
    ({'fig3': 6, 'fig5': 10, 'table1': 12, 'table2': 42}, 7)
    """

    pattern: MotionPattern
    alphabet: tuple[str, ...]
    min_joints: int
    max_joints: int
    n_limbs: int
    seed: int
    samples: int
    joints: tuple[JointQualification, ...]
    #: Every joint combination, in the paper's order.
    limbs: tuple[Limb, ...]
    #: The accepted mechanisms, in listing order (groups kept together, each in the paper's order).
    mechanisms: tuple[Mechanism, ...]
    excluded: tuple[Exclusion, ...]

    def limbs_of(self, kind: str) -> tuple[Limb, ...]:
        """The limbs of one class: ``"qualified"``, ``"supporting"`` or ``"rejected"``."""
        return tuple(limb for limb in self.limbs if limb.kind == kind)

    @property
    def groups(self) -> dict[str, tuple[Mechanism, ...]]:
        """Mechanisms by group, in listing order (``fig3``, ``fig5``, ``table1``, ``table2`` for
        the paper's 2T synthesis)."""
        out: dict[str, list[Mechanism]] = {}
        for m in self.mechanisms:
            out.setdefault(m.group, []).append(m)
        return {k: tuple(v) for k, v in out.items()}

    def group(self, name: str) -> tuple[Mechanism, ...]:
        """The mechanisms of one group (empty when there is none)."""
        return self.groups.get(name, ())

    def mechanism(self, name: str) -> Mechanism:
        """A mechanism by name (``"PPa-PPa"``); KeyError when it is not a solution."""
        for m in self.mechanisms:
            if m.name == name:
                return m
        raise KeyError(name)

    def records(self) -> list[dict[str, Any]]:
        """The rows of the synthesis table: one row of synthesis.csv / synthesis.json per
        mechanism (:func:`mechanism_record`), the ``--json`` output of ``planar2t synthesis``.

        Table rows, not results: their format is the files' (:meth:`to_dict` gives the result).
        """
        return [mechanism_record(m) for m in self.mechanisms]


def mechanism_record(m: Mechanism) -> dict[str, Any]:
    """One row of synthesis.csv (and one object of synthesis.json): a mechanism's name, group,
    limbs, platform_twist, dof, loop_mobility, idle_dof and the terms behind them.

    A row of the synthesis table, in the files' documented format, not a result: the mechanism
    itself is the result (``m.to_dict()`` gives all its fields).

    Parameters
    ----------
    m : Mechanism
        An accepted mechanism.

    Returns
    -------
    dict of str to Any
        The row: JSON-ready values, lists for the limbs and twists (the ``--json`` output of
        ``planar2t synthesis``; :data:`planar2t.synthesis.tables.CSV_COLUMNS` joins them).

    Examples
    --------
    >>> from planar2t.synthesis import mechanism_record, synthesize
    >>> r = mechanism_record(synthesize().mechanism("PPa-PPa"))
    >>> r["limbs"], r["dof"], r["loop_mobility"], r["idle_dof"]
    (['PPa', 'PPa'], 2, 2, 0)
    """
    return {
        "name": m.name,
        "group": m.group,
        "limbs": list(m.limb_names),
        "limb_twists": [limb.twist_description for limb in m.limbs],
        "limb_wrenches": [limb.wrench_description for limb in m.limbs],
        "platform_twist": list(m.platform_twist),
        "platform_wrench": m.platform_wrench_description,
        "dof": m.dof,
        "loop_mobility": m.loop_mobility,
        "loop_mobility_numeric": m.mobility.numeric,
        "idle_dof": m.idle_dof,
        "common_constraints": m.mobility.common_constraints,
        "order": m.mobility.order,
        "redundant_constraints": m.mobility.redundant,
    }


def group_name(limbs: Sequence[Limb], pattern: MotionPattern, n_limbs: int) -> str:
    """The group of an accepted mechanism. For the paper's setting (2T, two limbs) these are the
    paper's figures and tables: two qualified limbs of 2 joints ``fig3``, of 3 joints ``fig5``, of
    2 and 3 joints ``table1``, a qualified limb with a supporting (R) limb ``table2``. Elsewhere:
    ``qualified-2+3`` or ``supported-2+3`` (joint counts of the limbs)."""
    sizes = "+".join(str(n) for n in sorted(limb.n_joints for limb in limbs))
    all_qualified = all(limb.kind == "qualified" for limb in limbs)
    if pattern.labels == ("Tx", "Ty") and n_limbs == 2 and sizes in ("2+2", "3+3", "2+3"):
        if all_qualified:
            return {"2+2": "fig3", "3+3": "fig5", "2+3": "table1"}[sizes]
        return "table2"
    return f"{'qualified' if all_qualified else 'supported'}-{sizes}"


#: The paper's groups, in the paper's order.
PAPER_GROUPS = ("fig3", "fig5", "table1", "table2")


def group_rank(group: str, appearance: Sequence[str]) -> tuple[int, int]:
    """Sort key of groups: the paper's groups in the paper's order, then others as they appear."""
    if group in PAPER_GROUPS:
        return (0, PAPER_GROUPS.index(group))
    return (1, list(appearance).index(group))


def _int_param(name: str, value: object, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise ValueError(f"{name} = {value!r}: must be an integer >= {low}")
    return int(value)


def synthesize(
    pattern: str | Sequence[str] = "Tx,Ty",
    alphabet: str | Sequence[str] = ("P", "R", "Pa"),
    max_joints: int = 3,
    min_joints: int | None = None,
    n_limbs: int = 2,
    seed: int = 0,
    samples: int = 3,
) -> Synthesis:
    """Type synthesis of parallel mechanisms for a motion pattern.

    Parameters
    ----------
    pattern:
        Platform motions, ``"Tx,Ty"`` (the paper's 2T) or e.g. ``["Tx", "Ty", "Rz"]``.
    alphabet:
        Joint types, from ``P``, ``R``, ``Pa``; their order is the naming and listing order.
    max_joints, min_joints:
        Joints per limb; ``min_joints`` defaults to the pattern's DOF (6 − 4 = 2 for 2T, Sec. II).
    n_limbs:
        Limbs between the base and the platform (≥ 2).
    seed, samples:
        The generic configurations: ``samples`` random placements from ``numpy`` seed ``seed``.

    Returns
    -------
    Synthesis
        Joints, limbs (with classes), accepted mechanisms by group, and the excluded candidates.

    Raises
    ------
    ValueError
        Naming the parameter and value: an unknown motion or joint, ``max_joints < 1``, ...

    Examples
    --------
    >>> s = synthesize("Tx,Ty,Rz", alphabet="R,P")
    >>> [limb.name for limb in s.limbs_of("qualified")]
    ['RRR', 'RPP', 'PRR']
    """
    p = MotionPattern.parse(pattern)
    letters = parse_alphabet(alphabet)
    hi = _int_param("max_joints", max_joints, 1)
    if hi > MAX_JOINTS_LIMIT:
        raise ValueError(f"max_joints = {hi}: must be <= {MAX_JOINTS_LIMIT}")
    lo = p.dof if min_joints is None else _int_param("min_joints", min_joints, 1)
    if lo > hi:
        raise ValueError(
            f"min_joints = {lo}: must be <= max_joints = {hi}"
            + (" (it defaults to the pattern's DOF)" if min_joints is None else "")
        )
    k = _int_param("n_limbs", n_limbs, 2)
    n_samples = _int_param("samples", samples, 1)
    seed_ = _int_param("seed", seed, 0)
    rng = np.random.default_rng(seed_)

    joints = {j: qualify_joint(j, p.wrenches, rng, n_samples) for j in letters}
    combos = [c for n in range(lo, hi + 1) for c in joint_combinations(letters, n)]
    limbs = [analyse_limb(c, letters, p, joints, rng, n_samples) for c in combos]
    # Qualified limbs first, then the rest, so that the pairs come out row by row as printed.
    ordered = [lb for lb in limbs if lb.kind == "qualified"] + [
        lb for lb in limbs if lb.kind != "qualified"
    ]
    if comb(len(ordered) + k - 1, k) > MAX_CANDIDATES:
        raise ValueError(
            f"n_limbs = {k}, max_joints = {hi}: {comb(len(ordered) + k - 1, k)} candidate "
            f"mechanisms, more than {MAX_CANDIDATES}; narrow the search"
        )

    accepted: list[Mechanism] = []
    excluded: list[Exclusion] = []
    for chosen in combinations_with_replacement(ordered, k):
        qualified = any(lb.kind == "qualified" for lb in chosen)
        m = analyse_mechanism(chosen, group_name(chosen, p, k), rng, n_samples)
        if qualified and p.is_motion(m.twists):
            accepted.append(m)
            continue
        if not qualified:
            why = "no limb is qualified (Sec. II: one limb must obey eqs. 5-7)"
        else:
            why = (
                f"the platform has {m.dof} DOF ({m.platform_twist_description}), "
                f"not {p.name}"
            )
        excluded.append(
            Exclusion(mechanism_name(chosen), m.limb_names, m.platform_twist, m.dof, why)
        )
    appearance = list(dict.fromkeys(m.group for m in accepted))
    accepted.sort(key=lambda m: group_rank(m.group, appearance))
    return Synthesis(
        pattern=p,
        alphabet=letters,
        min_joints=lo,
        max_joints=hi,
        n_limbs=k,
        seed=seed_,
        samples=n_samples,
        joints=tuple(joints[j] for j in letters),
        limbs=tuple(limbs),
        mechanisms=tuple(accepted),
        excluded=tuple(excluded),
    )
