"""``planar2t compare [--topologies fig3|all] [--step MM] [--optimise] --out DIR``: the
synthesized mechanisms dimensioned by :func:`planar2t.family.dimension`, analysed by the general
engine and ranked; with ``--optimise``, each topology's Pareto front (:mod:`planar2t.optimise`).

DIR receives ``compare.md`` (the table and the ranking), ``compare.csv``, ``compare.json``,
``family_workspaces.png``, ``family_indices.png`` and ``mechanisms/NAME.toml`` (each dimensioned
mechanism, loadable with :func:`planar2t.load_mechanism` to change and re-analyse; those given
with ``--mechanism`` as ``userK-NAME.toml``); with
``--optimise`` also ``fronts.json``, ``fronts.png`` and ``optimise-cache.jsonl`` (every
evaluation: running the same command again resumes an interrupted optimisation). Files are
written beside and renamed, so an interruption never leaves half a file. Exit status: 0, 2 on
bad input or a file of DIR that cannot be written (the line names it), 130 on Ctrl-C, 143 on
SIGTERM, 129 on SIGHUP (:func:`planar2t.cli.main` answers the signals).
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ._core import Design, Grid
from ._failure import fail
from ._json import dumps
from ._output import OutputError, writing
from .design import load_design
from .family import TOPOLOGY_SETS, FamilyRow, Footprint, analyse, compare, topologies
from .mechanism import SINGULARITY_MARGIN, Mechanism, global_indices, load_mechanism, mechanism_to_toml
from .names import GLOBAL_ERROR_INDICES
from .names import label as quantity_label
from .plotting_family import INDEX_PANELS, fig_family_indices, fig_family_workspaces, row_value
from .workspace import design_grid

if TYPE_CHECKING:  # the optimiser is imported only when asked for (run_optimise)
    from .optimise import Verdict

#: The table's columns: (header, panel key or attribute, format).
COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("area mm²", "area_mm2", ".0f"),
    ("area/footprint", "area_per_footprint", ".3f"),
    ("sing.-free", "conditioned_fraction", ".3f"),
    ("mean LCI", "mean_LCI", ".3f"),
    *((quantity_label(k), k, ".3f") for k in ("GEC_Tx", "GEC_Ty", "GEP_Tx", "GEP_Ty", "GER_TxTy")),
    (quantity_label("smallest_margin"), "smallest_margin", ".3f"),
)


def row_index(row: FamilyRow, key: str) -> float:
    """One column of the table for a row (NaN for a mechanism without workspace)."""
    gi = row.indices
    if gi is None or gi.poses == 0:
        return math.nan
    if key == "area_mm2":
        return gi.area_mm2
    return row_value(row, key)


def format_cell(v: float, spec: str) -> str:
    """A table cell: ``spec`` formatting, an en dash for NaN."""
    return format(v, spec) if math.isfinite(v) else "–"


def ranking(rows: Sequence[FamilyRow]) -> list[tuple[str, str, float]]:
    """The best mechanism per index of :data:`INDEX_PANELS` (largest area and singularity-free
    fraction, smallest LCI and GEC): (index, mechanism, value)."""
    out = []
    for label, key in INDEX_PANELS:
        scored = [(row_value(r, key), r.name) for r in rows if math.isfinite(row_value(r, key))]
        if not scored:
            continue
        best = max(scored) if key in ("area_per_footprint", "conditioned_fraction") else min(scored)
        out.append((label, best[1], best[0]))
    return out


#: The criteria of :func:`dominance`: (panel key, True when larger is better).
CRITERIA: tuple[tuple[str, bool], ...] = (
    ("area_per_footprint", True),
    ("mean_LCI", False),
    ("GEC_Tx", False),
    ("GEC_Ty", False),
    ("conditioned_fraction", True),
)


def dominance(rows: Sequence[FamilyRow]) -> dict[str, list[str]]:
    """For each mechanism with a workspace, the mechanisms that dominate it on every index of
    :data:`CRITERIA` (at least as good on all, better on one): an empty list marks a mechanism
    no other beats outright, a choice that depends on what the task weighs."""
    scored = {}
    for r in rows:
        v = [row_value(r, k) if up else -row_value(r, k) for k, up in CRITERIA]
        if all(math.isfinite(x) for x in v):
            scored[r.name] = v
    return {
        n: [o for o, w in scored.items() if o != n and all(a >= b for a, b in zip(w, v)) and w != v]
        for n, v in scored.items()
    }


def markdown(
    rows: Sequence[FamilyRow], fp: Footprint, step: float, prototype: dict[str, Any], seconds: float
) -> str:
    """The comparison as Markdown: the table, the ranking, the notes and the prototype check."""
    head = "| mechanism | group | " + " | ".join(c[0] for c in COLUMNS) + " | note |"
    lines = [
        "# The synthesized family compared",
        "",
        f"Default dimensioning of one footprint (rail {fp.rail:g} mm, rods {fp.rod:g} mm, "
        f"bars 2 × {fp.half_bar:g} mm; `planar2t.family`), one {step:g} mm grid over "
        f"x_P ∈ [{-fp.rod:g}, {fp.rail + fp.rod:g}], y_P ∈ [0, {2 * fp.rod:g}] mm. Means over the "
        f"singularity-free workspace nodes (margin ≥ {SINGULARITY_MARGIN}); area per footprint = "
        f"area / ({fp.rail:g} × {fp.rod:g} mm²); uniform error sources (every length of the "
        "description, one unit error each). Reference values computed by planar2t, not published.",
        "",
        head,
        "|" + "---|" * (len(COLUMNS) + 3),
    ]
    for r in rows:
        cells = [format_cell(row_index(r, key), spec) for _, key, spec in COLUMNS]
        lines.append(f"| {r.name} | {r.group} | " + " | ".join(cells) + f" | {r.note} |")
    lines += ["", "## Best per index", ""]
    lines += [f"- {label}: **{name}** ({v:.3f})" for label, name, v in ranking(rows)]
    dom = dominance(rows)
    free = [n for n, by in dom.items() if not by]
    lines += [
        "",
        "Not beaten outright by another on all five of area per footprint, mean LCI, GEC Tx, GEC Ty "
        f"and singularity-free fraction: {', '.join(free) or 'none'}.",
    ]
    lines += [f"- {n} is dominated by {', '.join(by)}." for n, by in dom.items() if by]
    lines += [
        "",
        "## The design through the general engine",
        "",
        "The 2-PPa of the design (the footprint's) as a `Mechanism` with the paper's seven error "
        f"sources: {prototype['poses']} poses, "
        + "; ".join(f"{quantity_label(k)} {prototype[k]:.4f}" for k in GLOBAL_ERROR_INDICES)
        + (
            " on the paper's grid (ERRATA); published, Sec. IV-D: 1.8565 / 0.8336 / 1.7093 and "
            "1.1585 / 0.5305 / 0.6606."
            if prototype["published"]
            else " on the design's grid (the paper publishes none for it)."
        ),
        "",
        f"Computed in {seconds:.1f} s.",
    ]
    return "\n".join(lines) + "\n"


def table_csv(rows: Sequence[FamilyRow]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["mechanism", "group", *(key for _, key, _ in COLUMNS), "note"])
    for r in rows:
        w.writerow([r.name, r.group, *(repr(row_index(r, key)) for _, key, _ in COLUMNS), r.note])
    return buf.getvalue()


def _write(path: Path, text: str) -> None:
    # Written beside and renamed, so that an interrupted run never leaves half a file.
    tmp = path.with_name(path.name + ".part")
    with writing(path):
        try:
            tmp.write_text(text, encoding="utf-8")
            tmp.replace(path)
        finally:
            tmp.unlink(missing_ok=True)


def _save(fig: Any, path: Path) -> None:
    with writing(path):
        fig.savefig(path, dpi=110)


def optimise_section(fronts: dict[str, Any], verdict: Verdict) -> str:
    """The optimisation's Markdown: the prototype against its own front, the best per objective."""
    p = verdict.prototype
    lines = [
        "",
        "## Dimensional optimisation (NSGA-II)",
        "",
        "Objectives on a 5 mm grid: singularity-free area (max), its mean LCI (min), max(GEC Tx, GEC Ty) "
        "(min); variables: both rods in [60, 140] mm, the bars' half length in [10, 35] mm, slider "
        "guides' inclination in [30°, 80°]; the rail fixed at the footprint's.",
        "",
        f"- The design's 2-PPa (its rods and bars): area {p.area_mm2:.0f} mm², mean LCI "
        f"{p.mean_LCI:.3f}, worst GEC {p.GEC_max:.3f}.",
    ]
    if verdict.front_size is not None:
        lines.append(
            f"- {verdict.dominated_by} of the {verdict.front_size} members of its own (PPa-PPa) front "
            "dominate it."
        )
        if verdict.best_dominating is not None:
            b = verdict.best_dominating
            lines.append(
                f"- The largest of them: rods {b['rod_A']:.1f} / {b['rod_B']:.1f} mm, bar half length "
                f"{b['half_bar']:.1f} mm: area {b['area_mm2']:.0f} mm², mean LCI {b['mean_LCI']:.3f}, "
                f"worst GEC {b['GEC_max']:.3f}."
            )
    for k, v in verdict.best_per_objective.items():
        lines.append(f"- Best {k} over all fronts: **{v.topology}** ({v.value:.3f}).")
    lines += ["", "| topology | front size | evaluations | best area | best mean LCI | best worst GEC |"]
    lines.append("|---|---|---|---|---|---|")
    for name, fr in fronts.items():
        if len(fr.F):
            lines.append(
                f"| {name} | {len(fr.F)} | {fr.evaluations} | {fr.F[:, 0].max():.0f} | "
                f"{fr.F[:, 1].min():.3f} | {fr.F[:, 2].min():.3f} |"
            )
        else:
            lines.append(f"| {name} | 0 | {fr.evaluations} | – | – | – |")
    return "\n".join(lines) + "\n"


