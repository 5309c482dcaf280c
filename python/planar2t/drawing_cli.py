"""``planar2t draw X Y --out FILE``: the 2-PPa drawn at a pose (or, with ``--joints``, at the
forward kinematics of two slider positions), the workspace and the pose's indices beside it.

A pose outside the workspace is drawn with its violated constraints in red and listed (exit 0);
sliders that cannot be assembled exit 3; a bad number, or a file that cannot be written (checked
before drawing, the line names it), exits 2.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from ._mpl import FIGURE_FORMATS, figure_format
from ._output import check_writable, writing

#: The resolutions a PNG is drawn at: beyond 1200 dpi the figure's pixels take gigabytes.
DPI = (10, 1200)


def cmd_draw(args: argparse.Namespace) -> int:
    from .cli import _design, emit
    from .kinematics import fk
    from .pose_drawing import pose_figure, pose_values

    if not DPI[0] <= args.dpi <= DPI[1]:
        raise ValueError(f"--dpi = {args.dpi}: must be in [{DPI[0]}, {DPI[1]}]")
    check_writable(args.out, "--out")  # refuse a bad name before drawing
    figure_format(args.out)
    d = _design(args)
    x, y = args.x, args.y
    if args.joints:
        p = fk(d, x, y, check_limits=False)
        x, y = p.x_P, p.y_P
    fig = pose_figure(d, x, y, beside=not args.alone)
    with writing(args.out):
        fig.savefig(args.out, dpi=args.dpi)
    # The keys of planar2t.names (theta1, theta2 in rad; kind), then the file written.
    v = {**pose_values(d, x, y).to_dict(), "file": str(args.out)}

    def num(key: str) -> str:
        return f"{v[key]:.6f}" if v[key] is not None and math.isfinite(v[key]) else "–"

    emit(args, v, [
        ("x_P, y_P (mm)", f"{x:.4f}, {y:.4f}"),
        ("x_A5, x_B5 (mm)", f"{num('x_A5')}, {num('x_B5')}"),
        ("LCI", num("LCI")), ("LECI", num("LECI")), ("singularity margin", num("margin")),
        ("status", "in the workspace" if not v["violated"] else "fails "
         + ", ".join(v["violated"])),
        ("written", args.out),
    ])
    return 0


def add_draw_command(subparsers: Any) -> None:
    """Registers ``draw`` on an argparse ``subparsers`` object."""
    p = subparsers.add_parser("draw", help="draw the robot at a pose X Y (mm, model frame)")
    p.add_argument("x", type=float, metavar="X", help="x_P (or x_A5 with --joints), mm")
    p.add_argument("y", type=float, metavar="Y", help="y_P (or x_B5 with --joints), mm")
    p.add_argument("--joints", action="store_true", help="X Y are the sliders x_A5, x_B5")
    p.add_argument("--out", required=True, metavar="FILE",
                   help=f"the figure ({', '.join('.' + f for f in FIGURE_FORMATS)})")
    p.add_argument("--alone", action="store_true", help="without the workspace panel")
    p.add_argument("--dpi", type=int, default=120,
                   help=f"resolution of a PNG, {DPI[0]} to {DPI[1]} (default 120)")
    p.add_argument("--design", metavar="FILE.toml", help="design file (default: the prototype)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=cmd_draw)
