"""The report's pictures of the robot: its figures as SVG with PNG beside them, the mechanism
section (Figs. 7–10), and the interactive part of ``index.html``.

The interactive part is plain inline JavaScript over inline JSON, with no network access and no
CDN: hovering the workspace map draws the mechanism at that node with its local indices, a click
pins it, and a slider (or "play") scrubs the circle experiment, desired against measured. Every
number the page shows was computed here in Python (the workspace maps of
:func:`planar2t.workspace`, the rods of :func:`planar2t.rod_clearance`, the run's log); the
script only looks them up and draws. The mechanism translates rigidly with x_P (DESIGN.md), so
the rods are stored once per row, relative to x_P.
"""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from matplotlib.figure import Figure as MplFigure

from ._core import Design
from ._mpl import save_figure
from .document import Figure, Html, Section
from .kinematics import REASON_BITS, rod_clearance
from .plotting import PAPER_Y_MAX
from .workspace import design_grid, workspace

#: Margin around the workspace in the interactive map (mm).
MAP_PAD = 10.0


class ReportContext(Protocol):
    """What the report hands to a section builder (:class:`planar2t.report.Context`)."""

    design: Design
    out: Path
    compare: bool
    files: list[Path]


def save_report_figure(ctx: ReportContext, fig: MplFigure, name: str, *, dpi: int = 110
                       ) -> tuple[str, str]:
    """Writes ``name.svg`` (embedded in the page) and ``name.png`` (for other uses) into the
    report folder; returns both file names."""
    svg, png = save_figure(fig, ctx.out / f"{name}.svg", dpi=dpi, also=("png",))
    ctx.files += [svg, png]
    return svg.name, png.name


def _figure_block(ctx: ReportContext, fig: MplFigure, name: str, caption: str,
                  data: list[str] | None = None) -> Figure:
    svg, png = save_report_figure(ctx, fig, name)
    return Figure(svg, caption, [*(data or []), png])


# ---------------------------------------------------------------------------------------------
# The mechanism section: Figs. 7–10.


def mechanism_section(ctx: ReportContext) -> Section:
    """Figs. 7–10 of the paper, drawn to scale from the kinematics."""
    from . import paper_figures as pf

    s = Section("The mechanism drawn (Figs. 7–10)", "mechanism")
    s.add(
        "The paper's figures of the mechanism itself, drawn by planar2t from the design and the "
        "kinematics (to scale, rods with their real diameter). Any pose can be drawn the same way "
        "with `planar2t.pose_drawing.draw_pose(design, x, y)`; an infeasible pose is drawn with "
        "its violated constraints in red.",
        _figure_block(ctx, pf.fig7_workflow(), "fig7_workflow",
                      "Fig. 7: the type-synthesis workflow, as carried out by `synthesize()`."),
        _figure_block(ctx, pf.fig8_mechanism(ctx.design), "fig8_mechanism",
                      "Fig. 8: the 2-PPa at the circle's start (110, 90) mm, model frame, with "
                      "its dimensions named."),
        _figure_block(ctx, pf.fig9_singularities(), "fig9_singularities",
                      "Fig. 9: each singular case at a configuration satisfying it, titled with "
                      "the class computed from J_Q and J_X; (f)–(h) need a rod of zero length and "
                      "cannot be assembled. Drawn with L6 = 10 mm so the two limbs stand apart."),
        _figure_block(ctx, pf.fig10_interference(), "fig10_interference",
                      "Fig. 10: the rods A3A4 and B1B2 of limbs in one plane (L6 = 2.5 mm) as "
                      "capsules of the rod diameter, the construction of eq. 22 and the distance "
                      "planar2t measures between the rod axes."),
    )
    return s


# ---------------------------------------------------------------------------------------------
# The interactive section.


def _num(v: Any, digits: int = 9) -> Any:
    """A JSON number rounded to ``digits`` decimals (more than the page shows, so that its
    rounding is Python's), None for NaN and infinities."""
    f = float(v)
    return round(f, digits) if math.isfinite(f) else None


