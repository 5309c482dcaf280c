"""The ``planar2t synthesis`` subcommand: tables of limbs and mechanisms, the comparison with the
paper's printed tables, and schematic drawings.

Wire it into the main parser with::

    sub = parser.add_subparsers(dest="command")
    add_synthesis_command(sub)
    ...
    if args.command == "synthesis":
        return run(args)

Examples::

    planar2t synthesis                       # 2T, joints P, R, Pa, up to 3 per limb, text tables
    planar2t synthesis --markdown            # the same as Markdown, with the paper comparison
    planar2t synthesis --json > mech.json    # one object per mechanism
    planar2t synthesis --pattern Tx,Ty,Rz --alphabet R,P
    planar2t synthesis --draw figures/       # Figs. 2-6 and Tables 1, 2 as PNG sheets
"""

from __future__ import annotations

import argparse
import sys
from typing import Any, TextIO

from .._failure import fail
from .enumeration import synthesize
from .paper import compare_with_paper
from .tables import report, to_csv, to_json


def add_synthesis_command(subparsers: Any) -> argparse.ArgumentParser:
    """Registers ``synthesis`` on an argparse subparsers object; returns its parser (whose
    ``func`` default is :func:`run`)."""
    p = subparsers.add_parser(
        "synthesis",
        help="type synthesis by screw theory: limbs and mechanisms (Sec. II)",
        description="Enumerate limbs and parallel mechanisms for a platform motion pattern by "
        "screw theory (Sec. II of Zou et al.): platform twist, DOF and loop mobility of each, and "
        "a comparison with the paper's printed tables.",
    )
    p.add_argument("--pattern", default="Tx,Ty",
                   help="platform motions, comma-separated from Tx,Ty,Tz,Rx,Ry,Rz (default Tx,Ty)")
    p.add_argument("--alphabet", default="P,R,Pa",
                   help="joint types, comma-separated from P,R,Pa (default P,R,Pa)")
    p.add_argument("--max-joints", type=int, default=3, help="joints per limb, at most (default 3)")
    p.add_argument("--min-joints", type=int, default=None,
                   help="joints per limb, at least (default: the pattern's DOF)")
    p.add_argument("--limbs", type=int, default=2, help="limbs per mechanism (default 2)")
    p.add_argument("--seed", type=int, default=0, help="seed of the generic configurations (default 0)")
    p.add_argument("--samples", type=int, default=3, help="generic configurations per check (default 3)")
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true", help="JSON: one object per mechanism")
    fmt.add_argument("--csv", action="store_true", help="CSV: one row per mechanism")
    fmt.add_argument("--markdown", action="store_true", help="Markdown report")
    p.add_argument("--draw", metavar="DIR", default=None,
                   help="also write schematic PNG sheets (Figs. 2-6, Tables 1-2) into DIR")
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace, out: TextIO | None = None) -> int:
    """Runs the subcommand: 0 on success, 2 on a bad argument (message on stderr)."""
    stream = out if out is not None else sys.stdout
    try:
        s = synthesize(
            pattern=args.pattern,
            alphabet=args.alphabet,
            max_joints=args.max_joints,
            min_joints=args.min_joints,
            n_limbs=args.limbs,
            seed=args.seed,
            samples=args.samples,
        )
    except ValueError as e:
        return fail(args.json, "bad_input", f"synthesis: {e}")
    if args.json:
        stream.write(to_json(s))
    elif args.csv:
        stream.write(to_csv(s))
    else:
        paper_setting = s.pattern.labels == ("Tx", "Ty") and s.n_limbs == 2
        comparison = compare_with_paper(s) if paper_setting else None
        stream.write(report(s, "markdown" if args.markdown else "text", comparison))
    if args.draw:
        from .drawing import draw_sheets

        for path in draw_sheets(s, args.draw):
            print(f"wrote {path}", file=sys.stderr)
    return 0
