"""The paper beside planar2t, as four kinds of row that are never mixed:

- ``"paper"``: a number printed in the paper (:mod:`planar2t.published`: the value as printed and
  where), planar2t's value and the residual; the tolerance is half a unit of the last printed
  digit, derived from the printed string. Only these rows count as "published numbers".
- ``"reference"``: a value planar2t derives that the paper does not print (pose counts, exact
  workspace bounds and areas), checked against a second, independent computation.
- ``"consistency"``: the paper against itself (Table 3's overall column against its X and Y).
- ``"statement"``: a checkable sentence of the paper, computed (e.g. "the local indices do not
  depend on X").

Every row names the reading of ``docs/errata.md`` it depends on; a row that holds only under an
errata reading or on a particular grid carries the same quantity without it (``alternatives``).
For a design other than the prototype the paper's rows are computed for that design with no
published value to compare (``published`` None), unless ``compare`` asks for the comparison.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from ._core import Design
from .indices import error_indices, lci, lci_closed_form
from .kinematics import ik
from .names import GLOBAL_ERROR_INDICES
from .names import label as quantity_label
from .published import printed
from .workspace import design_grid, exact_workspace, global_indices, workspace

Kind = Literal["paper", "reference", "consistency", "statement"]
KINDS: tuple[Kind, ...] = ("paper", "reference", "consistency", "statement")

#: The y_P cap of the global indices and of Fig. 12 (docs/errata.md, reading 8), mm.
Y_CAP = 95.0
#: Fig. 12(b–c) vary L2 over 20 mm from the prototype's (the figures' axis; the text prints no
#: range), keeping L4/L2.
FIG12_L2_SPAN = 20.0


@dataclass(frozen=True)
class Alternative:
    """The same quantity without a reading (another grid, the literal formula)."""

    reading: str
    computed: float


@dataclass(frozen=True)
class Check:
    """One row. ``published``: for paper rows the value exactly as printed (None when this design
    has no published value), for consistency rows the printed value checked, for statements the
    printed sentence. ``within``: the row holds (None when there is nothing to compare)."""

    kind: Kind
    section: str
    item: str
    location: str
    published: str | None
    computed: float | str
    tolerance: float | None
    within: bool | None
    reading: str
    how: str
    note: str = ""
    #: Reference rows: the second computation the value is checked against.
    independent: float | None = None
    alternatives: tuple[Alternative, ...] = field(default_factory=tuple)

    @property
    def residual(self) -> float | None:
        if self.kind in ("paper", "consistency") and self.published is not None:
            return float(self.computed) - float(self.published)
        if self.kind == "reference" and self.independent is not None:
            return float(self.computed) - self.independent
        return None

    @property
    def missed(self) -> bool:
        return self.within is False

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "section": self.section,
            "item": self.item,
            "location": self.location,
            "published": self.published,
            "computed": self.computed,
            "tolerance": self.tolerance,
            "within": self.within,
            "residual": self.residual,
            "reading": self.reading,
            "how": self.how,
            "note": self.note,
            "independent": self.independent,
            "alternatives": [{"reading": a.reading, "computed": a.computed} for a in self.alternatives],
        }


def _close(a: float, b: float, tol: float) -> bool:
    # The printed tolerance plus a few ulps, so that a value exactly on the rounding edge holds.
    return bool(abs(a - b) <= tol + 1e-12 * max(1.0, abs(b)))


def paper_row(
    section: str,
    key: str,
    item: str,
    computed: float,
    compare: bool,
    *,
    reading: str,
    how: str,
    note: str = "",
    alternatives: Sequence[Alternative] = (),
) -> Check:
    """A row of a printed number: compared within half a unit of its last digit when ``compare``."""
    p = printed(key)
    within = _close(float(computed), p.value, p.tolerance) if compare else None
    return Check("paper", section, item, p.location, p.text if compare else None, float(computed),
                 p.tolerance, within, reading, how, note, None, tuple(alternatives))


def reference_row(
    section: str, item: str, computed: float, independent: float, tolerance: float, *, reading: str,
    how: str,
) -> Check:
    """A value planar2t derives (not in the paper) against a second computation of it."""
    return Check("reference", section, item, "not in the paper: derived by planar2t", None,
                 float(computed), float(tolerance), _close(computed, independent, tolerance), reading,
                 how, independent=float(independent))


def statement_row(
    section: str, location: str, claim: str, computed: str, holds: bool, *, reading: str, how: str,
    compare: bool, tolerance: float | None = None,
) -> Check:
    """A checkable sentence of the paper: ``computed`` says what planar2t finds, ``holds`` whether
    the sentence is true of it. For another design it is computed but judges nothing."""
    return Check("statement", section, claim, location, claim if compare else None, computed,
                 tolerance, holds if compare else None, reading, how)


# ---------------------------------------------------------------------------------------------


def synthesis_checks(design: Design, compare: bool) -> list[Check]:
    """Sec. II: how many mechanisms each figure and table shows, enumerated by the rules (they do
    not depend on the dimensions, so they are compared for every design)."""
    from .synthesis import synthesize

    s = synthesize()
    how = "enumerated by the rules of Sec. II (screw qualification, eqs. 5–7)"
    groups = (("fig3", "Fig. 3"), ("fig5", "Fig. 5"), ("table1", "Table 1"), ("table2", "Table 2"))
    return [
        paper_row("synthesis", f"{g}_mechanisms", f"mechanisms in {label}", len(s.group(g)), True,
                  reading="readings 3 (three couples in eq. 6) and 10 (Table 2's duplicate)", how=how)
        for g, label in groups
    ]


def kinematics_checks(design: Design, compare: bool, start: tuple[float, float]) -> list[Check]:
    """Sec. V's start configuration: IK at the circle's start plus the printed X offset."""
    p_off = printed("offset_x")
    off, t = p_off.value, p_off.text
    x, y = start
    s = ik(design, x, y)
    # The literal eq. 13 (θ2 acute): x_B5 = x_P + L5 + L6 − L4·cos θ2 with cos θ2 > 0.
    literal_b = x + design.L5 + design.L6 - design.L4 * math.sqrt(1.0 - (y / design.L4) ** 2)
    how = f"IK (eqs. 10, 13) at X = ({x:g}, {y:g}) mm, plus the printed {t} mm offset"
    reading = f"reading 1 (θ2 obtuse); reading 9 (the {t} mm offset)"
    return [
        paper_row("kinematics", "start_x_A5", f"x_A5 + {t} at the circle's start (mm)", s.x_A5 + off,
                  compare, reading=reading, how=how),
        paper_row("kinematics", "start_x_B5", f"x_B5 + {t} at the circle's start (mm)", s.x_B5 + off,
                  compare, reading=reading, how=how,
                  alternatives=[Alternative("eq. 13 as printed (θ2 acute)", literal_b + off)]),
    ]


def _row_extents(w: Any) -> tuple[np.ndarray, np.ndarray]:
    """For each grid row holding workspace nodes (bottom to top): the leftmost and rightmost x."""
    m = w.mask
    rows = np.flatnonzero(m.any(axis=1))
    lo = np.array([w.x[np.argmax(m[j])] for j in rows])
    hi = np.array([w.x[len(w.x) - 1 - np.argmax(m[j][::-1])] for j in rows])
    return lo, hi


def workspace_checks(design: Design, compare: bool) -> list[Check]:
    """Sec. IV-B: the symmetry axis, the shape statements, and the exact bounds and area."""
    step = 0.1
    w = workspace(design, design_grid(design, step=step), fields=["margin"])
    if w.poses == 0:
        return []
    lo, hi = _row_extents(w)
    mid = 0.5 * (lo + hi)
    m = w.mask
    contiguous = all(m[j, int(np.argmax(m[j])):].cumprod().sum() == m[j].sum() for j in range(m.shape[0]))
    # Row to row, how much wider the workspace gets (0 for a single row).
    widening = float(np.diff(hi - lo).min()) if len(lo) > 1 else 0.0
    margin = float(np.nanmin(w.maps["margin"][m]))
    grid = f"grid search, {step} mm"
    loc = "Sec. IV-B, text on Fig. 11"
    rows = [
        paper_row("workspace", "symmetry_x", "symmetry axis X (mm)", float(mid.mean()), compare,
                  reading="stated constraints only", how=f"mean midpoint of the workspace rows ({grid})"),
        statement_row("workspace", loc, "the reachable workspace owns a symmetric shape",
                      f"row midpoints span {np.ptp(mid):.3f} mm", bool(np.ptp(mid) <= step),
                      reading="stated constraints only", how=f"{grid}; holds if they span ≤ one step",
                      compare=compare, tolerance=step),
        statement_row("workspace", loc, "the workspace region keeps increasing as the height rises",
                      f"row width changes by {widening:+.3f} mm at worst",
                      widening >= -step, reading="stated constraints only",
                      how=f"{grid}; holds if no row is narrower than the one below by more than a step",
                      compare=compare, tolerance=step),
        statement_row("workspace", loc, "the reachable workspace has no hollow parts",
                      "every row one interval" if contiguous else "a row with a gap", contiguous,
                      reading="stated constraints only", how=grid, compare=compare),
        statement_row("workspace", loc, "it is a singularity-free workspace",
                      f"smallest singularity margin {margin:.4f}", margin > 0.0,
                      reading="stated constraints only", how=f"{grid}; margin 0 at a singularity",
                      compare=compare),
    ]
    # The exact workspace (bisection and adaptive Simpson, in the core) against this grid search:
    # a bound lies within two steps of the outermost row (a row shows on the grid once it is a node
    # wide), the area within the boundary nodes' area.
    caps: list[float | None] = [None, Y_CAP] if compare else [None]
    for cap in caps:
        ex = exact_workspace(design, y_max=cap)
        if ex is None:
            continue
        wc = w if cap is None else workspace(design, design_grid(design, step=step, y_max=cap), indices=False)
        yc = wc.points()[:, 1]
        band = len(wc.boundary()) * step**2
        tag = "" if cap is None else f" with y_P ≤ {cap:g}"
        how = "exact (bisection on row feasibility, adaptive Simpson on row widths) vs " + grid
        reading = "stated constraints only" if cap is None else "reading 8 (the y_P ≤ 95 mm cap)"
        if cap is None:
            rows += [
                reference_row("workspace", "lowest y_P (mm)", ex.exact_y_range[0], float(yc.min()), 2 * step,
                              reading=reading, how=how + "; tolerance: two grid steps"),
                reference_row("workspace", "highest y_P (mm)", ex.exact_y_range[1], float(yc.max()), 2 * step,
                              reading=reading, how=how + "; tolerance: two grid steps"),
            ]
        rows.append(reference_row("workspace", f"area{tag} (mm²)", ex.exact_area_mm2, wc.area_mm2, band,
                                  reading=reading, how=how + "; tolerance: the boundary nodes' area"))
    return rows


def _argmin_golden(f: Callable[[float], float], a: float, b: float, tol: float = 1e-7) -> float:
    """The minimiser of a unimodal function on [a, b] by golden-section search."""
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    while b - a > tol:
        if f(c) < f(d):
            b, d = d, c
            c = b - g * (b - a)
        else:
            a, c = c, d
            d = a + g * (b - a)
    return 0.5 * (a + b)


def dexterity_checks(design: Design, compare: bool) -> list[Check]:
    """Fig. 12 (a)–(c): LCI over the workspace's heights (1 mm, y_P ≤ 95) and over L2."""
    gi = global_indices(design, design_grid(design, y_max=Y_CAP))
    full = global_indices(design, design_grid(design))
    if gi.y_range is None or full.y_range is None:  # no workspace node on the grid
        return []
    x = 0.5 * design.L1
    ys = np.arange(gi.y_range[0], gi.y_range[1] + 0.5)
    ys_full = np.arange(full.y_range[0], full.y_range[1] + 0.5)
    a = np.array([lci(design, x, y) for y in ys])
    ratio = design.L4 / design.L2
    Ls = np.arange(design.L2, design.L2 + FIG12_L2_SPAN + 0.5)
    y_b = printed("fig12b_y").value if compare else float(ys[-1])
    b = [lci_closed_form(L, L * ratio, y_b) for L in Ls]
    c = np.array([[lci_closed_form(L, L * ratio, y) for y in ys] for L in Ls])
    c_full = [lci_closed_form(L, L * ratio, y) for L in Ls for y in ys_full]
    turn = _argmin_golden(lambda y: lci(design, x, y), float(ys[0]), float(ys[-1]))
    grid_a = f"y_P on the workspace's 1 mm rows, {ys[0]:g} ≤ y ≤ {ys[-1]:g}"
    grid_c = f"{grid_a}; L2 from {Ls[0]:g} to {Ls[-1]:g} mm (L4/L2 kept)"
    cap = "reading 8 (the y_P ≤ 95 mm cap)"
    no_cap = f"without the cap (y_P up to {ys_full[-1]:g})"
    return [
        paper_row("dexterity", "fig12a_lci_min", "Fig. 12(a) smallest LCI", float(a.min()), compare,
                  reading=cap, how=grid_a),
        paper_row("dexterity", "fig12a_lci_max", "Fig. 12(a) largest LCI", float(a.max()), compare,
                  reading=cap, how=grid_a,
                  alternatives=[Alternative(no_cap, max(lci(design, x, y) for y in ys_full))]),
        paper_row("dexterity", "fig12a_turn_y", "Fig. 12(a) LCI turns upward at y_P (mm)", turn, compare,
                  reading="none", how="golden-section minimum of LCI(y_P) (eq. 23)",
                  alternatives=[Alternative("on the 1 mm rows", float(ys[int(a.argmin())]))]),
        paper_row("dexterity", "fig12b_lci_min", f"Fig. 12(b) smallest LCI (y_P = {y_b:g})", min(b), compare,
                  reading="L2 over the figure's 20 mm axis", how="eq. 24 over L2 on a 1 mm grid"),
        paper_row("dexterity", "fig12b_lci_max", f"Fig. 12(b) largest LCI (y_P = {y_b:g})", max(b), compare,
                  reading="L2 over the figure's 20 mm axis", how="eq. 24 over L2 on a 1 mm grid"),
        paper_row("dexterity", "fig12c_lci_min", "Fig. 12(c) smallest LCI", float(c.min()), compare,
                  reading=cap, how=grid_c,
                  note="LCI ≥ 2 at every pose (eq. 25, equality at y_P = L2/√2), so with the printed "
                  "'2' (tolerance 0.5) this row can only miss upward"),
        paper_row("dexterity", "fig12c_lci_max", "Fig. 12(c) largest LCI", float(c.max()), compare,
                  reading=cap, how=grid_c, alternatives=[Alternative(no_cap, max(c_full))]),
    ]