def map_data(design: Design, *, step: float = 1.0) -> dict[str, Any]:
    """The workspace map of the page: the grid window around the workspace, each node's reason
    code, the local values of each workspace node, and per row the rods relative to x_P."""
    d = design
    w = workspace(d, design_grid(d, step=step), indices=True)
    x, y, m = w.x, w.y, w.mask
    if m.any():
        jj, ii = np.nonzero(m)
        i0 = int(np.searchsorted(x, x[ii.min()] - MAP_PAD))
        i1 = int(np.searchsorted(x, x[ii.max()] + MAP_PAD, side="right"))
        j0 = int(np.searchsorted(y, y[jj.min()] - MAP_PAD))
        j1 = int(np.searchsorted(y, y[jj.max()] + MAP_PAD, side="right"))
    else:
        i0, i1, j0, j1 = 0, x.size, 0, y.size
    xs, ys = x[i0:i1], y[j0:j1]
    keys = ("x_A5", "x_B5", "theta1", "theta2", "LCI", "LECI", "margin")
    values: dict[str, list[Any]] = {}
    for j in range(j0, j1):
        for i in range(i0, i1):
            if m[j, i]:
                values[f"{i - i0},{j - j0}"] = [_num(w.maps[k][j, i]) for k in keys]
    mid = d.L1 / 2
    reach = min(d.L2, d.L4)
    rows: list[Any] = []
    for v in ys:
        if abs(v) <= reach:
            rods = rod_clearance(d, mid, float(v)).rods.copy()
            rods[..., 0] -= mid
            rows.append([[[_num(c, 4) for c in e] for e in rod] for rod in rods.reshape(6, 2, 2)])
        else:
            rows.append(None)
    return {
        "x": [_num(v, 4) for v in xs],
        "y": [_num(v, 4) for v in ys],
        "reason": w.reason[j0:j1, i0:i1].astype(int).ravel().tolist(),
        "keys": list(keys),
        "values": values,
        "rows": rows,
    }


def run_data(design: Design, log: Path) -> dict[str, Any]:
    """One run of the circle for the slider: per step t, desired and measured platform points
    (FK of the encoders), present joints, and the rods at the measured pose."""
    from .experiment import ExperimentResult

    r = ExperimentResult.from_csv(log)
    c = r.columns
    rods = []
    for x, y in zip(c["fk_x"], c["fk_y"]):
        rods.append([[[_num(v, 4) for v in e] for e in rod]
                     for rod in rod_clearance(design, float(x), float(y)).rods.reshape(6, 2, 2)])
    cols = ("t", "desired_x", "desired_y", "fk_x", "fk_y", "present_x_A5", "present_x_B5")
    return {"name": log.stem, **{k: [_num(v) for v in c[k]] for k in cols}, "rods": rods,
            "rmse": {k: _num(v) for k, v in r.rmse().to_dict().items()}}


def page_data(design: Design, logs: dict[str, Path], *, paper: bool) -> dict[str, Any]:
    """Everything the interactive part needs, as plain JSON."""
    d = design
    return {
        "design": d.to_dict(),
        "reasons": dict(REASON_BITS),
        "cap": PAPER_Y_MAX if paper else None,
        "map": map_data(d),
        "runs": {k: run_data(d, p) for k, p in logs.items() if p.exists()},
    }


def _script_json(data: Any) -> str:
    """JSON safe inside a <script> element (no "</" sequence, no NaN)."""
    return json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")


_STYLE = """
#p2t .row { display: flex; flex-wrap: wrap; gap: 1em; align-items: flex-start; }
#p2t canvas { border: 1px solid #ccc; background: #fff; }
#p2t table { font-size: 0.88em; } #p2t td.num { text-align: right; font-family: monospace; }
#p2t .bad { color: #c62828; } #p2t .note { font-size: 0.85em; color: #555; }
"""

