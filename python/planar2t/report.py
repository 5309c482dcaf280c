"""The main job: the paper reproduced, end to end, as a folder with ``index.html``, ``report.md``
and the data behind every figure (CSV/JSON).

``build_report(out, design)`` runs every part of the package on a design (default: the paper's
prototype) — synthesis, kinematics, singularities, workspace, dexterity, error indices and the
circle experiment on the servo emulator (or on hardware with ``port``) — and writes one readable
page with a section per part of the paper, the paper beside planar2t in four kinds of row
(:mod:`planar2t.reproduce`: printed numbers, reference values, the paper's consistency, its
statements), and the errata of ``docs/errata.md`` with the computation behind each.

For a design other than the prototype the circle of Sec. V is placed inside that design's
workspace (:func:`place_circle`), and a section that cannot apply to the design says why.

The report never destroys a file of the user's (:func:`prepare_folder`): it writes into a new or
empty folder, marking it with :data:`MARKER`, or into one it marked before; any other folder only
with ``force``; never into a folder that holds its design input, and never over a ``design.toml``
it did not write.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import math
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from . import __version__, _stops, report_page
from ._core import Design
from ._json import dumps
from ._output import writing
from .design import design_to_toml
from .document import Block, Figure, Section, Table, fmt, render_html, render_markdown
from .errata import errata
from .indices import error_indices, lci
from .kinematics import classify_singularity, fk, ik, ik_batch, jacobians
from .published import printed
from .reproduce import Y_CAP, Check, circle_statement, is_paper_design, paper_start, reproduce_parts

log = logging.getLogger(__name__)


class Progress:
    """One line per step on a stream (stderr), with its duration; silent when ``quiet``. Each
    finished step is also one INFO record (``-v``), whatever ``quiet`` says."""

    def __init__(self, total: int, quiet: bool = False, stream: TextIO | None = None) -> None:
        self.total, self.quiet, self.k, self.what = total, quiet, 0, ""
        self.stream = stream if stream is not None else sys.stderr
        self._t = time.perf_counter()

    def step(self, what: str) -> None:
        self.k += 1
        self.what = what
        self._t = time.perf_counter()
        if not self.quiet:
            print(f"[{self.k}/{self.total}] {what} ...", file=self.stream, flush=True)

    def done(self, note: str = "") -> None:
        dt = time.perf_counter() - self._t
        log.info("report: [%d/%d] %s: done in %.1f s%s", self.k, self.total, self.what, dt,
                 f" ({note})" if note else "")
        if not self.quiet:
            print(f"      done in {dt:.1f} s{(' — ' + note) if note else ''}", file=self.stream, flush=True)


class NoWorkspaceError(ValueError):
    """The design reaches no pose: there is nothing to report on."""


@dataclass(frozen=True)
class Circle:
    """Where the circle experiment runs: the path [x0 + r sin t, y0 + r (cos t − 1)] mm (model
    frame) starting at ``start`` = (x0, y0) with radius ``radius``, and why it sits there."""

    start: tuple[float, float]
    radius: float
    why: str

    def trajectory(self) -> Any:
        from .control import Trajectory, paper_circle

        t = paper_circle().t  # Sec. V's schedule: 73 steps of π/36 s
        x0, y0 = self.start
        xy = np.column_stack([x0 + self.radius * np.sin(t), y0 + self.radius * (np.cos(t) - 1.0)])
        return Trajectory(t, xy, "circle")


#: The paper's circle has unit radius (Sec. V: [110 + sin t, 90 + (cos t − 1)] mm).
PAPER_RADIUS = 1.0
#: A placed circle must fit with this much room to spare: radius × (1 + margin) inside the workspace.
CIRCLE_MARGIN = 0.5


def _circle_fits(design: Design, centre: tuple[float, float], radius: float) -> bool:
    t = np.linspace(0.0, 2.0 * math.pi, 145)
    pts = np.column_stack([centre[0] + radius * np.sin(t), centre[1] + radius * np.cos(t)])
    return not bool(np.any(ik_batch(design, pts).reason))


def place_circle(design: Design) -> Circle | None:
    """The paper's circle for the prototype; for another design a circle centred on the row of
    its best LECI (1 mm grid), at that row's midpoint, with the paper's unit radius scaled down
    until it fits with :data:`CIRCLE_MARGIN` to spare. None when no circle of 0.01 mm fits."""
    if is_paper_design(design):
        return Circle(paper_start(), PAPER_RADIUS, "the paper's circle (Sec. V)")
    from ._core import Grid
    from .workspace import design_grid, global_indices, workspace

    gi = global_indices(design, design_grid(design))
    if gi.poses == 0:
        return None
    y = gi.LECI_best_y
    row = workspace(design, Grid((0.0, design.L1), (y, y), 0.01, 0.0, y), indices=False).points()
    if len(row) == 0:
        return None
    centre = (0.5 * float(row[:, 0].min() + row[:, 0].max()), y)
    lo, hi = 0.0, PAPER_RADIUS
    if not _circle_fits(design, centre, hi * (1.0 + CIRCLE_MARGIN)):
        for _ in range(30):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if _circle_fits(design, centre, mid * (1.0 + CIRCLE_MARGIN)) else (lo, mid)
        hi = lo
    if hi < 0.01:
        return None
    why = (f"centred at ({centre[0]:.3f}, {y:g}) mm: the best-LECI height, midway along that row of "
           f"the workspace; radius {hi:.3f} mm (the paper's {PAPER_RADIUS:g} mm"
           f"{'' if hi == PAPER_RADIUS else ', scaled down'}, fitting with {CIRCLE_MARGIN:.0%} to spare)")
    return Circle((centre[0], y + hi), hi, why)


@dataclass
class Context:
    """What every section builder gets: the design, where to write, and the files written.
    ``compare``: the paper's printed numbers are compared with this design's."""

    design: Design
    out: Path
    compare: bool
    port: str | None
    circle: Circle | None
    #: The emulator's clock rate (1: real time); a faster clock shortens the run, not the path.
    time_scale: float = 1.0
    checks: list[Check] = field(default_factory=list)
    #: Parts of the comparison that cannot be computed for this design, each with the reason.
    skipped: list[str] = field(default_factory=list)
    files: list[Path] = field(default_factory=list)

    def write_json(self, name: str, data: Any) -> str:
        p = self.out / name
        with writing(p):
            p.write_text(dumps(data) + "\n", encoding="utf-8")
        self.files.append(p)
        return name


def figure(ctx: Context, name: str, caption: str) -> Figure:
    """Draws figure ``name`` of :data:`planar2t.plotting.FIGURES` (SVG, PNG beside it) with its
    data as CSV."""
    from .plotting import FIGURES, write_csv
    from .report_page import save_report_figure

    fig_fn, data_fn = FIGURES[name]
    data = data_fn(ctx.design)
    svg, png = save_report_figure(ctx, fig_fn(ctx.design, data=data), name)
    csv = write_csv(data, ctx.out / f"{name}.csv")
    ctx.files.append(csv)
    return Figure(svg, caption, [csv.name, png])


# ---------------------------------------------------------------------------------------------
# Sections


def synthesis_section(ctx: Context) -> Section:
    from .synthesis import compare_with_paper, synthesize
    from .synthesis.drawing import draw_sheets, sheets
    from .synthesis.tables import panel_label, to_csv

    s = synthesize()
    sec = Section("Type synthesis (Sec. II)", "synthesis")
    limb_rows = [
        [
            lb.name,
            lb.kind,
            str(lb.dof),
            lb.twist_description,
            lb.wrench_description,
            ", ".join(lb.unqualified_joints) or "–",
        ]
        for lb in s.limbs
        if lb.kind != "rejected"
    ]
    rejected = ", ".join(lb.name for lb in s.limbs_of("rejected"))
    mech_rows = []
    for group, ms in s.groups.items():
        for k, m in enumerate(ms):
            mech_rows.append(
                [
                    group,
                    panel_label(group, k),
                    m.name,
                    "{" + ", ".join(m.platform_twist) + "}",
                    str(m.dof),
                    str(m.loop_mobility),
                    str(m.mobility.numeric),
                    str(m.idle_dof),
                ]
            )
    diffs = compare_with_paper(s)
    with writing(ctx.out / "synthesis.csv"):
        (ctx.out / "synthesis.csv").write_text(to_csv(s), encoding="utf-8")
    ctx.files.append(ctx.out / "synthesis.csv")
    ctx.write_json("synthesis.json", s.records())
    one_dof = sum(1 for e in s.excluded if e.dof == 1)
    sec.add(
        f"The platform's constraint system for {{Tx, Ty}} (eq. 3) is three couples and a force along Z; "
        f"P and Pa joints qualify (eqs. 5–7), R fails through the couple about Z. Limbs are joint "
        f"combinations with no two P joints parallel; rejected: {rejected} (a single translation plus Rz). "
        f"Every number below is computed from twists at seeded random configurations "
        f"({s.samples} samples), not typed in.",
        Table(
            ["limb", "class", "DOF", "twist system", "wrench system", "unqualified joints"],
            limb_rows,
            "Limbs (Figs. 2, 4, 6)",
        ),
        Table(
            [
                "group",
                "panel",
                "mechanism",
                "platform twist",
                "DOF",
                "loop mobility (G–K)",
                "numeric",
                "idle DOF",
            ],
            mech_rows,
            f"The {len(s.mechanisms)} mechanisms: Fig. 3, Fig. 5, Table 1 (28) and Table 2 (42)",
        ),
        f"{one_dof} candidate pairs with a 2-joint R-limb (RR, PR, RPa) leave the platform 1 DOF: that is "
        "why the paper lists only 3-joint R-limbs.",
        Table(
            ["item", "printed", "computed", "agrees", "note"],
            [[d.item, d.printed, d.computed, "yes" if d.agrees else "NO", d.note] for d in diffs],
            "The paper's tables against the computation",
        ),
    )
    titles = {name: title for name, title, _ in sheets(s, "svg")}
    for p in draw_sheets(s, ctx.out / "synthesis", "svg", also=("png",)):
        ctx.files += [p, p.with_suffix(".png")]
        png = f"synthesis/{p.stem}.png"
        sec.add(Figure(f"synthesis/{p.name}", titles[p.name], ["synthesis.csv", "synthesis.json", png]))
    return sec


def kinematics_section(ctx: Context) -> Section:
    d = ctx.design
    s = Section("Kinematics (Sec. III)", "kinematics")
    if ctx.circle is None:
        return s.add("No circle fits inside this design's workspace: there is no experiment start to "
                     "analyse.")
    x, y = ctx.circle.start
    q = ik(d, x, y)
    off = printed("offset_x").value
    p = fk(d, q.x_A5, q.x_B5)
    j = jacobians(d, x, y)
    rows = [
        ["x_P, y_P (model frame)", fmt(x, 3), fmt(y, 3)],
        ["x_A5, x_B5 (eqs. 10, 13)", fmt(q.x_A5), fmt(q.x_B5)],
        [f"x_A5, x_B5 + {off:g} mm (Sec. V frame)", fmt(q.x_A5 + off), fmt(q.x_B5 + off)],
        ["θ1, θ2 (deg; θ2 obtuse, ERRATA 1)", fmt(math.degrees(q.theta1), 4), fmt(math.degrees(q.theta2), 4)],
        ["FK of those joints (eqs. 17–18)", fmt(p.x_P, 9), fmt(p.y_P, 9)],
        ["J row 1 (q̇ = J ẋ)", fmt(float(j.J[0, 0])), fmt(float(j.J[0, 1]))],
        ["J row 2", fmt(float(j.J[1, 0])), fmt(float(j.J[1, 1]))],
        ["LCI (eq. 23), LECI (eq. 31)", fmt(lci(d, x, y)), fmt(error_indices(d, x, y).LECI)],
    ]
    s.add(
        f"The start of the circle experiment, X = ({x:g}, {y:g}) mm in the model frame "
        f"({ctx.circle.why}): inverse kinematics, the forward kinematics of its joints (a round trip), "
        "and the Jacobians.",
        Table(["quantity", "first", "second"], rows),
    )
    ctx.write_json(
        "kinematics.json", {"ik": q.to_dict(), "fk": p.to_dict(), "J": j.J, "J_Q": j.J_Q, "J_X": j.J_X}
    )
    return s


#: One constructed configuration per case of Fig. 9: (L2, L4, θ1, θ2).
FIG9_CASES: dict[str, tuple[float, float, float, float]] = {
    "a": (80.0, 100.0, math.pi / 2, math.pi - math.asin(0.8)),
    "b": (100.0, 80.0, math.asin(0.8), math.pi / 2),
    "c": (100.0, 100.0, math.pi, math.pi),
    "d": (100.0, 100.0, 0.0, math.pi),
    "e": (100.0, 100.0, 0.0, 0.0),
    "f": (0.0, 100.0, 0.0, math.pi),
    "g": (100.0, 0.0, 0.0, math.pi),
    "h": (0.0, 0.0, 0.0, math.pi),
    "i": (100.0, 100.0, 1.0, 1.0),
}


def singularity_section(ctx: Context) -> Section:
    s = Section("Singularities (Sec. IV-A)", "singularity")
    rows = []
    for case, (L2, L4, t1, t2) in FIG9_CASES.items():
        c = classify_singularity(L2, L4, t1, t2)
        rows.append(
            [
                f"9({case})",
                fmt(L2, 1),
                fmt(L4, 1),
                fmt(math.degrees(t1), 2),
                fmt(math.degrees(t2), 2),
                c.kind,
                c.cases,
                "yes" if case in c.cases else "NO",
            ]
        )
    s.add(
        "Each case of Fig. 9 at a constructed configuration, classified from J_Q = diag(−η₁, −η₂) and "
        "J_X = [[η₁, y], [η₂, y]] (type I: det J_Q = 0; type II: det J_X = 0; combined: both).",
        Table(["case", "L2", "L4", "θ1 (deg)", "θ2 (deg)", "class", "cases found", "as in Fig. 9"], rows),
        "The 'general' type-II branch L2 ≠ L4 with cos θ1 = L4 cos θ2 / L2 of the text cannot be "
        "assembled: with y_P ≠ 0 it puts both limbs' circles on one centre. Only Fig. 9(i) remains.",
        figure(
            ctx,
            "singularity_margin",
            "Distance to the nearest singularity over the plane (margin in "
            "[0, 1], 0 at a singularity) with the workspace outline: the workspace is singularity-free.",
        ),
    )
    return s


def workspace_section(ctx: Context) -> Section:
    from .workspace import design_grid, exact_workspace, workspace

    d = ctx.design
    s = Section("Workspace (Sec. IV-B)", "workspace")
    w = workspace(d, design_grid(d, step=0.5), indices=False)
    ex = exact_workspace(d)
    counts = w.reason_counts()
    rows = [
        ["grid nodes (0.5 mm)", fmt(len(w.grid))],
        ["workspace nodes", fmt(w.poses)],
        ["area, nodes × step² (mm²)", fmt(w.area_mm2, 2)],
    ]
    if ex is not None:
        rows += [
            ["exact area (mm²)", fmt(ex.exact_area_mm2, 2)],
            ["exact y_P range (mm)", f"{ex.exact_y_range[0]:.4f} .. {ex.exact_y_range[1]:.4f}"],
        ]
    rows += [[f"nodes failing {k}", fmt(v)] for k, v in counts.items() if v]
    s.add(
        "Grid search over the plane with every constraint of Sec. IV-B: strokes, θ1/θ2 ranges, base-bar "
        "collision |x_B5 − x_A5| ≥ L3 + L5, x_A5 < x_P < x_B5, and rod interference (capsules of the rod "
        "diameter, for rods of the two limbs that share a plane).",
        Table(["quantity", "value"], rows),
        figure(
            ctx,
            "fig11_workspace",
            "Fig. 11: the reachable workspace; infeasible nodes coloured by their main failing constraint.",
        ),
    )
    ctx.write_json(
        "workspace.json",
        {
            "poses": w.poses,
            "area_mm2": w.area_mm2,
            "failures": counts,
            "exact": None if ex is None else ex.to_dict(),
        },
    )
    return s


def dexterity_section(ctx: Context) -> Section:
    s = Section("Dexterity (Sec. IV-C)", "dexterity")
    s.add(
        "LCI = ‖J‖_F ‖J⁻¹‖_F (eq. 23), independent of x_P; eq. 24 in y_P, L2, L4; eq. 25 for L2 = L4.",
        figure(ctx, "fig12a_lci_y", "Fig. 12(a): LCI against y_P."),
        figure(ctx, "fig12b_lci_L2", "Fig. 12(b): LCI against L2 at y_P = 95 mm."),
        figure(ctx, "fig12c_lci_surface", "Fig. 12(c): LCI over y_P and L2."),
    )
    return s


def error_section(ctx: Context) -> Section:
    from .workspace import design_grid, global_indices

    d = ctx.design
    gi = global_indices(d, design_grid(d, y_max=Y_CAP))
    s = Section("Kinematic error indices (Sec. IV-D)", "errors")
    if gi.poses == 0:
        return s.add(f"This design reaches no pose of the paper's grid (1 mm, y_P ≤ {Y_CAP:g} mm): no "
                     "global indices.")
    rows = [
        ["GEC", fmt(gi.GEC_Tx, 4), fmt(gi.GEC_Ty, 4)],
        ["GEP", fmt(gi.GEP_Tx, 4), fmt(gi.GEP_Ty, 4)],
        ["GER (Tx/Ty, Ty/Tx)", fmt(gi.GER_TxTy, 4), fmt(gi.GER_TyTx, 4)],
    ]
    if ctx.compare:
        rows += [["published GEC / GEP / GER (Sec. IV-D)",
                  *[" / ".join(printed(f"{i}_{dof}").text for i, dof in zip(("GEC", "GEP", "GER"), dofs))
                    for dofs in (("Tx", "Tx", "TxTy"), ("Ty", "Ty", "TyTx"))]]]
    s.add(
        f"J_E of eq. 38 (2×7, sources x_A5, x_B5, L2 … L6); LECI with the spectral norm and the "
        f"Moore–Penrose inverse; LEC, LEP, LER per DOF row with their squares restored. Global means "
        f"over the {gi.poses} poses of the paper's grid (1 mm, x_P on half-integers, y_P ≤ {Y_CAP:g} mm; "
        "the same indices on the other grids are in the table of the paper's numbers). "
        f"Best LECI at y_P = {gi.LECI_best_y:g} mm.",
        Table(["global index", "Tx", "Ty"], rows),
        figure(ctx, "fig13a_leci", "Fig. 13(a): LECI."),
        figure(ctx, "fig13b_error_Tx", "Fig. 13(b): LEC, LEP, LER along Tx."),
        figure(ctx, "fig13c_error_Ty", "Fig. 13(c): LEC, LEP, LER along Ty."),
    )
    ctx.write_json("global_indices.json", gi.to_dict())
    return s


def _run_circle(ctx: Context, circle: Circle, controller: str) -> Any:
    """One run of the circle: on the emulator over a pty, or on the robot at ``ctx.port``
    (declared homing: the carriages must stand at the circle's start)."""
    import contextlib

    from .experiment import run_trajectory
    from .robot import Robot, emulator_session

    log = ctx.out / f"experiment_{controller}.csv"
    start = ik(ctx.design, *circle.start)
    with contextlib.ExitStack() as stack:
        if ctx.port:
            from .dynamixel import Bus

            bus = stack.enter_context(Bus(ctx.port))
            robot = stack.enter_context(Robot(ctx.design, bus))
        else:
            robot, _ = stack.enter_context(emulator_session(
                ctx.design, home=(start.x_A5, start.x_B5), time_scale=ctx.time_scale))
        robot.home_declared(start.x_A5, start.x_B5)
        result = run_trajectory(robot, circle.trajectory(), controller, log=log, port=ctx.port)
    ctx.files.append(log)
    return result


def experiment_section(ctx: Context) -> Section:
    from .control import joint_path
    from .plotting_experiment import write_experiment_figures

    s = Section("Experiment (Sec. V)", "experiment")
    if ctx.circle is None:
        return s.add("No circle of 0.01 mm radius fits inside this design's workspace with "
                     f"{CIRCLE_MARGIN:.0%} to spare: the experiment cannot run.")
    circle = ctx.circle
    where = f"the robot at {ctx.port}" if ctx.port else "the servo emulator over a pseudo-terminal"
    results = {c: _run_circle(ctx, circle, c) for c in ("open", "pid")}
    speed = float(np.abs(joint_path(ctx.design, circle.trajectory()).q_dot).max())
    keys = ["rmse_x", "rmse_y", "rmse_xy", "rmse_motor1", "rmse_motor2"]
    rows = []
    for c, label in (("open", "no controller"), ("pid", "PID control")):
        t = results[c].rmse()
        rows.append([f"{label}, planar2t ({'robot' if ctx.port else 'emulator'})",
                     *[fmt(getattr(t, k), 4) for k in keys], str(t.steps)])
        if ctx.compare:
            rows.append([f"{label}, paper (printed, Table 3)",
                         *[printed(f"table3_{c}_{k}").text for k in keys],
                         printed("circle_steps").text])
    pid_better = results["pid"].rmse().rmse_xy < results["open"].rmse().rmse_xy
    x0, y0 = circle.start
    r = circle.radius
    s.add(
        f"The circle X = [{x0:g} + {r:g} sin t, {y0:g} + {r:g} (cos t − 1)] mm (model frame; "
        f"{circle.why}), {len(circle.trajectory().t)} steps of π/36 s, run on {where}: open loop (IK "
        "goals on a drift-free schedule) and the joint-space PID of eqs. 41–43 with the paper's gains, "
        "its output u (mm) added to the position goal, integral and output clamped, the derivative on "
        "the measured position. Every step is logged (CSV beside this page).",
        Table(["case", "X", "Y", "overall", "motor 1", "motor 2", "steps"], rows, "Table 3: RMSE (mm)"),
        "The emulated robot has the MX-64's no-load speed (63 rpm: 2.1 mm/s on the 2 mm screw), its "
        "position loop as a 5 ms lag, whole encoder counts (1/2048 mm) and hard stops at the stroke ends; "
        f"no load, friction or compliance, and nothing tuned. This circle asks the sliders for up to "
        f"{speed:.2f} mm/s. With the paper's gains the PID is "
        f"{'better' if pid_better else 'not better'} than open loop on this plant (overall RMSE). The "
        "paper's gains were tuned by trial and error on its slower, loaded, 3-D-printed prototype, so "
        "the emulator's numbers are not a reproduction of Table 3 and are not compared with it.",
    )
    ctx.checks.append(circle_statement(ctx.design, circle.trajectory(), results["open"], ctx.compare))
    for p in write_experiment_figures(results, ctx.out, "svg", also=("png",)):
        ctx.files += [p, p.with_suffix(".png")]
        fig_no = "15" if "open" in p.name else "16"
        name = "experiment_open.csv" if fig_no == "15" else "experiment_pid.csv"
        s.add(
            Figure(p.name, f"Fig. {fig_no}: path, X/Y errors, pulses desired vs real, joint errors.",
                   [name, p.with_suffix(".png").name])
        )
    ctx.write_json("experiment.json", {"circle": {"start": circle.start, "radius": circle.radius,
                                                  "why": circle.why},
                                       **{c: r.rmse() for c, r in results.items()}})
    return s


def _yes(v: bool | None) -> str:
    return {None: "–", True: "yes", False: "NO"}[v]


def _num(v: float | str | None, digits: int = 6) -> str:
    if v is None or isinstance(v, str):
        return fmt(v)
    return fmt(float(v), 0 if float(v).is_integer() and abs(v) < 1e6 else digits)


def _g(v: float | None) -> str:
    return "–" if v is None else f"{v:.3g}"


def reproduction_tables(checks: list[Check], compare: bool, skipped: list[str]) -> list[Block]:
    """The four kinds of row, one table each, with the headline that counts only printed numbers."""
    by = {k: [c for c in checks if c.kind == k] for k in ("paper", "reference", "consistency", "statement")}
    paper = [c for c in by["paper"] if c.published is not None]
    ok = sum(1 for c in paper if c.within)
    if compare:
        headline = (f"**{ok} of {len(paper)} published numbers reproduced** within half a unit of their "
                    "last printed digit. Only numbers printed in the paper count here; each row gives "
                    "where it is printed.")
    else:
        headline = (f"**No published numbers for this design**: the paper prints its numbers for its "
                    f"prototype only, so the rows below are this design's values of the same quantities. "
                    f"The type synthesis does not depend on the dimensions: {ok} of {len(paper)} of its "
                    "printed counts reproduced.")
    missed = [c for c in checks if c.missed]
    blocks: list[Block] = [headline, *skipped]
    if missed:
        blocks.append("**Missed**: " + "; ".join(f"{c.item} ({c.kind}, {c.location})" for c in missed) + ".")
    blocks += [
        "**Printed in the paper.** Tolerance: half a unit of the last printed digit, from the printed "
        "string. 'Reading' is the entry of the errata the row depends on; the last column is the same "
        "quantity without that reading or on another grid.",
        Table(["where printed", "item", "published", "planar2t", "residual", "tolerance", "within",
               "reading", "without the reading"],
              [[c.location, c.item + (f" ({c.note})" if c.note else ""), c.published or "n/a",
                _num(c.computed), _num(c.residual), _g(c.tolerance if c.published else None), _yes(c.within),
                c.reading,
                "; ".join(f"{a.reading}: {_num(a.computed, 4)}" for a in c.alternatives) or "–"]
               for c in by["paper"]]),
        "**Reference values derived by planar2t** (not printed in the paper), each against a second, "
        "independent computation.",
        Table(["item", "planar2t", "independent", "tolerance", "agree", "reading", "how"],
              [[c.item, _num(c.computed), _num(c.independent), _g(c.tolerance), _yes(c.within), c.reading,
                c.how] for c in by["reference"]]),
        "**The paper against itself.**",
        Table(["where", "item", "printed", "computed from the paper", "tolerance", "consistent", "how"],
              [[c.location, c.item, c.published or "–", _num(c.computed), _g(c.tolerance), _yes(c.within),
                c.how] for c in by["consistency"]]),
        "**The paper's statements, computed**"
        + ("" if compare else " (for this design: shown, not judged)") + ".",
        Table(["where", "the paper says", "planar2t computes", "holds", "reading", "how"],
              [[c.location, c.item, str(c.computed), _yes(c.within), c.reading, c.how]
               for c in by["statement"]]),
    ]
    return blocks


def reproduction_section(ctx: Context) -> Section:
    s = Section("Paper vs planar2t", "reproduction")
    s.add(*reproduction_tables(ctx.checks, ctx.compare, ctx.skipped))
    ctx.write_json("checks.json", [c.to_dict() for c in ctx.checks])
    return s


def errata_section(ctx: Context) -> Section:
    s = Section("Errata", "errata")
    items = errata()
    s.add(
        "The readings under which the paper's numbers come out (`docs/errata.md`), each computed now "
        "under the paper as printed and under the reading.",
        Table(["#", "reading", "as printed", "as read", "supports the reading"],
              [[str(e.number), e.title, e.as_printed, e.as_read, _yes(e.supports)] for e in items]),
    )
    ctx.write_json("errata.json", [e.to_dict() for e in items])
    return s


def family_section(ctx: Context) -> Section:
    """The synthesized Fig. 3 family through the general engine (`planar2t compare`, 1 mm grid);
    the time it took is printed with it (about 2 s: well within the report's time)."""
    from .compare_cli import COLUMNS, format_cell, ranking, row_index, run_compare

    t0 = time.perf_counter()
    rows, _ = run_compare(ctx.out / "family", "fig3", 1.0, design=ctx.design)
    seconds = time.perf_counter() - t0
    s = Section("The Fig. 3 family compared (general engine)", "family")
    table = [[r.name, *(format_cell(row_index(r, key), spec) for _, key, spec in COLUMNS)] for r in rows]
    s.add(
        "Every mechanism of Fig. 3 with the default dimensioning of the design's footprint "
        "(`planar2t.family`), analysed by the general engine on a 1 mm grid; means over the "
        "singularity-free workspace; uniform error sources. Reference values computed by planar2t, "
        f"not published. Computed in {seconds:.1f} s; `planar2t compare` runs it finer and with "
        "`--optimise` adds each topology's Pareto front.",
        Table(["mechanism", *(c[0] for c in COLUMNS)], table),
        "Best: " + "; ".join(f"{label}: {name}" for label, name, _ in ranking(rows)) + ".",
        Figure("family/family_workspaces.png", "The workspaces, coloured by LCI.", ["family/compare.csv"]),
        Figure("family/family_indices.png", "The indices side by side.", ["family/compare.json"]),
    )
    ctx.files += [ctx.out / "family" / f for f in ("compare.md", "compare.csv", "compare.json")]
    return s


#: The sections in page order, each with the progress label it shows.
SECTIONS: list[tuple[str, Callable[[Context], Section]]] = [
    ("type synthesis (Sec. II)", synthesis_section),
    ("kinematics", kinematics_section),
    ("singularities", singularity_section),
    ("workspace (Fig. 11)", workspace_section),
    ("dexterity (Fig. 12)", dexterity_section),
    ("error indices (Fig. 13)", error_section),
    ("circle experiment on the emulator (Figs. 15, 16; Table 3)", experiment_section),
    ("the mechanism drawn (Figs. 7-10)", report_page.mechanism_section),
    ("the robot moving: animation and interactive page", report_page.interactive_section),
    ("the Fig. 3 family compared (general engine)", family_section),
    ("errata", errata_section),
]


@dataclass(frozen=True)
class ReportResult:
    """Where the report is and how its rows fared. ``compared``: the paper's printed numbers were
    compared with this design's (the prototype, or ``compare=True``)."""

    out: Path
    checks: list[Check]
    seconds: float
    compared: bool

    @property
    def printed_rows(self) -> list[Check]:
        """The paper rows with a published value to compare."""
        return [c for c in self.checks if c.kind == "paper" and c.published is not None]

    @property
    def reproduced(self) -> int:
        return sum(1 for c in self.printed_rows if c.within)

    @property
    def published(self) -> int:
        return len(self.printed_rows)

    @property
    def missed(self) -> list[Check]:
        """Every row that does not hold: a printed number outside its tolerance, a reference value
        its second computation disagrees with, an inconsistency, a statement that fails."""
        return [c for c in self.checks if c.missed]


def _section_or_reason(ctx: Context, label: str, build: Callable[[Context], Section]) -> Section:
    """A section, or, when it cannot apply to this design, one that says why."""
    try:
        return build(ctx)
    except ValueError as e:  # UnreachableError included: a pose the design cannot reach
        log.warning("report: %s cannot be computed for this design: %s", label, e)
        return Section(label[0].upper() + label[1:], build.__name__.removesuffix("_section")).add(
            f"This part cannot be computed for this design: {e}")


# ---------------------------------------------------------------------------------------------
# The report folder

#: The file that marks a folder as a report folder: the planar2t version and the SHA-256 of each
#: ``design.toml`` the report wrote there (the last :data:`_KEPT_DESIGNS`).
MARKER = ".planar2t-report"
_KEPT_DESIGNS = 16
#: A ``design.toml`` larger than this is not one the report wrote (the report's hold a few hundred
#: bytes).
_DESIGN_BYTES = 1 << 20
#: How deep the report writes below its folder (``family/mechanisms/NAME.toml``).
_DEPTH = 2


class ReportFolderError(ValueError):
    """The report would destroy a file that is not its own, or has no folder to write into."""


def _marked_designs(outdir: Path) -> list[str] | None:
    """The hashes of the design files the report wrote into ``outdir``; None without a marker."""
    marker = outdir / MARKER
    if not marker.is_file():
        return None
    try:
        kept = json.loads(marker.read_text(encoding="utf-8")).get("design.toml", [])
    except (OSError, UnicodeDecodeError, ValueError, AttributeError):
        return []  # a marker the report cannot read vouches for no design file
    return [h for h in kept if isinstance(h, str)] if isinstance(kept, list) else []


def _mark(outdir: Path, designs: list[str]) -> None:
    # Written beside and renamed: an interruption leaves the old marker or the new one.
    marker, tmp = outdir / MARKER, outdir / (MARKER + ".part")
    with writing(marker):
        tmp.write_text(dumps({"planar2t": __version__, "design.toml": designs[-_KEPT_DESIGNS:]}) + "\n",
                       encoding="utf-8")
        tmp.replace(marker)


def _sha256(path: Path) -> str | None:
    try:
        with path.open("rb") as f:
            data = f.read(_DESIGN_BYTES + 1)
    except OSError:
        return None
    return hashlib.sha256(data).hexdigest() if len(data) <= _DESIGN_BYTES else None


def _holding(outdir: Path, design_file: str | Path) -> Path | None:
    """The path under ``outdir`` (as deep as the report writes) that is ``design_file`` — the
    file itself, a hard link or a symbolic link to it — or None."""
    try:
        target = os.stat(design_file)
    except OSError:
        return None  # gone since it was read: nothing left to write over
    level = [outdir]
    for _ in range(_DEPTH + 1):
        below = []
        for folder in level:
            with contextlib.suppress(OSError), os.scandir(folder) as entries:
                for e in entries:
                    with contextlib.suppress(OSError):
                        st = e.stat()
                        if (st.st_dev, st.st_ino) == (target.st_dev, target.st_ino):
                            return Path(e.path)
                        if e.is_dir(follow_symlinks=False):
                            below.append(Path(e.path))
        level = below
    return None


def prepare_folder(out: str | Path, *, force: bool = False, design_file: str | Path | None = None) -> Path:
    """The report folder ``out``, created and marked when it is new or empty; returns it.

    Refuses (:class:`ReportFolderError`, one line naming the folder): an empty name (it would be
    the current folder); a path that is not a folder; a non-empty folder without :data:`MARKER`
    unless ``force`` (which then marks it); and, even with ``force``, a folder that holds
    ``design_file`` (the file the design was read from) or a ``design.toml`` the report did not
    write. Nothing is deleted: files of an earlier report that this one does not write stay."""
    if not str(out).strip():
        raise ReportFolderError(f"the report folder (--out) must be named, got {str(out)!r}: an "
                                "empty name would write into the current folder")
    outdir = Path(out)
    if outdir.exists() and not outdir.is_dir():
        raise ReportFolderError(f"the report folder {str(outdir)!r} exists and is not a folder")
    designs = _marked_designs(outdir) if outdir.is_dir() else None
    fresh = not outdir.exists() or not any(outdir.iterdir())
    if designs is None and not fresh and not force:
        raise ReportFolderError(
            f"the report folder {str(outdir)!r} is not empty and holds no report (no {MARKER}): "
            "its files could be overwritten; choose a new folder, or --force (force=True) to write "
            "into it anyway")
    if design_file is not None and outdir.is_dir():
        held = _holding(outdir, design_file)
        if held is not None:
            raise ReportFolderError(
                f"the report folder {str(outdir)!r} holds the design file {str(design_file)!r}"
                + ("" if held == Path(design_file) else f" (as {str(held)!r})")
                + ": the report could write over it; choose another folder (--force does not "
                "change this)")
    own = outdir / "design.toml"
    if (own.exists() or own.is_symlink()) and (own.is_symlink() or _sha256(own) not in (designs or [])):
        raise ReportFolderError(
            f"{str(own)!r} is not a design file the report wrote (edited since, or another's): the "
            "report would write over it; move it away or choose another folder (--force does not "
            "change this)")
    with writing(outdir):
        outdir.mkdir(parents=True, exist_ok=True)
    if designs is None:
        _mark(outdir, [])
    return outdir


def _write_design(outdir: Path, text: str) -> None:
    """``design.toml``, its hash recorded in the marker first: an interruption between the two
    leaves a design file the marker vouches for."""
    designs = _marked_designs(outdir) or []
    _mark(outdir, [*designs, hashlib.sha256(text.encode("utf-8")).hexdigest()])
    path, tmp = outdir / "design.toml", outdir / "design.toml.part"
    with writing(path):
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(path)  # a new file: never through a link to another one


def build_report(
    out: str | Path = "report",
    design: Design | None = None,
    *,
    port: str | None = None,
    quiet: bool = False,
    compare: bool | None = None,
    time_scale: float = 1.0,
    force: bool = False,
    design_file: str | Path | None = None,
) -> ReportResult:
    """Writes the report folder and returns its summary. ``compare`` (default: the design is the
    prototype) compares the paper's printed numbers with this design's, e.g. for an as-built
    prototype. ``time_scale`` runs the emulated experiment that many times faster than real time.
    ``force`` and ``design_file`` (the file ``design`` was read from): see :func:`prepare_folder`,
    which refuses before any computation. Raises :class:`NoWorkspaceError` for a design that
    reaches no pose, :class:`ReportFolderError` for a folder it must not write into."""
    from .workspace import exact_workspace

    t0 = time.perf_counter()
    d = design if design is not None else Design.paper()
    if exact_workspace(d) is None:
        raise NoWorkspaceError("the design reaches no pose (empty workspace): nothing to report; "
                               "`planar2t design check` shows its constraints")
    outdir = prepare_folder(out, force=force, design_file=design_file)
    cmp = is_paper_design(d) if compare is None else bool(compare)
    circle = place_circle(d)
    ctx = Context(d, outdir, cmp, port, circle, time_scale)
    progress = Progress(len(SECTIONS) + 2, quiet)
    progress.step("paper vs planar2t: the printed numbers, reference values, consistency, statements")
    ctx.checks, ctx.skipped = reproduce_parts(d, compare=cmp, start=circle.start if circle else None)
    n_ok = sum(1 for c in ctx.checks if c.kind == "paper" and c.within)
    progress.done(f"{n_ok} printed numbers reproduced")
    sections = []
    for label, build in SECTIONS:
        _stops.raise_if_received()  # a Ctrl-C whose exception Python dropped stops here
        progress.step(label)
        sections.append(_section_or_reason(ctx, label, build))
        progress.done()
    progress.step("writing index.html and report.md")
    # The comparison goes first on the page; it is built last, once the experiment's row is in.
    sections.insert(0, reproduction_section(ctx))
    _write_design(outdir, design_to_toml(d))
    title = "planar2t: Zou et al., a planar parallel robot with pure translations, reproduced"
    if is_paper_design(d):
        which = "the paper's prototype (Sec. IV-B)"
    else:
        which = "a design other than the paper's" + (
            ", compared with the paper's printed numbers" if cmp else ": no published numbers for it")
    intro = [
        f"Design: {which}; see `design.toml`. planar2t {__version__}, generated "
        f"{time.strftime('%Y-%m-%d %H:%M:%S')}.",
        "Numbers labelled 'published' or 'printed' are the paper's, with where they are printed; every "
        "other number and every figure is computed by planar2t, and the data behind each figure sits "
        "beside this page as CSV or JSON. Reference values are planar2t's own derivations, not the "
        "paper's. The readings of the paper are in `docs/errata.md`.",
    ]
    for name, render in (("index.html", render_html), ("report.md", render_markdown)):
        with writing(outdir / name):
            (outdir / name).write_text(render(title, intro, sections), encoding="utf-8")
    progress.done()
    return ReportResult(outdir, ctx.checks, time.perf_counter() - t0, cmp)
