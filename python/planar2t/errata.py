"""The readings under which the paper's numbers come out, each with the computation that shows it.

Every :class:`Erratum` is computed when :func:`errata` runs (at report time): the quantity under
the paper as printed, the same quantity under the reading, and whether the computation supports
the reading. ``docs/errata.md`` is this module's output (``python -m planar2t.errata``), so the
document, the report and the code cite one list; code comments cite its entries as "ERRATA n".
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from ._core import Design, Grid
from .indices import error_jacobian
from .kinematics import fk_batch, ik, ik_batch, jacobians, rod_clearance
from .published import printed
from .workspace import design_grid, exact_workspace, global_indices, workspace


@dataclass(frozen=True)
class Erratum:
    """A reading of the paper: what is printed, what is meant, and the computation under both."""

    number: int
    title: str
    detail: str
    as_printed: str
    as_read: str
    supports: bool

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def _paper_points() -> np.ndarray:
    """The 1059 poses of the paper's grid (reading 8)."""
    return workspace(Design.paper(), Grid.paper(), indices=False).points()


def _within(value: float, key: str) -> bool:
    p = printed(key)
    return abs(value - p.value) <= p.tolerance


def theta2_obtuse() -> Erratum:
    d = Design.paper()
    x, y = printed("circle_x").value, printed("circle_y").value
    off = printed("offset_x").value
    q = ik(d, x, y)
    # Eq. 13 as printed: θ2 = arcsin(y_P/L4), acute, so cos θ2 > 0 in x_B5 = x_P + L5 + L6 − L4 cos θ2.
    theta2 = math.asin(y / d.L4)
    xb_literal = x + d.L5 + d.L6 - d.L4 * math.cos(theta2)
    gap = abs(xb_literal - q.x_A5)
    return Erratum(
        1, "θ2 is obtuse: θ2 = π − arcsin(y_P/L4) (eq. 13 prints arcsin)",
        "With the printed arcsin both sliders land on the same point, a singular configuration, and "
        f"Sec. V's start joint {printed('start_x_B5').text} mm cannot come out.",
        f"at X = ({x:g}, {y:g}): x_B5 = {xb_literal:.6f} mm, |x_B5 − x_A5| = {gap:.1e} mm "
        f"(x_B5 + {off:g} = {xb_literal + off:.4f}, printed {printed('start_x_B5').text})",
        f"x_B5 = {q.x_B5:.6f} mm, x_B5 + {off:g} = {q.x_B5 + off:.4f} (printed "
        f"{printed('start_x_B5').text})",
        gap < 1e-9 and _within(q.x_B5 + off, "start_x_B5"),
    )


def eq13_names() -> Erratum:
    # The difference between L3 and L5 in P_B6 shows only when they differ.
    d = Design(L3=20.0, L5=25.0, L6=-20.0)
    pts = workspace(d, design_grid(d, step=2.0), indices=False).points()
    q = ik_batch(d, pts)
    joints = np.column_stack([q.x_A5, q.x_B5])
    back = fk_batch(d, joints)
    # As printed, P_B6 = (x_P + L3 + L6, y_P): x_B5 would be short by L5 − L3.
    literal = fk_batch(d, joints + np.array([0.0, d.L3 - d.L5]), check_limits=False)
    err = float(np.max(np.hypot(back.x_P - pts[:, 0], back.y_P - pts[:, 1])))
    err_lit = float(np.nanmax(np.hypot(literal.x_P - pts[:, 0], literal.y_P - pts[:, 1])))
    return Erratum(
        2, "eq. 13 reads x_P1 for x_P; P_B6 = (x_P + L5 + L6, y_P) (Sec. III prints L3)",
        "For the symmetric prototype (L3 = L5) the two readings agree; a design with L3 ≠ L5 tells "
        "them apart through the IK/FK round trip.",
        f"L3 = 20, L5 = 25: FK(IK(X)) misses X by up to {err_lit:.4f} mm over {len(pts)} poses",
        f"FK(IK(X)) returns X to {err:.1e} mm over the same poses",
        err < 1e-9 and err_lit > 1e-3,
    )