_SCRIPT = r"""
(function () {
  "use strict";
  const D = JSON.parse(document.getElementById("p2t-data").textContent);
  const g = D.design, M = D.map, NX = M.x.length, NY = M.y.length;
  const STEP = NX > 1 ? M.x[1] - M.x[0] : 1;
  const names = Object.keys(D.reasons);
  const fmt = (v, n) => (v === null || v === undefined) ? "–" : Number(v).toFixed(n);
  const deg = v => (v === null) ? null : v * 180 / Math.PI;
  function failing(code) { return names.filter(k => (code & D.reasons[k]) !== 0); }

  // A view maps model coordinates (mm) into a canvas, y up, equal scales.
  function view(canvas, x0, x1, y0, y1) {
    const s = Math.min(canvas.width / (x1 - x0), canvas.height / (y1 - y0));
    const ox = (canvas.width - s * (x1 - x0)) / 2, oy = (canvas.height - s * (y1 - y0)) / 2;
    return {
      s: s,
      px: x => ox + (x - x0) * s,
      py: y => canvas.height - oy - (y - y0) * s,
      mx: px => x0 + (px - ox) / s,
      my: py => y0 + (canvas.height - oy - py) / s,
    };
  }

  // LECI colours: dark blue (small, good) to yellow (large), as viridis.
  const STOPS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  function colour(t) {
    t = Math.max(0, Math.min(1, t)) * (STOPS.length - 1);
    const k = Math.min(STOPS.length - 2, Math.floor(t)), f = t - k;
    const c = STOPS[k].map((v, i) => Math.round(v + f * (STOPS[k + 1][i] - v)));
    return "rgb(" + c.join(",") + ")";
  }

  const mapCanvas = document.getElementById("p2t-map");
  const mv = view(mapCanvas, M.x[0] - STEP / 2, M.x[NX - 1] + STEP / 2,
                  M.y[0] - STEP / 2, M.y[NY - 1] + STEP / 2);
  const iLECI = M.keys.indexOf("LECI");
  const leci = Object.values(M.values).map(v => v[iLECI]).filter(v => v !== null);
  const lo = Math.min(...leci), hi = Math.max(...leci);

  function drawMap(mark) {
    const c = mapCanvas.getContext("2d");
    c.clearRect(0, 0, mapCanvas.width, mapCanvas.height);
    const w = STEP * mv.s + 0.6;
    for (let j = 0; j < NY; j++) {
      for (let i = 0; i < NX; i++) {
        const v = M.values[i + "," + j];
        c.fillStyle = v ? colour((v[iLECI] - lo) / ((hi - lo) || 1)) : "#e3e3e3";
        c.fillRect(mv.px(M.x[i] - STEP / 2), mv.py(M.y[j] + STEP / 2), w, w);
      }
    }
    if (D.cap !== null && D.cap >= M.y[0] && D.cap <= M.y[NY - 1]) {
      c.strokeStyle = "#000"; c.setLineDash([5, 4]); c.beginPath();
      c.moveTo(mv.px(M.x[0]), mv.py(D.cap)); c.lineTo(mv.px(M.x[NX - 1]), mv.py(D.cap));
      c.stroke(); c.setLineDash([]);
    }
    if (mark) {
      c.strokeStyle = "#c62828"; c.lineWidth = 2; c.beginPath();
      c.arc(mv.px(mark.x), mv.py(mark.y), 5, 0, 2 * Math.PI); c.stroke(); c.lineWidth = 1;
    }
  }

  const BLUE = "#1f77b4", ORANGE = "#ff7f0e", RED = "#c62828", GREEN = "rgba(44,160,44,0.6)";
  // The whole mechanism: rail with both stroke ranges, sliders, rods with their diameter, pins,
  // platform and P. rods: six [[x, y], [x, y]] (A1A2, A3A4, A2A4, B1B2, B3B4, B2B4).
  function drawRobot(canvas, rods, xA5, xB5, xP, yP, bad) {
    const top = Math.max(g.L2, g.L4) + 12;
    const v = view(canvas, -10, g.L1 + 10, -22, top);
    const c = canvas.getContext("2d");
    c.clearRect(0, 0, canvas.width, canvas.height);
    c.fillStyle = "#d9d9d9"; c.fillRect(v.px(0), v.py(-6), g.L1 * v.s, 3 * v.s);
    [[g.x_A5_range, BLUE, -12], [g.x_B5_range, ORANGE, -16]].forEach(([r, col, yy]) => {
      c.strokeStyle = col; c.lineWidth = 3; c.beginPath();
      c.moveTo(v.px(r[0]), v.py(yy)); c.lineTo(v.px(r[1]), v.py(yy)); c.stroke();
    });
    if (!rods) {
      c.fillStyle = RED; c.font = "14px sans-serif";
      c.fillText("cannot be assembled at this height", 20, 30);
      return;
    }
    [[xA5, g.L3], [xB5, g.L5]].forEach(([x, h]) => {
      c.lineWidth = 1; c.strokeStyle = bad ? RED : "#000"; c.fillStyle = "#fff";
      c.fillRect(v.px(x - h), v.py(0), 2 * h * v.s, 6 * v.s);
      c.strokeRect(v.px(x - h), v.py(0), 2 * h * v.s, 6 * v.s);
    });
    c.lineCap = "round";
    rods.forEach((r, k) => {
      c.strokeStyle = bad ? RED : (k < 3 ? BLUE : ORANGE);
      c.lineWidth = Math.max(1.5, g.rod_diameter * v.s);
      c.beginPath(); c.moveTo(v.px(r[0][0]), v.py(r[0][1]));
      c.lineTo(v.px(r[1][0]), v.py(r[1][1])); c.stroke();
    });
    c.lineWidth = 1; c.strokeStyle = "#000"; c.fillStyle = "#fff";
    rods.forEach(r => r.forEach(e => {
      c.beginPath(); c.arc(v.px(e[0]), v.py(e[1]), 3, 0, 2 * Math.PI); c.fill(); c.stroke();
    }));
    const left = Math.min(rods[2][0][0], rods[5][0][0]), right = Math.max(rods[2][1][0], rods[5][1][0]);
    c.fillStyle = GREEN;
    c.fillRect(v.px(left), v.py(yP + g.rod_diameter / 2 + 5), (right - left) * v.s, 5 * v.s);
    c.fillStyle = "#000"; c.beginPath(); c.arc(v.px(xP), v.py(yP), 3.5, 0, 2 * Math.PI); c.fill();
    c.font = "12px sans-serif"; c.fillText("P", v.px(xP) + 6, v.py(yP) - 14);
  }

  function cell(id, text, bad) {
    const el = document.getElementById(id);
    el.textContent = text;
    el.className = "num" + (bad ? " bad" : "");
  }

  // The node nearest to a model point, or null outside the map.
  function node(x, y) {
    const i = Math.round((x - M.x[0]) / STEP), j = Math.round((y - M.y[0]) / STEP);
    return (i < 0 || j < 0 || i >= NX || j >= NY) ? null : {i: i, j: j};
  }

  let pinned = null;
  function select(x, y) {
    const n = node(x, y);
    if (!n) return false;
    const xP = M.x[n.i], yP = M.y[n.j];
    const code = M.reason[n.j * NX + n.i], v = M.values[n.i + "," + n.j] || null;
    const at = k => v ? v[M.keys.indexOf(k)] : null;
    const row = M.rows[n.j];
    const rods = row ? row.map(r => r.map(e => [e[0] + xP, e[1]])) : null;
    const bad = code !== 0;
    // Off the workspace the sliders are still where the rods put them: the bars' middles.
    const xA5 = v ? at("x_A5") : rods ? (rods[0][0][0] + rods[1][0][0]) / 2 : null;
    const xB5 = v ? at("x_B5") : rods ? (rods[3][0][0] + rods[4][0][0]) / 2 : null;
    drawRobot(document.getElementById("p2t-robot"), rods, xA5, xB5, xP, yP, bad);
    drawMap({x: xP, y: yP});
    cell("p2t-xP", fmt(xP, 2)); cell("p2t-yP", fmt(yP, 2));
    cell("p2t-xA5", fmt(xA5, 4)); cell("p2t-xB5", fmt(xB5, 4));
    cell("p2t-t1", fmt(deg(at("theta1")), 3)); cell("p2t-t2", fmt(deg(at("theta2")), 3));
    cell("p2t-LCI", fmt(at("LCI"), 6)); cell("p2t-LECI", fmt(at("LECI"), 6));
    cell("p2t-margin", fmt(at("margin"), 6));
    cell("p2t-status", bad ? "fails " + failing(code).join(", ") : "in the workspace", bad);
    return true;
  }

  function eventPoint(ev) {
    const r = mapCanvas.getBoundingClientRect();
    const px = (ev.clientX - r.left) * mapCanvas.width / r.width;
    const py = (ev.clientY - r.top) * mapCanvas.height / r.height;
    return {x: mv.mx(px), y: mv.my(py)};
  }
  mapCanvas.addEventListener("mousemove", ev => {
    if (!pinned) { const p = eventPoint(ev); select(p.x, p.y); }
  });
  mapCanvas.addEventListener("click", ev => {
    const p = eventPoint(ev);
    pinned = select(p.x, p.y) ? p : null;
    document.getElementById("p2t-pin").textContent = pinned ?
      "pinned: hovering leaves this pose; click elsewhere to move the pin" : "";
  });

  // The circle experiment.
  const runs = Object.keys(D.runs);
  const slider = document.getElementById("p2t-step");
  let run = runs[0] || null, timer = null;
  function showStep(k) {
    if (!run) return;
    const R = D.runs[run];
    k = Math.max(0, Math.min(R.t.length - 1, k | 0));
    slider.value = k;
    const rods = R.rods[k];
    drawRobot(document.getElementById("p2t-run-robot"), rods, R.present_x_A5[k],
              R.present_x_B5[k], R.fk_x[k], R.fk_y[k], false);
    const pc = document.getElementById("p2t-run-path");
    const xs = R.desired_x.concat(R.fk_x), ys = R.desired_y.concat(R.fk_y);
    const x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
    const pad = 0.15 * Math.max(x1 - x0, y1 - y0, 0.1);
    const v = view(pc, x0 - pad, x1 + pad, y0 - pad, y1 + pad);
    const c = pc.getContext("2d");
    c.clearRect(0, 0, pc.width, pc.height);
    c.strokeStyle = "#999"; c.setLineDash([4, 3]); c.beginPath();
    R.desired_x.forEach((x, i) => i ? c.lineTo(v.px(x), v.py(R.desired_y[i]))
                                    : c.moveTo(v.px(x), v.py(R.desired_y[i])));
    c.stroke(); c.setLineDash([]);
    c.strokeStyle = RED; c.beginPath();
    for (let i = 0; i <= k; i++) {
      i ? c.lineTo(v.px(R.fk_x[i]), v.py(R.fk_y[i])) : c.moveTo(v.px(R.fk_x[i]), v.py(R.fk_y[i]));
    }
    c.stroke();
    c.fillStyle = BLUE; c.beginPath();
    c.arc(v.px(R.desired_x[k]), v.py(R.desired_y[k]), 5, 0, 2 * Math.PI); c.fill();
    c.strokeStyle = RED; c.lineWidth = 2; c.beginPath();
    c.moveTo(v.px(R.fk_x[k]) - 5, v.py(R.fk_y[k]) - 5); c.lineTo(v.px(R.fk_x[k]) + 5, v.py(R.fk_y[k]) + 5);
    c.moveTo(v.px(R.fk_x[k]) - 5, v.py(R.fk_y[k]) + 5); c.lineTo(v.px(R.fk_x[k]) + 5, v.py(R.fk_y[k]) - 5);
    c.stroke(); c.lineWidth = 1;
    const err = Math.hypot(R.desired_x[k] - R.fk_x[k], R.desired_y[k] - R.fk_y[k]);
    cell("p2t-run-t", fmt(R.t[k], 3) + " s (step " + k + " of " + (R.t.length - 1) + ")");
    cell("p2t-run-d", "(" + fmt(R.desired_x[k], 4) + ", " + fmt(R.desired_y[k], 4) + ")");
    cell("p2t-run-r", "(" + fmt(R.fk_x[k], 4) + ", " + fmt(R.fk_y[k], 4) + ")");
    cell("p2t-run-e", fmt(err, 4));
    cell("p2t-run-q", "(" + fmt(R.present_x_A5[k], 4) + ", " + fmt(R.present_x_B5[k], 4) + ")");
  }
  if (run) {
    slider.max = D.runs[run].t.length - 1;
    slider.addEventListener("input", () => showStep(Number(slider.value)));
    document.querySelectorAll("input[name=p2t-run]").forEach(el => el.addEventListener("change",
      () => { run = el.value; slider.max = D.runs[run].t.length - 1; showStep(Number(slider.value)); }));
    document.getElementById("p2t-play").addEventListener("click", ev => {
      if (timer) { clearInterval(timer); timer = null; ev.target.textContent = "play"; return; }
      ev.target.textContent = "pause";
      timer = setInterval(() => {
        const n = D.runs[run].t.length, k = (Number(slider.value) + 1) % n;
        showStep(k);
      }, 1000 * (D.runs[run].t[1] - D.runs[run].t[0]));
    });
    showStep(0);
  } else {
    document.getElementById("p2t-run").textContent = "no run of the circle in this report";
  }

  const start = node(M.x[Math.floor(NX / 2)], M.y[Math.floor(NY / 2)]);
  drawMap(null);
  if (start) select(M.x[start.i], M.y[start.j]);
  // For scripted checks (the browser test): where a model point is on screen, and the state.
  window.p2t = {
    clientPoint: function (x, y) {
      const r = mapCanvas.getBoundingClientRect();
      return {x: r.left + mv.px(x) * r.width / mapCanvas.width,
              y: r.top + mv.py(y) * r.height / mapCanvas.height};
    },
    select: select, showStep: showStep,
  };
})();
"""


