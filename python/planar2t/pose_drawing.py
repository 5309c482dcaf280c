"""The 2-PPa drawn at a pose, to scale, for any design (the paper's Fig. 8 at a configuration).

:func:`draw_pose` draws the base rail with both stroke ranges, the sliders A5 and B5 with their
bars A1A3 and B1B3, both parallelograms (rods drawn with the design's real diameter), the top bars,
the platform and point P, every pin, and labels. A pose outside the workspace is drawn, not
refused: the violated constraints of Sec. IV-B (the bits of :data:`planar2t.REASON_BITS`) are
highlighted in red on the parts they concern and listed in the axes. :func:`pose_figure` puts the
workspace outline with the pose marked and the pose's LCI, LECI and singularity margin beside it.
Units: mm and rad, model frame (the base rail's left end is the origin O).

>>> import planar2t as p2t
>>> from planar2t.pose_drawing import draw_pose, pose_figure
>>> ax = draw_pose(p2t.Design.paper(), 110.0, 90.0)
>>> ax.get_xlabel()
'X (mm, model frame)'
>>> fig = pose_figure(p2t.Design.paper(), 110.0, 99.0)   # fails base_collision: drawn in red
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Arc, Circle, Polygon, Rectangle

from ._core import Design
from ._mpl import new_figure
from .errors import UnreachableError
from .indices import error_indices, lci
from .kinematics import fk, ik, ik_batch, reason_names, rod_clearance, singularity
from .results import OldDict, Result

#: Colours of the parts: limb A, limb B, platform, a violated constraint.
LIMB_COLOURS = ("#1f77b4", "#ff7f0e")
PLATFORM_COLOUR = "#2ca02c"
VIOLATION = "#d62728"
#: Height of the slider blocks below the rail (mm, drawing only).
SLIDER_HEIGHT = 6.0
#: Height of the platform plate above P (mm, drawing only).
PLATFORM_HEIGHT = 5.0

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Pose(Result):
    """Everything drawn for a pose: the platform point, the sliders (mm), the angles (rad),
    ``rods`` (2 limbs, 3 rods, 2 ends, xy) as :func:`planar2t.rod_clearance` returns them,
    ``reason`` (the failed constraints' bits, 0 in the workspace) and ``violated`` (their names).
    ``rods`` is None when a limb cannot reach the height (reach_A / reach_B).

    Examples
    --------
    >>> import planar2t as p2t
    >>> from planar2t.pose_drawing import Pose
    >>> Pose.at(p2t.Design.paper(), 500.0, 90.0).violated
    ('stroke_A', 'stroke_B')
    >>> pose = Pose.at(p2t.Design.paper(), 110.0, 90.0)
    >>> pose.reason, round(pose.x_A5, 3), pose.rods.shape
    (0, 66.411, (2, 3, 2, 2))
    """

    x_P: float
    y_P: float
    x_A5: float
    x_B5: float
    theta1: float
    theta2: float
    rods: FloatArray | None
    reason: int
    violated: tuple[str, ...] = field(default=())
    clearance: float = math.inf
    #: False for :meth:`configuration`: the constraints were not evaluated.
    checked: bool = True

    @classmethod
    def at(cls, design: Design, x_P: float, y_P: float) -> Pose:
        """The pose of platform point (x_P, y_P), feasible or not."""
        for name, v in (("x_P", x_P), ("y_P", y_P)):
            if not math.isfinite(v):
                raise ValueError(f"{name} = {v!r}: must be a finite number (mm)")
        reason = int(ik_batch(design, [[x_P, y_P]]).reason[0])
        try:
            q = ik(design, x_P, y_P, check_limits=False)
        except UnreachableError:
            nan = math.nan
            return cls(x_P, y_P, nan, nan, nan, nan, None, reason, tuple(reason_names(reason)))
        rc = rod_clearance(design, x_P, y_P)
        return cls(x_P, y_P, q.x_A5, q.x_B5, q.theta1, q.theta2, rc.rods, reason,
                   tuple(reason_names(reason)), rc.distance)

    @classmethod
    def configuration(cls, design: Design, x_P: float, theta1: float, theta2: float) -> Pose:
        """A configuration given by its angles, any assembly branch (the singular cases of
        Fig. 9 lie on branches the IK does not take): y_P = L2 sin θ1, which must equal
        L4 sin θ2, and the sliders from the limbs' closure x_P − L3 − L6 − L2 cos θ1 = x_A5,
        x_P + L5 + L6 − L4 cos θ2 = x_B5 (eqs. 10, 13 before the root is chosen). No constraint
        of Sec. IV-B is checked."""
        d = design
        y = d.L2 * math.sin(theta1)
        if not math.isclose(y, d.L4 * math.sin(theta2), abs_tol=1e-9 * (d.L2 + d.L4)):
            raise ValueError(f"theta1 = {theta1!r}, theta2 = {theta2!r}: the limbs do not meet "
                             f"(L2 sin θ1 = {y:g} ≠ L4 sin θ2 = {d.L4 * math.sin(theta2):g} mm)")
        x_A5 = x_P - d.L3 - d.L6 - d.L2 * math.cos(theta1)
        x_B5 = x_P + d.L5 + d.L6 - d.L4 * math.cos(theta2)
        return cls(x_P, y, x_A5, x_B5, theta1, theta2, parallelogram_rods(d, x_P, y, x_A5, x_B5),
                   0, checked=False)


def parallelogram_rods(design: Design, x_P: float, y_P: float, x_A5: float,
                       x_B5: float) -> FloatArray:
    """The rods of both parallelograms, (2 limbs, 3 rods, 2 ends, xy) mm, in the order of
    :func:`planar2t.rod_clearance` (A1A2, A3A4, A2A4, B1B2, B3B4, B2B4): the bars A1A3, B1B3 are
    centred on the sliders A5, B5 and the top bars on A6 = x_P − L3 − L6, B6 = x_P + L5 + L6
    (Fig. 8, Sec. III).

    Parameters
    ----------
    design : Design
        The mechanism (mm).
    x_P, y_P : float
        The platform point (mm).
    x_A5, x_B5 : float
        The sliders (mm); not checked against the platform point.

    Returns
    -------
    ndarray, shape (2, 3, 2, 2)
        Limb, rod, end, xy (mm).

    Examples
    --------
    >>> import planar2t as p2t
    >>> from planar2t.pose_drawing import parallelogram_rods
    >>> d = p2t.Design.paper()
    >>> q = p2t.ik(d, 110.0, 90.0)
    >>> parallelogram_rods(d, 110.0, 90.0, q.x_A5, q.x_B5)[0, 0].round(3).tolist()  # A1A2
    [[43.911, 0.0], [87.5, 90.0]]
    """
    d = design
    a6, b6 = x_P - d.L3 - d.L6, x_P + d.L5 + d.L6
    a1, a3 = (x_A5 - d.L3, 0.0), (x_A5 + d.L3, 0.0)
    a2, a4 = (a6 - d.L3, y_P), (a6 + d.L3, y_P)
    b1, b3 = (x_B5 - d.L5, 0.0), (x_B5 + d.L5, 0.0)
    b2, b4 = (b6 - d.L5, y_P), (b6 + d.L5, y_P)
    return np.array([[[a1, a2], [a3, a4], [a2, a4]], [[b1, b2], [b3, b4], [b2, b4]]])


def capsule(ax: Axes, a: Any, b: Any, diameter: float, colour: str, z: float = 2.0,
            alpha: float = 1.0) -> None:
    """A rod from a to b as a capsule of the given diameter, in data units (mm).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    a, b : pair of float
        The rod's ends (mm).
    diameter : float
        The rod's diameter (mm).
    colour : str
        A matplotlib colour.
    z : float, optional
        Drawing order.
    alpha : float, optional
        Opacity.

    Returns
    -------
    None
        The patches are added to ``ax``: a rectangle (when a ≠ b) and a disc at each end.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from planar2t.pose_drawing import capsule
    >>> ax = Figure().add_subplot()
    >>> capsule(ax, (0.0, 0.0), (10.0, 0.0), 4.0, "C0")
    >>> len(ax.patches)
    3
    """
    (x0, y0), (x1, y1) = a, b
    length = math.hypot(x1 - x0, y1 - y0)
    r = diameter / 2
    if length > 0:
        nx, ny = -(y1 - y0) / length * r, (x1 - x0) / length * r
        ax.add_patch(Polygon([(x0 + nx, y0 + ny), (x1 + nx, y1 + ny), (x1 - nx, y1 - ny),
                              (x0 - nx, y0 - ny)], closed=True, facecolor=colour,
                             edgecolor="none", zorder=z, alpha=alpha))
    for x, y in (a, b):
        ax.add_patch(Circle((x, y), r, facecolor=colour, edgecolor="none", zorder=z,
                            alpha=alpha))


def _pin(ax: Axes, at: Any, r: float) -> None:
    ax.add_patch(Circle((float(at[0]), float(at[1])), r, facecolor="white", edgecolor="black",
                        lw=0.8, zorder=5))


def _label(ax: Axes, at: Any, text: str, dx: float, dy: float, **kw: Any) -> None:
    ax.annotate(text, (float(at[0]), float(at[1])), textcoords="offset points", xytext=(dx, dy), fontsize=8,
                ha="center", va="center", zorder=6, **kw)


def _angle_arc(ax: Axes, centre: Any, theta: float, allowed: tuple[float, float], name: str,
               bad: bool, colour: str, dy: float) -> None:
    """The angle of a rod from the +X axis, with its allowed range as a light wedge."""
    r = 14.0
    lo, hi = (math.degrees(v) for v in allowed)
    ax.add_patch(Arc(centre, 2 * r, 2 * r, theta1=lo, theta2=hi, color=colour, lw=3, alpha=0.25,
                     zorder=1))
    ax.add_patch(Arc(centre, 2 * r, 2 * r, theta1=0, theta2=math.degrees(theta),
                     color=VIOLATION if bad else "0.2", lw=1.6 if bad else 0.9, zorder=6))
    mid = theta / 2
    ax.annotate(f"{name} = {math.degrees(theta):.1f}°", (centre[0] + r * math.cos(mid),
                centre[1] + r * math.sin(mid)), textcoords="offset points", xytext=(14, dy),
                fontsize=8, color=VIOLATION if bad else "0.2", zorder=6)


def draw_pose(design: Design, x_P: float, y_P: float, ax: Axes | None = None, *,
              labels: bool = True, title: bool = True) -> Axes:
    """Draws the mechanism at platform point (x_P, y_P) mm into ``ax`` (a new figure when None)
    and returns the axes. Infeasible poses are drawn with the violated constraints in red.

    Parameters
    ----------
    design : Design
        The mechanism (mm, rad).
    x_P, y_P : float
        The platform point (mm, model frame).
    ax : matplotlib.axes.Axes, optional
        Where to draw.
    labels : bool, optional
        Label the joints.
    title : bool, optional
        Title the axes with the pose and its verdict.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.

    Raises
    ------
    ValueError
        A non-finite x_P or y_P.

    Examples
    --------
    >>> import planar2t as p2t
    >>> from planar2t.pose_drawing import draw_pose
    >>> draw_pose(p2t.Design.paper(), 110.0, 90.0).get_title()
    '2-PPa at P = (110, 90) mm: in the workspace'
    """
    return draw_configuration(design, Pose.at(design, x_P, y_P), ax, labels=labels, title=title)


def draw_configuration(design: Design, pose: Pose, ax: Axes | None = None, *,
                       labels: bool = True, title: bool = True) -> Axes:
    """Draws a :class:`Pose` (see :func:`draw_pose`).

    Parameters
    ----------
    design : Design
        The mechanism (mm, rad).
    pose : Pose
        From :meth:`Pose.at` or :meth:`Pose.configuration` (any assembly branch).
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure when None.
    labels, title : bool, optional
        As for :func:`draw_pose`.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.

    Examples
    --------
    >>> import math
    >>> import planar2t as p2t
    >>> from planar2t.pose_drawing import Pose, draw_configuration
    >>> d = p2t.Design.paper()
    >>> ax = draw_configuration(d, Pose.configuration(d, 110.0, 1.0, math.pi - 1.0))
    >>> ax.get_title()
    '2-PPa at P = (110, 84.1471) mm: constraints not checked'
    """
    if ax is None:
        ax = new_figure((8.0, 4.8)).add_subplot()
    x_P, y_P = pose.x_P, pose.y_P
    d = design
    bad = set(pose.violated)
    D = d.rod_diameter
    pin = max(D * 0.45, 1.2)

    # Base: the rail from O to L1, hatched below, both stroke ranges under it, L1 dimensioned.
    ax.add_patch(Rectangle((0.0, -SLIDER_HEIGHT - 3.0), d.L1, 3.0, facecolor="0.85",
                           edgecolor="0.4", hatch="////", lw=0.8, zorder=1))
    for k, (rng, name) in enumerate(((d.x_A5_range, "stroke_A"), (d.x_B5_range, "stroke_B"))):
        yb = -SLIDER_HEIGHT - 6.0 - 4.0 * k
        colour = VIOLATION if name in bad else LIMB_COLOURS[k]
        ax.plot(rng, [yb, yb], color=colour, lw=2.5, solid_capstyle="butt", zorder=2)
        for end in rng:
            ax.plot([end] * 2, [yb - 1.2, yb + 1.2], color=colour, lw=1)
        if labels:
            ax.annotate(f"x_{'AB'[k]}5 ∈ [{rng[0]:g}, {rng[1]:g}]", (rng[1], yb),
                        textcoords="offset points", xytext=(4, 0), fontsize=7, va="center",
                        color=colour)
    if labels:
        yd = -SLIDER_HEIGHT - 18.0
        ax.annotate("", (0.0, yd), (d.L1, yd), arrowprops={"arrowstyle": "<->", "lw": 0.8})
        ax.text(d.L1 / 2, yd - 1.0, f"L1 = {d.L1:g} mm (rail; O at its left end)", ha="center",
                va="top", fontsize=7)
    if pose.rods is None:
        ax.plot([x_P], [y_P], "x", color=VIOLATION, ms=12, mew=2.5, zorder=6)
        for k, L in enumerate((d.L2, d.L4)):
            ax.axhline(L, color=LIMB_COLOURS[k], ls=":", lw=1)
        ax.text(0.02, 0.6, f"P = ({x_P:g}, {y_P:g}) mm cannot be assembled: "
                + ", ".join(pose.violated) + f"\n(|y_P| > L2 = {d.L2:g} or L4 = {d.L4:g} mm)",
                transform=ax.transAxes, va="top", fontsize=9, color=VIOLATION)
    else:
        _draw_limbs(ax, d, pose, bad, pin, labels)

    top = max(y_P, d.L2, d.L4) + PLATFORM_HEIGHT + 8.0
    if pose.rods is not None:
        xs = pose.rods[..., 0]
        ax.set_xlim(min(-12.0, float(xs.min()) - 8.0), max(d.L1 + 40.0, float(xs.max()) + 8.0))
    else:
        ax.set_xlim(-12.0, d.L1 + 40.0)
    ax.set_ylim(-SLIDER_HEIGHT - 26.0, top)
    ax.set_aspect("equal")
    ax.set_xlabel("X (mm, model frame)")
    ax.set_ylabel("Y (mm, model frame)")
    if title:
        state = ("constraints not checked" if not pose.checked else "in the workspace"
                 if pose.reason == 0 else "fails " + ", ".join(pose.violated))
        ax.set_title(f"2-PPa at P = ({x_P:g}, {y_P:g}) mm: {state}", fontsize=10,
                     color="black" if pose.reason == 0 else VIOLATION)
    return ax


def _draw_limbs(ax: Axes, d: Design, pose: Pose, bad: set[str], pin: float,
                labels: bool) -> None:
    assert pose.rods is not None
    D = d.rod_diameter
    slider_bad = {"base_collision", "order"}
    # Interference: the closest pair of rods in red, their distance measured.
    hit = closest_rods(pose.rods)[3] if "interference" in bad else (-1, -1)
    for k, (x5, half, name) in enumerate(((pose.x_A5, d.L3, "A"), (pose.x_B5, d.L5, "B"))):
        colour = LIMB_COLOURS[k]
        red = f"stroke_{name}" in bad or bool(slider_bad & bad)
        # The slider block on the rail and its bar A1A3 / B1B3 at y = 0.
        ax.add_patch(Rectangle((x5 - half, -SLIDER_HEIGHT), 2 * half, SLIDER_HEIGHT,
                               facecolor="white", edgecolor=VIOLATION if red else "black",
                               lw=2.0 if red else 1.0, zorder=3))
        rods = pose.rods[k]
        for j in range(3):
            capsule(ax, rods[j][0], rods[j][1], D, VIOLATION if j == hit[k] else colour,
                     z=3.5 if j == 2 else 2.0)
        for j in range(2):
            for e in range(2):
                _pin(ax, rods[j][e], pin)
        if labels:
            _label(ax, rods[0][0], f"{name}1", -6, -8)
            _label(ax, rods[1][0], f"{name}3", 6, -8)
            dy = 12 if k == 0 else 22
            _label(ax, rods[0][1], f"{name}2", -8, dy)
            _label(ax, rods[1][1], f"{name}4", 8, dy)
            ax.text(x5, -SLIDER_HEIGHT / 2, f"{name}5 = {x5:.2f}", ha="center", va="center",
                    fontsize=7, zorder=6, color=VIOLATION if red else colour)
    # The angles θ1 (of A3A4) and θ2 (of B3B4) from +X, with their allowed ranges.
    _angle_arc(ax, pose.rods[0][1][0], pose.theta1, d.theta1_range, "θ1", "theta1" in bad,
               LIMB_COLOURS[0], -10)
    _angle_arc(ax, pose.rods[1][1][0], pose.theta2, d.theta2_range, "θ2", "theta2" in bad,
               LIMB_COLOURS[1], 6)
    # The platform: a plate over both top bars, P marked.
    left = float(min(pose.rods[0][2][0][0], pose.rods[1][2][0][0]))
    right = float(max(pose.rods[0][2][1][0], pose.rods[1][2][1][0]))
    y = pose.y_P
    ax.add_patch(Rectangle((left, y + D / 2), right - left, PLATFORM_HEIGHT,
                           facecolor=PLATFORM_COLOUR, alpha=0.55, edgecolor=PLATFORM_COLOUR,
                           zorder=4))
    ax.plot([pose.x_P], [y], "o", color=VIOLATION if "order" in bad else "black", ms=5,
            zorder=7)
    if labels:
        _label(ax, (pose.x_P, y + PLATFORM_HEIGHT + D / 2), f"P ({pose.x_P:.2f}, {y:.2f})", 0, 8)
    if "interference" in bad and math.isfinite(pose.clearance):
        _mark_closest_rods(ax, pose, D)
    if bad:
        ax.text(0.01, 0.98, "violated: " + ", ".join(sorted(bad)), transform=ax.transAxes,
                va="top", fontsize=8, color=VIOLATION, zorder=8)
    if not labels:
        return
    planes = "one plane" if d.limbs_coplanar() else f"planes {d.limb_planes[0]} and " \
        f"{d.limb_planes[1]}"
    ax.text(0.01, 0.92 if bad else 0.98, f"limb A (blue), limb B (orange): {planes}; "
            f"rods Ø{D:g} mm", transform=ax.transAxes, va="top", fontsize=7, color="0.3")


#: Rod pairs (limb A rod, limb B rod) in the order ties are resolved: the inner rods A3A4 and
#: B1B2 first (where limbs in one plane meet first), the two top bars never (both are platform).
ROD_PAIRS = ((1, 0), (0, 0), (1, 1), (0, 1), (2, 0), (2, 1), (0, 2), (1, 2))


def closest_rods(rods: FloatArray) -> tuple[float, FloatArray, FloatArray, tuple[int, int]]:
    """The closest pair of a limb-A rod and a limb-B rod (eq. 21): the axis distance (mm), the
    closest points on each and the pair's indices into ``rods[0]``, ``rods[1]``.

    Parameters
    ----------
    rods : ndarray, shape (2, 3, 2, 2)
        Limb, rod, end, xy (mm), as :func:`parallelogram_rods` gives them.

    Returns
    -------
    distance : float
        The smallest axis distance (mm); ties go in the order of :data:`ROD_PAIRS`.
    p, q : ndarray, shape (2,)
        The closest points on the limb-A and limb-B rod (mm).
    pair : tuple of two int
        The rods' indices.

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t.pose_drawing import closest_rods
    >>> a = [[[0, 0], [0, 10]], [[10, 0], [10, 10]], [[0, 10], [10, 10]]]
    >>> b = [[[13, 0], [13, 10]], [[20, 0], [20, 10]], [[13, 10], [20, 10]]]
    >>> d, p, q, pair = closest_rods(np.array([a, b], dtype=float))
    >>> d, pair
    (3.0, (1, 0))
    """
    best: tuple[float, FloatArray, FloatArray, tuple[int, int]] = (
        math.inf, np.zeros(2), np.zeros(2), (-1, -1))
    for i, j in ROD_PAIRS:
        d, p, q = segment_closest(rods[0][i], rods[1][j])
        if d < best[0]:
            best = (d, p, q, (i, j))
    return best


def segment_closest(a: Any, b: Any) -> tuple[float, FloatArray, FloatArray]:
    """Closest points of segments a = (a0, a1) and b = (b0, b1) in the plane (mm): the minimum
    over the four end-to-segment distances, or 0 at a crossing.

    Parameters
    ----------
    a, b : pair of points
        The segments' ends (mm).

    Returns
    -------
    distance : float
        Their distance (mm).
    p, q : ndarray, shape (2,)
        The closest points on ``a`` and ``b``.

    Examples
    --------
    >>> from planar2t.pose_drawing import segment_closest
    >>> d, p, q = segment_closest([(0, 0), (10, 0)], [(5, 3), (5, 10)])
    >>> d, p.tolist(), q.tolist()
    (3.0, [5.0, 0.0], [5.0, 3.0])
    >>> segment_closest([(0, 0), (10, 10)], [(0, 10), (10, 0)])[0]  # crossing
    0.0
    """
    a0, a1 = np.asarray(a[0], float), np.asarray(a[1], float)
    b0, b1 = np.asarray(b[0], float), np.asarray(b[1], float)

    def cross(u: FloatArray, v: FloatArray) -> float:
        return float(u[0] * v[1] - u[1] * v[0])

    r, s = a1 - a0, b1 - b0
    den = cross(r, s)
    if den != 0.0:
        t, u = cross(b0 - a0, s) / den, cross(b0 - a0, r) / den
        if 0.0 <= t <= 1.0 and 0.0 <= u <= 1.0:
            p = a0 + t * r
            return 0.0, p, p

    def onto(p: FloatArray, q0: FloatArray, q1: FloatArray) -> FloatArray:
        v = q1 - q0
        n = float(v @ v)
        t = 0.0 if n == 0.0 else min(1.0, max(0.0, float((p - q0) @ v) / n))
        return np.asarray(q0 + t * v)

    cands = [(a0, onto(a0, b0, b1)), (a1, onto(a1, b0, b1)), (onto(b0, a0, a1), b0),
             (onto(b1, a0, a1), b1)]
    p, q = min(cands, key=lambda c: float(np.hypot(*(c[0] - c[1]))))
    return float(np.hypot(*(p - q))), p, q


def _mark_closest_rods(ax: Axes, pose: Pose, diameter: float) -> None:
    assert pose.rods is not None
    dist, p, q, _ = closest_rods(pose.rods)
    ax.plot([p[0], q[0]], [p[1], q[1]], color=VIOLATION, lw=1.2, zorder=8)
    ax.plot([p[0], q[0]], [p[1], q[1]], "o", color=VIOLATION, ms=3, zorder=8)
    _label(ax, p,
           f"rod axes {dist:.2f} mm apart (< Ø{diameter:g} mm)", 70, 0, color=VIOLATION,
           bbox={"facecolor": "white", "edgecolor": VIOLATION, "lw": 0.6, "pad": 1.5})


@dataclass(frozen=True)
class PoseValues(OldDict):
    """The numbers shown beside a pose's drawing (:func:`pose_values`), by the keys of
    :mod:`planar2t.names`. The indices are None where a limb cannot reach.

    Parameters
    ----------
    x_P, y_P : float
        The platform point (mm).
    x_A5, x_B5 : float
        The sliders (mm); NaN where a limb cannot reach.
    theta1, theta2 : float
        The rod angles (rad; eq. 13); NaN where a limb cannot reach. The drawing labels them in
        degrees.
    LCI, LECI : float or None
        The local conditioning index (eq. 23) and error-coupling index (eq. 31).
    kind : str or None
        The singularity class, as :attr:`planar2t.Singularity.kind` names it.
    margin : float or None
        The singularity margin (Sec. IV-A), 0 at a singularity, up to 1.
    violated : tuple of str
        The constraints of Sec. IV-B the pose fails (:func:`planar2t.reason_names`).

    Examples
    --------
    >>> import planar2t as p2t
    >>> v = pose_values(p2t.Design.paper(), 110.0, 90.0)
    >>> round(v.theta1, 6), v.kind, v.to_dict()["violated"]
    (1.11977, 'none', [])
    """

    x_P: float
    y_P: float
    x_A5: float
    x_B5: float
    theta1: float
    theta2: float
    LCI: float | None
    LECI: float | None
    kind: str | None
    margin: float | None
    violated: tuple[str, ...]

    _OLD_CALL = "pose_values()"
    #: 0.1 gave the angles in degrees and called the class "singularity".
    _OLD_KEYS = {"theta1_deg": ("theta1", math.degrees), "theta2_deg": ("theta2", math.degrees),
                 "singularity": ("kind", None)}


def pose_values(design: Design, x_P: float, y_P: float) -> PoseValues:
    """The pose's numbers shown beside the drawing: joints (mm), angles (rad), LCI (eq. 23),
    LECI (eq. 31), singularity class and margin, the constraints violated. Indices are None
    where a limb cannot reach.

    Parameters
    ----------
    design : Design
        The mechanism (mm, rad).
    x_P, y_P : float
        The platform point (mm).

    Returns
    -------
    PoseValues
        ``x_P``, ``y_P``, ``x_A5``, ``x_B5`` (mm), ``theta1``, ``theta2`` (rad), ``LCI``,
        ``LECI``, ``kind``, ``margin`` and ``violated``.

    Raises
    ------
    ValueError
        ``x_P`` or ``y_P`` not a finite number.

    Examples
    --------
    >>> import planar2t as p2t
    >>> from planar2t.pose_drawing import pose_values
    >>> v = pose_values(p2t.Design.paper(), 110.0, 90.0)
    >>> round(v.theta1, 4), round(v.LCI, 4), v.kind, v.violated
    (1.1198, 2.5491, 'none', ())
    """
    pose = Pose.at(design, x_P, y_P)
    if pose.rods is None:  # a limb cannot reach: no Jacobian, no index
        LCI = LECI = margin = None
        kind = None
    else:
        s = singularity(design, x_P, y_P)
        LCI, LECI = lci(design, x_P, y_P), error_indices(design, x_P, y_P).LECI
        kind, margin = s.kind, s.margin
    return PoseValues(x_P, y_P, pose.x_A5, pose.x_B5, pose.theta1, pose.theta2, LCI, LECI, kind,
                      margin, pose.violated)


def draw_indices(design: Design, x_P: float, y_P: float, ax: Axes, *,
                 step: float = 1.0) -> None:
    """The workspace outline (grid search, ``step`` mm) with the pose marked, and the pose's
    local indices as a small table under it.

    Parameters
    ----------
    design : Design
        The mechanism (mm, rad).
    x_P, y_P : float
        The platform point (mm).
    ax : matplotlib.axes.Axes
        Where to draw.
    step : float, optional
        Grid step of the workspace search (mm).

    Returns
    -------
    None
        Drawn into ``ax``.

    Examples
    --------
    >>> import planar2t as p2t
    >>> from matplotlib.figure import Figure
    >>> from planar2t.pose_drawing import draw_indices
    >>> ax = Figure().add_subplot()
    >>> draw_indices(p2t.Design.paper(), 110.0, 90.0, ax, step=5.0)
    >>> "LCI = 2.5491" in ax.texts[0].get_text()
    True
    """
    from .workspace import design_grid, workspace

    w = workspace(design, design_grid(design, step=step), indices=False)
    ax.contourf(w.x, w.y, w.mask.astype(float), levels=[0.5, 1.5], colors=["#c7e9c0"])
    ax.contour(w.x, w.y, w.mask.astype(float), levels=[0.5], colors=[PLATFORM_COLOUR],
               linewidths=1.0)
    v = pose_values(design, x_P, y_P)
    ax.plot([x_P], [y_P], "o" if not v.violated else "x",
            color="black" if not v.violated else VIOLATION, ms=7, mew=2)
    ax.set_aspect("equal")
    pts = w.points()
    xs = np.append(pts[:, 0], x_P) if pts.size else np.array([0.0, design.L1, x_P])
    ys = np.append(pts[:, 1], y_P) if pts.size else np.array([0.0, min(design.L2, design.L4), y_P])
    ax.set_xlim(xs.min() - 8.0, xs.max() + 8.0)
    ax.set_ylim(ys.min() - 8.0, ys.max() + 8.0)
    if not pts.size:
        ax.text(0.5, 0.5, "the design has no workspace", transform=ax.transAxes, ha="center",
                color=VIOLATION)
    ax.set_xlabel("x_P (mm, model frame)")
    ax.set_ylabel("y_P (mm, model frame)")
    ax.set_title(f"workspace ({step:g} mm grid) and the pose", fontsize=9)

    def num(value: float | None, digits: int) -> str:
        return "–" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"

    # Degrees only here, in the text meant for reading; the values are in rad.
    lines = [f"x_A5 = {num(v.x_A5, 3)} mm, x_B5 = {num(v.x_B5, 3)} mm",
             f"θ1 = {num(math.degrees(v.theta1), 2)}°, θ2 = {num(math.degrees(v.theta2), 2)}°",
             f"LCI = {num(v.LCI, 4)}, LECI = {num(v.LECI, 4)}",
             f"singularity margin = {num(v.margin, 4)} ({v.kind or '–'})",
             "in the workspace" if not v.violated else "fails " + ", ".join(v.violated)]
    # Below the axis label whatever the panel's height: offset in points from the axes' foot.
    ax.annotate("\n".join(lines), (0.0, 0.0), xycoords="axes fraction", xytext=(0, -34),
                textcoords="offset points", va="top", fontsize=8, family="monospace",
                color="black" if not v.violated else VIOLATION)


def pose_figure(design: Design, x_P: float, y_P: float, *, beside: bool = True,
                step: float = 1.0) -> Figure:
    """:func:`draw_pose` on the left and, with ``beside``, :func:`draw_indices` on the right.

    Parameters
    ----------
    design : Design
        The mechanism (mm, rad).
    x_P, y_P : float
        The platform point (mm).
    beside : bool, optional
        Add the workspace and indices panel.
    step : float, optional
        Its grid step (mm).

    Returns
    -------
    matplotlib.figure.Figure
        One or two panels, drawn without pyplot.

    Examples
    --------
    >>> import planar2t as p2t
    >>> from planar2t.pose_drawing import pose_figure
    >>> len(pose_figure(p2t.Design.paper(), 110.0, 90.0, step=5.0).axes)
    2
    """
    fig = new_figure((12.0, 5.0) if beside else (8.0, 4.8))
    if beside:
        ax0, ax1 = fig.subplots(1, 2, width_ratios=[2.0, 1.0])
        draw_pose(design, x_P, y_P, ax0)
        draw_indices(design, x_P, y_P, ax1, step=step)
    else:
        draw_pose(design, x_P, y_P, fig.add_subplot())
    return fig


def draw_joints(design: Design, x_A5: float, x_B5: float, ax: Axes | None = None, *,
                mode: str = "up", **kw: Any) -> Axes:
    """:func:`draw_pose` at the forward kinematics (eqs. 17–18) of sliders x_A5, x_B5 (mm).

    Parameters
    ----------
    design : Design
        The mechanism (mm, rad).
    x_A5, x_B5 : float
        The sliders (mm).
    ax : matplotlib.axes.Axes, optional
        Where to draw.
    mode : {"up", "down"}, optional
        The assembly mode.
    **kw
        Passed to :func:`draw_pose` (``labels``, ``title``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.

    Raises
    ------
    planar2t.UnreachableError
        The limbs cannot be assembled at these sliders.

    Examples
    --------
    >>> import planar2t as p2t
    >>> from planar2t.pose_drawing import draw_joints
    >>> q = p2t.ik(p2t.Design.paper(), 110.0, 90.0)
    >>> draw_joints(p2t.Design.paper(), q.x_A5, q.x_B5).get_title()
    '2-PPa at P = (110, 90) mm: in the workspace'
    """
    p = fk(design, x_A5, x_B5, mode="down" if mode == "down" else "up", check_limits=False)
    return draw_pose(design, p.x_P, p.y_P, ax, **kw)