def eq6_couples() -> Erratum:
    from .synthesis import synthesize

    couples = np.eye(3)  # the three orthogonal couples of eq. 3, one along Z
    # As printed, eq. 6 asks s_R ⊥ s_C,1 three times: the admissible R axes are the null space of
    # one couple (2-dimensional) whichever couple s_C,1 is; as meant, of all three (0-dimensional).
    def axes(rows: np.ndarray) -> int:
        return 3 - int(np.linalg.matrix_rank(rows))

    literal = [axes(couples[k : k + 1]) for k in range(3)]
    meant = axes(couples)
    r = next(j for j in synthesize().joints if j.letter == "R")
    return Erratum(
        3, "eq. 6 repeats s_C,1: the three couples s_C,1, s_C,2, s_C,3 are meant",
        "Sec. II concludes that no revolute joint qualifies because its axis would have to be "
        "orthogonal to all three couples; the printed eq. 6 tests one couple three times.",
        f"s_R ⊥ s_C,1 only: admissible R axis directions span {literal} dimensions for s_C,1 = X, Y, Z "
        "(an R joint would qualify)",
        f"s_R ⊥ s_C,1..3: {meant} dimensions; the synthesis finds R violating "
        f"{', '.join(r.violated)} (|virtual power| up to {r.max_virtual_power:.3g})",
        all(n == 2 for n in literal) and meant == 0 and not r.qualified,
    )


def _jacobians_at(points: np.ndarray) -> np.ndarray:
    d = Design.paper()
    return np.array([error_jacobian(d, x, y) for x, y in points])


def squares() -> Erratum:
    je = _jacobians_at(_paper_points())
    sums = je.sum(axis=2)  # (poses, DOF): Σ_j EJ_ij, what eq. 32 as printed takes the root of
    with np.errstate(invalid="ignore"):
        lec_literal = np.sqrt(sums)
    gec = np.sqrt((je**2).sum(axis=2)).mean(axis=0)
    return Erratum(
        4, "eqs. 32–34 lost their squares: LEC(i) = sqrt(Σ_j EJ_ij²), LEP(i) = LEC(i)/‖EJ‖_F, "
        "LER(i/k) = LEC(i)/LEC(k)",
        "As printed, LEC(Tx) is the root of the row sum of J_E, which is 1 at every pose.",
        f"LEC(Tx) from {np.nanmin(lec_literal[:, 0]):.12f} to {np.nanmax(lec_literal[:, 0]):.12f} over "
        f"the {len(je)} poses, so GEC(Tx) = {np.nanmean(lec_literal[:, 0]):.4f} (the Ty row sums run "
        f"from {sums[:, 1].min():.4f} to {sums[:, 1].max():.4f})",
        f"GEC(Tx) = {gec[0]:.4f}, GEC(Ty) = {gec[1]:.4f} (printed {printed('GEC_Tx').text}, "
        f"{printed('GEC_Ty').text})",
        _within(float(gec[0]), "GEC_Tx") and _within(float(gec[1]), "GEC_Ty")
        and not _within(float(np.nanmean(lec_literal[:, 0])), "GEC_Tx"),
    )


def rows_not_columns() -> Erratum:
    je = _jacobians_at(_paper_points())
    rows = np.sqrt((je**2).sum(axis=2)).mean(axis=0)
    cols = np.sqrt((je**2).sum(axis=1)).mean(axis=0)[:2]
    return Erratum(
        5, "DOF i is row i of the λ×n error Jacobian (the text says 'the i-th column')",
        "EJ is λ×n with one row per platform DOF; its columns are the error sources.",
        f"columns x_A5, x_B5 as the DOFs: GEC = {cols[0]:.4f}, {cols[1]:.4f}",
        f"rows Tx, Ty: GEC = {rows[0]:.4f}, {rows[1]:.4f} (printed {printed('GEC_Tx').text}, "
        f"{printed('GEC_Ty').text})",
        _within(float(rows[0]), "GEC_Tx") and _within(float(rows[1]), "GEC_Ty")
        and not (_within(float(cols[0]), "GEC_Tx") or _within(float(cols[1]), "GEC_Ty")),
    )


