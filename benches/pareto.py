"""Benchmark: the Pareto front of a sweep table against its size (random objectives in [0, 1)).

    python benches/pareto.py [--sizes 10000,100000,1000000] [--all-pairs 10000,40000]

The front is found in lexicographic order against the front so far (``planar2t.pareto``): the work
is n·(front + block) comparisons. ``--all-pairs`` times, on the same tables, the test it replaced:
every row against every row, vectorised in blocks of 512 rows (n² comparisons).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from planar2t.pareto import pareto_front


def all_pairs_front(f: np.ndarray) -> np.ndarray:
    """The replaced test (objectives to minimise, (n, k)): each block of rows against all rows."""
    front = np.zeros(len(f), dtype=bool)
    for s in range(0, len(f), 512):
        a = f[s : s + 512, None, :]
        front[s : s + 512] = ~np.any(np.all(f[None] <= a, axis=2) & np.any(f[None] < a, axis=2), axis=1)
    return front


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="10000,100000,1000000")
    ap.add_argument("--all-pairs", default="", help="sizes at which to time the replaced n² test too")
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    print("rows       objectives  front  seconds  method")
    old_sizes = {int(s) for s in args.all_pairs.split(",") if s}
    sizes = {int(s) for s in args.sizes.split(",") if s} | old_sizes
    for n in sorted(sizes):
        table = {"area": rng.random(n), "gec": rng.random(n), "lci": rng.random(n)}
        for senses in ({"area": "max", "gec": "min"}, {"area": "max", "gec": "min", "lci": "min"}):
            t = time.perf_counter()
            front = pareto_front(table, senses)  # type: ignore[arg-type]
            took = time.perf_counter() - t
            print(f"{n:<10} {len(senses):<11} {int(front.sum()):<6} {took:<8.3f} front so far")
            if n in old_sizes:
                f = np.column_stack([table[k] if v == "min" else -table[k] for k, v in senses.items()])
                t = time.perf_counter()
                old = all_pairs_front(f)
                assert (old == front).all()
                took = time.perf_counter() - t
                print(f"{n:<10} {len(senses):<11} {int(old.sum()):<6} {took:<8.3f} all pairs")


if __name__ == "__main__":
    main()