def run_optimise(
    out: Path,
    names: Sequence[str],
    population: int,
    generations: int,
    executor: str,
    workers: int | None,
    footprint: Footprint,
) -> tuple[str, Verdict]:
    """The fronts of the topologies into ``out``: (Markdown section, verdict)."""
    from .exploration_cli import executor_from_config
    from .optimise import optimise, prototype_point, verdict
    from .plotting_family import fig_fronts

    fronts = {}
    with executor_from_config({"kind": executor, "workers": workers}) as ex:
        for name in names:
            fronts[name] = optimise(
                name,
                population=population,
                generations=generations,
                executor=ex,
                cache_file=out / "optimise-cache.jsonl",
                footprint=footprint,
            )
    proto = prototype_point(footprint=footprint)
    v = verdict(fronts, proto)
    _write(out / "fronts.json", dumps({"fronts": {n: f.rows() for n, f in fronts.items()}, "verdict": v}))
    _save(fig_fronts(fronts, proto.to_dict()), out / "fronts.png")
    return optimise_section(fronts, v), v


def run_compare(
    out: str | Path,
    which: str = "fig3",
    step: float = 1.0,
    *,
    design: Design | None = None,
    mechanisms: Sequence[Mechanism] = (),
    optimise: bool = False,
    population: int = 32,
    generations: int = 20,
    executor: str = "inprocess",
    workers: int | None = None,
) -> tuple[list[FamilyRow], dict[str, Any]]:
    """Runs the comparison (and with ``optimise`` the fronts) into ``out``; returns the rows and
    the summary (plain data, as ``compare.json`` holds it). ``design`` (default: the prototype)
    sets the footprint (rail L1, rods L2 and L4, bars 2·L3); ``mechanisms`` are the user's own,
    tabled beside the family (group ``user``)."""
    if not (isinstance(step, (int, float)) and math.isfinite(step) and 0.1 <= step <= 20):
        raise ValueError(f"step = {step!r}: must be a number of mm in [0.1, 20]")
    d0 = design if design is not None else Design.paper()
    fp = Footprint.from_design(d0)
    t0 = time.perf_counter()
    rows = compare(topologies(which), fp, step) + [analyse(m, "user", fp, step) for m in mechanisms]
    proto_grid = Grid.paper() if d0 == Design.paper() else design_grid(d0)
    proto = global_indices(Mechanism.from_design(d0), proto_grid).to_dict()
    proto["published"] = d0 == Design.paper()
    d = Path(out)
    with writing(d / "mechanisms"):
        (d / "mechanisms").mkdir(parents=True, exist_ok=True)
    extra, verdict = "", None
    if optimise:
        names = [r.name for r in rows if r.indices is not None and r.indices.conditioned > 0]
        extra, verdict = run_optimise(d, names, population, generations, executor, workers, fp)
    seconds = time.perf_counter() - t0
    _write(d / "compare.md", markdown(rows, fp, step, proto, seconds) + extra)
    _write(d / "compare.csv", table_csv(rows))
    summary = {
        "out": str(d),
        "topologies": which,
        "step_mm": step,
        "rows": [r.to_dict() for r in rows],
        "ranking": [{"index": a, "mechanism": b, "value": v} for a, b, v in ranking(rows)],
        "dominated_by": dominance(rows),
        "design_paper_sources": proto,
        "optimisation": verdict.to_dict() if verdict is not None else None,
        "seconds": seconds,
    }
    _write(d / "compare.json", dumps(summary))
    users = 0
    for r in rows:
        if r.mechanism is None:
            continue
        # A user's mechanism may share a family member's name: numbered, it never overwrites one.
        users += r.group == "user"
        stem = f"user{users}-{r.name}" if r.group == "user" else r.name
        _write(d / "mechanisms" / f"{stem}.toml", mechanism_to_toml(r.mechanism))
    _save(fig_family_workspaces([r for r in rows if r.group in ("fig3", "user")] or rows[:6], fp),
          d / "family_workspaces.png")
    _save(fig_family_indices(rows), d / "family_indices.png")
    return rows, summary