def _ler_crossing(design: Design, lo: float, hi: float) -> float | None:
    """The height where LER(Tx/Ty) = 1 (the errors along Tx and Ty equal), by bisection."""
    f = lambda y: error_indices(design, 0.5 * design.L1, y).LER_TxTy - 1.0  # noqa: E731
    if f(lo) * f(hi) > 0:
        return None
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(lo) * f(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


def error_index_checks(design: Design, compare: bool) -> list[Check]:
    """Sec. IV-D: best LECI height, the six global indices (with the same indices on the other
    grids), and its statements on the local indices."""
    grids = {
        "paper": design_grid(design, x_anchor=0.5, y_max=Y_CAP),
        "integer x": design_grid(design, x_anchor=0.0, y_max=Y_CAP),
        "no y_P cap": design_grid(design, x_anchor=0.5),
        "integer x, no y_P cap": design_grid(design, x_anchor=0.0),
    }
    gis = {k: global_indices(design, g) for k, g in grids.items()}
    gi = gis["paper"]
    if gi.y_range is None:  # no workspace node on the grid
        return []
    frob = global_indices(design, grids["paper"], norm="frobenius")
    how = "1 mm grid, x_P on half-integers, y_P ≤ 95 (reading 8); eqs. 32–37 with squares, rows as DOFs"
    reading = "readings 4, 5, 8 and the half-integer grid"
    rows = [
        reference_row("error indices", "poses on the grid (SODP of eqs. 35–37)", gi.poses,
                      workspace(design, grids["paper"], indices=False, path="nodes").poses, 0.0,
                      reading="reading 8 and the half-integer grid",
                      how="streaming reduction over rows vs per-node grid search"),
        paper_row("error indices", "best_leci_y", "best LECI at Y (mm)", gi.LECI_best_y, compare,
                  reading="reading 6 (spectral LECI)", how="1 mm rows of the paper's grid",
                  alternatives=[Alternative("Frobenius norm in eq. 31", frob.LECI_best_y)]),
    ]
    for key in GLOBAL_ERROR_INDICES:
        alts = [Alternative(f"on the grid with {k}", float(getattr(gis[k], key)))
                for k in grids if k != "paper"]
        rows.append(paper_row("error indices", key, quantity_label(key), float(getattr(gi, key)), compare,
                              reading=reading, how=how, alternatives=alts))
    rows += _local_index_statements(design, compare, gi.y_range)
    return rows


def _local_index_statements(design: Design, compare: bool, y_range: tuple[float, float]) -> list[Check]:
    loc = "Sec. IV-D, text on Fig. 13"
    ys = np.linspace(y_range[0], y_range[1], 57)
    e = [[error_indices(design, x, y) for x in np.linspace(0.25 * design.L1, 0.75 * design.L1, 9)]
         for y in ys]
    names = ("LECI", "LEC_Tx", "LEC_Ty", "LEP_Tx", "LEP_Ty", "LER_TxTy", "LER_TyTx")
    table = np.array([[[getattr(v, n) for n in names] for v in row] for row in e])  # (y, x, index)
    spread = float(np.max(np.ptp(table, axis=1) / np.abs(table).max(axis=1)))
    along = table[:, 0, :]
    tx = along[:, [1, 3, 5]]
    ty = along[:, [2, 4, 6]]
    rising = float(np.diff(tx, axis=0).min())
    falling = float(np.diff(ty, axis=0).max())
    cross = _ler_crossing(design, y_range[0], y_range[1])
    p77 = printed("similar_errors_y")
    lo, hi = printed("ler_band_low").value, printed("ler_band_high").value
    reach = min(design.L2, design.L4)
    band = [error_indices(design, 0.5 * design.L1, y).LER_TxTy for y in np.linspace(lo, hi, 21)
            if 0.0 < y < reach]
    reading = "readings 4 and 5 (squares, rows as DOFs)"
    grid = f"{len(ys)} heights from {y_range[0]:g} to {y_range[1]:g} mm"
    return [
        statement_row("error indices", loc, "these local performance indices are not related to the X "
                      "component", f"largest relative change along X: {spread:.1e}", spread <= 1e-9,
                      reading=reading, how=f"{grid} × 9 positions along X; holds below 1e-9",
                      compare=compare, tolerance=1e-9),
        statement_row("error indices", loc, "LEC, LEP, LER(Tx/Ty) keep improving with a larger Y "
                      "(read: their values rise with Y)", f"smallest step from one height to the next: "
                      f"{rising:+.2e}", rising > 0.0, reading=reading, how=grid, compare=compare),
        statement_row("error indices", loc, "along Ty, these three performances decrease as Y reduces "
                      "(read: LEC, LEP, LER(Ty/Tx) rise as Y falls, the error grows)",
                      f"largest step from one height to the next: {falling:+.2e}", falling < 0.0,
                      reading=reading, how=grid, compare=compare),
        statement_row("error indices", loc, f"the error along Tx is similar to that along Ty when Y is "
                      f"around {p77.text} mm", "no crossing" if cross is None else
                      f"LER(Tx/Ty) = 1 at Y = {cross:.4f} mm",
                      cross is not None and _close(cross, p77.value, p77.tolerance), reading=reading,
                      how=f"bisection on LER(Tx/Ty) = 1; within half a unit of the printed {p77.text}",
                      compare=compare, tolerance=p77.tolerance),
        statement_row("error indices", printed("ler_band_low").location,
                      f"LER(Tx/Ty) is larger than 1 when Y ranges from {lo:g} mm to {hi:g} mm",
                      f"smallest LER(Tx/Ty) there: {min(band):.4f}" if len(band) == 21 else
                      f"this design reaches y_P < {reach:g} mm only", len(band) == 21 and min(band) > 1.0,
                      reading=reading,
                      how="21 heights across the band", compare=compare),
    ]


def table3_consistency() -> list[Check]:
    """Table 3 against itself: its "overall" column is hypot of its X and Y columns. With every
    entry rounded to its printed digit, the row is consistent when hypot over the X and Y
    rounding intervals reaches the overall's rounding interval."""
    out = []
    for case, label in (("open", "no controller"), ("pid", "PID control")):
        px, py, pxy = (printed(f"table3_{case}_{c}") for c in ("rmse_x", "rmse_y", "rmse_xy"))
        h = math.hypot(px.value, py.value)
        # d hypot = (x dx + y dy)/h: the inputs' rounding moves it by up to (x·½u_x + y·½u_y)/h.
        tol = pxy.tolerance + (px.value * px.tolerance + py.value * py.tolerance) / h
        out.append(Check("consistency", "experiment", f"Table 3 overall RMSE = hypot(X, Y), {label} (mm)",
                         pxy.location, pxy.text, h, tol, _close(h, pxy.value, tol), "none",
                         f"hypot of the printed {px.text} and {py.text}; tolerance: the overall's half "
                         "unit plus the inputs' rounding carried through hypot"))
    return out


def circle_statement(design: Design, trajectory: Any, result: Any, compare: bool) -> Check:
    """Sec. V on Fig. 15: "the largest movement errors occur when mobile platform runs at the left
    and right sides of this trajectory". A speed-limited servo lags most where the sliders must move
    fastest, so the row judges where the path demands the largest slider speed (from the path alone,
    independent of how the run was scheduled) and shows the run's measured errors beside it."""
    from .control import joint_path

    xy = trajectory.xy
    centre = 0.5 * (xy.max(axis=0) + xy.min(axis=0))
    d = xy - centre
    side = np.abs(d[:, 0]) >= np.abs(d[:, 1])  # within 45° of the horizontal diameter
    speed = np.abs(joint_path(design, trajectory).q_dot).max(axis=1)
    k = int(np.argmax(speed))
    c = result.columns
    err = np.hypot(c["desired_x"] - c["fk_x"], c["desired_y"] - c["fk_y"])
    n = min(len(err), len(side))
    measured = (f"; the run's mean error: {err[:n][side[:n]].mean():.4f} mm on the sides, "
                f"{err[:n][~side[:n]].mean():.4f} mm at top and bottom") if n else ""
    where = ("left" if d[k, 0] < 0 else "right") + " side" if side[k] else "top or bottom"
    return statement_row(
        "experiment", "Sec. V, on Fig. 15",
        "the largest movement errors occur at the left and right sides of the trajectory",
        f"largest slider speed demanded: {speed[k]:.3f} mm/s at step {k} ({where}){measured}",
        bool(side[k]) and bool(speed[side].mean() > speed[~side].mean()),
        reading="a speed-limited servo lags most where the sliders must move fastest",
        how="slider rates of the path (IK, central differences); the side steps lie within 45° of the "
        "horizontal diameter", compare=compare)


def is_paper_design(design: Design) -> bool:
    """True for the prototype of Sec. IV-B, whose numbers the paper prints."""
    return design == Design.paper()


def paper_start() -> tuple[float, float]:
    """The paper's circle start in the model frame (Sec. V), mm."""
    return printed("circle_x").value, printed("circle_y").value


def reproduce_parts(
    design: Design | None = None, *, compare: bool | None = None, start: tuple[float, float] | None = None
) -> tuple[list[Check], list[str]]:
    """Every design check (default design: the prototype), and for each part that cannot be
    computed for this design (a height it cannot reach, say) one line saying why.

    ``compare`` (default: the design is the prototype) compares the paper's printed numbers with
    this design's; ``start`` is the experiment's start point (default the paper's, Sec. V)."""
    d = design if design is not None else Design.paper()
    cmp = is_paper_design(d) if compare is None else compare
    s = start or paper_start()
    parts: list[tuple[str, Callable[[], list[Check]]]] = [
        ("synthesis", lambda: synthesis_checks(d, cmp)),
        ("kinematics", lambda: kinematics_checks(d, cmp, s)),
        ("workspace", lambda: workspace_checks(d, cmp)),
        ("dexterity", lambda: dexterity_checks(d, cmp)),
        ("error indices", lambda: error_index_checks(d, cmp)),
        ("experiment", table3_consistency),
    ]
    rows: list[Check] = []
    skipped: list[str] = []
    for name, part in parts:
        try:
            rows += part()
        except ValueError as e:  # UnreachableError included
            skipped.append(f"{name}: cannot be computed for this design: {e}")
    return rows, skipped


def reproduce(
    design: Design | None = None, *, compare: bool | None = None, start: tuple[float, float] | None = None
) -> list[Check]:
    """The rows of :func:`reproduce_parts` (the same arguments)."""
    return reproduce_parts(design, compare=compare, start=start)[0]
