"""The paper's figures of the mechanism itself, drawn to scale from the kinematics: Fig. 7 (the
type-synthesis workflow, a diagram), Fig. 8 (the 2-PPa with its dimensions named), Fig. 9 (every
singular case of Sec. IV-A at a configuration, labelled with the class computed for it) and
Fig. 10 (two adjacent rods as capsules, the construction of eq. 22 and the distance measured).

Each ``fig*`` function returns a :class:`matplotlib.figure.Figure` on its own Agg canvas (nothing
global is touched). Units: mm and rad, model frame.

>>> from planar2t import paper_figures
>>> fig = paper_figures.fig9_singularities()
>>> [ax.get_title().split(":")[0] for ax in fig.axes][:3]
['(a) θ1 = π/2', '(b) θ2 = π/2', '(c) θ1 = θ2 = π']
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import FancyBboxPatch

from ._core import Design
from ._mpl import new_figure
from .kinematics import classify_singularity, rod_clearance
from .pose_drawing import (
    LIMB_COLOURS,
    VIOLATION,
    Pose,
    capsule,
    closest_rods,
    draw_configuration,
    draw_pose,
    segment_closest,
)
from .results import OldDict

FloatArray = np.ndarray


# ---------------------------------------------------------------------------------------------
# Fig. 7: the workflow of the type synthesis (Sec. II).

#: The steps of Fig. 7, top to bottom, with the equations or figures they rest on.
WORKFLOW = (
    ("Desired platform motion", "twist system {Tx, Ty}"),
    ("Platform constraint system", "wrenches reciprocal to it: three couples and a Z force (eq. 3)"),
    ("Joint screws", "P and Pa qualify, R fails through the couple about Z (eqs. 5–7)"),
    ("Limbs", "joint combinations, no two P joints parallel; qualified and supporting limbs "
              "(Figs. 2, 4, 6)"),
    ("Mechanisms", "pairs of limbs; platform twist and loop mobility checked (G–K criterion)"),
    ("Results", "Figs. 3 and 5, Tables 1 and 2; one is chosen: the 2-PPa of Fig. 3(f)"),
)


def fig7_workflow() -> Figure:
    """Fig. 7: the type-synthesis workflow as boxes and arrows (the steps of :data:`WORKFLOW`,
    each carried out by :func:`planar2t.synthesize`).

    Returns
    -------
    matplotlib.figure.Figure
        One panel on its own Agg canvas.

    Examples
    --------
    >>> from planar2t.paper_figures import fig7_workflow
    >>> fig7_workflow().axes[0].get_title()
    'Type synthesis by screw theory (Fig. 7)'
    """
    fig = new_figure((7.5, 6.0))
    ax = fig.add_subplot()
    n = len(WORKFLOW)
    for k, (head, body) in enumerate(WORKFLOW):
        y = n - 1 - k
        ax.add_patch(FancyBboxPatch((0.05, y + 0.12), 0.9, 0.66, boxstyle="round,pad=0.02",
                                    facecolor="#eef4fb" if k % 2 == 0 else "#f6f6f6",
                                    edgecolor="0.35", lw=1.0))
        ax.text(0.5, y + 0.6, head, ha="center", va="center", fontsize=10, weight="bold")
        ax.text(0.5, y + 0.33, body, ha="center", va="center", fontsize=8, wrap=True)
        if k < n - 1:
            ax.annotate("", (0.5, y - 0.2), (0.5, y + 0.1),
                        arrowprops={"arrowstyle": "-|>", "lw": 1.2, "color": "0.3"})
    ax.set_xlim(0, 1)
    ax.set_ylim(-0.05, n)
    ax.axis("off")
    ax.set_title("Type synthesis by screw theory (Fig. 7)", fontsize=11)
    return fig


# ---------------------------------------------------------------------------------------------
# Fig. 8: the mechanism with its dimensions named.


def _dimension(ax: Axes, a: tuple[float, float], b: tuple[float, float], text: str,
               offset: tuple[float, float], colour: str = "0.15") -> None:
    """A dimension line from a to b, shifted by ``offset`` (mm), labelled at its middle."""
    (x0, y0), (x1, y1) = a, b
    ox, oy = offset
    ax.annotate("", (x0 + ox, y0 + oy), (x1 + ox, y1 + oy),
                arrowprops={"arrowstyle": "<->", "lw": 0.8, "color": colour,
                            "shrinkA": 0, "shrinkB": 0})
    ax.text((x0 + x1) / 2 + ox, (y0 + y1) / 2 + oy, text, ha="center", va="center", fontsize=8,
            color=colour, bbox={"facecolor": "white", "edgecolor": "none", "pad": 0.6})


def fig8_mechanism(design: Design | None = None, x_P: float = 110.0,
                   y_P: float = 90.0) -> Figure:
    """Fig. 8: the 2-PPa at (x_P, y_P) (default: the start of the Sec. V circle) with the frame
    O-XY, the midpoints A5, A6, B5, B6 and the dimensions L1…L6, θ1, θ2 named on it.

    Parameters
    ----------
    design : Design, optional
        The mechanism (mm, rad); the paper's prototype by default.
    x_P, y_P : float, optional
        The platform point (mm, model frame).

    Returns
    -------
    matplotlib.figure.Figure
        One panel; only the pose, without dimensions, where a limb cannot reach.

    Examples
    --------
    >>> from planar2t.paper_figures import fig8_mechanism
    >>> fig8_mechanism().axes[0].get_title().startswith("The 2-PPa (Fig. 8), the paper's prototype")
    True
    """
    d = design if design is not None else Design.paper()
    fig = new_figure((10.0, 6.0))
    ax = fig.add_subplot()
    pose = Pose.at(d, x_P, y_P)
    draw_configuration(d, pose, ax, title=False)
    if pose.rods is None:
        return fig
    (a1, a2), (a3, a4), _ = pose.rods[0]
    (b1, b2), (b3, b4), _ = pose.rods[1]
    _dimension(ax, tuple(a1), tuple(a2), f"L2 = {d.L2:g}", (-9.0, 0.0), LIMB_COLOURS[0])
    _dimension(ax, tuple(b3), tuple(b4), f"L4 = {d.L4:g}", (9.0, 0.0), LIMB_COLOURS[1])
    _dimension(ax, tuple(a1), (pose.x_A5, 0.0), f"L3 = {d.L3:g}", (0.0, 9.0), LIMB_COLOURS[0])
    _dimension(ax, (pose.x_B5, 0.0), tuple(b3), f"L5 = {d.L5:g}", (0.0, 9.0), LIMB_COLOURS[1])
    # L6: the X distance from P to A4 (and from B2 to P), signed; A6 and B6 the top bars' middles.
    a6, b6 = x_P - d.L3 - d.L6, x_P + d.L5 + d.L6
    _dimension(ax, (x_P, y_P), tuple(a4), f"L6 = {d.L6:g}", (0.0, 16.0))
    for name, x in (("A6", a6), ("B6", b6)):
        ax.plot([x], [y_P], "D", color="0.2", ms=3.5, zorder=8)
        ax.annotate(name, (x, y_P), textcoords="offset points",
                    xytext=(-10 if name == "A6" else 10, -9), fontsize=8, ha="center")
    # The frame O-XY at the rail's left end.
    ax.annotate("", (30.0, 0.0), (0.0, 0.0), arrowprops={"arrowstyle": "-|>", "lw": 1.2})
    ax.annotate("", (0.0, 30.0), (0.0, 0.0), arrowprops={"arrowstyle": "-|>", "lw": 1.2})
    ax.text(31.0, 1.0, "X", fontsize=9)
    ax.text(1.0, 31.0, "Y", fontsize=9)
    frame = "the paper's prototype" if d == Design.paper() else "this design"
    ax.set_title(f"The 2-PPa (Fig. 8), {frame}: dimensions in mm, angles from +X", fontsize=10)
    return fig


# ---------------------------------------------------------------------------------------------
# Fig. 9: the singular configurations.


@dataclass(frozen=True)
class SingularCase:
    """One panel of Fig. 9: the condition as the paper labels it, the rod lengths L2, L4 (mm)
    and angles θ1, θ2 (rad) of a configuration satisfying it; L2 or L4 = 0 cannot be built.

    Examples
    --------
    >>> from planar2t.paper_figures import FIG9
    >>> FIG9["a"].label, FIG9["a"].assemblable, FIG9["f"].assemblable
    ('θ1 = π/2', True, False)
    """

    label: str
    L2: float
    L4: float
    theta1: float
    theta2: float

    @property
    def assemblable(self) -> bool:
        """A rod of zero length (Fig. 9(f–h)) is no 2-PPa: planar2t's Design needs L2, L4 > 0."""
        return self.L2 > 0 and self.L4 > 0