def cmd_compare(args: argparse.Namespace) -> int:
    try:
        design = load_design(args.design) if args.design is not None else None
        mechanisms = [load_mechanism(f) for f in args.mechanism or []]
        _, s = run_compare(
            args.out,
            args.topologies,
            args.step,
            design=design,
            mechanisms=mechanisms,
            optimise=args.optimise,
            population=args.population,
            generations=args.generations,
            executor=args.executor,
            workers=args.workers,
        )
    except OSError as e:  # an OutputError names its file; others are of the folder
        return fail(args.json, "bad_input", str(e) if isinstance(e, OutputError) else
                    f"cannot write {args.out!r}: {e.strerror or e}")
    if args.json:
        print(dumps({k: v for k, v in s.items() if k != "rows"}))
        return 0
    print(
        f"compared {len(s['rows'])} mechanisms in {s['seconds']:.1f} s; "
        f"table in {Path(args.out) / 'compare.md'}"
    )
    for r in s["ranking"]:
        print(f"  best {r['index']}: {r['mechanism']} ({r['value']:.3f})")
    v = s["optimisation"]
    if v is not None and "front_size" in v:
        print(f"  the prototype is dominated by {v['dominated_by']} of its {v['front_size']} front members")
    return 0


def add_compare_command(sub: Any) -> None:
    """Adds ``compare`` to the CLI's subcommands."""
    p = sub.add_parser("compare", help="dimension, analyse and rank the synthesized mechanisms")
    p.add_argument(
        "--topologies", choices=TOPOLOGY_SETS, default="fig3", help="fig3 (six, default) or all (70)"
    )
    p.add_argument("--step", type=float, default=1.0, help="grid step (mm, default 1, the paper's)")
    p.add_argument("--out", default="compare", metavar="DIR", help="output folder (default ./compare)")
    p.add_argument(
        "--design",
        metavar="FILE.toml",
        help="the footprint: rail L1, rods L2 and L4, bars 2*L3 (default: the paper's prototype)",
    )
    p.add_argument(
        "--mechanism",
        action="append",
        metavar="FILE.toml",
        help="a mechanism of your own to table beside the family (repeatable)",
    )
    p.add_argument("--optimise", action="store_true", help="also each topology's Pareto front (NSGA-II)")
    p.add_argument("--population", type=int, default=32, help="NSGA-II population (default 32)")
    p.add_argument("--generations", type=int, default=20, help="NSGA-II generations (default 20)")
    p.add_argument(
        "--executor",
        choices=["inprocess", "processes", "dask"],
        default="inprocess",
        help="where the optimiser's evaluations run (default inprocess)",
    )
    p.add_argument("--workers", type=int, default=None, help="workers of the processes or dask executor")
    p.add_argument("--json", action="store_true", help="machine-readable summary")
    p.set_defaults(func=cmd_compare)
