"""The paper's printed lists and tables, AS PRINTED, and their comparison with the computation.

This module is data transcribed from Sec. II of Zou et al. (figure captions, text and Tables 1–2,
typos included). It is used ONLY by :func:`compare_with_paper`; the enumeration computes
everything itself and never reads it.

Names are compared as joint combinations (``PaPP`` and ``PPPa`` are one limb), orders as printed.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

from ..results import Result
from .enumeration import Synthesis

#: Fig. 2 and the text: the qualified limbs with two joints, as printed.
PRINTED_FIG2_LIMBS = ("PP", "PaPa", "PPa")
#: Fig. 4 and the text: the qualified limbs with three joints, as printed.
PRINTED_FIG4_LIMBS = ("PPP", "PaPaPa", "PPaPa", "PaPP")
#: Fig. 6 and the text: the unqualified (R) limbs, as printed.
PRINTED_FIG6_LIMBS = ("RRR", "PRR", "RPP", "RPaPa", "PaRR", "PRPa")
#: Fig. 3: the text names only panel (f), the 2-PPa robot of Sec. III.
PRINTED_FIG3_F = "PPa-PPa"
#: Fig. 3: "The mobility of these structures is 2" and "the sum of motions of the mobile
#: platform is equal to the mechanism's mobility".
PRINTED_FIG3_MOBILITY = 2
#: Sec. II: "three constraint couples and one constraint force", the common constraint 4.
PRINTED_COMMON_CONSTRAINT_FIG3 = 4

#: Table 1, as printed (rows).
PRINTED_TABLE1 = (
    ("PP-PPP", "PP-PaPaPa", "PP-PPaPa", "PP-PaPP"),
    ("PaPa-PPP", "PaPa-PaPaPa", "PaPa-PPaPa", "PaPa-PaPP"),
    ("PPa-PPP", "PPa-PaPaPa", "PPa-PPaPa", "PPa-PaPP"),
)

#: Table 2, as printed (rows); row 6, column 5 reads "PPaPa-PRR" (ERRATA 10).
PRINTED_TABLE2 = (
    ("PP-RRR", "PP-PRR", "PP-RPP", "PP-RPaPa", "PP-PaRR", "PP-PRPa"),
    ("PaPa-RRR", "PaPa-PRR", "PaPa-RPP", "PaPa-RPaPa", "PaPa-PaRR", "PaPa-PRPa"),
    ("PPa-RRR", "PPa-PRR", "PPa-RPP", "PPa-RPaPa", "PPa-PaRR", "PPa-PRPa"),
    ("PPP-RRR", "PPP-PRR", "PPP-RPP", "PPP-RPaPa", "PPP-PaRR", "PPP-PRPa"),
    ("PaPaPa-RRR", "PaPaPa-PRR", "PaPaPa-RPP", "PaPaPa-RPaPa", "PaPaPa-PaRR", "PaPaPa-PRPa"),
    ("PPaPa-RRR", "PPaPa-PRR", "PPaPa-RPP", "PPaPa-RPaPa", "PPaPa-PRR", "PPaPa-PRPa"),
    ("PaPP-RRR", "PaPP-PRR", "PaPP-RPP", "PaPP-RPaPa", "PaPP-PaRR", "PaPP-PRPa"),
)

#: Sec. II on Table 2: "the combination of kinematic branches in this group leads to additional
#: rotational movement for the mobile platform" (ERRATA 11).
PRINTED_TABLE2_CLAIM = "additional rotational movement for the mobile platform"


def joints_of(name: str) -> tuple[str, ...]:
    """A limb name split into joint letters: ``"PaPP"`` → ``("Pa", "P", "P")``."""
    letters = re.findall(r"Pa|P|R", name)
    if "".join(letters) != name:
        raise ValueError(f"name = {name!r}: not a sequence of P, R, Pa")
    return tuple(letters)


def combination(limb: str) -> tuple[tuple[str, int], ...]:
    """A limb as a joint combination (a sorted multiset), so that PaPP equals PPPa."""
    return tuple(sorted(Counter(joints_of(limb)).items()))


def mechanism_key(name: str) -> tuple[tuple[tuple[str, int], ...], ...]:
    """A mechanism as the ordered combinations of its limbs."""
    return tuple(combination(limb) for limb in name.split("-"))


@dataclass(frozen=True)
class Difference(Result):
    """One comparison item: what the paper prints, what is computed, and whether they agree.

    Examples
    --------
    >>> from planar2t.synthesis import compare_with_paper, synthesize
    >>> compare_with_paper(synthesize())[0]
    Difference(item='Fig. 2 limbs', printed='PP, PaPa, PPa', computed='PP, PaPa, PPa', agrees=True, note='')
    """

    item: str
    printed: str
    computed: str
    agrees: bool
    note: str = ""


def _list_item(item: str, printed: Sequence[str], computed: Sequence[str]) -> Difference:
    same_set = Counter(map(combination, printed)) == Counter(map(combination, computed))
    same_order = [combination(x) for x in printed] == [combination(x) for x in computed]
    note = "" if same_order else ("same limbs, different order" if same_set else "")
    return Difference(item, ", ".join(printed), ", ".join(computed), same_set and same_order, note)


def _table_item(item: str, printed: Sequence[Sequence[str]], computed: Sequence[str]) -> Difference:
    flat = [x for row in printed for x in row]
    pk = [mechanism_key(x) for x in flat]
    ck = [mechanism_key(x) for x in computed]
    notes = []
    dup = [flat[i] for i, k in enumerate(pk) if pk.count(k) > 1 and pk.index(k) != i]
    if dup:
        where = [
            f"{x} (row {i // len(printed[0]) + 1}, column {i % len(printed[0]) + 1})"
            for i, x in enumerate(flat)
            if x in dup and pk.index(mechanism_key(x)) != i
        ]
        notes.append("printed twice: " + "; ".join(where))
    missing = [computed[i] for i, k in enumerate(ck) if k not in pk]
    if missing:
        notes.append("computed but not printed: " + ", ".join(missing))
    extra = [flat[i] for i, k in enumerate(pk) if k not in ck]
    if extra:
        notes.append("printed but not computed: " + ", ".join(extra))
    if not notes and pk != ck:
        notes.append("same mechanisms, different order")
    agrees = not notes
    printed_count = f"{len(flat)} entries, {len(set(pk))} distinct"
    return Difference(item, printed_count, f"{len(computed)} mechanisms", agrees, "; ".join(notes))


def _values(v: Sequence[int]) -> str:
    return " or ".join(str(x) for x in v) or "(none)"


def compare_with_paper(s: Synthesis) -> list[Difference]:
    """Compares a 2T synthesis (``synthesize()``'s defaults) with the paper's printed lists and
    tables: limbs of Figs. 2, 4, 6, the contents of Fig. 3 (f), Table 1, Table 2, the mobility of
    Fig. 3 and the claim of "additional rotational movement" for Table 2 (ERRATA 10–11).

    Parameters
    ----------
    s : Synthesis
        A synthesis of the {Tx, Ty} pattern with two limbs.

    Returns
    -------
    list of Difference
        One item per list or table, with a note where they differ.

    Raises
    ------
    ValueError
        A synthesis of another pattern or number of limbs.

    Examples
    --------
    >>> from planar2t.synthesis import compare_with_paper, synthesize
    >>> [d.item for d in compare_with_paper(synthesize()) if not d.agrees]  # ERRATA 10–11
    ['Table 2', 'Table 2 platform motion']
    """
    if s.pattern.labels != ("Tx", "Ty") or s.n_limbs != 2:
        raise ValueError(
            f"pattern = {s.pattern.name}, n_limbs = {s.n_limbs}: the paper's tables are for "
            "{Tx, Ty} with 2 limbs"
        )
    q = s.limbs_of("qualified")
    supporting = s.limbs_of("supporting")
    out = [
        _list_item("Fig. 2 limbs", PRINTED_FIG2_LIMBS, [lb.name for lb in q if lb.n_joints == 2]),
        _list_item("Fig. 4 limbs", PRINTED_FIG4_LIMBS, [lb.name for lb in q if lb.n_joints == 3]),
        _list_item("Fig. 6 limbs", PRINTED_FIG6_LIMBS, [lb.name for lb in supporting]),
    ]
    fig3 = s.group("fig3")
    f = fig3[5].name if len(fig3) > 5 else "(none)"
    out.append(Difference("Fig. 3 (f)", PRINTED_FIG3_F, f, f == PRINTED_FIG3_F))
    out.append(_table_item("Table 1", PRINTED_TABLE1, [m.name for m in s.group("table1")]))
    out.append(_table_item("Table 2", PRINTED_TABLE2, [m.name for m in s.group("table2")]))
    mob = sorted({m.loop_mobility for m in fig3})
    lam = sorted({m.mobility.common_constraints for m in fig3})
    out.append(
        Difference(
            "Fig. 3 mobility",
            f"common constraint {PRINTED_COMMON_CONSTRAINT_FIG3}, order 2, mobility "
            f"{PRINTED_FIG3_MOBILITY} = platform DOF",
            f"common constraint {_values(lam)}, mobility {_values(mob)}, idle "
            f"{_values(sorted({m.idle_dof for m in fig3}))}",
            mob == [PRINTED_FIG3_MOBILITY]
            and lam == [PRINTED_COMMON_CONSTRAINT_FIG3]
            and all(m.idle_dof == 0 for m in fig3),
        )
    )
    t2 = s.group("table2")
    motions = sorted({"{" + ", ".join(m.platform_twist) + "}" for m in t2})
    rotates = any(any(x.startswith("R") for x in m.platform_twist) for m in t2)
    out.append(
        Difference(
            "Table 2 platform motion",
            PRINTED_TABLE2_CLAIM,
            f"platform twist {', '.join(motions)} for all {len(t2)}; each R-limb alone allows "
            f"{{{', '.join(supporting[0].motion) if supporting else ''}}}, the qualified limb's "
            "Z couple removes Rz",
            rotates,
            "" if rotates else "no additional rotation: the platform only translates",
        )
    )
    return out