def _values_table(rows: list[tuple[str, str]]) -> str:
    return "<table>" + "".join(
        f'<tr><th>{label}</th><td id="{ident}" class="num">–</td></tr>' for ident, label in rows
    ) + "</table>"


def interactive_html(data: dict[str, Any]) -> str:
    """The interactive block of ``index.html``: two canvases and a table for the workspace,
    a slider and two canvases for the circle, the data and the script."""
    pose = _values_table([
        ("p2t-xP", "x_P (mm, model frame)"), ("p2t-yP", "y_P (mm, model frame)"),
        ("p2t-xA5", "x_A5 (mm)"), ("p2t-xB5", "x_B5 (mm)"), ("p2t-t1", "θ1 (deg)"),
        ("p2t-t2", "θ2 (deg)"), ("p2t-LCI", "LCI (eq. 23)"), ("p2t-LECI", "LECI (eq. 31)"),
        ("p2t-margin", "singularity margin"), ("p2t-status", "status"),
    ])
    runs = data["runs"]
    radios = " ".join(
        f'<label><input type="radio" name="p2t-run" value="{k}"{" checked" if n == 0 else ""}> '
        f'{"open loop" if k == "open" else "PID" if k == "pid" else k}</label>'
        for n, k in enumerate(runs))
    run_table = _values_table([
        ("p2t-run-t", "t"), ("p2t-run-d", "desired D (mm)"), ("p2t-run-r", "measured R (mm)"),
        ("p2t-run-e", "|D − R| (mm)"), ("p2t-run-q", "x_A5, x_B5 measured (mm)"),
    ])
    cap = " The dashed line is the paper's cap y_P = 95 mm." if data["cap"] else ""
    return f"""<div id="p2t"><style>{_STYLE}</style>
<h3>The workspace: hover to draw the mechanism, click to pin</h3>
<p class="note">Nodes of the 1 mm grid (x_P on half-integers); colour: LECI from dark (small) to
yellow (large), grey: outside the workspace.{cap} Values are planar2t's for the node.</p>
<div class="row"><div><canvas id="p2t-map" width="520" height="260"></canvas>
<div id="p2t-pin" class="note"></div></div>
<canvas id="p2t-robot" width="520" height="300"></canvas>{pose}</div>
<h3 id="p2t-run">The circle experiment, step by step</h3>
<p>{radios} <input type="range" id="p2t-step" min="0" max="0" value="0" style="width:24em">
<button id="p2t-play" type="button">play</button></p>
<p class="note">Left: the robot at the measured pose (FK of the encoders). Right: the path
zoomed, desired (dashed, blue dot) and measured so far (red, cross).</p>
<div class="row"><canvas id="p2t-run-robot" width="520" height="300"></canvas>
<canvas id="p2t-run-path" width="300" height="300"></canvas>{run_table}</div>
<script type="application/json" id="p2t-data">{_script_json(data)}</script>
<script>{_SCRIPT}</script></div>"""


