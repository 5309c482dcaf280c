"""planar2t against its peers, like for like, in one process: each workload through planar2t,
NumPy and numba (benches/peers.py), checked for agreement, timed as the best of interleaved
rounds with a pause between calls (so that one runtime's spinning threads do not slow the
other), and printed as times and ratios beside the targets of issue 11. Every output array is
fresh memory from the OS in every runtime (``fresh_pages``), as a first call would see it.

Workloads, on the paper's prototype:

- ``ik_batch`` / ``fk_batch``: 10⁶ points, the same four outputs and reason codes; the limit is
  a parallel fill of the same output bytes on fresh NumPy pages (nothing computed), in one block
  of memory (the faster of the two ways measured).
- ``ik`` scalar from Python, against the same checked formula in plain Python ``math``.
- ``map``: ``workspace(fields=LCI, LECI, LEC_Tx, LEC_Ty)`` at step 0.05 mm (7.8 M nodes) against
  numba per node with the row constants hoisted; the limit is a parallel fill of the same bytes.
- ``nodes``: ``global_indices(path="nodes")`` against numba per node with the same hoisting.
- ``rows``: ``global_indices()`` at 10⁴–10⁶ rows against numba with the same row trick.
- the algorithmic gain, planar2t's rows path against its own nodes path, on its own line.

Run::

    python benches/compare.py --json benches/results/compare.json

numba is in the ``test`` extra; without it the numba rows are skipped. ``--threads N`` runs
rayon and numba on N threads (set before either starts).
"""

from __future__ import annotations

import argparse
import ctypes
import json
import math
import os
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import peers  # noqa: E402

import planar2t  # noqa: E402

#: The targets of issue 11: (workload, peer) → the least planar2t/peer speed ratio, or for a
#: limit the largest time ratio planar2t/limit.
TARGETS: dict[tuple[str, str], tuple[str, float]] = {
    ("ik_batch", "numpy"): ("speed", 4.0),
    ("ik_batch", "numba"): ("speed", 2.0),
    ("ik_batch", "limit"): ("within", 1.5),
    ("fk_batch", "numba"): ("speed", 2.0),
    ("fk_batch", "limit"): ("within", 1.5),
    ("ik scalar", "python"): ("speed", 1.0),
    ("map", "numba"): ("speed", 1.5),
    ("map", "limit"): ("within", 1.3),
    ("nodes", "numba"): ("speed", 1.5),
    ("rows", "numba"): ("speed", 2.0),
}

GLOBAL_KEYS = ("GEC_Tx", "GEC_Ty", "GEP_Tx", "GEP_Ty", "GER_TxTy", "GER_TyTx", "mean_LCI", "mean_LECI",
               "LCI_min", "LCI_max")


# ---------------------------------------------------------------------------------------------
# planar2t's side, in the peers' shapes


def planar2t_map(d: planar2t.Design, g: planar2t.Grid) -> dict[str, np.ndarray]:
    w = planar2t.workspace(d, g, fields=peers.MAP_FIELDS)
    return {"reason": w.reason, **{k: w.maps[k] for k in peers.MAP_FIELDS}}


def planar2t_global(d: planar2t.Design, g: planar2t.Grid, path: str = "rows") -> dict[str, float]:
    r = planar2t.global_indices(d, g, path=path)  # type: ignore[arg-type]
    return {
        "poses": r.poses,
        "GEC_Tx": r.GEC_Tx, "GEC_Ty": r.GEC_Ty, "GEP_Tx": r.GEP_Tx, "GEP_Ty": r.GEP_Ty,
        "GER_TxTy": r.GER_TxTy, "GER_TyTx": r.GER_TyTx,
        "mean_LCI": r.mean_LCI, "mean_LECI": r.mean_LECI,
        "LCI_min": r.LCI_range[0], "LCI_max": r.LCI_range[1],
    }


