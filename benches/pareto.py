"""Benchmark: the Pareto front of a sweep table against its size (random objectives in [0, 1)).

    python benches/pareto.py [--sizes 10000,100000,1000000]

The front is found in lexicographic order against the front so far (``planar2t.pareto``): the work
is n·(front + block) comparisons, where the all-pairs test it replaced was n²
(6.6 s at 10⁴ rows, 106 s at 4·10⁴, measured before the change).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from planar2t.pareto import pareto_front


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="10000,100000,1000000")
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    print("rows       objectives  front  seconds")
    for n in (int(s) for s in args.sizes.split(",")):
        table = {"area": rng.random(n), "gec": rng.random(n), "lci": rng.random(n)}
        for senses in ({"area": "max", "gec": "min"}, {"area": "max", "gec": "min", "lci": "min"}):
            t = time.perf_counter()
            front = pareto_front(table, senses)  # type: ignore[arg-type]
            print(f"{n:<10} {len(senses):<11} {int(front.sum()):<6} {time.perf_counter() - t:.3f}")


if __name__ == "__main__":
    main()