def spectral_leci() -> Erratum:
    d, g = Design.paper(), Grid.paper()
    spec = global_indices(d, g)
    frob = global_indices(d, g, norm="frobenius")
    assert spec.LECI_range is not None and frob.LECI_range is not None  # the prototype's grid
    return Erratum(
        6, "LECI uses the spectral norm and the Moore–Penrose inverse (eq. 31)",
        "Sec. IV-D: 'when this index approaches 1, every error source tends to have a more equal "
        "effect'. With Frobenius norms a 2-row matrix has ‖A‖_F‖A⁺‖_F ≥ 2, so it cannot approach 1.",
        f"Frobenius: best LECI {frob.LECI_range[0]:.5f} at Y = {frob.LECI_best_y:g} mm",
        f"spectral: best LECI {spec.LECI_range[0]:.5f} at Y = {spec.LECI_best_y:g} mm (printed "
        f"{printed('best_leci_y').text})",
        spec.LECI_range[0] < 1.01 and frob.LECI_range[0] >= 2.0 - 1e-9
        and _within(spec.LECI_best_y, "best_leci_y"),
    )


def interference() -> Erratum:
    d = Design.paper()
    g = design_grid(d, step=1.0)
    apart = workspace(d, g, indices=False)
    together = workspace(d.replace(limb_planes=(0, 0)), g, indices=False)
    eq22 = np.array([rod_clearance(d, x, y).eq22 for x, y in apart.points()])
    n_apart = apart.reason_counts()["interference"]
    n_together = together.reason_counts()["interference"]
    return Erratum(
        7, "eq. 22: with L6 = −L3 the limbs sit in different planes and |A4B2| = 2|L6| at every pose",
        "The two top bars coincide in projection, so the prototype's limbs cannot share a plane; the "
        "check of eq. 22 never binds for it. It does bind for limbs in one plane, so planar2t "
        "computes the real rod distances.",
        f"limbs in one plane: {n_together} grid nodes interfere, {together.poses} poses remain",
        f"limbs in two planes: |A4B2| from {eq22.min():.6f} to {eq22.max():.6f} mm over "
        f"{apart.poses} poses; {n_apart} nodes interfere",
        n_apart == 0 and float(np.ptp(eq22)) < 1e-9 and abs(eq22[0] - 2 * abs(d.L6)) < 1e-9,
    )


def y_cap() -> Erratum:
    d = Design.paper()
    capped = global_indices(d, Grid.paper())
    full = global_indices(d, design_grid(d))
    assert full.y_range is not None  # the prototype's grid
    ex = exact_workspace(d)
    top = math.nan if ex is None else ex.exact_y_range[1]
    return Erratum(
        8, "an unstated cap y_P ≤ 95 mm on the grid of the global indices and of Fig. 12",
        f"The stated constraints reach y_P = {top:.2f} mm (exact workspace). The published global "
        "indices and Fig. 12's largest LCI come out on a 1 mm grid with x_P on half-integers and "
        "y_P ≤ 95 mm.",
        f"stated constraints only: {full.poses} poses up to y = {full.y_range[1]:g}, GEC(Tx) = "
        f"{full.GEC_Tx:.4f}, GER(Tx/Ty) = {full.GER_TxTy:.4f}",
        f"y_P ≤ 95: {capped.poses} poses, GEC(Tx) = {capped.GEC_Tx:.4f}, GER(Tx/Ty) = "
        f"{capped.GER_TxTy:.4f} (printed {printed('GEC_Tx').text}, {printed('GER_TxTy').text})",
        _within(capped.GEC_Tx, "GEC_Tx") and _within(capped.GER_TxTy, "GER_TxTy")
        and not _within(full.GEC_Tx, "GEC_Tx"),
    )