#: The cases of Fig. 9 (Sec. IV-A), each at a configuration of its condition.
FIG9: dict[str, SingularCase] = {
    "a": SingularCase("θ1 = π/2", 80.0, 100.0, math.pi / 2, math.pi - math.asin(0.8)),
    "b": SingularCase("θ2 = π/2", 100.0, 80.0, math.asin(0.8), math.pi / 2),
    "c": SingularCase("θ1 = θ2 = π", 100.0, 100.0, math.pi, math.pi),
    "d": SingularCase("θ1 = 0 & θ2 = π", 100.0, 100.0, 0.0, math.pi),
    "e": SingularCase("θ1 = θ2 = 0", 100.0, 100.0, 0.0, 0.0),
    "f": SingularCase("L2 = 0", 0.0, 100.0, 0.0, math.pi),
    "g": SingularCase("L4 = 0", 100.0, 0.0, 0.0, math.pi),
    "h": SingularCase("L2 = L4 = 0", 0.0, 0.0, 0.0, math.pi),
    "i": SingularCase("L2 = L4 & θ1 = θ2", 100.0, 100.0, 1.0, 1.0),
}


#: Fig. 9's default dimensions: the prototype's with L6 = 10 mm, so that the top bars of the two
#: limbs stand apart (with L6 = −L3 the flat cases put both sliders on one spot).
FIG9_DESIGN = Design.paper().replace(L6=10.0)