def interactive_section(ctx: ReportContext) -> Section:
    """The robot moving: the circle run as an animation (GIF, and MP4 with ffmpeg) and the
    interactive workspace map and run slider. Runs after the experiment section, whose logs
    (``experiment_open.csv``, ``experiment_pid.csv``) it reads."""
    from .animation import animate

    logs = {k: ctx.out / f"experiment_{k}.csv" for k in ("open", "pid")}
    s = Section("The robot moving", "moving")
    blocks: list[Any] = []
    if logs["open"].exists():
        gif = animate(ctx.design, logs["open"], ctx.out / "circle_open.gif")
        ctx.files.append(gif.path)
        data = [logs["open"].name]
        if shutil.which("ffmpeg"):
            mp4 = animate(ctx.design, logs["open"], ctx.out / "circle_open.mp4")
            ctx.files.append(mp4.path)
            data.append(mp4.path.name)
        blocks.append(Figure(gif.path.name, f"The circle experiment, open loop, animated "
                             f"({gif.frames} frames): the robot at the measured pose, and the "
                             "path zoomed, desired against measured.", data))
    page_json = page_data(ctx.design, logs, paper=ctx.compare)
    page = ctx.out / "interactive.json"
    page.write_text(json.dumps(page_json, allow_nan=False) + "\n", encoding="utf-8")
    ctx.files.append(page)
    blocks.append(Html(interactive_html(page_json),
                       "The interactive workspace map and run slider are in `index.html` "
                       "(their data: `interactive.json`)."))
    s.add(*blocks)
    return s