def offsets() -> Erratum:
    p = {k: printed(k) for k in ("start_X", "start_Y", "offset_x", "offset_y", "circle_x", "circle_y")}
    dx = p["start_X"].value - p["offset_x"].value
    dy = p["start_Y"].value - p["offset_y"].value
    fit = p["start_Y"].value - p["circle_y"].value
    q = ik(Design.paper(), p["circle_x"].value, p["circle_y"].value)
    a5 = q.x_A5 + p["offset_x"].value
    return Erratum(
        9, f"Sec. V: the {p['offset_y'].text} mm Y offset does not fit eq. 40 and the model path "
        f"({fit:.2f} would)",
        f"Eq. 40 minus the offsets should give the model path [{p['circle_x'].text} + sin t, "
        f"{p['circle_y'].text} + (cos t − 1)]. The {p['offset_x'].text} mm X offset also applies to "
        "the joint coordinates.",
        f"{p['start_Y'].text} − {p['offset_y'].text} = {dy:.2f} ≠ {p['circle_y'].text}",
        f"{p['start_X'].text} − {p['offset_x'].text} = {dx:.2f}; {p['start_Y'].text} − "
        f"{p['circle_y'].text} = {fit:.2f}; x_A5 + {p['offset_x'].text} = {a5:.4f} (printed "
        f"{printed('start_x_A5').text})",
        abs(dx - p["circle_x"].value) < 1e-9 and abs(dy - p["circle_y"].value) > 1.0
        and _within(a5, "start_x_A5"),
    )


def _synthesis() -> Any:
    from .synthesis import compare_with_paper, synthesize

    s = synthesize()
    return s, {d.item: d for d in compare_with_paper(s)}


def table2_duplicate() -> Erratum:
    _, diffs = _synthesis()
    t2 = diffs["Table 2"]
    return Erratum(
        10, "Table 2, row PPaPa, column 5 prints PPaPa-PRR (a duplicate of column 2): PPaPa-PaRR is meant",
        "The row pairs PPaPa with each R-limb of Fig. 6 in order; column 5 is PaRR.",
        f"Table 2: {t2.printed}",
        f"enumerated: {t2.computed}; {t2.note}",
        not t2.agrees and "PPaPa-PaRR" in t2.note,
    )


def no_rotation() -> Erratum:
    s, _ = _synthesis()
    twists = sorted({"{" + ", ".join(m.platform_twist) + "}" for m in s.mechanisms})
    return Erratum(
        11, "Sec. II: the R-limb class gives the platform no additional rotation",
        "Each R-limb alone allows {Tx, Ty, Rz}, but the other (qualified) limb's couple about Z "
        "removes Rz.",
        "Sec. II: 'additional rotational movement for the mobile platform'",
        f"{len(s.mechanisms)} mechanisms enumerated, platform twist systems: {', '.join(twists)}",
        twists == ["{Tx, Ty}"],
    )


def eq19_sign() -> Erratum:
    d = Design.paper()
    x, y = printed("circle_x").value, printed("circle_y").value
    j = jacobians(d, x, y)
    h = 1e-5
    def q(px: float, py: float) -> np.ndarray:
        s = ik(d, px, py)
        return np.array([s.x_A5, s.x_B5])

    # Central differences of the inverse kinematics: column k is dq/dX_k.
    fd = np.column_stack([q(x + h, y) - q(x - h, y), q(x, y + h) - q(x, y - h)]) / (2 * h)
    printed_j = np.linalg.solve(j.J_Q, j.J_X)
    e_printed = float(np.abs(printed_j - fd).max())
    e_read = float(np.abs(j.J - fd).max())
    return Erratum(
        12, "eq. 19 drops a sign: J_Q q̇ + J_X Ẋ = 0, so J = −J_Q⁻¹ J_X maps Ẋ to q̇",
        "Differentiating eqs. 14–15 with J_Q and J_X as printed gives J_Q q̇ + J_X Ẋ = 0. No "
        "norm-based index changes.",
        f"J_Q⁻¹ J_X at ({x:g}, {y:g}) differs from the finite-difference derivative of IK by up to "
        f"{e_printed:.4f}",
        f"J = −J_Q⁻¹ J_X differs from it by {e_read:.1e}",
        e_read < 1e-5 and e_printed > 0.1,
    )