def singular_pose(case: SingularCase, design: Design | None = None) -> tuple[Design, Pose]:
    """The design (``design``'s other dimensions, default :data:`FIG9_DESIGN`, with the case's
    L2 and L4) and the configuration of a case of Fig. 9, its point P at the rail's middle.

    Parameters
    ----------
    case : SingularCase
        A case of :data:`FIG9`, with L2, L4 > 0.
    design : Design, optional
        The other dimensions; :data:`FIG9_DESIGN` by default.

    Returns
    -------
    design : Design
        With the case's L2 and L4 (mm).
    pose : Pose
        The configuration (constraints not checked).

    Raises
    ------
    ValueError
        A case with a zero-length rod (the design refuses it), or angles at which the limbs do
        not meet.

    Examples
    --------
    >>> from planar2t.paper_figures import FIG9, singular_pose
    >>> d, pose = singular_pose(FIG9["i"])  # L2 = L4 and θ1 = θ2 = 1 rad
    >>> pose.x_P, round(pose.y_P, 4)
    (97.5, 84.1471)
    """
    base = design if design is not None else FIG9_DESIGN
    d = base.replace(L2=case.L2, L4=case.L4)
    return d, Pose.configuration(d, d.L1 / 2, case.theta1, case.theta2)


def fig9_singularities(design: Design | None = None) -> Figure:
    """Fig. 9: each singular case of Sec. IV-A drawn at a configuration, titled with its
    condition and the class :func:`planar2t.classify_singularity` computes for it; the cases
    with a zero-length rod are stated as not assemblable.

    Parameters
    ----------
    design : Design, optional
        The dimensions other than L2, L4; :data:`FIG9_DESIGN` by default.

    Returns
    -------
    matplotlib.figure.Figure
        Nine panels, (a) to (i), on its own Agg canvas.

    Examples
    --------
    >>> from planar2t.paper_figures import fig9_singularities
    >>> fig9_singularities().axes[8].get_title().split(":")[0]
    '(i) L2 = L4 & θ1 = θ2'
    """
    fig = new_figure((15.0, 10.5))
    axes = fig.subplots(3, 3)
    for ax, (key, case) in zip(axes.flat, FIG9.items()):
        c = classify_singularity(case.L2, case.L4, case.theta1, case.theta2)
        head = f"({key}) {case.label}: {c.kind}"
        if not case.assemblable:
            ax.axis("off")
            ax.set_title(head, fontsize=10)
            ax.text(0.5, 0.5, "not assemblable: a rod of zero length is no parallelogram.\n"
                    "The platform would keep only the X translation (Sec. IV-A).",
                    ha="center", va="center", fontsize=9, transform=ax.transAxes, wrap=True)
            continue
        d, pose = singular_pose(case, design)
        draw_configuration(d, pose, ax, labels=False, title=False)
        ax.set_title(head, fontsize=10)
        note = f"L2 = {case.L2:g}, L4 = {case.L4:g} mm, y_P = {pose.y_P:.1f} mm"
        if key == "i":
            note += "\nall sloped rods parallel: locked sliders do not hold P"
        ax.text(0.02, 0.97, note, transform=ax.transAxes, va="top", fontsize=8)
    d0 = design if design is not None else FIG9_DESIGN
    fig.suptitle("Singular configurations (Fig. 9): class computed from J_Q and J_X (eq. 19); "
                 f"L1 = {d0.L1:g}, L3 = {d0.L3:g}, L5 = {d0.L5:g}, L6 = {d0.L6:g} mm", fontsize=12)
    return fig