def grid(d: planar2t.Design, step: float, rows: int | None = None) -> planar2t.Grid:
    """x_P ∈ [0, L1], y_P ∈ [0, L2] at `step`; with `rows`, y_P's step makes that many rows (the
    x step is then the same)."""
    if rows is not None:
        step = d.L2 / (rows - 1)
    return planar2t.Grid((0.0, d.L1), (0.0, d.L2), step)


def bench_points(d: planar2t.Design, n: int, seed: int = 0) -> np.ndarray:
    """n points uniform over [0, L1] × [0, L2], about 5 % of them in the workspace."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(0.0, d.L1, n), rng.uniform(0.0, d.L2, n)])


# ---------------------------------------------------------------------------------------------
# Agreement


def columns_differ(a: tuple[np.ndarray, ...], b: tuple[np.ndarray, ...], rtol: float = 1e-13) -> list[str]:
    """What differs between two batch results: the reason codes exactly, the values to rtol."""
    if not np.array_equal(a[4], b[4]):
        return [f"reason differs at {int(np.count_nonzero(a[4] != b[4]))} points"]
    ok = a[4] == 0
    out = []
    for k in range(4):
        u, v = a[k][ok], b[k][ok]
        err = float(np.max(np.abs(u - v) / np.maximum(np.abs(v), 1.0))) if u.size else 0.0
        if not err <= rtol:
            out.append(f"column {k}: relative difference {err:.3g} > {rtol:g}")
        if not (np.isnan(a[k][~ok]).all() and np.isnan(b[k][~ok]).all()):
            out.append(f"column {k}: an infeasible point is not NaN")
    return out


def maps_differ(a: dict[str, np.ndarray], b: dict[str, np.ndarray], rtol: float = 1e-13) -> list[str]:
    """What differs between two maps: the reason codes exactly, the fields to rtol."""
    return columns_differ(
        tuple(a[k] for k in peers.MAP_FIELDS) + (a["reason"],),
        tuple(b[k] for k in peers.MAP_FIELDS) + (b["reason"],),
        rtol,
    )


def globals_differ(a: dict[str, float], b: dict[str, float], rtol: float = 1e-13) -> list[str]:
    """What differs between two reductions: the pose counts exactly, the figures to rtol."""
    out = [] if a["poses"] == b["poses"] else [f"poses {a['poses']} vs {b['poses']}"]
    out += [f"{k}: {a[k]!r} vs {b[k]!r}" for k in GLOBAL_KEYS if not abs(a[k] - b[k]) <= rtol * abs(b[k])]
    return out


# ---------------------------------------------------------------------------------------------
# Timing


def interleaved(fns: dict[str, Callable[[], Any]], rounds: int, pause: float = 0.05) -> dict[str, float]:
    """The best wall time of each function over `rounds` rounds, the functions interleaved in
    each round and separated by `pause` seconds."""
    best = dict.fromkeys(fns, math.inf)
    for _ in range(rounds):
        for name, f in fns.items():
            time.sleep(pause)
            t = time.perf_counter()
            out = f()
            best[name] = min(best[name], time.perf_counter() - t)
            del out
    return best


def machine() -> dict[str, Any]:
    cpu = platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            cpu = next((ln.split(":", 1)[1].strip() for ln in fh if ln.startswith("model name")), cpu)
    except OSError:
        pass
    info: dict[str, Any] = {
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "load_average": os.getloadavg(),
        "cpu": cpu,
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "planar2t": planar2t.__version__,
        "rayon_threads": os.environ.get("RAYON_NUM_THREADS", str(os.cpu_count())),
    }
    try:
        import numba

        try:
            layer = numba.threading_layer()  # the layer in use, once a parallel kernel has run
        except ValueError:
            layer = numba.config.THREADING_LAYER
        info.update(numba=numba.__version__, numba_threads=numba.get_num_threads(), numba_layer=layer)
    except ImportError:
        info["numba"] = None
    return info


# ---------------------------------------------------------------------------------------------
# The workloads


def run(points: int, map_step: float, rows: list[int], rounds: int, use_numba: bool = True) -> dict[str, Any]:
    d = planar2t.Design.paper()
    p = peers.params(d)
    nb = peers.build_numba() if use_numba else None
    results: dict[str, dict[str, float]] = {}
    agreement: dict[str, list[str]] = {}
    compile_s = None
    if nb is not None:
        t = time.perf_counter()
        _warm(nb, p)
        compile_s = time.perf_counter() - t

    # Batch IK and FK, with and without the joint limits.
    pts = bench_points(d, points)
    ref = planar2t.ik_batch(d, pts, check_limits=False)
    q = np.column_stack([ref.x_A5, ref.x_B5])
    q = np.ascontiguousarray(q[np.isfinite(q).all(axis=1)])
    q = np.ascontiguousarray(np.resize(q, (points, 2)))
    for name, check in (("ik_batch", False), ("ik_batch (limits)", True)):
        ours = lambda c=check: _cols(planar2t.ik_batch(d, pts, check_limits=c))  # noqa: E731
        fns: dict[str, Callable[[], Any]] = {
            "planar2t": ours, "numpy": lambda c=check: peers.numpy_ik(p, pts, c)}
        if nb is not None:
            fns["numba"] = lambda c=check: _numba_cols(nb["ik"], p, pts, c)
            fns["limit"] = lambda: _numba_cols(nb["fill"], out_only=points)
        agreement[f"{name}: numpy"] = columns_differ(fns["numpy"](), ours())
        if nb is not None:
            agreement[f"{name}: numba"] = columns_differ(fns["numba"](), ours())
        results[name] = interleaved(fns, rounds)
    ours_fk = lambda: _cols(planar2t.fk_batch(d, q, check_limits=False))  # noqa: E731
    fns = {"planar2t": ours_fk, "numpy": lambda: peers.numpy_fk(p, q)}
    if nb is not None:
        fns["numba"] = lambda: _numba_cols(nb["fk"], p, q)
        fns["limit"] = lambda: _numba_cols(nb["fill"], out_only=points)
    for peer in ("numpy", "numba"):
        if peer in fns:
            agreement[f"fk_batch: {peer}"] = columns_differ(fns[peer](), ours_fk())
    results["fk_batch"] = interleaved(fns, rounds)

    # Scalar IK from Python, per call.
    py_ik = peers.python_ik(d)
    calls = 20000
    assert abs(py_ik(110.0, 90.0)[0] - planar2t.ik(d, 110.0, 90.0).x_A5) < 1e-12
    t = interleaved({
        "planar2t": lambda: [planar2t.ik(d, 110.0, 90.0) for _ in range(calls)],
        "python": lambda: [py_ik(110.0, 90.0) for _ in range(calls)],
    }, rounds)
    results["ik scalar"] = {k: v / calls for k, v in t.items()}

    # The map and the per-node reduction on one grid.
    g = grid(d, map_step)
    xs, ys = np.asarray(g.x), np.asarray(g.y)
    ref_map = planar2t_map(d, g)
    fns = {"planar2t": lambda: planar2t_map(d, g)}
    if nb is not None:
        fns["numba"] = lambda: _numba_map(nb["map4"], p, xs, ys)
        fns["limit"] = lambda: _numba_map(nb["fill_map"], None, xs, ys)
        agreement["map: numba"] = maps_differ(fns["numba"](), ref_map)
    small = grid(d, 0.5)
    agreement["map: numpy (step 0.5)"] = maps_differ(
        peers.numpy_map(p, np.asarray(small.x), np.asarray(small.y)), planar2t_map(d, small))
    del ref_map
    results["map"] = interleaved(fns, rounds)

    ref_glob = planar2t_global(d, g, "nodes")
    fns = {"planar2t": lambda: planar2t_global(d, g, "nodes")}
    if nb is not None:
        fns["numba"] = lambda: peers.numba_reduction(nb, "reduce_nodes", p, xs, ys)
        agreement["nodes: numba"] = globals_differ(fns["numba"](), ref_glob)
    agreement["nodes: planar2t rows path"] = globals_differ(planar2t_global(d, g), ref_glob)
    agreement["nodes: numpy (step 0.5)"] = globals_differ(
        peers.numpy_global(p, np.asarray(small.x), np.asarray(small.y)), planar2t_global(d, small, "nodes"))
    results["nodes"] = interleaved(fns, rounds)
    results["rows vs nodes (algorithmic)"] = interleaved(
        {"planar2t": lambda: planar2t_global(d, g), "nodes": lambda: planar2t_global(d, g, "nodes")}, rounds)

    # The row-structured reduction over many rows.
    for n in rows:
        gr = grid(d, 0.0, rows=n)
        ys = np.asarray(gr.y)
        args = (p, gr.x_anchor, int(round(gr.x[0] / gr.step)), gr.nx, gr.step, ys)
        fns = {"planar2t": lambda gr=gr: planar2t_global(d, gr)}
        if nb is not None:
            fns["numba"] = lambda args=args: peers.numba_reduction(nb, "reduce_rows", *args)
            agreement[f"rows {n}: numba"] = globals_differ(fns["numba"](), planar2t_global(d, gr))
        results[f"rows {n:.0e}"] = interleaved(fns, rounds)

    return {
        "machine": machine(),
        "workload": {"points": points, "map_step_mm": map_step, "map_nodes": len(g), "rows": rows},
        "numba_compile_s": compile_s,
        "times_s": results,
        "verdicts": verdicts(results),
        "agreement": agreement,
        "agree": not any(agreement.values()),
    }


def _cols(b: Any) -> tuple[np.ndarray, ...]:
    return tuple(getattr(b, f) for f in b.__dataclass_fields__)


def _numba_cols(kernel: Any, *args: Any, out_only: int | None = None) -> tuple[np.ndarray, ...]:
    n = out_only if out_only is not None else args[1].shape[0]
    out = peers.empty_block_columns(n) if out_only is not None else peers.empty_columns(n)
    kernel(*args, *out)
    return out


def _numba_map(kernel: Any, p: np.ndarray | None, xs: np.ndarray, ys: np.ndarray) -> dict[str, np.ndarray]:
    shape = (ys.size, xs.size)
    out = tuple(np.empty(shape) for _ in peers.MAP_FIELDS)
    reason = np.empty(shape, np.uint32)
    if p is None:
        kernel(out, reason)
    else:
        kernel(p, xs, ys, out, reason)
    return {"reason": reason, **dict(zip(peers.MAP_FIELDS, out))}


def _warm(nb: dict[str, Any], p: np.ndarray) -> None:
    """Compiles every kernel on tiny inputs (the compile time is reported, not timed)."""
    two = np.array([[97.5, 80.0], [0.0, 0.0]])
    _numba_cols(nb["ik"], p, two, True)
    _numba_cols(nb["fk"], p, two)
    _numba_cols(nb["fill"], out_only=2)
    xs = ys = np.array([0.0, 80.0])
    _numba_map(nb["map4"], p, xs, ys)
    _numba_map(nb["fill_map"], None, xs, ys)
    nb["reduce_nodes"](p, xs, ys)
    nb["reduce_rows"](p, 0.0, 0, 2, 1.0, ys)


def verdicts(results: dict[str, dict[str, float]]) -> list[dict[str, Any]]:
    """Each target of issue 11 with the measured ratio and whether it is met."""
    out = []
    for (work, peer), (kind, target) in TARGETS.items():
        works = [w for w in results
                 if w == work or (work == "rows" and w.startswith("rows ") and "vs" not in w)]
        for w in works:
            t = results[w]
            if peer not in t:
                continue
            ratio = t[peer] / t["planar2t"] if kind == "speed" else t["planar2t"] / t[peer]
            met = ratio >= target if kind == "speed" else ratio <= target
            out.append({"workload": w, "peer": peer, "kind": kind, "target": target, "ratio": ratio,
                        "met": met})
    return out


def render(r: dict[str, Any]) -> str:
    m = r["machine"]
    lines = [
        f"{m['date']}; load average {m['load_average'][0]:.2f}; {m['cpu']}, {m['cores']} cores; "
        f"rayon threads {m['rayon_threads']}; numpy {m['numpy']}; numba {m.get('numba')} "
        f"({m.get('numba_threads')} threads, {m.get('numba_layer')} layer)",
        "",
        f"{'workload':28s} " + " ".join(f"{k:>12s}" for k in ("planar2t", "numpy", "numba", "python",
                                                               "limit", "nodes")),
    ]
    for w, t in r["times_s"].items():
        unit, scale = ("µs", 1e6) if w == "ik scalar" else ("ms", 1e3)
        cells = [f"{t[k] * scale:10.3f}{unit}" if k in t else f"{'':12s}"
                 for k in ("planar2t", "numpy", "numba", "python", "limit", "nodes")]
        lines.append(f"{w:28s} " + " ".join(cells))
    lines += ["", f"{'target':44s} {'ratio':>8s} {'target':>8s}  met"]
    for v in r["verdicts"]:
        what = (f"{v['workload']}: speed vs {v['peer']}" if v["kind"] == "speed"
                else f"{v['workload']}: time / {v['peer']}")
        op = ">=" if v["kind"] == "speed" else "<="
        lines.append(f"{what:44s} {v['ratio']:8.2f} {op} {v['target']:5.1f}  {'yes' if v['met'] else 'NO'}")
    alg = r["times_s"].get("rows vs nodes (algorithmic)")
    if alg:
        gain = alg["nodes"] / alg["planar2t"]
        lines.append(f"{'algorithmic gain: rows path vs nodes path':44s} {gain:8.1f}")
    lines.append("")
    lines += [f"{k}: {'agree' if not v else '; '.join(v)}" for k, v in r["agreement"].items()]
    return "\n".join(lines)


def fresh_pages() -> bool:
    """Makes glibc's malloc take every block of 1 MiB or more straight from the OS (and give it
    back on free), for every runtime in the process alike, so that each timed call writes fresh
    pages: by default the threshold adapts to freed blocks and later calls reuse warm memory or
    not, depending on what ran before. Returns whether it could (glibc only)."""
    try:
        libc = ctypes.CDLL("libc.so.6")
    except OSError:
        return False
    m_trim_threshold, m_mmap_threshold = -1, -3
    return bool(libc.mallopt(m_mmap_threshold, 1 << 20)) and bool(libc.mallopt(m_trim_threshold, 1 << 20))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=10**6, help="batch size (default 10⁶)")
    ap.add_argument("--map-step", type=float, default=0.05, help="map grid step, mm (default 0.05)")
    ap.add_argument("--rows", type=int, nargs="*", default=[10**4, 10**5, 10**6],
                    help="row counts of the row-structured reduction")
    ap.add_argument("--rounds", type=int, default=7, help="interleaved rounds (best is kept)")
    ap.add_argument("--threads", type=int, help="threads for rayon and numba")
    ap.add_argument("--no-numba", action="store_true", help="skip numba")
    ap.add_argument("--numba-layer", choices=["default", "omp", "tbb", "workqueue"], default="default",
                    help="numba's threading layer (default: numba's own choice)")
    ap.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    a = ap.parse_args(argv)
    fresh = fresh_pages()
    try:
        import numba

        numba.config.THREADING_LAYER = a.numba_layer
        if a.threads:
            numba.set_num_threads(a.threads)
    except ImportError:
        pass
    if a.threads:
        os.environ["RAYON_NUM_THREADS"] = str(a.threads)
    r = run(a.points, a.map_step, a.rows, a.rounds, use_numba=not a.no_numba)
    r["machine"]["fresh_pages"] = fresh
    print(render(r))
    if a.json:
        Path(a.json).write_text(json.dumps(r, indent=2), encoding="utf-8")
    return 0 if r["agree"] else 1


if __name__ == "__main__":
    sys.exit(main())