def general_type2() -> Erratum:
    # Sec. IV-A's branch cos θ1 = L4 cos θ2 / L2 with L2 ≠ L4: enumerate rod ratios, θ2 and both
    # branches of θ1, and ask whether both limbs can hold the platform at one height
    # (L2 sin θ1 = L4 sin θ2 = y_P ≠ 0).
    def mismatch(L2: float, L4: float) -> tuple[int, float]:
        n, worst = 0, math.inf
        for theta2 in np.linspace(0.0, math.pi, 181)[1:-1]:
            c = L4 * math.cos(theta2) / L2
            if abs(c) <= 1.0:
                for theta1 in (math.acos(c), -math.acos(c)):
                    n += 1
                    worst = min(worst, abs(L2 * math.sin(theta1) - L4 * math.sin(theta2)))
        return n, worst

    ratios = [(100.0, L4) for L4 in (50.0, 80.0, 95.0, 105.0, 125.0, 200.0)]
    runs = [mismatch(L2, L4) for L2, L4 in ratios]
    count, worst = sum(n for n, _ in runs), min(w for _, w in runs)
    same = mismatch(100.0, 100.0)[1]
    return Erratum(
        13, "the 'general' type-II branch L2 ≠ L4, cos θ1 = L4 cos θ2 / L2 cannot be assembled",
        "With y_P ≠ 0 both limbs must reach one height, L2 sin θ1 = L4 sin θ2; with the branch's "
        "cosine relation that forces L2 = L4. Only Fig. 9(i) remains.",
        "Sec. IV-A lists the branch as a type-II singularity for L2 ≠ L4",
        f"{count} configurations enumerated ({len(ratios)} rod ratios, θ2 in 1° steps, both θ1 "
        f"branches): the heights differ by at least {worst:.4f} mm; with L2 = L4 by {same:.1e} mm",
        worst > 1e-3 and same < 1e-9,
    )


#: The errata in order, each a computation.
ERRATA: tuple[Callable[[], Erratum], ...] = (
    theta2_obtuse, eq13_names, eq6_couples, squares, rows_not_columns, spectral_leci, interference,
    y_cap, offsets, table2_duplicate, no_rotation, eq19_sign, general_type2,
)


def errata() -> list[Erratum]:
    """Every erratum, computed now."""
    return [f() for f in ERRATA]


def to_markdown(items: list[Erratum]) -> str:
    """``docs/errata.md``: the readings with the numbers planar2t computes for each."""
    out = [
        "# Errata: reading the paper so that its numbers come out",
        "",
        "Zou et al., *Design and Kinematic Analysis of a Novel Planar Parallel Robot With Pure "
        "Translations*, has typos and one unstated assumption. Each entry below is a reading, what "
        "the paper prints, and the computation planar2t runs for it under the paper as printed and "
        "under the reading. This file is generated by `python -m planar2t.errata` (a test checks "
        "that it matches the computation); `planar2t report` recomputes every entry. Code comments "
        "cite the entries as \"ERRATA n\".",
        "",
        "Prototype (Sec. IV-B): L1 = 195, L2 = L4 = 100, L3 = L5 = 22.5, L6 = −L3 (mm), rod diameter "
        "4 mm, θ1 ∈ [π/36, 17π/36], θ2 ∈ [19π/36, 35π/36]. The grid of the global indices "
        "(reading 8): 1 mm steps, x_P on half-integers, y_P on integers, y_P ≤ 95, bounds inclusive. "
        "Fig. 12(b–c) vary L2 from 100 to 120 mm (the figures' range; the text prints none).",
        "",
    ]
    for e in items:
        out += [
            f"## {e.number}. {e.title}",
            "",
            e.detail,
            "",
            f"- as printed: {e.as_printed}",
            f"- as read: {e.as_read}",
            f"- the computation supports the reading: {'yes' if e.supports else 'NO'}",
            "",
        ]
    return "\n".join(out)


if __name__ == "__main__":
    sys.stdout.write(to_markdown(errata()))