# ---------------------------------------------------------------------------------------------
# Fig. 10: two adjacent rods and eq. 22.

#: A design whose limbs share a plane, so rods A3A4 and B1B2 can touch: 2·L6 = 5 mm > D = 4 mm.
FIG10_DESIGN = Design(L1=300.0, L2=100.0, L3=20.0, L4=100.0, L5=20.0, L6=2.5,
                      limb_planes=(0, 0))


def _foot(p: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """The foot of the perpendicular from p onto the line through a and b."""
    v = b - a
    return np.asarray(a + float((p - a) @ v) / float(v @ v) * v)


def cross2(u: FloatArray, v: FloatArray) -> float:
    """The z component of the cross product of two plane vectors.

    Parameters
    ----------
    u, v : ndarray, shape (2,)
        Plane vectors.

    Returns
    -------
    float
        u_x v_y − u_y v_x.

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t.paper_figures import cross2
    >>> cross2(np.array([1.0, 0.0]), np.array([0.0, 2.0]))
    2.0
    """
    return float(u[0] * v[1] - u[1] * v[0])


def _meet(p: FloatArray, u: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Where the line through p along u meets the line through a and b."""
    v = b - a
    t = cross2(a - p, v) / cross2(u, v)
    return np.asarray(p + t * u)


@dataclass(frozen=True)
class Eq22Construction(OldDict):
    """The points of Fig. 10 for rods A3A4 and B1B2 (:func:`eq22_construction`), each an
    ndarray of shape (2,) in mm, model frame.

    Parameters
    ----------
    A3, A4 : ndarray, shape (2,)
        Limb A's inner rod, from A3 to A4.
    B1, B2 : ndarray, shape (2,)
        Limb B's inner rod, from B1 to B2.
    C1, C2 : ndarray, shape (2,)
        On the rods' extensions past A4 and B2.
    D1 : ndarray, shape (2,)
        On line B1B2, with A3D1 ⟂ A3A4.
    D2 : ndarray, shape (2,)
        The foot from A4 on line B2C2.
    D3 : ndarray, shape (2,)
        On line A3A4, with B1D3 ⟂ B1B2.
    D4 : ndarray, shape (2,)
        The foot from B2 on line A4C1.

    Examples
    --------
    >>> pts = eq22_construction(FIG10_DESIGN, 150.0, 80.0)
    >>> list(pts.to_dict())
    ['A3', 'A4', 'B1', 'B2', 'C1', 'C2', 'D1', 'D2', 'D3', 'D4']
    """

    A3: FloatArray
    A4: FloatArray
    B1: FloatArray
    B2: FloatArray
    C1: FloatArray
    C2: FloatArray
    D1: FloatArray
    D2: FloatArray
    D3: FloatArray
    D4: FloatArray

    _OLD_CALL = "eq22_construction()"


def eq22_construction(design: Design, x_P: float, y_P: float) -> Eq22Construction:
    """The points of Fig. 10 for rods A3A4 and B1B2: C1, C2 on their extensions past A4 and B2,
    D1 (on line B1B2, A3D1 ⟂ A3A4), D3 (on line A3A4, B1D3 ⟂ B1B2), D2 (foot from A4 on line
    B2C2) and D4 (foot from B2 on line A4C1).

    Parameters
    ----------
    design : Design
        The mechanism (mm).
    x_P, y_P : float
        The platform point (mm).

    Returns
    -------
    Eq22Construction
        The points A3, A4, B1, B2, C1, C2, D1, D2, D3, D4, each shape (2,) (mm, model frame).

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t.paper_figures import FIG10_DESIGN, eq22_construction
    >>> pts = eq22_construction(FIG10_DESIGN, 150.0, 80.0)
    >>> float(np.hypot(*(pts.A4 - pts.B2)))  # |A4B2| = 2·L6
    5.0
    """
    rods = rod_clearance(design, x_P, y_P).rods
    a3, a4 = rods[0][1]
    b1, b2 = rods[1][0]
    ua, ub = a4 - a3, b2 - b1
    na, nb = np.array([-ua[1], ua[0]]), np.array([-ub[1], ub[0]])
    return Eq22Construction(A3=a3, A4=a4, B1=b1, B2=b2, C1=a4 + 0.25 * ua, C2=b2 + 0.25 * ub,
                            D1=_meet(a3, na, b1, b2), D2=_foot(a4, b1, b2),
                            D3=_meet(b1, nb, a3, a4), D4=_foot(b2, a3, a4))


def fig10_interference(design: Design | None = None, x_P: float | None = None,
                       y_P: float = 80.0) -> Figure:
    """Fig. 10: rods A3A4 and B1B2 of limbs in one plane as capsules of the rod diameter, the
    construction points of eq. 22, the four distances it compares and the segment distance
    planar2t measures (default: :data:`FIG10_DESIGN` at its middle, y_P = 80 mm).

    Parameters
    ----------
    design : Design, optional
        A design whose limbs share a plane; :data:`FIG10_DESIGN` by default.
    x_P : float, optional
        The platform's x (mm); the rail's middle by default.
    y_P : float, optional
        The platform's y (mm).

    Returns
    -------
    matplotlib.figure.Figure
        The pose, and the rods with the construction (with a zoomed inset).

    Examples
    --------
    >>> from planar2t.paper_figures import fig10_interference
    >>> fig10_interference().axes[1].get_title()
    'Two adjacent rods (Fig. 10): capsules Ø D_BAR, construction of eq. 22'
    """
    d = design if design is not None else FIG10_DESIGN
    x, y = (x_P if x_P is not None else d.L1 / 2), y_P
    pts = eq22_construction(d, x, y).to_dict()  # the points by name, to draw and label
    rc = rod_clearance(d, x, y)
    dist, p, q, _ = closest_rods(rc.rods)
    fig = new_figure((12.0, 5.6))
    ax0, ax1 = fig.subplots(1, 2, width_ratios=[1.0, 1.2])
    draw_pose(d, x, y, ax0, labels=False, title=False)
    ax0.set_title(f"limbs in one plane, L6 = {d.L6:g} mm: the inner rods A3A4, B1B2", fontsize=9)
    zoom = ax1.inset_axes((0.6, 0.55, 0.38, 0.4))
    for a in (ax1, zoom):
        for (s0, s1), colour in ((("A3", "A4"), LIMB_COLOURS[0]), (("B1", "B2"), LIMB_COLOURS[1])):
            capsule(a, pts[s0], pts[s1], d.rod_diameter, colour, alpha=0.35)
            a.plot(*zip(pts[s0], pts[s1]), color=colour, lw=0.8)
        for s, e in (("A4", "C1"), ("B2", "C2")):
            a.plot(*zip(pts[s], pts[e]), ls="--", color="0.4", lw=0.8)
        for s, e in (("A3", "D1"), ("B1", "D3"), ("A4", "D2"), ("B2", "D4")):
            a.plot(*zip(pts[s], pts[e]), ls=":", color="0.2", lw=0.9)
        a.plot([p[0], q[0]], [p[1], q[1]], color=VIOLATION, lw=1.6, zorder=7)
        a.set_aspect("equal")
    for name, v in pts.items():
        ax1.plot([v[0]], [v[1]], "o", ms=3, color="black", zorder=6)
        ax1.annotate(name, tuple(v), textcoords="offset points", xytext=(5, 4), fontsize=8)
    for name in ("A4", "B2", "D2", "D4"):
        zoom.annotate(name, tuple(pts[name]), textcoords="offset points", fontsize=7,
                      xytext=(-14 if name in ("A4", "D4") else 4, -10))
    mid = (pts["A4"] + pts["B2"]) / 2
    zoom.set_xlim(mid[0] - 8.0, mid[0] + 8.0)
    zoom.set_ylim(mid[1] - 8.0, mid[1] + 4.0)
    zoom.set_title("near A4, B2 (red: closest rod axes)", fontsize=7)
    zoom.tick_params(labelsize=6)
    ends = np.array([pts[k] for k in ("A3", "A4", "B1", "B2", "C1", "C2")])
    ax1.set_xlim(ends[:, 0].min() - 25.0, ends[:, 0].max() + 25.0)
    ax1.set_ylim(ends[:, 1].min() - 75.0, ends[:, 1].max() + 10.0)
    measures = {
        "|A4B2|": float(np.hypot(*(pts["A4"] - pts["B2"]))),
        "|A3B1|": float(np.hypot(*(pts["A3"] - pts["B1"]))),
        "|A3D1|": float(np.hypot(*(pts["A3"] - pts["D1"]))),
        "|B1D3|": float(np.hypot(*(pts["B1"] - pts["D3"]))),
    }
    seg = segment_closest(rc.rods[0][1], rc.rods[1][0])[0]
    lines = [f"{k} = {v:.3f} mm" for k, v in measures.items()]
    lines += ["(D1, D3 lie off the rods, outside the view)",
              f"eq. 22: min = {min(measures.values()):.3f} mm (paper: = |A4B2|)",
              f"D_MIN of rods A3A4, B1B2 (segment distance) = {seg:.3f} mm",
              f"closest rods overall (red) = {dist:.3f} mm; D_BAR = {d.rod_diameter:g} mm",
              "eq. 21 holds" if dist >= d.rod_diameter else "eq. 21 fails: the rods interfere"]
    ax1.text(0.02, 0.02, "\n".join(lines), transform=ax1.transAxes, fontsize=8,
             family="monospace", va="bottom",
             bbox={"facecolor": "white", "edgecolor": "0.7", "pad": 3})
    ax1.set_xlabel("X (mm, model frame)")
    ax1.set_ylabel("Y (mm, model frame)")
    ax1.set_title("Two adjacent rods (Fig. 10): capsules Ø D_BAR, construction of eq. 22",
                  fontsize=9)
    return fig
